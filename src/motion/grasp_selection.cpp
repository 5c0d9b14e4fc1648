#include "scooter/motion/grasp_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace scooter::motion {

Eigen::Isometry3d tcpPose(const grasping::Grasp& g) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << -g.handAxis(), g.closing(), g.approach();
  X.translation() = g.position();
  return X;
}

Eigen::Isometry3d preGraspPose(const grasping::Grasp& g, double distance_m) {
  Eigen::Isometry3d X = tcpPose(g);
  X.translation() -= distance_m * g.approach();
  return X;
}

double widthFactor(double w, const SelectionParams& p) {
  const double to_limit = std::min(std::abs(w - p.min_width_m), std::abs(w - p.max_width_m));
  return 1 - std::max(0.0, p.width_window_m - to_limit) / p.width_window_m;
}

double jointFactor(const wire::ArmVector& q_now, const wire::ArmVector& q_grasp,
                   const SelectionParams& p) {
  return std::max(0.0, 1 - (q_now - q_grasp).norm() / p.joint_range_rad);
}

double approachFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& x,
                      const SelectionParams& p) {
  return std::abs(x.z()) > p.side_axis_z ? 0.5 + 0.5 * std::abs(a.y()) : 1.0;
}

double surfaceFactor(const Eigen::Vector3d& b, const perception::PointCloud& sample,
                     const SelectionParams& p) {
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& q : sample.points_V)
    nearest = std::min(nearest, (q.cast<double>() - b).squaredNorm());
  return 1 - std::min(p.gripper_length_m, std::sqrt(nearest)) / p.gripper_length_m;
}

double laserFactor(const Eigen::Vector3d& b, const Eigen::Vector3d& laser,
                   const SelectionParams& p) {
  return std::exp(-p.laser_gain * std::max(0.0, (laser - b).norm() - p.laser_threshold_m));
}

double pregraspOpening(const grasping::Grasp& grasp, const SelectionParams& p,
                       double max_finger_opening_m) {
  return std::clamp(grasp.width_m / 2 + p.pregrasp_margin_m, 0.0, max_finger_opening_m);
}

std::vector<ReachableGrasp> filterGrasps(const std::vector<grasping::Grasp>& grasps,
                                         const Ur5Ik& ik, const CollisionWorld& world,
                                         const wire::ArmVector& q_now, const SelectionParams& p,
                                         std::vector<RejectedGrasp>* rejected) {
  std::vector<ReachableGrasp> out;
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const Hand open{pregraspOpening(grasps[i], p, world.kinematics().maxFingerOpening_m())};
    std::optional<ReachableGrasp> best;
    // A rejection names why its nearest IK branch (of both flips: the grasp solution nearest
    // q_now) failed, the branch the arm would have taken; the farther ones fail for reasons of
    // their own (another elbow, another wrist) that say little about the grasp.
    std::string reason = "no IK";
    double nearest = std::numeric_limits<double>::infinity();
    const auto failed = [&](const wire::ArmVector& q_grasp, std::string why) {
      if (const double d = (q_grasp - q_now).norm(); d < nearest)
        nearest = d, reason = std::move(why);
    };
    for (int flip = 0; flip < 2; ++flip) {
      grasping::Grasp g = grasps[i];
      if (flip)
        g.X_VG.linear().col(1) *= -1, g.X_VG.linear().col(2) *= -1;  // turned about the approach
      for (const auto& q_grasp : ik.solveNear(tcpPose(g), q_now)) {
        if (best && (q_grasp - q_now).norm() >= (best->q_grasp - q_now).norm()) break;
        if (const auto hit = world.collision(q_grasp, open)) {
          failed(q_grasp, "collision at the grasp: " + hit->a + " / " + hit->b);
          continue;
        }
        const auto pre = ik.solveNear(preGraspPose(g, p.pregrasp_distance_m), q_grasp);
        if (pre.empty() || (pre.front() - q_grasp).cwiseAbs().maxCoeff() > p.max_branch_jump_rad) {
          failed(q_grasp, "no IK for the pre-grasp on the grasp's branch");
          continue;
        }
        if (const auto hit = world.collision(pre.front(), open)) {
          failed(q_grasp, "collision at the pre-grasp: " + hit->a + " / " + hit->b);
          continue;
        }
        ReachableGrasp r;
        r.index = i;
        r.grasp = g;
        r.q_grasp = q_grasp;
        r.q_pre = pre.front();
        r.opening_m = open.opening_m;
        best = r;
        break;  // the nearest collision-free solution of this flip
      }
    }
    if (best)
      out.push_back(*best);
    else if (rejected)
      rejected->push_back({i, reason});
  }
  return out;
}

