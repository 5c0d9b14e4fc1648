#pragma once
// The robot's low-level controllers, as the real UR5 and 2F-85 controllers run them: a joint PD
// loop with gravity compensation tracking a trajectory, and force-limited finger closing.
// Both compute actuator commands from the simulated encoders once per physics step.

#include <Eigen/Core>

#include "scooter/wire/types.hpp"

namespace scooter::twin {

/// Joint PD gains of the arm (N m / rad, N m s / rad).
struct ArmGains {
  wire::ArmVector kp = (wire::ArmVector() << 4000, 4000, 2500, 500, 500, 200).finished();
  wire::ArmVector kd = (wire::ArmVector() << 250, 250, 150, 25, 25, 10).finished();
};

/// Tracks a joint trajectory (cubic Hermite between its points) or holds a set point.
class ArmDriver {
 public:
  explicit ArmDriver(ArmGains gains = {}) : gains_(gains) {}

  /// Holds q_rad from now on.
  void hold(const wire::ArmVector& q_rad);
  /// Follows `trajectory` starting at time start_s (the trajectory's t = 0).
  void follow(const wire::JointTrajectory& trajectory, double start_s);
  /// The set point (position, velocity) at time t_s.
  void setpoint(double t_s, wire::ArmVector* q_rad, wire::ArmVector* qd_radps) const;
  /// Joint torques: PD around the set point plus the bias forces (gravity, Coriolis) the
  /// controller compensates.
  wire::ArmVector torque(double t_s, const wire::ArmVector& q, const wire::ArmVector& qd,
                         const wire::ArmVector& bias) const;
  /// True once the current trajectory's end time has passed.
  bool finished(double t_s) const;
  double endTime() const;

 private:
  ArmGains gains_;
  wire::JointTrajectory trajectory_;  // empty: hold hold_q_
  double start_s_ = 0;
  wire::ArmVector hold_q_ = wire::ArmVector::Zero();
};

/// Robotiq 2F-85 behaviour: the fingers move to the commanded width at the commanded speed; when
/// an object blocks them while closing, they squeeze it with the commanded force and hold it.
class GripperDriver {
 public:
  enum class State { kMoving, kHolding, kReached };

  /// Starts a new command (the width is clamped to 0 .. wire::kGripperStroke_m).
  void command(const wire::GripperCommand& cmd, double finger_q_m);
  /// Actuator force on the left finger joint (the grip force is half of it: the equality that
  /// mirrors the right finger carries the other half). finger_q_m is the opening of one finger.
  double force(double dt_s, double finger_q_m, double finger_qd_mps);
  State state() const { return state_; }
  const wire::GripperCommand& current() const { return cmd_; }

  static constexpr double kMaxFingerTravel_m = wire::kGripperStroke_m / 2;

 private:
  wire::GripperCommand cmd_;
  double target_q_m_ = kMaxFingerTravel_m;  // ramping set point of one finger's opening
  State state_ = State::kReached;
  static constexpr double kKp = 5000;  // N/m
  static constexpr double kKd = 50;    // N s/m
  static constexpr double kBlockedLag_m = 0.002;
};

}  // namespace scooter::twin
