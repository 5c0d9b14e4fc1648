#pragma once
// Surface normals and GPD's local reference frames of the segment (steps 2 and 4 of the
// detector; private to src/grasping).

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/perception/point_cloud.hpp"

namespace scooter::grasping {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& points);

/// Surface normals of `cloud` (the segment's points, `segment` their sensors and viewpoints)
/// estimated over `surface` within params.normal_radius_m, turned towards the sensor that saw
/// each point (or away from the centroid for a complete scan); zero where none is estimated.
std::vector<Eigen::Vector3f> normals(const perception::PointCloud& segment, Cloud::Ptr cloud,
                                     Cloud::Ptr surface, const DetectorParams& params);

/// A seed's local frame (GPD): the curvature axis, the direction its neighbours' normals vary
/// least; the normal, the direction they share, facing their mean; the binormal completing them.
struct LocalFrame {
  Eigen::Vector3f axis, normal, binormal;
};
/// From the neighbours' normals (indices into `n`); nothing when they cancel out.
std::optional<LocalFrame> localFrame(const std::vector<Eigen::Vector3f>& n,
                                     const std::vector<int>& neighbours);

}  // namespace scooter::grasping
