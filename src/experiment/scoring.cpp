#include "scooter/experiment/scoring.hpp"

#include <algorithm>
#include <cmath>

#include <stdexcept>

namespace scooter::experiment {

SegmentScore scoreSegment(const perception::PointCloud& cloud, const std::vector<int>& segment,
                          const std::vector<wire::Image<std::int16_t>>& ids, int target) {
  if (cloud.pixel.size() != cloud.size() || cloud.sensor.size() != cloud.size())
    throw std::invalid_argument("[experiment::scoreSegment] cloud lacks per-point sensor/pixel");
  auto isTarget = [&](int i) {
    const auto& image = ids.at(cloud.sensor[i]);
    return image.data.at(cloud.pixel[i]) == target;
  };
  SegmentScore score;
  score.segment_points = segment.size();
  for (size_t i = 0; i < cloud.size(); ++i) score.target_points += isTarget(static_cast<int>(i));
  size_t hits = 0;
  for (int i : segment) hits += isTarget(i);
  score.precision = segment.empty() ? 0.0 : static_cast<double>(hits) / segment.size();
  score.recall = score.target_points == 0 ? 0.0 : static_cast<double>(hits) / score.target_points;
  return score;
}

bool graspOnTarget(const grasping::Grasp& g, const Eigen::Isometry3d& X_VO,
                   const Eigen::Vector3d& size) {
  if (g.closing_points_V.empty()) return false;
  int inside = 0;
  const Eigen::Isometry3d X_OV = X_VO.inverse();
  for (const auto& p : g.closing_points_V) {
    const Eigen::Vector3d q = X_OV * p.cast<double>();
    inside += (q.cwiseAbs().array() <= 0.5 * size.array() + 0.005).all();
  }
  return 2 * inside >= static_cast<int>(g.closing_points_V.size());
}

PickJudgement judgePick(const twin::World& world, const workflow::AttemptRecord& rec,
                        const std::string& target, const Eigen::Isometry3d& X_VO) {
  using workflow::Failure;
  PickJudgement j;
  j.detected =
      rec.selected && graspOnTarget(*rec.selected, X_VO, world.scene().object(target).spec.size_m);
  j.grasped = world.inBasket(target);
  j.failure = rec.failure;
  if (j.failure == Failure::kNone && !j.detected) j.failure = Failure::kWrongObject;
  if (j.failure == Failure::kNone && !j.grasped) j.failure = Failure::kExecute;
  if (j.grasped) j.failure = Failure::kNone;
  return j;
}

bool inHand(const twin::World& world, const std::string& target) {
  const Eigen::Vector3d p = world.objectPose(target).translation();
  const double reach = 0.5 * world.scene().object(target).spec.size_m.norm() + 0.02;
  return (p - world.X_WTcp().translation()).norm() <= reach;
}

PickJudgement judgeHold(const twin::World& world, const workflow::AttemptRecord& rec,
                        const std::string& target, const Eigen::Isometry3d& X_VO) {
  using workflow::Failure;
  PickJudgement j;
  j.detected =
      rec.selected && graspOnTarget(*rec.selected, X_VO, world.scene().object(target).spec.size_m);
  const Eigen::Isometry3d X_WO_then = world.X_WV() * X_VO;  // the vehicle has not moved since
  j.grasped = inHand(world, target) &&
              world.objectPose(target).translation().z() > X_WO_then.translation().z() + 0.03;
  j.failure = rec.failure;
  if (j.failure == Failure::kNone && !j.detected) j.failure = Failure::kWrongObject;
  if (j.failure == Failure::kNone && !j.grasped) j.failure = Failure::kExecute;
  if (j.grasped && j.detected) j.failure = Failure::kNone;
  return j;
}

bool onSurface(const twin::World& world, const std::string& object, const twin::Surface& surface,
               double tolerance_m) {
  const Eigen::Vector3d p_S = surface.X_WS.inverse() * world.objectPose(object).translation();
  return std::abs(world.lowestCorner_z(object) - surface.X_WS.translation().z()) <= tolerance_m &&
         std::abs(p_S.x()) <= surface.half_extent_m.x() &&
         std::abs(p_S.y()) <= surface.half_extent_m.y();
}

PlaceJudgement judgePlace(const twin::World& world, const workflow::AttemptRecord& rec,
                          const std::string& target, const twin::Surface& surface,
                          const Eigen::Vector3d& spot_W, double tolerance_m) {
  PlaceJudgement j;
  const Eigen::Isometry3d X_WO = world.objectPose(target);
  j.error_m = (X_WO.translation() - spot_W).head<2>().norm();
  if (inHand(world, target))
    j.detail = "still in the hand";
  else if (!onSurface(world, target, surface))
    j.detail = "not on " + surface.name;
  else if (world.objectLinearVelocity(target).norm() > 0.02)
    j.detail = "not at rest";
  else if (j.error_m > tolerance_m)
    j.detail = "on " + surface.name + " but " + std::to_string(j.error_m) + " m from the spot";
  j.placed = j.detail.empty();
  if (j.placed) return j;  // there, whatever the stack thinks of its last step
  if (rec.failure != workflow::Failure::kNone)
    j.failure = rec.failure, j.detail = rec.detail;
  else
    j.failure = workflow::Failure::kExecute;
  return j;
}

}  // namespace scooter::experiment
