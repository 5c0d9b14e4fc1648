#include "scooter/experiment/scoring.hpp"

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

bool graspOnTarget(const grasping::Grasp& g, const Eigen::Isometry3d& X_VO, const Eigen::Vector3d& size) {
  if (g.closing_points_V.empty()) return false;
  int inside = 0;
  const Eigen::Isometry3d X_OV = X_VO.inverse();
  for (const auto& p : g.closing_points_V) {
    const Eigen::Vector3d q = X_OV * p.cast<double>();
    inside += (q.cwiseAbs().array() <= 0.5 * size.array() + 0.005).all();
  }
  return 2 * inside >= static_cast<int>(g.closing_points_V.size());
}

PickJudgement judgePick(const twin::World& world, const workflow::AttemptRecord& rec, const std::string& target,
                        const Eigen::Isometry3d& X_VO) {
  using workflow::Failure;
  PickJudgement j;
  j.detected = rec.selected && graspOnTarget(*rec.selected, X_VO, world.scene().object(target).spec.size_m);
  j.grasped = world.inBasket(target);
  j.failure = rec.failure;
  if (j.failure == Failure::kNone && !j.detected) j.failure = Failure::kWrongObject;
  if (j.failure == Failure::kNone && !j.grasped) j.failure = Failure::kExecute;
  if (j.grasped) j.failure = Failure::kNone;
  return j;
}

}  // namespace scooter::experiment
