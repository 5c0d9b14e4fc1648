#include "scooter/twin/driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "angle.hpp"

namespace scooter::twin {
namespace {

/// The yaw that points the vehicle's forward (+y) along a world direction.
double yawFacing(double dx, double dy) { return std::atan2(dy, dx) - M_PI / 2; }

class Leg {
 public:
  Leg(World& world, const DriveParams& p, DriveResult* result)
      : world_(world), p_(p), result_(result) {}

  /// Steps physics one control period at a commanded (forward, yaw rate), ramped.
  bool command(double forward, double yaw_rate) {
    const double dv = p_.accel_mps2 * p_.control_period_s;
    v_ = std::clamp(forward, v_ - dv, v_ + dv);
    w_ = std::clamp(yaw_rate, w_ - dv * 2, w_ + dv * 2);
    world_.driveBase(v_, w_);
    const Pose2d before = world_.basePose();
    const bool ok = world_.stepFor(p_.control_period_s);
    const Pose2d after = world_.basePose();
    result_->path_m += std::hypot(after.x_m - before.x_m, after.y_m - before.y_m);
    return ok;
  }
  /// Turns in place to `yaw`; false if it timed out or diverged.
  bool turn(double yaw) {
    const double nominal =
        std::abs(wrapAngle(yaw - world_.basePose().yaw_rad)) / p_.yaw_rate_radps + 1.0;
    for (double t = 0; t < p_.timeout_factor * nominal; t += p_.control_period_s) {
      const double err = wrapAngle(yaw - world_.basePose().yaw_rad);
      if (std::abs(err) < p_.yaw_tolerance_rad && std::abs(w_) < 0.05) return stop();
      // Slow down into the goal: at most the rate that can still brake in the remaining angle.
      const double brake = std::sqrt(2 * 2 * p_.accel_mps2 * std::abs(err));
      if (!command(0, std::copysign(std::min({p_.yaw_rate_radps, brake, 3 * std::abs(err) + 0.05}),
                                    err)))
        return false;
    }
    return false;
  }
  /// Drives forward to (x, y), steering at it; false if blocked (timed out) or diverged.
  bool straight(double x, double y) {
    const Pose2d start = world_.basePose();
    const double nominal = std::hypot(x - start.x_m, y - start.y_m) / p_.speed_mps + 2.0;
    for (double t = 0; t < p_.timeout_factor * nominal; t += p_.control_period_s) {
      const Pose2d now = world_.basePose();
      const double fx = -std::sin(now.yaw_rad), fy = std::cos(now.yaw_rad);
      const double dx = x - now.x_m, dy = y - now.y_m;
      const double along = dx * fx + dy * fy;
      // There, or past it (the scooter does not back up to it).
      if (std::hypot(dx, dy) < p_.position_tolerance_m || along < 0) return stop();
      const double brake = std::sqrt(2 * p_.accel_mps2 * std::abs(along));
      const double v =
          std::copysign(std::min({p_.speed_mps, brake, 2 * std::abs(along) + 0.03}), along);
      // Steer at the point while it is ahead (a person looks where they drive).
      const double heading =
          std::hypot(dx, dy) > 0.1 ? wrapAngle(yawFacing(dx, dy) - now.yaw_rad) : 0.0;
      if (!command(v, std::clamp(2.0 * heading, -p_.yaw_rate_radps, p_.yaw_rate_radps)))
        return false;
    }
    return false;
  }
  /// Backs straight up `distance_m` (slowly, as a person looking over their shoulder); false if
  /// blocked or diverged.
  bool back(double distance_m) {
    const Pose2d start = world_.basePose();
    const double speed = 0.5 * p_.speed_mps;
    const double nominal = distance_m / speed + 2.0;
    for (double t = 0; t < p_.timeout_factor * nominal; t += p_.control_period_s) {
      const Pose2d now = world_.basePose();
      const double left = distance_m - std::hypot(now.x_m - start.x_m, now.y_m - start.y_m);
      if (left < p_.position_tolerance_m) return stop();
      const double brake = std::sqrt(2 * p_.accel_mps2 * left);
      if (!command(-std::min({speed, brake, 2 * left + 0.03}), 0)) return false;
    }
    return false;
  }
  bool stop() {
    for (int k = 0; k < 100 && (std::abs(v_) > 1e-3 || std::abs(w_) > 1e-3); ++k)
      if (!command(0, 0)) return false;
    world_.driveBase(0, 0);
    v_ = w_ = 0;
    return true;
  }

