#pragma once
// The stack's point cloud: plain Eigen points in the vehicle frame, with the sensor that saw each
// point (so normals can be turned towards it). PCL types stay inside the .cpp files.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "scooter/wire/camera_model.hpp"

namespace scooter::perception {

struct PointCloud {
  std::vector<Eigen::Vector3f> points_V;      // (n) vehicle frame, metres
  std::vector<std::uint8_t> sensor;           // (n) index into viewpoints_V, or empty
  std::vector<std::uint32_t> pixel;           // (n) v * width + u in that sensor's image, or empty
  std::vector<Eigen::Vector3f> viewpoints_V;  // (sensors) each sensor's optical centre
  std::vector<wire::CameraModel> cameras;     // (sensors) each sensor's calibration, or empty
                                              //   (a PCD file): with `pixel`, what each sensor
                                              //   saw free, for occlusion reasoning
  size_t size() const { return points_V.size(); }
  bool empty() const { return points_V.empty(); }
};

/// Writes a binary PCD (x y z, plus the sensor index as a "sensor" field when present).
void savePcd(const std::filesystem::path& path, const PointCloud& cloud);
/// Reads the x y z of any PCD (points with non-finite coordinates dropped). The PCD's VIEWPOINT
/// becomes the single viewpoint. Throws std::runtime_error naming the file on failure.
PointCloud loadPcd(const std::filesystem::path& path);

}  // namespace scooter::perception