void rankGrasps(std::vector<ReachableGrasp>* grasps, const wire::ArmVector& q_now,
                const perception::PointCloud& segment, const Eigen::Vector3d& laser_V,
                const SelectionParams& p) {
  for (auto& r : *grasps) {
    r.factors.width = widthFactor(r.grasp.width_m, p);
    r.factors.joint = jointFactor(q_now, r.q_grasp, p);
    r.factors.approach = approachFactor(r.grasp.approach(), r.grasp.handAxis(), p);
    r.factors.surface = surfaceFactor(r.grasp.bottom_V, segment, p);
    r.factors.laser = laserFactor(r.grasp.bottom_V, laser_V, p);
    r.factors.grasp = r.grasp.success >= 0 ? r.grasp.success : 1.0;
  }
  std::stable_sort(grasps->begin(), grasps->end(), [](const auto& a, const auto& b) {
    return a.factors.total() > b.factors.total();
  });
}

std::vector<std::vector<std::size_t>> clusterCompleteLinkage(const std::vector<Eigen::Vector3d>& x,
                                                             double max_distance_m) {
  // Naive agglomeration (n is at most a few hundred grasps): merge the two clusters whose
  // farthest members are nearest while that distance stays within the limit.
  const std::size_t n = x.size();
  std::vector<std::vector<std::size_t>> clusters(n);
  for (std::size_t i = 0; i < n; ++i) clusters[i] = {i};
  // d[a][b]: the complete-linkage distance between clusters a and b (max over members).
  std::vector<std::vector<double>> d(n, std::vector<double>(n, 0));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) d[i][j] = d[j][i] = (x[i] - x[j]).norm();
  std::vector<bool> alive(n, true);
  while (true) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t ba = 0, bb = 0;
    for (std::size_t a = 0; a < n; ++a) {
      if (!alive[a]) continue;
      for (std::size_t b = a + 1; b < n; ++b)
        if (alive[b] && d[a][b] < best) best = d[a][b], ba = a, bb = b;
    }
    if (!(best <= max_distance_m)) break;
    clusters[ba].insert(clusters[ba].end(), clusters[bb].begin(), clusters[bb].end());
    alive[bb] = false;
    for (std::size_t c = 0; c < n; ++c)
      if (alive[c] && c != ba) d[ba][c] = d[c][ba] = std::max(d[ba][c], d[bb][c]);
  }
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t a = 0; a < n; ++a)
    if (alive[a]) {
      std::sort(clusters[a].begin(), clusters[a].end());
      out.push_back(clusters[a]);
    }
  std::sort(out.begin(), out.end(),
            [](const auto& a, const auto& b) { return a.front() < b.front(); });
  return out;
}

Eigen::Isometry3d placePose(const Eigen::Isometry3d& X_VTcp_grasp, double surface_height_m,
                            const Eigen::Vector3d& place_laser_V) {
  Eigen::Isometry3d X = X_VTcp_grasp;
  X.translation() =
      place_laser_V + Eigen::Vector3d(0, 0, X_VTcp_grasp.translation().z() - surface_height_m);
  return X;
}

std::vector<Eigen::Isometry3d> placePoses(const Eigen::Isometry3d& X_VTcp_grasp,
                                          double surface_height_m,
                                          const Eigen::Vector3d& place_laser_V,
                                          const Eigen::Isometry3d& X_TcpB, int yaws) {
  const Eigen::Isometry3d X_kept = placePose(X_VTcp_grasp, surface_height_m, place_laser_V);
  std::vector<Eigen::Isometry3d> poses;
  const int n = std::max(1, yaws);
  // Turns of 0, +1, -1, +2, -2, ... steps of 2 pi / n: the grasp's orientation first, the nearest
  // next.
  for (int i = 0; i < n; ++i) {
    const int step = (i + 1) / 2 * (i % 2 ? 1 : -1);
    Eigen::Isometry3d X = X_kept;
    X.linear() = Eigen::AngleAxisd(2 * M_PI * step / n, Eigen::Vector3d::UnitZ()) * X_kept.linear();
    const Eigen::Vector3d centre = (X * X_TcpB).translation();
    X.translation().head<2>() += place_laser_V.head<2>() - centre.head<2>();
    poses.push_back(X);
  }
  return poses;
}

}  // namespace scooter::motion
