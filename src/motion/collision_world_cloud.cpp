// The collision world's making (CollisionWorld::Impl::build): the fused cloud made into the
// octree, the target's own octree and the support planes' boxes.
#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "collision_world_impl.hpp"

namespace scooter::motion {
namespace {

constexpr double kSupportCell_m = 0.05;      // the support boxes' grid in the vehicle's x-y
constexpr int kSupportCellPoints = 50;       // a cell this full of surface points is surface
constexpr double kSupportDepth_m = 0.02;     // the boxes' depth below the plane
constexpr int kBandVoxelPoints = 5;          // a voxel in a support's band needs this many points
constexpr double kSupportMinHalf_m = 0.002;  // a run of one line of points: a box 4 mm across

/// A support cell: its surface points, counted, and their extent in the vehicle's x-y.
struct SupportCell {
  int points = 0;
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector2f hi = -lo;
  void add(const Eigen::Vector3f& p) {
    ++points;
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
};
using SupportCells = std::map<std::pair<int, int>, SupportCell>;  // keyed (y, x)

/// A plane's surface cells as boxes: each row of the grid (fixed y) merged into runs along x.
/// A run ends where its points end (a board's edge inside a cell): at its first and last cells'
/// points in x, and in y at its points' extent unless the next row's cell beside it is surface
/// too (there the boxes meet at the cells' border).
std::vector<OrientedBox> supportBoxesOf(const perception::Plane& plane, const SupportCells& cells) {
  std::vector<OrientedBox> boxes;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), plane.normal).toRotationMatrix();
  const auto full = [&](int y, int x) {
    const auto it = cells.find({y, x});
    return it != cells.end() && it->second.points >= kSupportCellPoints;
  };
  for (auto it = cells.begin(); it != cells.end();) {
    if (it->second.points < kSupportCellPoints) {
      ++it;
      continue;
    }
    // A run: consecutive full cells of the same row.
    const int y = it->first.first, x0 = it->first.second;
    int x1 = x0;
    double y_lo = it->second.lo.y(), y_hi = it->second.hi.y();
    bool below = full(y - 1, x0), above = full(y + 1, x0);
    const double x_lo = it->second.lo.x();
    double x_hi = it->second.hi.x();
    auto next = std::next(it);
    while (next != cells.end() && next->first.first == y && next->first.second == x1 + 1 &&
           next->second.points >= kSupportCellPoints) {
      x1 = next->first.second;
      x_hi = next->second.hi.x();
      y_lo = std::min<double>(y_lo, next->second.lo.y());
      y_hi = std::max<double>(y_hi, next->second.hi.y());
      below |= full(y - 1, x1), above |= full(y + 1, x1);
      ++next;
    }
    if (below) y_lo = y * kSupportCell_m;
    if (above) y_hi = (y + 1) * kSupportCell_m;
    const double cx = (x_lo + x_hi) / 2, cy = (y_lo + y_hi) / 2;
    OrientedBox box;
    box.X_VB.linear() = R;
    box.X_VB.translation() =
        Eigen::Vector3d(cx, cy, plane.heightAt(cx, cy)) - R.col(2) * (kSupportDepth_m / 2);
    box.half_extents =
        Eigen::Vector3d(std::max((x_hi - x_lo) / 2, kSupportMinHalf_m),
                        std::max((y_hi - y_lo) / 2, kSupportMinHalf_m), kSupportDepth_m / 2);
    boxes.push_back(box);
    it = next;
  }
  return boxes;
}

std::uint64_t packKey(const octomap::OcTreeKey& key) {
  return (std::uint64_t(key[0]) << 32) | (std::uint64_t(key[1]) << 16) | key[2];
}

/// The self filter a voxel of `grid` at a time (the voxel's centre stands for its points), each
/// voxel asked once: the world's making and robotPoints decide alike. `on_robot(centre)`.
template <typename OnRobot>
class RobotVoxels {
 public:
  RobotVoxels(const octomap::OcTree& grid, OnRobot on_robot)
      : grid_(grid), on_robot_(std::move(on_robot)) {}
  /// Whether the voxel holding p is on the robot; nothing if p is outside the grid.
  std::optional<bool> operator()(const Eigen::Vector3f& p) {
    octomap::OcTreeKey key;
    if (!grid_.coordToKeyChecked(p.x(), p.y(), p.z(), key)) return std::nullopt;
    const auto [it, added] = memo_.try_emplace(packKey(key), false);
    if (added) {
      const octomap::point3d c = grid_.keyToCoord(key);
      it->second = on_robot_(Eigen::Vector3d(c.x(), c.y(), c.z()));
    }
    return it->second;
  }

