#pragma once
// The robot's kinematics as its software knows it: parsed from the URDF with urdfdom (the stack
// never reads the simulator's model). Forward kinematics of any link in the URDF's root frame
// (the vehicle frame V).

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scooter/wire/types.hpp"

namespace scooter::motion {

/// A joint's limits (rad or m, rad/s or m/s).
struct JointLimits {
  double lower = 0, upper = 0, velocity = 0, effort = 0;
};

/// One collision primitive of a link, from the URDF's <collision> elements.
struct CollisionShape {
  std::string link;
  std::string name;  // the <collision> element's name, or empty
  enum class Type { kBox, kCylinder, kSphere } type = Type::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: edge lengths; cylinder: radius, length;
                                                   //   sphere: radius
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  // shape frame in the link frame
};

class Kinematics {
 public:
  /// Parses a URDF; throws std::runtime_error naming the file if urdfdom rejects it or if the
  /// six arm joints (shoulder_pan .. wrist_3) are missing.
  static Kinematics loadUrdf(const std::filesystem::path& urdf_path);
  /// The project's robot (models/ur5_2f85.urdf).
  static Kinematics loadDefault();

  const std::string& rootLink() const { return root_; }
  std::vector<std::string> linkNames() const;
  /// Names of the six arm joints in order.
  static const std::array<std::string, 6>& armJointNames();
  const JointLimits& limits(const std::string& joint) const;
  /// The fingers' full opening, each (the URDF's finger_left upper limit: 0.0425 m for the 2F-85,
  /// half its 85 mm stroke).
  double maxFingerOpening_m() const { return limits("finger_left").upper; }
  /// Every link's collision primitives (meshes are not modelled: the URDF's are primitives).
  const std::vector<CollisionShape>& collisionShapes() const { return shapes_; }

  /// Pose of `link` in the root frame for arm configuration q and finger opening (per finger,
  /// 0 .. maxFingerOpening_m(); the right finger mimics the left). Throws std::out_of_range on an
  /// unknown link.
  Eigen::Isometry3d linkPose(const std::string& link, const wire::ArmVector& q_rad,
                             double finger_opening_m = 0) const;

  struct Joint;
  /// The joints from the root to `link`, in order (throws std::out_of_range on an unknown link).
  std::vector<Joint> chain(const std::string& link) const;

  /// One joint on a link's path to the root.
  struct Joint {
    std::string name;
    std::string parent, child;
    enum class Type { kFixed, kRevolute, kPrismatic } type = Type::kFixed;
    Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    std::string mimic;  // joint it mimics (multiplier 1), or empty
  };

 private:
  std::string root_;
  std::map<std::string, Joint> parent_joint_;  // by child link
  std::map<std::string, JointLimits> limits_;
  std::vector<std::string> links_;
  std::vector<CollisionShape> shapes_;
};

}  // namespace scooter::motion
