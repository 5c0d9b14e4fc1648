#include "scooter/twin/arm_driver.hpp"

#include <algorithm>
#include <cmath>

namespace scooter::twin {

using wire::ArmVector;

void ArmDriver::hold(const ArmVector& q_rad) {
  trajectory_.points.clear();
  hold_q_ = q_rad;
}

void ArmDriver::follow(const wire::JointTrajectory& trajectory, double start_s) {
  trajectory_ = trajectory;
  start_s_ = start_s;
  if (!trajectory_.points.empty()) hold_q_ = trajectory_.points.back().q_rad;
}

double ArmDriver::endTime() const { return start_s_ + trajectory_.duration_s(); }

bool ArmDriver::finished(double t_s) const {
  return trajectory_.points.empty() || t_s >= endTime();
}

void ArmDriver::setpoint(double t_s, ArmVector* q, ArmVector* qd) const {
  const auto& pts = trajectory_.points;
  if (pts.empty() || t_s >= endTime()) {
    *q = hold_q_;
    qd->setZero();
    return;
  }
  const double t = std::max(0.0, t_s - start_s_);
  if (pts.size() == 1 || t <= pts.front().t_s) {
    *q = pts.front().q_rad;
    *qd = pts.front().qd_radps;
    return;
  }
  // Cubic Hermite between the two points around t.
  size_t i = 1;
  while (i + 1 < pts.size() && pts[i].t_s < t) ++i;
  const auto& a = pts[i - 1];
  const auto& b = pts[i];
  const double h = std::max(1e-9, b.t_s - a.t_s);
  const double s = std::clamp((t - a.t_s) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  *q = h00 * a.q_rad + h10 * h * a.qd_radps + h01 * b.q_rad + h11 * h * b.qd_radps;
  const double d00 = (6 * s2 - 6 * s) / h, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = (-6 * s2 + 6 * s) / h, d11 = 3 * s2 - 2 * s;
  *qd = d00 * a.q_rad + d10 * a.qd_radps + d01 * b.q_rad + d11 * b.qd_radps;
}

ArmVector ArmDriver::torque(double t_s, const ArmVector& q, const ArmVector& qd,
                            const ArmVector& bias) const {
  ArmVector q_ref, qd_ref;
  setpoint(t_s, &q_ref, &qd_ref);
  return bias + gains_.kp.cwiseProduct(q_ref - q) + gains_.kd.cwiseProduct(qd_ref - qd);
}

void GripperDriver::command(const wire::GripperCommand& cmd, double finger_q_m) {
  cmd_ = cmd;
  cmd_.width_m = std::clamp(cmd.width_m, 0.0, 2 * kMaxFingerTravel_m);
  cmd_.speed_mps = std::clamp(cmd.speed_mps, 0.02, 0.15);
  cmd_.force_N = std::clamp(cmd.force_N, 20.0, 235.0);
  target_q_m_ = finger_q_m;
  state_ = State::kMoving;
}

double GripperDriver::force(double dt_s, double q, double qd) {
  const double goal = cmd_.width_m / 2;
  const double f_max = 2 * cmd_.force_N;  // on the left joint; grip force = f / 2
  if (state_ == State::kMoving) {
    // Each finger moves at half the width's speed.
    const double step = cmd_.speed_mps / 2 * dt_s;
    target_q_m_ += std::clamp(goal - target_q_m_, -step, step);
    const bool closing = goal < q;
    if (closing && q - target_q_m_ > kBlockedLag_m)
      state_ = State::kHolding;
    else if (std::abs(target_q_m_ - goal) < 1e-9 && std::abs(q - goal) < 5e-4)
      state_ = State::kReached;
  }
  if (state_ == State::kHolding) return -f_max;  // squeeze with the set force
  return std::clamp(kKp * (target_q_m_ - q) - kKd * qd, -f_max, f_max);
}

}  // namespace scooter::twin