 private:
  const octomap::OcTree& grid_;
  OnRobot on_robot_;
  std::unordered_map<std::uint64_t, bool> memo_;
};

/// A cloud sorted into the collision world's parts a point at a time (add), then the support
/// bands' voxels (finish): a support plane's surface points into its cells (not the robot's,
/// not a held target's), the target's points into its own finer octree, the other points near a
/// target to be picked into a fine octree too (where the fingers come in), the rest into the
/// octree, a voxel's centre standing for its points and the robot's voxels (`on_robot(centre)`,
/// the self filter) left out.
template <typename OnRobot>
class CloudSorter {
 public:
  CloudSorter(const CollisionWorldParams& params, const std::vector<perception::Plane>& planes,
              const std::optional<OrientedBox>& target, bool target_held, OnRobot on_robot)
      : params_(params),
        planes_(planes),
        target_(target),
        target_held_(target_held),
        on_robot_(on_robot),
        octree_(std::make_shared<octomap::OcTree>(params.voxel_m)),
        cells_(planes.size()),
        robot_voxels_(*octree_, on_robot),
        target_octree_(std::make_shared<octomap::OcTree>(params.target_voxel_m)),
        near_octree_(std::make_shared<octomap::OcTree>(params.target_voxel_m)) {
    seen_.reserve(1 << 16);
    // Near the target's box: within target_padding_m of it (its frame inverted once: this runs
    // for every point of the cloud).
    if (target_) {
      X_BV_ = target_->X_VB.inverse();
      near_half_ = target_->half_extents.array() + params.target_padding_m;
      around_half_ = target_->half_extents.array() + params.near_target_m;
    }
  }

  void add(const Eigen::Vector3f& pf) {
    if (!pf.allFinite() || pf.z() < params_.min_height_m) return;
    // Near the target: asked of a surface's point only when the target is held.
    const bool held = target_held_ && nearTarget(pf.cast<double>());
    const int support = planes_.empty() ? 0 : onSupport(pf, held);
    if (support == 1) return;
    octomap::OcTreeKey key;
    if (!octree_->coordToKeyChecked(pf.x(), pf.y(), pf.z(), key)) return;
    const bool target = held || (!target_held_ && nearTarget(pf.cast<double>()));
    if (support == 2) {
      ++band_voxels_[packKey(key)];
      if (target) target_band_[packKey(key)].push_back(pf);
      return;
    }
    if (target) {
      insertTarget(pf);
      return;
    }
    if (!target_held_ && aroundTarget(pf.cast<double>())) {
      insertNear(pf);
      return;
    }
    if (!seen_.insert(packKey(key)).second) return;
    insert(key);
  }

  /// The bands' voxels full enough to stand on a surface join the octree (or, near the target,
  /// the target's octree); the octrees' inner nodes are updated.
  void finish() {
    for (const auto& [packed, points] : band_voxels_) {
      if (points < kBandVoxelPoints) continue;
      if (const auto it = target_band_.find(packed); it != target_band_.end())
        for (const auto& pf : it->second) insertTarget(pf);
      if (!seen_.insert(packed).second) continue;
      octomap::OcTreeKey key;
      key[0] = static_cast<octomap::key_type>(packed >> 32);
      key[1] = static_cast<octomap::key_type>((packed >> 16) & 0xffff);
      key[2] = static_cast<octomap::key_type>(packed & 0xffff);
      const octomap::point3d c = octree_->keyToCoord(key);
      if (!nearTarget(Eigen::Vector3d(c.x(), c.y(), c.z()))) insert(key);
    }
    octree_->updateInnerOccupancy();
    target_octree_->updateInnerOccupancy();
    near_octree_->updateInnerOccupancy();
  }

  std::shared_ptr<octomap::OcTree> octree() const { return octree_; }
  /// The fine octree of the other points near the target, or none.
  std::shared_ptr<octomap::OcTree> nearOctree() const {
    return near_seen_.empty() ? nullptr : near_octree_;
  }
  /// The target's octree, or none if no point was the target's.
  std::shared_ptr<octomap::OcTree> targetOctree() const {
    return target_seen_.empty() ? nullptr : target_octree_;
  }
  const SupportCells& supportCells(std::size_t plane) const { return cells_[plane]; }

