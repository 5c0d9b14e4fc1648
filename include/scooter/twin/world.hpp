#pragma once
// One running trial: an mjData on a shared SceneModel, with the robot's low-level controllers,
// the scooter's planar drive, object placement and the laser device. Ground truth lives here;
// only the twin's operator and judge may read it.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scooter/twin/arm_driver.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/wire/types.hpp"

struct mjData_;
typedef struct mjData_ mjData;

namespace scooter::twin {

/// A folded arm pose that keeps the arm out of the sensors' view of the workspace.
wire::ArmVector homeConfiguration();

/// Where a laser beam hit the scene.
struct LaserHit {
  int beam = 0;                                   // 0 or 1
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // hit point in the world
  int geom = -1;                                  // the geom it hit
  int body = -1;                                  // that geom's body
};

/// Whether a geom (by World::geomName) belongs to the gripper: a finger, a pad or its base.
bool isHandGeom(const std::string& geom);

class World {
 public:
  explicit World(std::shared_ptr<const SceneModel> scene);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const SceneModel& scene() const { return *scene_; }
  std::shared_ptr<const SceneModel> scenePtr() const { return scene_; }
  /// This world's own copy of the scene's model (sleeping objects leave the contact solver by
  /// their geoms' contact bits).
  const mjModel* model() const { return model_; }
  mjData* data() { return data_; }
  const mjData* data() const { return data_; }

  /// Back to the model's initial state: arm at home, gripper open, base at the scene's default
  /// start point, every object stowed out of the way, laser off.
  void reset();
  double time_s() const;

  // ---- scooter base (planar, on the floor) ----
  void setBasePose(const Pose2d& pose_W);
  Pose2d basePose() const;
  /// The vehicle frame V in the world.
  Eigen::Isometry3d X_WV() const;
  /// Drives with a forward speed and a yaw rate in the vehicle frame until changed.
  void driveBase(double forward_mps, double yaw_rate_radps);
  /// The first contact (now, as last computed) between the scooter with its arm (and the object
  /// `carried` in its hand, if named) and anything else, as "<scooter geom> / <other geom>", or
  /// nothing. `depth_m`, if given: how deep that contact is (m, >= 0).
  std::optional<std::string> scooterContact(const std::string& carried = "",
                                            double* depth_m = nullptr) const;
  /// The names of the geoms touching `object` now (as last computed), each once. A sleeping
  /// object has no contacts (see setSleeping); the robot near it wakes it first.
  std::vector<std::string> objectContacts(const std::string& object) const;
  /// A geom's name, or "geom <id> of <body>" for an unnamed one.
  std::string geomName(int geom) const;
  /// A footprint probe: the base put at `pose` (and `carried`, if named, at X_TcpO from the
  /// hand), positions and contacts computed, nothing else (cheaper than forward()); then
  /// scooterContact. Call setBasePose or forward() afterwards to make the world whole again.
  std::optional<std::string> probeScooterAt(
      const Pose2d& pose, const std::string& carried = "",
      const Eigen::Isometry3d& X_TcpO = Eigen::Isometry3d::Identity(), double* depth_m = nullptr);

  // ---- objects ----
  /// Puts an object at a pose (its bounding-box centre) at rest.
  void placeObject(const std::string& name, const Eigen::Isometry3d& X_WO);
  /// Puts an object upright on a surface at (x, y) in the surface's frame, yawed by yaw_rad.
  void placeOnSurface(const std::string& name, const Surface& surface, double x_m, double y_m,
                      double yaw_rad = 0);
  /// Moves an object far away from everything, at rest.
  void stowObject(const std::string& name);
  Eigen::Isometry3d objectPose(const std::string& name) const;
  /// The object's pose at the instant of the last kinematics pass: the instant X_WTcp, the
  /// contacts and every other derived quantity describe (objectPose is the state integrated one
  /// step further). Relative poses of the object and the hand take both from the same instant.
  Eigen::Isometry3d objectPoseAtKinematics(const std::string& name) const;
  Eigen::Vector3d objectLinearVelocity(const std::string& name) const;

