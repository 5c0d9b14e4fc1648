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

}  // namespace scooter::experiment