 private:
  bool nearTarget(const Eigen::Vector3d& p) const {
    return target_ && ((X_BV_ * p).cwiseAbs().array() <= near_half_.array()).all();
  }
  /// Within near_target_m of the target's box.
  bool aroundTarget(const Eigen::Vector3d& p) const {
    return target_ && ((X_BV_ * p).cwiseAbs().array() <= around_half_.array()).all();
  }
  /// 1: on a plane's surface (a cell's point unless `held` or the robot's), 2: in its band, 0:
  /// neither. `held`: near the box of a target held in the hand (CollisionScene::target_held):
  /// its points at a plane's height (carried at a board's height to a place) are no surface
  /// under it.
  int onSupport(const Eigen::Vector3f& pf, bool held) {
    int where = 0;
    for (std::size_t k = 0; k < planes_.size() && !where; ++k) {
      const perception::Plane& plane = planes_[k];
      const double distance = std::abs(plane.signedDistance(pf.cast<double>()));
      if (distance <= plane.surface_m) {
        // The self filter a voxel at a time: the scooter's own flat parts (the seat, the
        // basket's floor) at a plane's height are the robot, no support.
        if (!held && !robot_voxels_(pf).value_or(true))
          cells_[k][{static_cast<int>(std::floor(pf.y() / kSupportCell_m)),
                     static_cast<int>(std::floor(pf.x() / kSupportCell_m))}]
              .add(pf);
        where = 1;
      } else if (distance <= plane.band_m) {
        where = 2;
      }
    }
    return where;
  }
  /// Into the target's octree, the self filter a fine voxel at a time.
  void insertTarget(const Eigen::Vector3f& pf) { insertFine(*target_octree_, &target_seen_, pf); }
  /// Into the fine octree of the target's surroundings, likewise.
  void insertNear(const Eigen::Vector3f& pf) { insertFine(*near_octree_, &near_seen_, pf); }
  /// A point into a fine octree, each voxel once (`seen`), unless its centre is on the robot.
  void insertFine(octomap::OcTree& fine, std::unordered_set<std::uint64_t>* seen,
                  const Eigen::Vector3f& pf) {
    octomap::OcTreeKey key;
    if (!fine.coordToKeyChecked(pf.x(), pf.y(), pf.z(), key) || !seen->insert(packKey(key)).second)
      return;
    const octomap::point3d c = fine.keyToCoord(key);
    if (!on_robot_(Eigen::Vector3d(c.x(), c.y(), c.z()))) fine.updateNode(key, true, true);
  }
  /// Into the octree: the voxel's centre stands for all its points.
  void insert(const octomap::OcTreeKey& key) {
    const octomap::point3d c = octree_->keyToCoord(key);
    const Eigen::Vector3d p(c.x(), c.y(), c.z());
    if (!on_robot_(p)) octree_->updateNode(key, true, true);
  }

  const CollisionWorldParams& params_;
  const std::vector<perception::Plane>& planes_;
  const std::optional<OrientedBox>& target_;
  bool target_held_;
  OnRobot on_robot_;
  std::shared_ptr<octomap::OcTree> octree_;
  std::unordered_set<std::uint64_t> seen_;
  // Per support plane, its surface points per cell, keyed (y, x): a row's cells are adjacent.
  std::vector<SupportCells> cells_;
  // Voxels in a support's band (past its surface, within its inlier distance, either side):
  // their points, counted. What stands on a surface fills its voxels; the surface's noise tail
  // (a point past three sigmas, alone in its voxel) makes none.
  std::unordered_map<std::uint64_t, int> band_voxels_;
  RobotVoxels<OnRobot> robot_voxels_;
  std::shared_ptr<octomap::OcTree> target_octree_;
  std::unordered_set<std::uint64_t> target_seen_;
  std::shared_ptr<octomap::OcTree> near_octree_;
  std::unordered_set<std::uint64_t> near_seen_;
  // The band's points near the target, by their (octree) voxel: they join the target's octree
  // when their voxel is full enough to stand on the surface.
  std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3f>> target_band_;
  Eigen::Isometry3d X_BV_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d near_half_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d around_half_ = Eigen::Vector3d::Zero();
};

}  // namespace

std::vector<bool> CollisionWorld::robotPoints(const perception::PointCloud& cloud,
                                              const wire::ArmVector& q) const {
  const Impl& w = *impl_;
  const double pad = w.params.self_filter_padding_m;
  const auto X = w.linkPoses(q, kinematics().maxFingerOpening_m());
  // Every shape's box, grown by the padding and a voxel: a point outside it is on none.
  Eigen::AlignedBox3d bounds;
  for (const auto& shape : w.shapes) {
    const Eigen::Isometry3d X_VS =
        (shape.arm_link < 0 ? Eigen::Isometry3d::Identity() : X[shape.arm_link]) * shape.spec.X_LS;
    const Eigen::Vector3d half =
        shape.spec.type == CollisionShape::Type::kBox ? Eigen::Vector3d(0.5 * shape.spec.size)
        : shape.spec.type == CollisionShape::Type::kCylinder
            ? Eigen::Vector3d(shape.spec.size[0], shape.spec.size[0], 0.5 * shape.spec.size[1])
            : Eigen::Vector3d::Constant(shape.spec.size[0]);
    const Eigen::Vector3d extent = X_VS.linear().cwiseAbs() * half;
    bounds.extend(X_VS.translation() - extent);
    bounds.extend(X_VS.translation() + extent);
  }
  const double grow = pad + w.params.voxel_m;
  bounds.min().array() -= grow;
  bounds.max().array() += grow;
  const octomap::OcTree grid(w.params.voxel_m);  // the making's voxels (only their keys are used)
  RobotVoxels onTheRobot(grid, [&](const Eigen::Vector3d& c) { return w.onRobot(X, c, pad); });
  std::vector<bool> robot(cloud.size(), false);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points_V[i];
    if (!p.allFinite() || !bounds.contains(p.cast<double>())) continue;
    robot[i] = onTheRobot(p).value_or(false);
  }
  return robot;
}