 private:
  World& world_;
  const DriveParams& p_;
  DriveResult* result_;
  double v_ = 0, w_ = 0;
};

}  // namespace

Pose2d parkingPose(const Surface& surface, double x_along_m, double standoff_m) {
  const Eigen::Vector3d p =
      surface.X_WS * Eigen::Vector3d(x_along_m, -surface.half_extent_m.y() - standoff_m, 0);
  const Eigen::Vector3d y_axis = surface.X_WS.linear().col(1);
  return {p.x(), p.y(), yawFacing(y_axis.x(), y_axis.y())};
}

double clearStandoff(World& world, const Surface& surface, double x_along_m, double margin_m,
                     const std::string& carried) {
  const Pose2d was = world.basePose();
  const Eigen::Isometry3d X_WO_was =
      carried.empty() ? Eigen::Isometry3d::Identity() : world.objectPose(carried);
  const Eigen::Isometry3d X_TcpO = world.X_WTcp().inverse() * X_WO_was;  // it rides in the hand
  // Rolling in from 1.5 m: the first free stretch (furniture behind the scooter may cover the
  // far end) ends where the scooter meets something.
  double clear = -1;
  for (double s = 1.5; s > 0.3; s -= 0.01) {
    if (world.probeScooterAt(parkingPose(surface, x_along_m, s), carried, X_TcpO)) {
      if (clear > 0) break;
      continue;
    }
    clear = s;
  }
  if (clear < 0) clear = 1.5;
  world.setBasePose(was);
  if (!carried.empty()) world.placeObject(carried, X_WO_was), world.forward();
  return clear + margin_m;
}

Pose2d reachParking(World& world, const Surface& surface, const Eigen::Vector3d& p_W,
                    const Eigen::Vector3d& error_m_rad, const std::string& carried) {
  const Eigen::Vector3d p_S = surface.X_WS.inverse() * p_W;
  const double x_along =
      std::clamp(p_S.x(), -surface.half_extent_m.x(), surface.half_extent_m.x()) + error_m_rad.x();
  const double base_ahead = (world.X_WV().inverse() * world.armBase_W()).y();
  // The edge is at -half_y in the surface frame, the vehicle's origin standoff behind it.
  const double reach = kComfortableReach_m + base_ahead - surface.half_extent_m.y() - p_S.y();
  const double standoff =
      std::max(clearStandoff(world, surface, x_along, 0.03, carried), reach + error_m_rad.y());
  Pose2d goal = parkingPose(surface, x_along, standoff);
  goal.yaw_rad += error_m_rad.z();
  return goal;
}

Pose2d reachParkingInSight(World& world, const Surface& surface, const Eigen::Vector3d& p_W,
                           const Eigen::Vector3d& error_m_rad, const std::string& carried,
                           const std::function<bool(World&)>& sees, double max_shift_m) {
  const Pose2d was = world.basePose();
  const Pose2d unmoved = reachParking(world, surface, p_W, error_m_rad, carried);
  // Along the edge in 0.15 m steps, and 0.15 m further back (the basket hides the floor just
  // ahead), nearest first.
  const int steps = static_cast<int>(max_shift_m / 0.15 + 1e-9);
  std::vector<Eigen::Vector2d> moves;
  for (int i = -steps; i <= steps; ++i)
    for (double back : {0.0, 0.15}) moves.emplace_back(0.15 * i, back);
  const auto key = [](const Eigen::Vector2d& m) {
    return std::make_pair(std::lround(1e3 * m.norm()), -m.x());
  };
  std::sort(moves.begin(), moves.end(),
            [&](const auto& a, const auto& b) { return key(a) < key(b); });
  for (const Eigen::Vector2d& m : moves) {
    const Pose2d goal = m.isZero()
                            ? unmoved
                            : reachParking(world, surface, p_W,
                                           error_m_rad + Eigen::Vector3d(m.x(), m.y(), 0), carried);
    world.setBasePose(goal);
    const bool seen = sees(world);
    world.setBasePose(was);
    if (seen) return goal;
  }
  return unmoved;
}

DriveResult driveTo(World& world, const Pose2d& asked, const DriveParams& p,
                    const std::string& carried) {
  DriveResult result;
  const double t0 = world.time_s();
  Leg leg(world, p, &result);
  Pose2d goal = asked;
  auto finish = [&](bool ok, const std::string& leg_name) {
    world.driveBase(0, 0);
    result.arrived = ok;
    result.duration_s = world.time_s() - t0;
    result.final_pose = world.basePose();
    if (!ok) {
      char at[96];
      std::snprintf(at, sizeof at, " at (%.2f, %.2f, %.0f deg)", result.final_pose.x_m,
                    result.final_pose.y_m, result.final_pose.yaw_rad * 180 / M_PI);
      const auto touching = world.scooterContact(carried);
      result.detail = (world.diverged() ? "physics diverged while " : "blocked while ") + leg_name +
                      at + (touching ? ": " + *touching : "");
    }
    return result;
  };
  // The staging point: `staging_m` straight back from the goal, or closer where that is taken.
  bool rolls_in = true;
  const Pose2d asked_staging = stagingPose(world, goal, p.staging_m, carried, p.route, &rolls_in);
  Pose2d staging = asked_staging;
  const Pose2d start = world.basePose();
  if (std::hypot(staging.x_m - start.x_m, staging.y_m - start.y_m) > p.position_tolerance_m) {
    // A way round the furniture; from a parking spot with no room to turn, the user first backs
    // away; where the spot asked for cannot be got to, the user parks up to 0.3 m beside it.
    // Without any way the user drives straight at the staging point (and may be stopped).
    std::size_t spent = 0;
    auto plan = [&] {
      // A spot the scooter cannot roll in to from any staging point is no way there.
      if (!rolls_in) return result.route = Route{}, false;
      result.route = planRoute(world, world.basePose(), staging, carried, p.route);
      result.route.checks += spent;
      spent = result.route.checks;
      return result.route.found;
    };
    if (!plan()) {
      if (rolls_in && !leg.back(p.staging_m)) return finish(false, "backing away");
      const Eigen::Vector2d beside(std::cos(asked.yaw_rad),
                                   std::sin(asked.yaw_rad));  // the vehicle's +x
      for (const double shift : {0.0, 0.1, -0.1, 0.2, -0.2, 0.3, -0.3}) {
        goal = asked;
        goal.x_m += shift * beside.x();
        goal.y_m += shift * beside.y();
        staging = stagingPose(world, goal, p.staging_m, carried, p.route, &rolls_in);
        if (plan()) break;
      }
      if (!result.route.found) goal = asked, staging = asked_staging;
    }
    const std::vector<Eigen::Vector2d> waypoints =
        result.route.found ? result.route.waypoints
                           : std::vector<Eigen::Vector2d>{{staging.x_m, staging.y_m}};
    for (std::size_t k = 0; k < waypoints.size(); ++k) {
      const Pose2d now = world.basePose();
      const Eigen::Vector2d& w = waypoints[k];
      if (std::hypot(w.x() - now.x_m, w.y() - now.y_m) <= p.position_tolerance_m) continue;
      const std::string to =
          k + 1 == waypoints.size() ? "the staging point" : "waypoint " + std::to_string(k + 1);
      if (!leg.turn(yawFacing(w.x() - now.x_m, w.y() - now.y_m)))
        return finish(false, "turning to " + to);
      if (!leg.straight(w.x(), w.y())) return finish(false, "driving to " + to);
    }
  }
  result.parked_beside_m = (Eigen::Vector2d(goal.x_m - asked.x_m, goal.y_m - asked.y_m)).norm();
  if (!leg.turn(goal.yaw_rad)) return finish(false, "turning to face the surface");
  if (!leg.straight(goal.x_m, goal.y_m)) return finish(false, "rolling in");
  if (!leg.turn(goal.yaw_rad)) return finish(false, "aligning");
  return finish(true, "");
}

}  // namespace scooter::twin
