#include "scooter/experiment/twin_robot.hpp"

#include <algorithm>
#include <limits>

#include "scooter/interface/projector.hpp"
#include "scooter/twin/projector.hpp"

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
  if (params_.record) recording_.frames = frames;
  return frames;
}

void TwinRobot::showProjectorImage(const wire::ProjectorImage& image) {
  projector_ = image;
  if (!params_.record || image.data.empty()) return;
  recording_.dsar = image;
  recording_.lit_scene =
      twin::renderLitScene(renderer_, world_, twin::Renderer::overviewCamera(world_), image, 960, 540).rgb;
}

void TwinRobot::startVideo(const std::filesystem::path& path) {
  stopVideo();
  video_ = std::make_unique<interface::VideoWriter>(path, 960, 540, 10);
  world_.setObserver([this] {
    video_->add(renderer_.renderFree(world_, twin::Renderer::overviewCamera(world_), 960, 540).rgb);
  }, 0.1);
}

void TwinRobot::stopVideo() {
  world_.setObserver(nullptr, 0);
  video_.reset();
}

void TwinRobot::showMonitor(const wire::MonitorFrame& frame) {
  monitor_ = frame;
  if (!params_.record) return;
  recording_.monitor_last = frame;
  if (!frame.clusters.empty()) recording_.monitor_choice = frame;
}

std::optional<wire::KeyEvent> ExpertUser::press(const wire::MonitorFrame& monitor) {
  const int press = presses_++;
  auto key = [&](wire::Key k) { return wire::KeyEvent{k, world_.time_s()}; };
  if (press == 0) {
    const twin::Aim aim = spot_ ? operator_.aimAtSpot(world_, *spot_, 0.02, 1) : operator_.aimAt(world_, target_, 1);
    last_aim_ = aim;
    if (!aim.on_target) return std::nullopt;
    return key(wire::Key::kConfirm);
  }
  if (press == 1) {
    world_.setLaserBeams(2);
    return key(wire::Key::kConfirm);
  }
  // Manual selection: the toggle is on monitor.current.
  const int n = static_cast<int>(monitor.clusters.size());
  if (n == 0 || monitor.current < 0) return key(wire::Key::kConfirm);
  const int choice = chooseCluster(world_, target_, monitor);
  if (monitor.current == choice) return key(wire::Key::kConfirm);
  const int ahead = (choice - monitor.current + n) % n;
  return key(2 * ahead <= n ? wire::Key::kNext : wire::Key::kPrevious);
}

int ExpertUser::chooseCluster(const twin::World& world, const std::string& target, const wire::MonitorFrame& monitor) {
  if (monitor.clusters.empty()) return -1;
  // The person sees the object and the outline's fingers: the grip point between the pads on the
  // object (its box, grown 5 mm, where it stands now) reads as "on it".
  const Eigen::Isometry3d X_VO = world.X_WV().inverse() * world.objectPose(target);
  const Eigen::Vector3d half = 0.5 * world.scene().object(target).spec.size_m;
  int nearest = 0;
  double nearest_m = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(monitor.clusters.size());
  for (int i = 0; i < n; ++i) {  // in the monitor's order (the stack's best first)
    const Eigen::Vector3d q = X_VO.inverse() * monitor.clusters[i].X_V_tcp.translation();
    const double outside_m = (q.cwiseAbs() - half).cwiseMax(0.0).norm();
    if (outside_m <= 0.005) return i;
    if (outside_m < nearest_m) nearest_m = outside_m, nearest = i;
  }
  return nearest;
}

std::vector<std::string> ExpertUser::order(const twin::World& world, std::vector<std::string> objects) {
  const Eigen::Vector3d base_W = world.armBase_W();
  auto distance = [&](const std::string& o) { return (world.objectPose(o).translation() - base_W).norm(); };
  std::sort(objects.begin(), objects.end(), [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  return objects;
}

workflow::WorkflowParams calibratedParams(const twin::World& world, workflow::WorkflowParams params) {
  wire::CameraModel projector = twin::projectorModel(world);
  projector.intrinsics = interface::calibrateProjector(twin::measureOnWall(world, 2.0));
  params.projector = projector;
  return params;
}

}  // namespace scooter::experiment
