#include "scooter/motion/kinematics.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>

#include <stdexcept>

#include "scooter/wire/paths.hpp"

namespace scooter::motion {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

}  // namespace

const std::array<std::string, 6>& Kinematics::armJointNames() {
  static const std::array<std::string, 6> kNames = {"shoulder_pan", "shoulder_lift", "elbow",
                                                    "wrist_1",      "wrist_2",       "wrist_3"};
  return kNames;
}

Kinematics Kinematics::loadUrdf(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(path.string() + ": URDF file does not exist");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(path.string());
  if (!model) throw std::runtime_error(path.string() + ": urdfdom could not parse the URDF");

  Kinematics k;
  k.root_ = model->getRoot()->name;
  for (const auto& [name, link] : model->links_) {
    k.links_.push_back(name);
    for (const auto& collision : link->collision_array) {
      if (!collision || !collision->geometry) continue;
      CollisionShape shape;
      shape.link = name;
      shape.name = collision->name;
      shape.X_LS = toIsometry(collision->origin);
      switch (collision->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*collision->geometry);
          shape.type = CollisionShape::Type::kBox;
          shape.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*collision->geometry);
          shape.type = CollisionShape::Type::kCylinder;
          shape.size = Eigen::Vector3d(c.radius, c.length, 0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sp = static_cast<const urdf::Sphere&>(*collision->geometry);
          shape.type = CollisionShape::Type::kSphere;
          shape.size = Eigen::Vector3d(sp.radius, 0, 0);
          break;
        }
        default:
          throw std::runtime_error(path.string() + ": link '" + name +
                                   "' has a mesh collision; the stack models boxes, cylinders "
                                   "and spheres");
      }
      k.shapes_.push_back(shape);
    }
  }
  for (const auto& [name, joint] : model->joints_) {
    Joint j;
    j.name = name;
    j.parent = joint->parent_link_name;
    j.child = joint->child_link_name;
    j.X_PJ = toIsometry(joint->parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
    switch (joint->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        j.type = Joint::Type::kRevolute;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = Joint::Type::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = Joint::Type::kFixed;
        break;
      default:
        throw std::runtime_error(path.string() + ": joint '" + name +
                                 "' has a type the stack does not model (fixed, revolute, "
                                 "continuous, prismatic)");
    }
    if (joint->mimic) j.mimic = joint->mimic->joint_name;
    if (joint->limits)
      k.limits_[name] = {joint->limits->lower, joint->limits->upper, joint->limits->velocity,
                         joint->limits->effort};
    k.parent_joint_[j.child] = j;
  }
  for (const auto& name : armJointNames())
    if (!model->getJoint(name))
      throw std::runtime_error(path.string() + ": no joint named '" + name +
                               "' (the stack expects the UR5's six joints)");
  return k;
}

Kinematics Kinematics::loadDefault() {
  return loadUrdf(wire::projectRoot() / "models" / "ur5_2f85.urdf");
}

std::vector<std::string> Kinematics::linkNames() const { return links_; }

const JointLimits& Kinematics::limits(const std::string& joint) const {
  const auto it = limits_.find(joint);
  if (it == limits_.end()) throw std::out_of_range("no limits for joint '" + joint + "'");
  return it->second;
}

std::vector<Kinematics::Joint> Kinematics::chain(const std::string& link) const {
  if (link != root_ && !parent_joint_.count(link))
    throw std::out_of_range("unknown link '" + link + "'");
  std::vector<Joint> joints;
  for (std::string current = link; current != root_;) {
    joints.push_back(parent_joint_.at(current));
    current = joints.back().parent;
  }
  std::reverse(joints.begin(), joints.end());
  return joints;
}

Eigen::Isometry3d Kinematics::linkPose(const std::string& link, const wire::ArmVector& q,
                                       double finger_opening_m) const {
  if (link != root_ && !parent_joint_.count(link))
    throw std::out_of_range("unknown link '" + link + "'");
  auto jointValue = [&](const Joint& j) {
    const std::string& name = j.mimic.empty() ? j.name : j.mimic;
    const auto& arm = armJointNames();
    for (int i = 0; i < 6; ++i)
      if (arm[i] == name) return q[i];
    return finger_opening_m;
  };
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::string current = link;
  while (current != root_) {
    const Joint& j = parent_joint_.at(current);
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == Joint::Type::kRevolute)
      motion.linear() = Eigen::AngleAxisd(jointValue(j), j.axis.normalized()).toRotationMatrix();
    else if (j.type == Joint::Type::kPrismatic)
      motion.translation() = jointValue(j) * j.axis.normalized();
    X = j.X_PJ * motion * X;
    current = j.parent;
  }
  return X;
}

}  // namespace scooter::motion
