#include "scooter/experiment/twin_robot.hpp"

#include <algorithm>
#include <limits>

#include "scooter/experiment/wall_ledger.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/twin/projector.hpp"
#include "scooter/workflow/params.hpp"

namespace scooter::experiment {

TwinRobot::TwinRobot(twin::World& world, twin::Renderer& renderer, twin::SensorRigOptions rig,
                     TwinRobotParams params)
    : world_(world), renderer_(renderer), rig_(world.scene(), rig), params_(params) {}

std::vector<wire::SensorFrame> TwinRobot::captureSensors() {
  std::vector<wire::SensorFrame> frames;
  for (int i = 0; i < rig_.sensorCount(); ++i) {
    // The previous sensor's projector off, this one's on: the robot waits, the world goes on.
    world_.stepFor(params_.sensor_switch_s);
    const ScopedWallPart rendering(WallPart::kCapture);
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

wire::MotionResult TwinRobot::execute(const wire::JointTrajectory& trajectory) {
  if (step_watcher_) step_watcher_(nullptr, nullptr);
  const wire::MotionResult result = world_.executeTrajectory(trajectory);
  if (step_watcher_) step_watcher_(nullptr, &result);
  return result;
}

wire::MotionResult TwinRobot::commandGripper(const wire::GripperCommand& command) {
  const bool opening = command.width_m > world_.gripperWidth();
  if (opening) world_.grip().freeFromHand();
  if (step_watcher_) step_watcher_(&command, nullptr);
  const wire::MotionResult result = world_.runGripper(command);
  if (!opening && !hold_oracle_.empty()) {
    for (const auto& geom : world_.objectContacts(hold_oracle_))
      if (geom.rfind("pad_", 0) == 0) {
        world_.grip().fixToHand(hold_oracle_);
        break;
      }
  }
  if (step_watcher_) step_watcher_(&command, &result);
  return result;
}

// The world has one observer; the video (every 0.1 s) and the motion watcher share it, so that
// neither changes when the other is on (an observer never steps the world).
void TwinRobot::observe() {
  if (video_ && world_.time_s() >= video_next_s_ - 1e-9) {
    video_next_s_ += 0.1;
    video_->add(renderer_.renderFree(world_, twin::Renderer::overviewCamera(world_), 960, 540).rgb);
  }
  if (motion_watcher_) motion_watcher_();
}

void TwinRobot::setMotionWatcher(std::function<void()> watcher, double period_s) {
  motion_watcher_ = std::move(watcher);
  motion_period_s_ = period_s;
  const double period = video_ && motion_watcher_ ? std::min(0.1, period_s)
                        : video_                  ? 0.1
                                                  : period_s;
  if (video_ || motion_watcher_)
    world_.setObserver([this] { observe(); }, period);
  else
    world_.setObserver(nullptr, 0);
}

void TwinRobot::startVideo(const std::filesystem::path& path) {
  stopVideo();
  video_ = std::make_unique<interface::VideoWriter>(path, 960, 540, 10);
  video_next_s_ = world_.time_s();
  setMotionWatcher(std::move(motion_watcher_), motion_period_s_);
}

void TwinRobot::stopVideo() {
  video_.reset();
  setMotionWatcher(std::move(motion_watcher_), motion_period_s_);
}

void TwinRobot::showMonitor(const wire::MonitorFrame& frame) {
  monitor_ = frame;
  if (!params_.record) return;
  recording_.monitor_last = frame;
  if (!frame.clusters.empty()) recording_.monitor_choice = frame;
}

workflow::WorkflowParams calibratedParams(const twin::World& world,
                                          workflow::WorkflowParams params) {
  params.projector =
      workflow::calibratedProjector(twin::projectorModel(world), twin::measureOnWall(world, 2.0));
  return params;
}

}  // namespace scooter::experiment
