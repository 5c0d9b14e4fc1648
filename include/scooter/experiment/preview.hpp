#pragma once
// `scooter-twin preview`: one look at a scene through the robot's eyes. Places objects, aims the
// laser if asked, captures the five sensors, and writes what they see.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace scooter::experiment {

struct PreviewOptions {
  std::filesystem::path scene;
  std::filesystem::path out_dir;
  std::uint64_t seed = 0;
  /// A point in the vehicle frame to aim both laser beams at.
  std::optional<Eigen::Vector3d> laser_V;
  /// Catalogue objects to place on the surface nearest the robot (names), or a random number.
  std::vector<std::string> objects;
  int random_objects = 0;
  bool noise = true;
  bool sunlight = false;
};

struct SensorSummary {
  std::string name;
  double valid_fraction = 0;  // pixels with depth
  double median_depth_m = 0;
  int laser_spots_visible = 0;  // spots the sensor sees (twin ground truth, not a detection)
};

struct PreviewReport {
  std::vector<SensorSummary> sensors;
  size_t cloud_points = 0;
  std::vector<std::string> placed;      // "<object> on <surface>"
  std::vector<std::string> not_placed;  // "<object> on <surface>": no room for it there
  std::vector<Eigen::Vector3d> laser_hits_V;
  std::vector<std::filesystem::path> files;
};

/// Runs the preview; throws std::runtime_error with a clear message on bad input.
PreviewReport runPreview(const PreviewOptions& options);

}  // namespace scooter::experiment
