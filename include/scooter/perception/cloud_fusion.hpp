#pragma once
// Step 1 of perception (paper §5.1, DESIGN §3 "Point cloud"): back-project each sensor's depth
// with its intrinsics, transform it into the vehicle frame, concatenate the clouds.

#include <vector>

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::perception {

struct CloudFusionParams {
  /// Voxel filter leaf size in metres; 0 keeps every point. A leaf of 3-5 mm thins the fused
  /// cloud where the five sensors overlap (the table is seen two or three times) and bounds its
  /// size, at the cost of the finest detail; keep it 0 where the segment's point count matters.
  double voxel_leaf_m = 0;
  /// Use every stride_px-th pixel in u and v (1 = all).
  int stride_px = 1;
};

class CloudFusion {
 public:
  explicit CloudFusion(CloudFusionParams params = {});
  /// The fused cloud. Pixels with no data (0), non-finite depth, or a malformed frame (depth size
  /// not matching its intrinsics) contribute nothing; an all-missing capture gives an empty cloud.
  PointCloud compute(const std::vector<wire::SensorFrame>& frames) const;

 private:
  CloudFusionParams params_;
};

}  // namespace scooter::perception