// One cell per 5 cm over the occupied voxels' extent (plus a voxel), each voxel marking every
// cell its cube touches.
CollisionWorld::Impl::Coarse CollisionWorld::Impl::coarseGrid(const octomap::OcTree& octree,
                                                              double voxel_m) {
  Coarse coarse;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  std::vector<Eigen::Vector3d> centres;
  for (auto it = octree.begin_leafs(); it != octree.end_leafs(); ++it)
    if (octree.isNodeOccupied(*it)) {
      centres.emplace_back(it.getX(), it.getY(), it.getZ());
      lo = lo.cwiseMin(centres.back());
      hi = hi.cwiseMax(centres.back());
    }
  if (!centres.empty()) {
    coarse.origin = lo.array() - voxel_m;
    coarse.size =
        (((hi - coarse.origin).array() + voxel_m) / coarse.cell).ceil().cast<int>().max(1).matrix();
    coarse.occupied.assign(static_cast<std::size_t>(coarse.size.prod()), 0);
    const double half = 0.5 * voxel_m;
    for (const auto& c : centres)  // each voxel marks every cell its cube touches
      for (int dx : {-1, 1})
        for (int dy : {-1, 1})
          for (int dz : {-1, 1}) {
            const Eigen::Vector3i k =
                ((c + half * Eigen::Vector3d(dx, dy, dz) - coarse.origin) / coarse.cell)
                    .array()
                    .floor()
                    .cast<int>()
                    .max(0)
                    .min(coarse.size.array() - 1)
                    .matrix();
            coarse.occupied[(static_cast<std::size_t>(k.x()) * coarse.size.y() + k.y()) *
                                coarse.size.z() +
                            k.z()] = 1;
          }
  }
  return coarse;
}

void CollisionWorld::Impl::addSupports(const std::vector<std::vector<OrientedBox>>& boxes,
                                       const std::array<Eigen::Isometry3d, 10>& X) {
  support_boxes.clear();
  supports.clear();
  support_plane.clear();
  // A box the robot is in as it was seen (the arm at q_now, the scooter) is the robot's own
  // surface or no surface at all: the robot cannot stand inside a table.
  place(X);
  const auto touchesRobot = [&](const fcl::CollisionObjectd& box) {
    for (const auto& shape : shapes)
      if (touch(box, *shape.object)) return true;
    return false;
  };
  for (std::size_t k = 0; k < support_planes.size(); ++k)
    for (const OrientedBox& box : boxes[k]) {
      const Eigen::Vector3d size = 2 * box.half_extents;
      auto object = std::make_unique<fcl::CollisionObjectd>(
          std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z()));
      object->setTransform(toFcl(box.X_VB));
      object->computeAABB();
      if (touchesRobot(*object)) continue;
      supports.push_back(std::move(object));
      support_plane.push_back(k);
      support_boxes.push_back(box);
    }
}

void CollisionWorld::Impl::build(const perception::PointCloud& cloud,
                                 const wire::ArmVector& q_now) {
  const double pad = params.self_filter_padding_m;
  const auto X = linkPoses(q_now, kinematics.maxFingerOpening_m());
  CloudSorter sorter(params, support_planes, target, target_held,
                     [&](const Eigen::Vector3d& c) { return onRobot(X, c, pad); });
  for (const auto& pf : cloud.points_V) sorter.add(pf);
  sorter.finish();
  target_octree = sorter.targetOctree();
  target_object = nullptr;
  if (target_octree) {
    target_object =
        std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(target_octree));
    target_object->computeAABB();
  }
  near_object = nullptr;
  if (const auto near = sorter.nearOctree()) {
    near_object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(near));
    near_object->computeAABB();
  }
  octree = sorter.octree();
  coarse = coarseGrid(*octree, params.voxel_m);
  std::vector<std::vector<OrientedBox>> boxes;
  for (std::size_t k = 0; k < support_planes.size(); ++k)
    boxes.push_back(supportBoxesOf(support_planes[k], sorter.supportCells(k)));
  addSupports(boxes, X);
  octree_object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::OcTreed>(octree));
  octree_object->computeAABB();
}

}  // namespace scooter::motion
