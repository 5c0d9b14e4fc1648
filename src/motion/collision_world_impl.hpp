#pragma once
// The collision world's inside (collision_world.hpp), shared by its two sources:
// collision_world.cpp (the robot's shapes, the queries) and collision_world_cloud.cpp (the cloud
// made into octrees and support boxes). FCL and octomap stay inside src/.

#include <fcl/geometry/octree/octree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scooter/motion/collision_world.hpp"

namespace scooter::motion {
namespace detail {

constexpr double kHuge = 1e9;
// A shape meeting the target's points: this many contacts are looked at, whether any lies
// outside the closing region.
constexpr std::size_t kTargetContacts = 4096;

// The arm's links from the base out; shapes on other links belong to the vehicle.
inline const std::array<std::string, 10> kArmLinks = {
    "base_link",    "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
    "wrist_2_link", "wrist_3_link",  "gripper_base",   "finger_left",  "finger_right"};
enum Link {
  kBase,
  kShoulder,
  kUpperArm,
  kForearm,
  kWrist1,
  kWrist2,
  kWrist3,
  kGripper,
  kFingerL,
  kFingerR
};

/// Link pairs that can touch without being neighbours in the chain.
inline std::vector<std::pair<int, int>> selfPairs() {
  std::vector<std::pair<int, int>> pairs;
  for (int a : {kForearm, kWrist1, kWrist2, kWrist3, kGripper, kFingerL, kFingerR})
    for (int b : {kBase, kShoulder})
      if (!(a == kForearm && b == kShoulder)) pairs.emplace_back(a, b);
  pairs.emplace_back(kForearm, kShoulder);
  for (int a : {kWrist2, kWrist3, kGripper, kFingerL, kFingerR}) pairs.emplace_back(a, kUpperArm);
  for (int a : {kGripper, kFingerL, kFingerR}) pairs.emplace_back(a, kForearm);
  return pairs;
}

inline fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

struct Shape {
  CollisionShape spec;
  int arm_link = -1;  // index into kArmLinks, or -1 for the vehicle
  std::unique_ptr<fcl::CollisionObjectd> object;

  /// The half extents of the shape's bounding box in its own frame.
  Eigen::Vector3d halfExtents() const {
    switch (spec.type) {
      case CollisionShape::Type::kBox:
        return 0.5 * spec.size;
      case CollisionShape::Type::kCylinder:
        return Eigen::Vector3d(spec.size[0], spec.size[0], 0.5 * spec.size[1]);
      case CollisionShape::Type::kSphere:
        return Eigen::Vector3d::Constant(spec.size[0]);
    }
    return Eigen::Vector3d::Zero();
  }

  /// Whether p (vehicle frame) lies inside the shape at pose X_VL, grown by `pad`.
  bool contains(const Eigen::Isometry3d& X_VL, const Eigen::Vector3d& p, double pad) const {
    const Eigen::Vector3d q = (X_VL * spec.X_LS).inverse() * p;
    switch (spec.type) {
      case CollisionShape::Type::kBox:
        return (q.cwiseAbs().array() <= (0.5 * spec.size).array() + pad).all();
      case CollisionShape::Type::kCylinder:
        return std::hypot(q.x(), q.y()) <= spec.size[0] + pad &&
               std::abs(q.z()) <= 0.5 * spec.size[1] + pad;
      case CollisionShape::Type::kSphere:
        return q.norm() <= spec.size[0] + pad;
    }
    return false;
  }
};

inline bool aabbOverlap(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  return a.getAABB().overlap(b.getAABB());
}

inline bool touch(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  if (!aabbOverlap(a, b)) return false;
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&a, &b, request, result) > 0;
}

}  // namespace detail

using namespace detail;  // NOLINT: this header is the collision world's own inside

