#include "scooter/perception/cloud_fusion.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace scooter::perception {

CloudFusion::CloudFusion(CloudFusionParams params) : params_(params) {
  if (!(params_.voxel_leaf_m >= 0) || !std::isfinite(params_.voxel_leaf_m))
    throw std::invalid_argument("perception.voxel_leaf_m = " +
                                std::to_string(params_.voxel_leaf_m) + "; must be >= 0 (0 = off)");
  if (params_.stride_px < 1)
    throw std::invalid_argument("perception.stride_px = " + std::to_string(params_.stride_px) +
                                "; must be >= 1");
}

PointCloud CloudFusion::compute(const std::vector<wire::SensorFrame>& frames) const {
  PointCloud cloud;
  const int stride = params_.stride_px;
  for (size_t s = 0; s < frames.size(); ++s) {
    const wire::SensorFrame& frame = frames[s];
    const wire::CameraModel& camera = frame.camera;
    const wire::Intrinsics& k = camera.intrinsics;
    cloud.viewpoints_V.push_back(camera.X_VS.translation().cast<float>());
    cloud.cameras.push_back(camera);
    if (frame.depth.width_px != k.width_px || frame.depth.height_px != k.height_px ||
        frame.depth.data.size() != static_cast<size_t>(k.width_px) * k.height_px ||
        !(k.fx_px > 0 && k.fy_px > 0))
      continue;  // a malformed frame sees nothing
    const Eigen::Matrix3f R = camera.X_VS.linear().cast<float>();
    const Eigen::Vector3f t = camera.X_VS.translation().cast<float>();
    const float fx = static_cast<float>(k.fx_px), fy = static_cast<float>(k.fy_px);
    const float cx = static_cast<float>(k.cx_px), cy = static_cast<float>(k.cy_px);
    for (int v = 0; v < k.height_px; v += stride)
      for (int u = 0; u < k.width_px; u += stride) {
        const float z = frame.depth.at(u, v);
        if (!(z > 0) || !std::isfinite(z)) continue;
        // Pixel (u, v) covers [u, u+1) x [v, v+1): its centre is at +0.5.
        const Eigen::Vector3f p_S((u + 0.5f - cx) * z / fx, (v + 0.5f - cy) * z / fy, z);
        cloud.points_V.push_back(R * p_S + t);
        cloud.sensor.push_back(static_cast<std::uint8_t>(s));
        cloud.pixel.push_back(static_cast<std::uint32_t>(v) * k.width_px + u);
      }
  }
  if (params_.voxel_leaf_m <= 0 || cloud.empty()) return cloud;

  // Voxel filter per sensor, so each point keeps the sensor that saw it (not its pixel: a voxel's
  // centroid is no pixel's point).
  PointCloud filtered;
  filtered.viewpoints_V = cloud.viewpoints_V;
  filtered.cameras = cloud.cameras;
  const float leaf = static_cast<float>(params_.voxel_leaf_m);
  for (size_t s = 0; s < frames.size(); ++s) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr in(new pcl::PointCloud<pcl::PointXYZ>);
    for (size_t i = 0; i < cloud.size(); ++i)
      if (cloud.sensor[i] == s) {
        const auto& p = cloud.points_V[i];
        in->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
      }
    if (in->empty()) continue;
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(in);
    grid.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<pcl::PointXYZ> out;
    grid.filter(out);
    for (const auto& p : out) {
      filtered.points_V.emplace_back(p.x, p.y, p.z);
      filtered.sensor.push_back(static_cast<std::uint8_t>(s));
    }
  }
  return filtered;
}

}  // namespace scooter::perception