  // ---- arm and gripper (encoders, and the controllers' commands) ----
  wire::ArmVector armPositions() const;
  wire::ArmVector armVelocities() const;
  /// Teleports the arm to q (at rest) and holds it there.
  void setArmConfiguration(const wire::ArmVector& q_rad);
  /// Holds the arm at q from now on (the PD loop moves it there).
  void holdArm(const wire::ArmVector& q_rad);
  /// Follows a trajectory, stepping physics until it ends and the arm settles.
  wire::MotionResult executeTrajectory(const wire::JointTrajectory& trajectory);
  /// Sets the gripper's fingers to a pad distance at once (at rest, no force).
  void setGripperWidth(double width_m);
  /// Runs a gripper command, stepping physics until the fingers stop.
  wire::MotionResult runGripper(const wire::GripperCommand& command, double timeout_s = 4.0);
  double gripperWidth() const;
  GripperDriver::State gripperState() const { return gripper_.state(); }
  /// The tool centre point (between the pads; z approach, y closing) in the world.
  Eigen::Isometry3d X_WTcp() const;
  /// The origin of the arm's base (the UR5's mounting flange on the pedestal) in the world.
  Eigen::Vector3d armBase_W() const;
  /// The hand's length from the tool centre point to the wrist's last joint (wrist_3_link's
  /// origin), in the model: 0.1425 m of the 2F-85 and 0.0823 m of the tool flange.
  double tcpToWrist_m() const;
  /// The judge's "in the basket", as a person looking into it would say: the object at rest
  /// (slower than 2 cm/s, or asleep), its centre inside the basket's walls (the MJCF's
  /// basket_volume site, in x and y), its lowest corner below the rim by 1 cm or more (supported
  /// by the floor, by what lies on it or by a wall below the rim: it cannot stand through a wall),
  /// and not touching the gripper — whatever the height of its centre. An object across the rim
  /// or resting on it outside is not in.
  bool inBasket(const std::string& object) const;
  /// At rest, as the judge means it: slower than 2 cm/s, or asleep.
  bool atRest(const std::string& object) const;
  /// The lowest of the 8 corners of the object's catalogue box (size_m about its origin), world z.
  double lowestCorner_z(const std::string& object) const;
  wire::JointState jointState() const;

  // ---- the free hand (a scene compiled with SceneOptions::free_hand) ----
  /// Puts the hand with its tcp at X_WTcp, at rest, its drive's target with it (what stuck to
  /// the pads is let go). Throws std::logic_error without a free hand.
  void placeFreeHand(const Eigen::Isometry3d& X_WTcp);
  /// Moves the drive's target to X_WTcp: from the next step its weld pulls the hand there (it
  /// stops against what it meets, as the arm's hand does against its PD loop).
  void driveFreeHand(const Eigen::Isometry3d& X_WTcp);

  // ---- laser device ----
  /// Places the handheld device at origin_W pointing along direction_W with 0, 1 (aiming) or 2
  /// (confirming) beams lit.
  void setLaser(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, int beams_lit);
  /// Aims from the user's hand, held in `posture` (laserHandFor_W), at a world point (the beams
  /// are 3 cm apart: one lands beside it).
  void aimLaserAt(const Eigen::Vector3d& target_W, int beams_lit, int posture = 0);
  int laserBeamsLit() const { return beams_lit_; }
  /// Switches beams on or off (0, 1, 2) without moving the device.
  void setLaserBeams(int beams_lit);
  /// Where beam 0 or 1 leaves the device, in the world.
  Eigen::Vector3d laserBeamOrigin_W(int beam) const;
  /// Ray-casts the lit beams against the scene (the laser device itself excluded).
  std::vector<LaserHit> laserHits() const;
  /// The seated user's eyes (between them) and left shoulder, in the world (models/README.md, "The
  /// seated user": a men's 50th-percentile body on the scooter's seat).
  Eigen::Vector3d userEye_W() const;
  Eigen::Vector3d userShoulder_W() const;
  /// Where the user's left hand holds the laser device to point at `target_W`, in one of
  /// kLaserHandPostures (models/README.md, "The seated user"). Posture 0: on the line from the
  /// eyes to the target, the pointing reach (0.60 m) from the shoulder: a person points along
  /// what they see. Then, sitting up, leaning forward, leaning forward and to the left, and to the
  /// right (16 each): on the line from the leaning eyes, then at 15 places on the pointing arm's
  /// sphere about the leaning shoulder (straight ahead to out to the left, across to the right;
  /// level, below, above).
  Eigen::Vector3d laserHandFor_W(const Eigen::Vector3d& target_W, int posture = 0) const;
  static constexpr int kLaserHandPostures = 64;
  /// The first thing a beam from origin_W along direction_W meets, as laserHits sees it (the
  /// laser device and the hand holding it excluded); nothing when it meets nothing.
  std::optional<LaserHit> castBeam(const Eigen::Vector3d& origin_W,
                                   const Eigen::Vector3d& direction_W) const;
  /// The free height over a surface: how far up from its top (its centre and four points halfway
  /// to its edges, the least of them) the first fixed thing is (a shelf's next board), movable
  /// ones (objects, the arm) looked past; infinity under the open sky.
  double clearanceAbove_m(const Surface& surface) const;
  /// The hand at rest: pointing straight ahead at the floor 1.5 m ahead of the scooter.
  Eigen::Vector3d laserHandPosition_W() const;

