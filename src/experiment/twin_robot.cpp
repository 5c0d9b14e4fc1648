#include "scooter/experiment/twin_robot.hpp"

#include <algorithm>

namespace scooter::experiment {

TwinRobot::TwinRobot(twin::World& world, twin::Renderer& renderer, twin::SensorRigOptions rig,
                     TwinRobotParams params)
    : world_(world), renderer_(renderer), rig_(world.scene(), rig), params_(params) {}

std::vector<wire::SensorFrame> TwinRobot::captureSensors() {
  std::vector<wire::SensorFrame> frames;
  for (int i = 0; i < rig_.sensorCount(); ++i) {
    // The previous sensor's projector off, this one's on: the robot waits, the world goes on.
    world_.stepFor(params_.sensor_switch_s);
    frames.push_back(rig_.captureOne(world_, renderer_, i));
  }
  return frames;
}

std::optional<wire::KeyEvent> ExpertUser::press() {
  if (presses_++ == 0) {
    if (!operator_.aimAt(world_, target_, 1).on_target) return std::nullopt;
  } else {
    world_.setLaserBeams(2);
  }
  return wire::KeyEvent{wire::Key::kConfirm, world_.time_s()};
}

std::vector<std::string> ExpertUser::order(const twin::World& world, std::vector<std::string> objects) {
  const Eigen::Vector3d base_W = world.X_WV() * Eigen::Vector3d(0, 0.70, 0.45);
  auto distance = [&](const std::string& o) { return (world.objectPose(o).translation() - base_W).norm(); };
  std::sort(objects.begin(), objects.end(), [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  return objects;
}

}  // namespace scooter::experiment
