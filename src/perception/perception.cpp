#include "scooter/perception/perception.hpp"

namespace scooter::perception {

Perception::Perception(PerceptionParams params)
    : fusion_(params.fusion), laser_(params.laser), segmenter_(params.segment) {}

PerceptionResult Perception::compute(const std::vector<wire::SensorFrame>& frames,
                                     const std::optional<Eigen::Vector3d>& previous_aim_V,
                                     const LaserDetector::OnRobot& on_robot,
                                     const RobotPoints& robot_points) const {
  PerceptionResult result;
  // 1. One cloud from the five sensors.
  result.cloud = fusion_.compute(frames);
  // 2. The laser pointer.
  result.laser = laser_.compute(frames, on_robot);
  if (!result.laser.detected()) return result;
  // 3.-4. Planes out; the cluster at the point of interest.
  const Eigen::Vector3d poi =
      result.laser.pointOfInterest(previous_aim_V ? &*previous_aim_V : nullptr);
  result.segment = segmenter_.compute(
      result.cloud, poi, robot_points ? robot_points(result.cloud) : std::vector<bool>());
  result.segment_cloud = select(result.cloud, result.segment.indices);
  return result;
}

}  // namespace scooter::perception
