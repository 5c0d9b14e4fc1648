#pragma once
// Test utilities: a numerical IK on the URDF's forward kinematics and joint-space lines. The
// stack's analytic UR5 IK and planner are the motion module's; tests that only need
// "put the hand there" use these.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <optional>

#include "scooter/motion/kinematics.hpp"

namespace scooter::testing_ik {

/// Damped least squares on the URDF's forward kinematics: the tcp at X_V_target (test utility,
/// the stack's analytic IK comes with the motion module).
inline wire::ArmVector solveIk(const motion::Kinematics& k, const Eigen::Isometry3d& target,
                               wire::ArmVector q) {
  for (int it = 0; it < 200; ++it) {
    const Eigen::Isometry3d X = k.linkPose("tcp", q);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - X.translation();
    const Eigen::AngleAxisd r(target.linear() * X.linear().transpose());
    e.tail<3>() = r.angle() * r.axis();
    if (e.norm() < 1e-9) break;
    Eigen::Matrix<double, 6, 6> J;
    for (int j = 0; j < 6; ++j) {
      wire::ArmVector dq = q;
      dq[j] += 1e-6;
      const Eigen::Isometry3d Xd = k.linkPose("tcp", dq);
      J.block<3, 1>(0, j) = (Xd.translation() - X.translation()) / 1e-6;
      const Eigen::AngleAxisd dr(Xd.linear() * X.linear().transpose());
      J.block<3, 1>(3, j) = dr.angle() * dr.axis() / 1e-6;
    }
    q += J.transpose() *
         (J * J.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(e);
  }
  // Into (-pi, pi]: the same pose, and inside the joints' +-2 pi range.
  for (int i = 0; i < 6; ++i) q[i] = std::remainder(q[i], 2 * M_PI);
  return q;
}

/// Whether solveIk reached the target.
inline bool reaches(const motion::Kinematics& k, const wire::ArmVector& q,
                    const Eigen::Isometry3d& target) {
  const Eigen::Isometry3d X = k.linkPose("tcp", q);
  return (X.translation() - target.translation()).norm() < 1e-4 &&
         Eigen::AngleAxisd(X.linear().transpose() * target.linear()).angle() < 1e-3;
}

inline wire::JointTrajectory line(const wire::ArmVector& a, const wire::ArmVector& b,
                                  double duration_s) {
  wire::JointTrajectory t;
  t.points.push_back({0.0, a, wire::ArmVector::Zero()});
  t.points.push_back({duration_s, b, wire::ArmVector::Zero()});
  return t;
}

/// A straight tcp line from the tcp at q_from to `to` (the orientation slerped), as waypoints
/// 1 cm apart each solved from the previous one; nothing if a waypoint is out of reach or the
/// arm would jump (a joint more than 0.3 rad between waypoints).
inline std::optional<wire::JointTrajectory> cartesianLine(const motion::Kinematics& k,
                                                          const wire::ArmVector& q_from,
                                                          const Eigen::Isometry3d& to,
                                                          double duration_s) {
  const Eigen::Isometry3d from = k.linkPose("tcp", q_from);
  const int n = std::max(
      2, static_cast<int>(std::ceil((to.translation() - from.translation()).norm() / 0.01)));
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  wire::JointTrajectory t;
  t.points.push_back({0.0, q_from, wire::ArmVector::Zero()});
  wire::ArmVector q = q_from;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = qa.slerp(s, qb).toRotationMatrix();
    X.translation() = (1 - s) * from.translation() + s * to.translation();
    wire::ArmVector next = solveIk(k, X, q);
    // solveIk wraps into (-pi, pi]: unwrap next to the branch nearest q.
    for (int j = 0; j < 6; ++j) next[j] = q[j] + std::remainder(next[j] - q[j], 2 * M_PI);
    if (!reaches(k, next, X) || (next - q).cwiseAbs().maxCoeff() > 0.3) return std::nullopt;
    q = next;
    t.points.push_back({duration_s * s, q, wire::ArmVector::Zero()});
  }
  return t;
}

}  // namespace scooter::testing_ik
