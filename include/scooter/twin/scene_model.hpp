#pragma once
// A compiled scene: the MJCF scene file (which includes models/robot.xml) plus the catalogue
// objects it should hold, compiled once into one read-only mjModel shared by every World that
// runs it (one mjData per running trial).

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scooter/twin/object_catalogue.hpp"

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace scooter::twin {

/// A pose on the floor: position and heading. yaw 0 means the vehicle's forward (+y) is world +y.
struct Pose2d {
  double x_m = 0;
  double y_m = 0;
  double yaw_rad = 0;
  Eigen::Isometry3d toIsometry() const;
};

/// A surface objects can stand on: an axis-aligned top face, from a `surface_<name>` site.
struct Surface {
  std::string name;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();   // centre of the top face, z up
  Eigen::Vector2d half_extent_m = Eigen::Vector2d::Zero();  // usable half size along S's x, y
};

/// A numbered tag on a surface (`tag_<surface>_<k>` sites).
struct Tag {
  std::string name;
  std::string surface;
  int number = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

/// Where the robot's parts live in the compiled model (MuJoCo ids and addresses).
struct RobotIndex {
  std::array<int, 3> base_qpos{};  // base_x, base_y, base_yaw
  std::array<int, 3> base_dof{};
  std::array<int, 3> base_actuator{};
  std::array<int, 6> arm_qpos{};
  std::array<int, 6> arm_dof{};
  std::array<int, 6> arm_actuator{};
  std::array<int, 2>
      finger_qpos{};  // left, right (opening of each, 0 .. half wire::kGripperStroke_m)
  std::array<int, 2> finger_dof{};
  int gripper_actuator = -1;
  int scooter_body = -1;
  int gripper_body = -1;
  int arm_base_body = -1;  // ur5_base: where the arm is mounted
  int laser_body = -1;
  int laser_mocap = -1;
  int user_arm_mocap = -1;  // the user's left arm (what is seen of it), shoulder to device
  int tcp_site = -1;
  int basket_site = -1;
  std::array<int, 2> laser_site{};
  std::vector<int> pad_geoms;
  std::vector<int> sensor_cameras;  // in capture order
  std::vector<std::string> sensor_names;
  int projector_camera = -1;
  // A scene compiled with SceneOptions::free_hand: the hand's free joint and its drive.
  int free_hand_qpos = -1;   // position 3, quaternion 4
  int free_hand_dof = -1;    // 6
  int free_hand_mocap = -1;  // the drive's target (a mocap body)
  int free_hand_weld = -1;   // the weld from the target to gripper_base
  bool freeHand() const { return free_hand_weld >= 0; }
};

/// How a scene is compiled.
struct SceneOptions {
  /// The gripper off the arm (grasp-eval: grasps tried without the arm and its planner): the
  /// models/robot.xml the scene includes is compiled with its gripper_base (and fingers) moved
  /// from the UR5's flange to a free body of the world, pulled by a weld from a mocap target
  /// (World::placeFreeHand, World::driveFreeHand). Parked out of the sensors' view; the arm
  /// stays, its flange bare. The scene must include a file named robot.xml.
  bool free_hand = false;
};

/// A catalogue object present in the model.
/// One geom of an object, as MuJoCo collides it (catalogue objects are primitives only).
struct Primitive {
  enum class Type { kSphere, kCapsule, kCylinder, kEllipsoid, kBox };
  Type type = Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // MuJoCo's geom_size: radius, half-length(s)
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();  // in the object's (body) frame
  /// Whether p_O (object frame) lies inside the geom.
  bool contains(const Eigen::Vector3d& p_O) const;
  /// Its exact axis-aligned half extent in the object frame, about X_OP's origin.
  Eigen::Vector3d halfExtent_O() const;
  /// Geom `g` of a compiled model (pose in its body's frame); nothing for a mesh, a height field
  /// or a plane. The scene's objects and the catalogue's checks read their geoms through it.
  static std::optional<Primitive> fromGeom(const mjModel* m, int g);
};

struct SceneObject {
  ObjectSpec spec;
  int body = -1;
  int qpos_adr = -1;  // free joint: 3 position + 4 quaternion (w, x, y, z)
  int dof_adr = -1;
  std::vector<Primitive> shape = {};  // its geoms: the true shape the judge tests points against
  /// Whether p_O (object frame) lies inside any of its geoms.
  bool contains(const Eigen::Vector3d& p_O) const;
};

class SceneModel {
 public:
  /// Compiles `scene_xml` with the given objects added to its world body. Throws
  /// std::runtime_error naming the file (scene or object) and MuJoCo's message with its line, or
  /// naming the missing robot element when the scene does not include models/robot.xml.
  /// Each object also gets an inactive weld to the gripper's base, named "scooter_hold_<object>":
  /// the pads' static friction (twin::Grip, grip.cpp) and the execution oracle of
  /// `run --oracle` (Grip::fixToHand) hold it with it.
  static std::shared_ptr<const SceneModel> load(const std::filesystem::path& scene_xml,
                                                const std::vector<ObjectSpec>& objects = {},
                                                const SceneOptions& options = {});
  ~SceneModel();
  SceneModel(const SceneModel&) = delete;
  SceneModel& operator=(const SceneModel&) = delete;

  const mjModel* model() const { return model_; }
  const std::filesystem::path& scenePath() const { return scene_path_; }
  const SceneOptions& options() const { return options_; }
  const RobotIndex& robot() const { return robot_; }
  const std::vector<SceneObject>& objects() const { return objects_; }
  /// The object with this name; throws std::out_of_range if the scene does not hold it.
  const SceneObject& object(const std::string& name) const;
  const std::vector<Surface>& surfaces() const { return surfaces_; }
  const Surface& surface(const std::string& name) const;
  const std::vector<Tag>& tags() const { return tags_; }
  /// Start poses from `start_point*` sites, by site name.
  const std::vector<std::pair<std::string, Pose2d>>& startPoints() const { return starts_; }
  std::optional<Pose2d> startPoint(const std::string& name) const;
  /// The first start point (sorted by name), or the origin when the scene defines none.
  Pose2d defaultStart() const;

 private:
  SceneModel() = default;
  void index();

  mjModel* model_ = nullptr;
  std::filesystem::path scene_path_;
  SceneOptions options_;
  RobotIndex robot_;
  std::vector<SceneObject> objects_;
  std::vector<Surface> surfaces_;
  std::vector<Tag> tags_;
  std::vector<std::pair<std::string, Pose2d>> starts_;
};

}  // namespace scooter::twin
