#include "scooter/motion/collision_world.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "collision_world_impl.hpp"
#include "scooter/wire/validate.hpp"

namespace scooter::motion {

OrientedBox OrientedBox::aroundSegment(const perception::PointCloud& segment) {
  OrientedBox box;
  if (segment.empty()) return box;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : segment.points_V) mean += p.head<2>().cast<double>();
  mean /= static_cast<double>(segment.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : segment.points_V) {
    const Eigen::Vector2d d = p.head<2>().cast<double>() - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  const double yaw = std::atan2(major.y(), major.x());
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& p : segment.points_V) {
    const Eigen::Vector3d q = R.transpose() * p.cast<double>();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  box.X_VB.linear() = R;
  box.X_VB.translation() = R * (0.5 * (lo + hi));
  box.half_extents = 0.5 * (hi - lo);
  return box;
}

CollisionWorld::CollisionWorld(const Kinematics& k, const CollisionScene& scene,
                               CollisionWorldParams params) {
  wire::requireInRange(params.voxel_m, 1e-3, 0.2, "motion.collision.voxel_m");
  wire::requireInRange(params.self_filter_padding_m, 0, 0.2,
                       "motion.collision.self_filter_padding_m");
  wire::requireInRange(params.target_padding_m, 0, 0.2, "motion.collision.target_padding_m");
  wire::requireInRange(params.target_voxel_m, 1e-3, 0.05, "motion.collision.target_voxel_m");
  wire::requireInRange(params.near_target_m, 0, 0.3, "motion.collision.near_target_m");
  // A point just beyond target_padding_m keeps its whole voxel in the octree: the cubes come
  // within target_padding_m - voxel_m of the box.
  wire::requireInRange(
      params.held_padding_m, 0, std::max(0.0, params.target_padding_m - params.voxel_m),
      "motion.collision.held_padding_m (at most target_padding_m - voxel_m: the held box must "
      "not meet the cloud kept round its own object)");
  wire::requireInRange(params.min_height_m, 0, 1, "motion.collision.min_height_m");
  wire::requireInRange(params.held_max_tilt_deg, 0, 180, "motion.collision.held_max_tilt_deg");
  impl_ = std::make_unique<Impl>(k, params);
  Impl& w = *impl_;
  w.target = scene.target;
  w.target_held = scene.target_held;
  for (const auto& plane : scene.supports)
    if (plane.normal.z() > 0 && plane.heightAt(0, 0) >= params.min_height_m)
      w.support_planes.push_back(plane);
  if (w.target) {
    // Grown at the sides and the top, not at the bottom (Hand's holding).
    const double pad = params.held_padding_m;
    const Eigen::Vector3d size =
        2 * w.target->half_extents + Eigen::Vector3d(2 * pad, 2 * pad, pad);
    w.held = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()));
  }
  w.build(scene.cloud ? *scene.cloud : perception::PointCloud{}, scene.q_seen);
}
CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

std::vector<OrientedBox> CollisionWorld::supportBoxes() const { return impl_->support_boxes; }

bool CollisionWorld::onRobot(const Eigen::Vector3d& p_V, const wire::ArmVector& q,
                             double padding_m) const {
  return impl_->onRobot(impl_->linkPoses(q, kinematics().maxFingerOpening_m()), p_V, padding_m);
}

std::function<bool(const Eigen::Vector3d&, double)> CollisionWorld::onRobotAt(
    const wire::ArmVector& q) const {
  return
      [w = impl_.get(), X = impl_->linkPoses(q, kinematics().maxFingerOpening_m())](
          const Eigen::Vector3d& p_V, double padding_m) { return w->onRobot(X, p_V, padding_m); };
}

Hand CollisionWorld::openHand() const { return Hand{kinematics().maxFingerOpening_m()}; }

Hand CollisionWorld::holding(const wire::ArmVector& q, double opening_m, bool upright) const {
  const Impl& w = *impl_;
  if (!w.target) throw std::logic_error("CollisionWorld::holding: the world has no target");
  Hand hand{opening_m, Hand::Target::kHeld};
  hand.upright = upright;
  Eigen::Isometry3d X_VB = w.target->X_VB;
  X_VB.translation().z() += w.params.held_padding_m / 2;  // the box grows at its top only
  hand.X_TcpB = w.kinematics.linkPose("tcp", q).inverse() * X_VB;
  return hand;
}

