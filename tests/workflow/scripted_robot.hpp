#pragma once
// A scripted wire::Robot for the workflow's tests: what a ROS driver author would implement, with
// no simulator behind it. Its sensors see boxes (a table, the floor, objects) by ray casting, its
// IR images show the user's laser spots where the script lit them, its arm goes where each
// trajectory ends, its gripper closes to the width the script says, and its user presses the
// script's keys. Everything the robot was asked to do is kept for the test to check.

#include <Eigen/Geometry>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "scooter/wire/robot.hpp"

namespace scooter::workflow::testing {

/// An axis-aligned box in the vehicle frame (the table, the floor, an object).
struct Box {
  Eigen::Vector3d lo, hi;
  /// The distance along the ray to the box's surface, if the ray meets it.
  std::optional<double> hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
};

/// What the user does at each press of a key: the key, and how many beams are lit after it (the
/// aim lights one, the confirm both; 0: the beam misses everything the sensors see).
struct Press {
  wire::Key key = wire::Key::kConfirm;
  int beams_after = 1;
};

class ScriptedRobot : public wire::Robot {
 public:
  /// `scene`: what the sensors see; `aim_V`: where the first beam lands (the second 3 cm to its
  /// +x); `home`: the arm's configuration at the start; `look_at_V`: where both sensors point.
  ScriptedRobot(std::vector<Box> scene, Eigen::Vector3d aim_V, const wire::ArmVector& home,
                const Eigen::Vector3d& look_at_V = Eigen::Vector3d(0.0, 1.2, 0.46));

  // ---- The script ------------------------------------------------------------------------------
  std::deque<Press> presses;     // popped by waitForKey; empty: the user gives up
  double closed_width_m = 0.06;  // where the fingers stop when closing (0: nothing)
  /// The arm step (0-based, counting executed trajectories) that stops short, and how.
  std::optional<int> fail_arm_step;
  wire::MotionStatus fail_status = wire::MotionStatus::kCollision;

  // ---- What happened ---------------------------------------------------------------------------
  int captures = 0;                                 // captureSensors calls
  std::vector<wire::JointTrajectory> trajectories;  // executed, in order
  std::vector<wire::ArmVector> trajectory_starts;   // the joint state when each was sent
  std::vector<wire::GripperCommand> gripper_commands;
  std::vector<wire::ProjectorImage> projector_images;
  std::vector<wire::MonitorFrame> monitor_frames;

  // ---- wire::Robot ---------------------------------------------------------------------------
  std::vector<wire::SensorFrame> captureSensors() override;
  wire::JointState jointState() override;
  wire::MotionResult execute(const wire::JointTrajectory& trajectory) override;
  wire::MotionResult commandGripper(const wire::GripperCommand& command) override;
  void showProjectorImage(const wire::ProjectorImage& image) override {
    projector_images.push_back(image);
  }
  void showMonitor(const wire::MonitorFrame& frame) override { monitor_frames.push_back(frame); }
  std::optional<wire::KeyEvent> waitForKey() override;
  double now_s() override { return clock_s_; }

  /// The two sensors' calibrated cameras (the robot's calibration, as a driver publishes it).
  const std::vector<wire::CameraModel>& cameras() const { return cameras_; }

 private:
  wire::SensorFrame render(const wire::CameraModel& camera, const std::string& name) const;

  std::vector<Box> scene_;
  std::vector<wire::CameraModel> cameras_;
  Eigen::Vector3d aim_V_;
  wire::ArmVector q_;
  double width_m_ = 0.085;
  int beams_ = 0;
  double clock_s_ = 0;
};

}  // namespace scooter::workflow::testing
