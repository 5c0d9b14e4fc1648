// The straight Cartesian lines of a task plan (approach, lift, lower, retreat): IK along the
// line with continuity, each step collision-checked (MotionPlanner::planCartesian).
#include <algorithm>
#include <cmath>

#include "scooter/motion/planner.hpp"

namespace scooter::motion {

PathResult MotionPlanner::planCartesian(const wire::ArmVector& q_from, const Eigen::Isometry3d& to,
                                        const Hand& hand) const {
  PathResult r;
  const Eigen::Isometry3d from = ik_.forward(q_from);
  const double angle = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
  const int n =
      std::max({1,
                static_cast<int>(std::ceil((to.translation() - from.translation()).norm() /
                                           params_.cartesian_step_m)),
                static_cast<int>(std::ceil(angle / 0.05))});
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  r.path = {q_from};
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = qa.slerp(s, qb).toRotationMatrix();
    X.translation() = (1 - s) * from.translation() + s * to.translation();
    const auto solutions = ik_.solveNear(X, r.path.back());
    if (solutions.empty() ||
        (solutions.front() - r.path.back()).cwiseAbs().maxCoeff() > params_.max_joint_step_rad) {
      r.failure = PlanFailure::kNoIk;
      r.detail =
          "no continuous IK along the line at " + std::to_string(static_cast<int>(100 * s)) + "%";
      return r;
    }
    if (const auto hit = firstCollision(r.path.back(), solutions.front(), hand)) {
      r.failure = PlanFailure::kCollision;
      r.detail = "line collides at " + std::to_string(static_cast<int>(100 * s)) + "%: " + *hit;
      return r;
    }
    r.path.push_back(solutions.front());
  }
  return r;
}

}  // namespace scooter::motion
