#pragma once
// The perception orchestrator (paper Fig. 1b, "Perception"): fuse the clouds, detect the laser,
// remove the planes and segment the target. Each step is its own class; this only calls them.

#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "scooter/perception/cloud_fusion.hpp"
#include "scooter/perception/laser_detector.hpp"
#include "scooter/perception/segmenter.hpp"

namespace scooter::perception {

/// Every perception parameter, with the paper's values as defaults.
struct PerceptionParams {
  CloudFusionParams fusion;
  LaserDetectorParams laser;
  SegmenterParams segment;
};

/// Reads the `perception:` section of a stack parameter file (params/stack.yaml). Keys not given
/// keep their defaults; an unknown key, a wrong type or a value breaking its rule is an error
/// naming the file, line, key and rule.
PerceptionParams loadPerceptionParams(const std::filesystem::path& yaml_path);

struct PerceptionResult {
  PointCloud cloud;  // fused, vehicle frame
  LaserDetection laser;
  Segment segment;  // indices into cloud; empty when the laser was not detected
  PointCloud segment_cloud;
};

class Perception {
 public:
  explicit Perception(PerceptionParams params = {});
  /// The robot's own points of a cloud (its self filter), one flag per point.
  using RobotPoints = std::function<std::vector<bool>(const PointCloud& cloud)>;
  /// 1. fuse, 2. detect the laser, 3.-4. planes out and segment at the point of interest (the
  /// detected spot nearest previous_aim_V if given, else the most supported one). on_robot and
  /// robot_points, if given, tell the robot's own body as the workflow does (its bright areas are
  /// no spot; its points no plane and no segment).
  PerceptionResult compute(const std::vector<wire::SensorFrame>& frames,
                           const std::optional<Eigen::Vector3d>& previous_aim_V = {},
                           const LaserDetector::OnRobot& on_robot = {},
                           const RobotPoints& robot_points = {}) const;

  const CloudFusion& fusion() const { return fusion_; }
  const LaserDetector& laser() const { return laser_; }
  const Segmenter& segmenter() const { return segmenter_; }

 private:
  CloudFusion fusion_;
  LaserDetector laser_;
  Segmenter segmenter_;
};

}  // namespace scooter::perception
