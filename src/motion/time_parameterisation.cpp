// Trapezoidal timing of a joint path within the joint speed and acceleration limits, stopping at
// corners (MotionPlanner::timeParameterise).
#include <algorithm>
#include <cmath>

#include "scooter/motion/planner.hpp"

namespace scooter::motion {

wire::JointTrajectory MotionPlanner::timeParameterise(const JointPath& input) const {
  wire::JointTrajectory out;
  JointPath path;
  for (const auto& q : input)
    if (path.empty() || (q - path.back()).norm() > 1e-9) path.push_back(q);
  if (path.empty()) return out;
  out.points.push_back({0.0, path.front(), wire::ArmVector::Zero()});
  // Runs between corners (direction change > ~11 deg) are timed as one trapezoid along their
  // joint-space arc length; the robot stops at corners.
  std::size_t begin = 0;
  double t0 = 0;
  while (begin + 1 < path.size()) {
    std::size_t end = begin + 1;
    while (end + 1 < path.size()) {
      const wire::ArmVector u = (path[end] - path[end - 1]).normalized();
      const wire::ArmVector v = (path[end + 1] - path[end]).normalized();
      if (u.dot(v) < std::cos(0.2)) break;
      ++end;
    }
    std::vector<double> s = {0};
    double worst = 0;  // the largest joint component of the unit direction: the rate limit
    for (std::size_t k = begin + 1; k <= end; ++k) {
      const wire::ArmVector d = path[k] - path[k - 1];
      s.push_back(s.back() + d.norm());
      worst = std::max(worst, d.cwiseAbs().maxCoeff() / d.norm());
    }
    const double L = s.back();
    const double v = params_.max_velocity_radps / worst,
                 a = params_.max_acceleration_radps2 / worst;
    const double t_acc = std::min(v / a, std::sqrt(L / a));
    const double v_peak = a * t_acc;
    const double t_cruise = std::max(0.0, (L - a * t_acc * t_acc) / v_peak);
    const double T = 2 * t_acc + t_cruise;
    auto at = [&](double t, double* speed) {
      if (t < t_acc) {
        *speed = a * t;
        return 0.5 * a * t * t;
      }
      if (t < t_acc + t_cruise) {
        *speed = v_peak;
        return 0.5 * a * t_acc * t_acc + v_peak * (t - t_acc);
      }
      const double r = std::max(0.0, T - t);
      *speed = a * r;
      return L - 0.5 * a * r * r;
    };
    const int samples = std::max(1, static_cast<int>(std::ceil(T / params_.sample_period_s)));
    std::size_t k = 0;
    for (int i = 1; i <= samples; ++i) {
      const double t = T * i / samples;
      double speed = 0;
      const double here = i == samples ? L : at(t, &speed);
      while (k + 2 < s.size() && s[k + 1] < here) ++k;
      const double len = s[k + 1] - s[k];
      const double f = len > 0 ? std::clamp((here - s[k]) / len, 0.0, 1.0) : 1.0;
      const wire::ArmVector d = path[begin + k + 1] - path[begin + k];
      const wire::ArmVector q = path[begin + k] + f * d;
      const wire::ArmVector qd =
          i == samples ? wire::ArmVector::Zero() : wire::ArmVector(d.normalized() * speed);
      out.points.push_back({t0 + t, q, qd});
    }
    t0 += T;
    begin = end;
  }
  return out;
}

}  // namespace scooter::motion
