#include "scooter/perception/cloud_fusion.hpp"

#include <pcl/common/common.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "scooter/wire/validate.hpp"

namespace scooter::perception {
namespace {

/// PCL's voxel grid, in slabs along x where the cloud's grid would pass PCL's 32-bit cell
/// indices (a millimetre leaf over a room). PCL puts a point in the cell floor(p / leaf) whatever
/// the slab, so the slabs, cut at whole cells, give the cells one grid over all would.
pcl::PointCloud<pcl::PointXYZ> voxelFilter(const pcl::PointCloud<pcl::PointXYZ>& in, float leaf) {
  Eigen::Vector4f lo, hi;
  pcl::getMinMax3D(in, lo, hi);
  const float inverse = 1.0f / leaf;  // as PCL computes the cells
  auto cell = [inverse](float v) { return static_cast<std::int64_t>(std::floor(v * inverse)); };
  const std::int64_t ny = cell(hi.y()) - cell(lo.y()) + 1, nz = cell(hi.z()) - cell(lo.z()) + 1;
  const std::int64_t max_cells = std::numeric_limits<std::int32_t>::max() / 2;
  if (ny * nz > max_cells)
    throw std::invalid_argument("[perception::CloudFusion] a " + std::to_string(leaf) +
                                " m voxel leaf over the cloud's y-z extent needs " +
                                std::to_string(ny * nz) + " cells per slab; raise voxel_leaf_m");
  const std::int64_t slab_cells = std::max<std::int64_t>(1, max_cells / (ny * nz));
  std::map<std::int64_t, pcl::PointCloud<pcl::PointXYZ>::Ptr> slabs;
  for (const auto& p : in) {
    const std::int64_t k = (cell(p.x) - cell(lo.x())) / slab_cells;
    auto& slab = slabs[k];
    if (!slab) slab.reset(new pcl::PointCloud<pcl::PointXYZ>);
    slab->push_back(p);
  }
  pcl::PointCloud<pcl::PointXYZ> out;
  for (const auto& [k, slab] : slabs) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(slab);
    grid.setLeafSize(leaf, leaf, leaf);
    pcl::PointCloud<pcl::PointXYZ> part;
    grid.filter(part);
    out += part;
  }
  return out;
}

}  // namespace

CloudFusion::CloudFusion(CloudFusionParams params) : params_(params) {
  // 0 = off; else at least a millimetre (the sensors resolve nothing finer, and a finer grid over
  // a room-sized cloud is billions of cells).
  if (!(params_.voxel_leaf_m == 0 ||
        (params_.voxel_leaf_m >= 0.001 && params_.voxel_leaf_m <= 0.1)))
    throw std::invalid_argument(
        "perception.fusion.voxel_leaf_m = " + wire::formatValue(params_.voxel_leaf_m) +
        "; must be 0 (off) or in [0.001, 0.1] m");
  if (params_.stride_px < 1)
    throw std::invalid_argument(
        "perception.fusion.stride_px = " + std::to_string(params_.stride_px) + "; must be >= 1");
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
    for (const auto& p : voxelFilter(*in, leaf)) {
      filtered.points_V.emplace_back(p.x, p.y, p.z);
      filtered.sensor.push_back(static_cast<std::uint8_t>(s));
    }
  }
  return filtered;
}

}  // namespace scooter::perception
