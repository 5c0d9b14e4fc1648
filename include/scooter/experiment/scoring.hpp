#pragma once
// Ground-truth scores of the stack's perception (twin side: uses the object-id images).

#include <cstdint>
#include <vector>

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/image.hpp"

namespace scooter::experiment {

struct SegmentScore {
  double precision = 0;   // segment points on the target / segment points
  double recall = 0;      // segment points on the target / fused points on the target
  size_t segment_points = 0;
  size_t target_points = 0;
};

/// Scores a segment (indices into `cloud`) against per-sensor object-id images. Every point of
/// the cloud must carry its sensor and pixel (the un-voxelised fused cloud does).
SegmentScore scoreSegment(const perception::PointCloud& cloud, const std::vector<int>& segment,
                          const std::vector<wire::Image<std::int16_t>>& object_ids, int target);

}  // namespace scooter::experiment
