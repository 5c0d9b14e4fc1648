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
      twin::renderLitScene(renderer_, world_, twin::Renderer::overviewCamera(world_), image, 960,
                           540)
          .rgb;
}

void TwinRobot::startVideo(const std::filesystem::path& path) {
  stopVideo();
  video_ = std::make_unique<interface::VideoWriter>(path, 960, 540, 10);
  world_.setObserver(
      [this] {
        video_->add(
            renderer_.renderFree(world_, twin::Renderer::overviewCamera(world_), 960, 540).rgb);
      },
      0.1);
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

workflow::WorkflowParams calibratedParams(const twin::World& world,
                                          workflow::WorkflowParams params) {
  wire::CameraModel projector = twin::projectorModel(world);
  projector.intrinsics = interface::calibrateProjector(twin::measureOnWall(world, 2.0));
  params.projector = projector;
  return params;
}

}  // namespace scooter::experiment