  // ---- physics ----
  /// Steps physics n times (controllers run every step). Returns false if MuJoCo reported the
  /// simulation unstable: the world is then put back as it was before that step, at rest, and
  /// what was in the hand let go (the attempt is lost, not the run nor the trial's other objects).
  bool step(int n = 1);
  /// Steps for a duration of simulated time.
  bool stepFor(double duration_s);
  bool diverged() const { return diverged_; }
  /// Calls `observer` after the step that reaches each multiple of period_s of simulated time
  /// (a camera recording a video); null stops it. It must not step the world.
  void setObserver(std::function<void()> observer, double period_s);
  /// Recomputes positions (after a teleport) without advancing time.
  void forward();
  /// Sleeping (on by default), as PhysX and Bullet do it (MuJoCo 2.2 has none): objects that have
  /// stayed still for 0.3 s (below 2 mm/s and 0.05 rad/s), touching furniture or each other but
  /// not the robot, with no part of the robot near, are taken out of the contact solver and held
  /// where they are, their weight cancelled, until the robot or a moving object comes near one of
  /// them (those it touched wake with it) or it is placed. Off: every object is simulated always.
  void setSleeping(bool on);
  bool asleep(const std::string& object) const;

  // ---- copies and the execution oracle (experiments, never the stack) ----
  /// Makes this world's state a copy of `other`'s (physics, sleeping, the controllers, the
  /// laser; not the observer): for trying something out without touching the trial's world.
  /// Throws std::invalid_argument unless both run on the same scene.
  void copyStateFrom(const World& other);
  /// Fixes `object` to the gripper's base where it now is in the hand (its weld) until
  /// freeFromHand, whatever the load (the execution oracle). False, nothing fixed, when the scene
  /// has no weld for it.
  bool fixToHand(const std::string& object);
  /// Frees whatever fixToHand fixed.
  void freeFromHand();
  /// The object fixed to the hand, or "".
  const std::string& fixedToHand() const { return fixed_to_hand_; }

  /// The object the pads hold by static friction now (world_grip.cpp), or "".
  std::string stuckInHand() const;
  /// Static friction at the pads on (the default) or off (MuJoCo's friction alone:
  /// for measuring what it changes and costs).
  void setStaticFriction(bool on);
  /// How often the pads' friction gave way (a stuck object's load past the limit) since reset.
  int gripSlips() const { return grip_slips_; }

 private:
  void stepOnce();
  // Static friction at the pads (world_grip.cpp).
  struct PadContacts {
    struct Point {
      Eigen::Vector3d p_W;
      double normal_N, mu, mu_torsion_m;
      double cone_used;  // of its friction cone (1: it slides)
    };
    std::vector<Point> points;
    bool left = false, right = false;  // a pad of that finger presses on the object
  };
  void activateHandWeld(int weld);  // the object's weld to the hand, where it is now
  void initGrip();
  void initFreeHand();
  void requireFreeHand(const char* what) const;
  void updateGrip();
  void unstick();
  void setPadFriction(bool on);
  PadContacts padContacts(int object) const;
  bool frictionHolds(int object, const PadContacts& contacts) const;
  void updateSleep();
  void setContacts(std::size_t object, bool on);
  void holdUp(std::size_t object);  // its weight cancelled
  void sleep(std::size_t object);
  void wake(std::size_t object);
  void wakeIsland(std::size_t object);  // with every object it fell asleep with

  std::shared_ptr<const SceneModel> scene_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  // Sleeping, per object (the scene's order): bounding radius about the body's origin, how long
  // it has been still, whether it sleeps or is stowed; the robot's colliding geoms.
  bool sleeping_ = true;
  int steps_since_sleep_check_ = 0;
  std::vector<double> object_radius_m_, still_s_;
  std::vector<char> asleep_, stowed_;
  std::vector<int> island_;  // asleep: the island it fell asleep with
  std::vector<int> robot_geoms_;
  std::vector<char> ours_;  // per body: the scooter's tree (and, during a probe, what it carries)
  std::vector<int> object_of_body_;             // by body id: the object's index, or -1
  std::vector<std::vector<int>> object_geoms_;  // each object's geoms
  ArmDriver arm_;
  GripperDriver gripper_;
  double drive_forward_mps_ = 0;
  double drive_yaw_rate_radps_ = 0;
  int beams_lit_ = 0;
  bool diverged_ = false;
  /// The state before the step being taken (World::step keeps it before every step; a buffer
  /// reused): a diverging step puts the world back there, at rest (MuJoCo's own reset put every
  /// object at the model's origin pose: the rest of the trial then judged objects it had not
  /// touched as lifted).
  std::vector<double> good_state_;
  void keepGoodState();
  void restoreGoodState();
  std::function<void()> observer_;
  double observer_period_s_ = 0, observer_next_s_ = 0;
  std::string fixed_to_hand_;
  std::vector<char> pad_left_;       // per pad geom: on the left finger
  std::vector<int> pad_condim_;      // per pad geom: its condim while it slides
  std::vector<int> weld_of_object_;  // per object: its weld to the hand (-1: none)
  bool static_friction_ = true;
  int grip_slips_ = 0;
  int stuck_ = -1;           // the object stuck to the pads, or -1
  int grip_candidate_ = -1;  // the object both fingers touched at the last step
  Eigen::Isometry3d X_HO_last_ = Eigen::Isometry3d::Identity();  // and where it was in the hand
};

}  // namespace scooter::twin
