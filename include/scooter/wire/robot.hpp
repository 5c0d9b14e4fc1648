#pragma once
// The one interface the stack talks to. The twin implements it; a ROS driver for the real scooter
// could implement the same (that is the test of the boundary, DESIGN.md §1).

#include <optional>
#include <vector>

#include "scooter/wire/types.hpp"

namespace scooter::wire {

class Robot {
 public:
  virtual ~Robot() = default;

  /// Captures every depth/IR sensor (one at a time, as the real robot must to avoid IR
  /// interference) and returns one frame per sensor, in a fixed order.
  virtual std::vector<SensorFrame> captureSensors() = 0;
  /// The arm's and gripper's current state.
  virtual JointState jointState() = 0;
  /// Executes a joint trajectory that starts at the current configuration; blocks until done.
  virtual MotionResult execute(const JointTrajectory& trajectory) = 0;
  /// Moves the fingers; blocks until they stop (at the width or at the force limit).
  virtual MotionResult commandGripper(const GripperCommand& command) = 0;
  /// Shows an image on the projector (an empty image switches it off).
  virtual void showProjectorImage(const ProjectorImage& image) = 0;
  /// Shows a frame on the handlebar monitor.
  virtual void showMonitor(const MonitorFrame& frame) = 0;
  /// Waits for the user's next key press; nothing if the user gave up.
  virtual std::optional<KeyEvent> waitForKey() = 0;
  /// The robot's clock in seconds.
  virtual double now_s() = 0;
};

}  // namespace scooter::wire
