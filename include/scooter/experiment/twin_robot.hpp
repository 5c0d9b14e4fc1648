#pragma once
// The twin behind the wire: wire::Robot implemented by the simulated scooter. The stack's
// workflow talks to this as it would to the real robot; the simulated user (twin::ExpertUser)
// acts when the workflow waits for a key.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include <string>
#include <vector>

#include "scooter/interface/video.hpp"
#include "scooter/twin/renderer.hpp"
#include "scooter/twin/sensor_rig.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/robot.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {

struct TwinRobotParams {
  double sensor_switch_s = 0.3;  // the paper switches its sensors one at a time (IR
                                 //   interference): each sensor costs this much robot time
  bool record = false;           // keep what the user saw, for --dump-images (see Recording)
};

/// What the robot showed and saw during an attempt, kept when TwinRobotParams::record is set.
struct Recording {
  std::vector<wire::SensorFrame> frames;  // the last capture
  wire::ProjectorImage dsar;              // the last image the projector lit
  wire::RgbImage lit_scene;               // the overview as the user saw it then
  wire::MonitorFrame monitor_choice;      // the last frame that showed grasp clusters
  wire::MonitorFrame monitor_last;        // the last frame shown
};

class TwinRobot : public wire::Robot {
 public:
  TwinRobot(twin::World& world, twin::Renderer& renderer, twin::SensorRigOptions rig,
            TwinRobotParams params = {});

  std::vector<wire::SensorFrame> captureSensors() override;
  wire::JointState jointState() override { return world_.jointState(); }
  wire::MotionResult execute(const wire::JointTrajectory& trajectory) override;
  wire::MotionResult commandGripper(const wire::GripperCommand& command) override;
  void showProjectorImage(const wire::ProjectorImage& image) override;
  void showMonitor(const wire::MonitorFrame& frame) override;
  /// The user's next key: whatever the user callback does (aim, then confirm); nothing without one.
  std::optional<wire::KeyEvent> waitForKey() override { return user_ ? user_() : std::nullopt; }
  double now_s() override { return world_.time_s(); }

  void setUser(std::function<std::optional<wire::KeyEvent>()> user) { user_ = std::move(user); }
  const wire::ProjectorImage& projectorImage() const { return projector_; }
  /// What the monitor shows now (the user looks at it to choose in manual selection).
  const wire::MonitorFrame& monitor() const { return monitor_; }
  twin::SensorRig& rig() { return rig_; }
  /// What was recorded since the last clearRecording (empty unless params.record).
  const Recording& recording() const { return recording_; }
  void clearRecording() { recording_ = {}; }
  /// Records the overview camera to an MP4 at 10 frames per simulated second until stopVideo.
  void startVideo(const std::filesystem::path& path);
  void stopVideo();

  /// Called before (result null) and after each arm step (gripper null) and gripper step the
  /// stack sent, after it with how it ended (--trace).
  using StepWatcher =
      std::function<void(const wire::GripperCommand* gripper, const wire::MotionResult* result)>;
  void setStepWatcher(StepWatcher watcher) { step_watcher_ = std::move(watcher); }
  /// Called every `period_s` of simulated time while the world steps (--trace), beside the video.
  void setMotionWatcher(std::function<void()> watcher, double period_s);
  /// The execution oracle (--oracle execution): once the fingers close touching `object`, it is
  /// fixed to the hand until they open (twin::Grip::fixToHand); "" ends it.
  void setHoldOracle(std::string object) { hold_oracle_ = std::move(object); }

 private:
  twin::World& world_;
  twin::Renderer& renderer_;
  twin::SensorRig rig_;
  TwinRobotParams params_;
  std::function<std::optional<wire::KeyEvent>()> user_;
  wire::ProjectorImage projector_;
  wire::MonitorFrame monitor_;
  Recording recording_;
  std::unique_ptr<interface::VideoWriter> video_;
  double video_next_s_ = 0;
  StepWatcher step_watcher_;
  std::function<void()> motion_watcher_;
  double motion_period_s_ = 0;
  std::string hold_oracle_;
  void observe();  // the world's one observer: the video's frames and the motion watcher
};

/// The stack's parameters with this robot's calibration: the projector's intrinsics by the
/// paper's wall procedure (simulated 2 m from a wall) and its pose on the scooter.
workflow::WorkflowParams calibratedParams(const twin::World& world,
                                          workflow::WorkflowParams params = {});

}  // namespace scooter::experiment
