#pragma once
// Step 1 of perception (paper §5.1, DESIGN §3 "Point cloud"): back-project each sensor's depth
// with its intrinsics, transform it into the vehicle frame, concatenate the clouds.

#include <vector>

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::perception {

struct CloudFusionParams {
  /// Voxel filter leaf size in metres; 0 keeps every point. Off by default: the filter costs
  /// more than it saves downstream (plane removal fits on a subsample, clustering on its own
  /// voxel grid; BM_FuseCloud times it), and it loses each point's pixel, which the occlusion
  /// reasoning needs. The paper's point-count thresholds (13,000 plane inliers, 500 cluster
  /// points) assume a dense cloud.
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