struct CollisionWorld::Impl {
  Kinematics kinematics;
  CollisionWorldParams params;
  std::vector<Shape> shapes;
  std::vector<std::vector<int>> by_link;  // shape indices per arm link
  std::vector<int> vehicle;               // shape indices of the vehicle
  std::unique_ptr<fcl::CollisionObjectd> floor;
  std::vector<std::pair<int, int>> self_pairs = selfPairs();
  std::shared_ptr<octomap::OcTree> octree;
  // A coarse occupancy grid over the octree's extent: a shape whose box meets no occupied coarse
  // cell cannot touch the cloud, and skips the octree traversal (most shapes, most of the time).
  struct Coarse {
    double cell = 0.05;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    Eigen::Vector3i size = Eigen::Vector3i::Zero();
    std::vector<std::uint8_t> occupied;
    bool any(const fcl::AABBd& box) const {
      if (occupied.empty()) return false;
      const Eigen::Vector3d lo = (box.min_ - origin) / cell, hi = (box.max_ - origin) / cell;
      const Eigen::Vector3i a = lo.array().floor().cast<int>().max(0).matrix();
      const Eigen::Vector3i b = hi.array().floor().cast<int>().min((size.array() - 1)).matrix();
      for (int x = a.x(); x <= b.x(); ++x)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int z = a.z(); z <= b.z(); ++z)
            if (occupied[(static_cast<std::size_t>(x) * size.y() + y) * size.z() + z]) return true;
      return false;
    }
  } coarse;
  std::unique_ptr<fcl::CollisionObjectd> octree_object;
  std::optional<OrientedBox> target;
  bool target_held = false;  // CollisionScene::target_held: its points make no support cell
  std::vector<perception::Plane> support_planes;  // the scene's, above min_height_m
  std::vector<OrientedBox> support_boxes;         // the planes, exactly
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> supports;
  std::vector<std::size_t> support_plane;  // each support's plane in support_planes

  /// The first support `object` (its AABB computed) meets, or none. The boxes lie under their
  /// plane: a shape whose box is wholly above a plane meets none of that plane's supports, and
  /// most shapes near a table are (the narrowphase skipped).
  bool touchesSupport(const fcl::CollisionObjectd& object) const {
    const fcl::AABBd& box = object.getAABB();
    const Eigen::Vector3d centre = 0.5 * (box.min_ + box.max_), half = 0.5 * (box.max_ - box.min_);
    std::vector<char> above(support_planes.size());
    for (std::size_t k = 0; k < support_planes.size(); ++k)
      above[k] =
          support_planes[k].signedDistance(centre) - support_planes[k].normal.cwiseAbs().dot(half) >
          0;
    for (std::size_t j = 0; j < supports.size(); ++j)
      if (!above[support_plane[j]] && touch(object, *supports[j])) return true;
    return false;
  }
  // The target's own points (those near its box), finer than the octree: obstacles to every
  // link but where they lie between the fingers (the closing region, in the gripper's frame at
  // the fingers' opening), while the target stands (Hand::Target::kStanding).
  std::shared_ptr<octomap::OcTree> target_octree;
  std::unique_ptr<fcl::CollisionObjectd> target_object;
  // The other points near a target to be picked (within near_target_m of its box), as finely:
  // an obstacle to every link and the held object, where the fingers come in beside it.
  std::unique_ptr<fcl::CollisionObjectd> near_object;
  // The target's box as the hand holds it (grown by held_padding_m at its sides and top), placed
  // at each query's hand (Hand::X_TcpB).
  std::unique_ptr<fcl::CollisionObjectd> held;
  Eigen::Isometry3d X_gripper_tcp = Eigen::Isometry3d::Identity();  // tcp in gripper_base
  mutable std::size_t checks = 0;

  explicit Impl(const Kinematics& k, CollisionWorldParams p) : kinematics(k), params(p) {
    if (!(params.voxel_m > 0.001 && params.voxel_m <= 0.1))
      throw std::invalid_argument("motion.collision.voxel_m must be in (0.001, 0.1] m");
    by_link.resize(kArmLinks.size());
    for (const auto& spec : kinematics.collisionShapes()) {
      Shape s;
      s.spec = spec;
      const auto it = std::find(kArmLinks.begin(), kArmLinks.end(), spec.link);
      s.arm_link = it == kArmLinks.end() ? -1 : static_cast<int>(it - kArmLinks.begin());
      std::shared_ptr<fcl::CollisionGeometryd> geometry;
      switch (spec.type) {
        case CollisionShape::Type::kBox:
          geometry = std::make_shared<fcl::Boxd>(spec.size.x(), spec.size.y(), spec.size.z());
          break;
        case CollisionShape::Type::kCylinder:
          geometry = std::make_shared<fcl::Cylinderd>(spec.size[0], spec.size[1]);
          break;
        case CollisionShape::Type::kSphere:
          geometry = std::make_shared<fcl::Sphered>(spec.size[0]);
          break;
      }
      s.object = std::make_unique<fcl::CollisionObjectd>(geometry);
      const int index = static_cast<int>(shapes.size());
      if (s.arm_link < 0) {
        // The vehicle's shapes do not move: in the root frame once.
        s.object->setTransform(
            toFcl(kinematics.linkPose(spec.link, wire::ArmVector::Zero()) * spec.X_LS));
        s.object->computeAABB();
        vehicle.push_back(index);
      } else {
        by_link[s.arm_link].push_back(index);
      }
      shapes.push_back(std::move(s));
    }
    if (vehicle.empty() || by_link[kGripper].empty())
      throw std::runtime_error("the URDF has no collision shapes for the vehicle or the gripper");
    compileChains();
    for (int finger : {kFingerL, kFingerR})
      if (by_link[finger].empty())
        throw std::runtime_error("the URDF has no collision shapes for " + kArmLinks[finger]);
    X_gripper_tcp = kinematics.linkPose("gripper_base", wire::ArmVector::Zero()).inverse() *
                    kinematics.linkPose("tcp", wire::ArmVector::Zero());
    floor = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Halfspaced>(Eigen::Vector3d::UnitZ(), 0.0));
    floor->computeAABB();
  }

  // Each arm link's chain from the root, compiled: (fixed transform, axis, kind, arm joint).
  struct ChainJoint {
    Eigen::Isometry3d X_PJ;
    Eigen::Vector3d axis;
    Kinematics::Joint::Type type;
    int arm_joint;  // 0..5, or -1 for a finger (the opening)
  };
  std::array<std::vector<ChainJoint>, 10> chains;

  void compileChains() {
    const auto& names = Kinematics::armJointNames();
    for (size_t l = 0; l < kArmLinks.size(); ++l)
      for (const auto& j : kinematics.chain(kArmLinks[l])) {
        const std::string& driver = j.mimic.empty() ? j.name : j.mimic;
        const auto it = std::find(names.begin(), names.end(), driver);
        chains[l].push_back({j.X_PJ, j.axis.normalized(), j.type,
                             it == names.end() ? -1 : static_cast<int>(it - names.begin())});
      }
  }

  /// Whether p lies within pad of the robot's shapes (the arm at link poses X, the scooter, its
  /// user).
  bool onRobot(const std::array<Eigen::Isometry3d, 10>& X, const Eigen::Vector3d& p,
               double pad) const {
    for (const auto& s : shapes)
      if (s.contains(s.arm_link < 0 ? Eigen::Isometry3d::Identity() : X[s.arm_link], p, pad))
        return true;
    return false;
  }

  std::array<Eigen::Isometry3d, 10> linkPoses(const wire::ArmVector& q, double opening) const {
    std::array<Eigen::Isometry3d, 10> X;
    for (size_t l = 0; l < kArmLinks.size(); ++l) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (const auto& j : chains[l]) {
        T = T * j.X_PJ;
        const double value = j.arm_joint >= 0 ? q[j.arm_joint] : opening;
        if (j.type == Kinematics::Joint::Type::kRevolute)
          T.rotate(Eigen::AngleAxisd(value, j.axis));
        else if (j.type == Kinematics::Joint::Type::kPrismatic)
          T.translate(value * j.axis);
      }
      X[l] = T;
    }
    return X;
  }

  /// The closing region, as the fingers stand at link poses X: in the gripper's frame, across the
  /// closing direction between the fingers' inner faces, along the hand axis and the approach
  /// within the fingers' extent (each finger's shapes' bounds).
  struct ClosingRegion {
    Eigen::Isometry3d X_GV;
    Eigen::Vector3d lo, hi;
    /// Whether p (vehicle frame) lies in it grown by `pad`.
    bool contains(const Eigen::Vector3d& p, double pad) const {
      const Eigen::Vector3d q = X_GV * p;
      return ((q - lo).array() >= -pad).all() && ((q - hi).array() <= pad).all();
    }
  };
  ClosingRegion closingRegion(const std::array<Eigen::Isometry3d, 10>& X) const {
    ClosingRegion r;
    r.X_GV = X[kGripper].inverse();
    r.lo = Eigen::Vector3d::Constant(kHuge);
    r.hi = -r.lo;
    double inner[2] = {kHuge, -kHuge};  // the left finger's (+y) lowest y, the right's highest
    for (int side = 0; side < 2; ++side)
      for (int i : by_link[side == 0 ? kFingerL : kFingerR]) {
        const Shape& s = shapes[i];
        const Eigen::Isometry3d X_GS = r.X_GV * X[s.arm_link] * s.spec.X_LS;
        const Eigen::Vector3d reach = X_GS.linear().cwiseAbs() * s.halfExtents();
        const Eigen::Vector3d c = X_GS.translation();
        r.lo = r.lo.cwiseMin(c - reach);
        r.hi = r.hi.cwiseMax(c + reach);
        inner[side] = side == 0 ? std::min(inner[0], c.y() - reach.y())
                                : std::max(inner[1], c.y() + reach.y());
      }
    r.lo.y() = inner[1];
    r.hi.y() = inner[0];
    return r;
  }

  /// Whether `object` meets the target's points (standing) outside the closing region at link
  /// poses X.
  bool touchesTarget(const fcl::CollisionObjectd& object,
                     const std::array<Eigen::Isometry3d, 10>& X) const {
    if (!target_object || !aabbOverlap(object, *target_object)) return false;
    fcl::CollisionRequestd request(kTargetContacts, true);
    fcl::CollisionResultd result;
    if (fcl::collide(&object, target_object.get(), request, result) == 0) return false;
    // Each contact lies in the overlap of the shape and one of the target's voxels: within a
    // voxel of the point's own place.
    const double pad = target_octree->getResolution();
    const ClosingRegion region = closingRegion(X);
    for (std::size_t k = 0; k < result.numContacts(); ++k)
      if (!region.contains(result.getContact(k).pos, pad)) return true;
    return result.numContacts() >= kTargetContacts;  // more than counted: some may lie outside
  }

  /// The cloud made into the octree, the target's own octree and the support boxes
  /// (collision_world_cloud.cpp).
  void build(const perception::PointCloud& cloud, const wire::ArmVector& q_seen);
  /// The coarse grid over an octree's occupied voxels.
  static Coarse coarseGrid(const octomap::OcTree& octree, double voxel_m);
  /// Each support plane's boxes (boxes[k] on support_planes[k]), kept unless the robot as it was
  /// seen (link poses X) touches one.
  void addSupports(const std::vector<std::vector<OrientedBox>>& boxes,
                   const std::array<Eigen::Isometry3d, 10>& X);

  void place(const std::array<Eigen::Isometry3d, 10>& X) const {
    for (size_t l = 0; l < kArmLinks.size(); ++l)
      for (int i : by_link[l]) {
        shapes[i].object->setTransform(toFcl(X[l] * shapes[i].spec.X_LS));
        shapes[i].object->computeAABB();
      }
  }
};

}  // namespace scooter::motion
