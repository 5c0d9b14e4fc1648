#pragma once
// One running trial: an mjData on a shared SceneModel, with the robot's low-level controllers,
// the scooter's planar drive and object placement. Ground truth lives here; only the twin's
// operator and judge may read it. The face is narrow; the concerns with state of their own are
// objects of their own, reached from it: the seated user (user(), a value), the laser device
// (laser()), the hand's grip (grip(): the pads' static friction and the oracle's hand weld).
// The world's own copy of the scene's model is edited at run time in one place only,
// src/twin/model_edits.hpp (which fields, and why); everything else reads it.

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scooter/twin/arm_driver.hpp"
#include "scooter/twin/grip.hpp"
#include "scooter/twin/laser_device.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/twin/seated_user.hpp"
#include "scooter/wire/types.hpp"

struct mjData_;
typedef struct mjData_ mjData;

namespace scooter::twin {

class ModelEdits;

/// A folded arm pose that keeps the arm out of the sensors' view of the workspace.
wire::ArmVector homeConfiguration();

/// Whether a geom (by World::geomName) belongs to the gripper: a finger, a pad or its base.
bool isHandGeom(const std::string& geom);

class World {
 public:
  /// A world on `scene` (not null), reset().
  explicit World(std::shared_ptr<const SceneModel> scene);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const SceneModel& scene() const { return *scene_; }
  std::shared_ptr<const SceneModel> scenePtr() const { return scene_; }
  /// This world's own copy of the scene's model, read-only: what changes in it as the world runs
  /// (sleepers' contact bits, the pads' condim, the hand's welds) changes in
  /// src/twin/model_edits.hpp only.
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

  // ---- the seated user and the laser device ----
  /// The person on the seat, where the scooter now stands.
  SeatedUser user() const { return SeatedUser(X_WV()); }
  /// The laser device the user holds.
  LaserDevice& laser() { return laser_; }
  const LaserDevice& laser() const { return laser_; }
  /// The free height over a surface: how far up from its top (its centre and four points halfway
  /// to its edges, the least of them) the first fixed thing is (a shelf's next board), movable
  /// ones (objects, the arm) looked past; infinity under the open sky.
  double clearanceAbove_m(const Surface& surface) const;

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

  // ---- copies (experiments, never the stack) ----
  /// Makes this world's state a copy of `other`'s (physics, sleeping, the controllers, the
  /// laser, the grip; not the observer): for trying something out without touching the trial's
  /// world. Throws std::invalid_argument unless both run on the same scene.
  void copyStateFrom(const World& other);

  // ---- the hand's grip ----
  /// The pads' static friction and the execution oracle's hand weld (experiments only fix an
  /// object to the hand).
  Grip& grip() { return grip_; }
  const Grip& grip() const { return grip_; }

 private:
  void stepOnce();
  void initFreeHand();
  void requireFreeHand(const char* what) const;
  void updateSleep();
  void setContacts(std::size_t object, bool on);
  void holdUp(std::size_t object);  // its weight cancelled
  void sleep(std::size_t object);
  void wake(std::size_t object);
  void wakeIsland(std::size_t object);  // with every object it fell asleep with

  std::shared_ptr<const SceneModel> scene_;
  std::unique_ptr<ModelEdits> edits_;  // owns the model's copy
  const mjModel* model_ = nullptr;     // edits_'s copy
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
  LaserDevice laser_{*this};
  Grip grip_;  // after edits_ and model_: made from them
};

}  // namespace scooter::twin