std::optional<CollisionPair> CollisionWorld::collision(const wire::ArmVector& q,
                                                       const Hand& hand) const {
  const Impl& w = *impl_;
  ++w.checks;
  const auto X = w.linkPoses(q, hand.opening_m);
  const bool held = hand.holds() && w.held;
  const bool standing = hand.target == Hand::Target::kStanding;
  // Held upright: the object's vertical axis within the limit (before any geometry).
  if (held && hand.upright &&
      (X[kGripper] * w.X_gripper_tcp * hand.X_TcpB).linear()(2, 2) <
          std::cos(w.params.held_max_tilt_deg * M_PI / 180))
    return CollisionPair{"target", "tilted"};
  w.place(X);
  // Self: the pairs that can meet.
  for (const auto& [a, b] : w.self_pairs)
    for (int i : w.by_link[a])
      for (int j : w.by_link[b])
        if (touch(*w.shapes[i].object, *w.shapes[j].object))
          return CollisionPair{kArmLinks[a], kArmLinks[b]};
  // The scooter's body and the floor (the base sits on its pedestal).
  for (size_t l = kShoulder; l < kArmLinks.size(); ++l)
    for (int i : w.by_link[l]) {
      for (int v : w.vehicle)
        if (touch(*w.shapes[i].object, *w.shapes[v].object))
          return CollisionPair{kArmLinks[l], "vehicle:" + w.shapes[v].spec.name};
      if (touch(*w.shapes[i].object, *w.floor)) return CollisionPair{kArmLinks[l], "floor"};
      if (!w.supports.empty() && w.touchesSupport(*w.shapes[i].object))
        return CollisionPair{kArmLinks[l], "support"};
      if (w.octree_object && w.coarse.any(w.shapes[i].object->getAABB()) &&
          touch(*w.shapes[i].object, *w.octree_object))
        return CollisionPair{kArmLinks[l], "octree"};
      if (w.near_object && touch(*w.shapes[i].object, *w.near_object))
        return CollisionPair{kArmLinks[l], "octree"};
      if (standing && w.touchesTarget(*w.shapes[i].object, X))
        return CollisionPair{kArmLinks[l], "target"};
    }
  // The held object: everything but the hand that holds it.
  if (held) {
    w.held->setTransform(toFcl(X[kGripper] * w.X_gripper_tcp * hand.X_TcpB));
    w.held->computeAABB();
    for (int v : w.vehicle)
      if (touch(*w.held, *w.shapes[v].object))
        return CollisionPair{"target", "vehicle:" + w.shapes[v].spec.name};
    if (touch(*w.held, *w.floor)) return CollisionPair{"target", "floor"};
    if (!w.supports.empty() && w.touchesSupport(*w.held)) return CollisionPair{"target", "support"};
    if (w.octree_object && w.coarse.any(w.held->getAABB()) && touch(*w.held, *w.octree_object))
      return CollisionPair{"target", "octree"};
    if (w.near_object && touch(*w.held, *w.near_object)) return CollisionPair{"target", "octree"};
    for (int l = kBase; l <= kWrist2; ++l)
      for (int i : w.by_link[l])
        if (touch(*w.held, *w.shapes[i].object)) return CollisionPair{"target", kArmLinks[l]};
  }
  return std::nullopt;
}

std::size_t CollisionWorld::checks() const { return impl_->checks; }
std::size_t CollisionWorld::occupiedVoxels() const {
  if (!impl_->octree) return 0;
  std::size_t n = 0;
  for (auto it = impl_->octree->begin_leafs(); it != impl_->octree->end_leafs(); ++it)
    n += impl_->octree->isNodeOccupied(*it);
  return n;
}
const Kinematics& CollisionWorld::kinematics() const { return impl_->kinematics; }
const CollisionWorldParams& CollisionWorld::params() const { return impl_->params; }

}  // namespace scooter::motion
