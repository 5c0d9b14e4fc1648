#pragma once
// The user at the scooter's tiller (twin side, DESIGN §4 rows 8.2 and 8.3): drives the planar base
// in physics as a person does when parking at a surface: turn towards a point in front of the
// parking spot, drive there, turn to face the surface, roll in and stop. Speeds ramp (a held
// object feels the accelerations); a base that is blocked stops where it is. The twin's clock
// charges the time the drive took.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scooter/twin/scene_model.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {

/// How the user finds a way across the room (planRoute).
struct RouteParams {
  double check_step_m = 0.08;   // footprint checks along a straight leg
  double turn_step_rad = 0.14;  // ... and through a turn in place (8 deg)
  double range_m = 0.8;         // the planner's longest leg between two samples
  int check_budget = 5000;      // footprint checks before the user gives up looking
  std::uint64_t seed = 0;       // the planner's samples (each route also salts it with its ends)
};

struct DriveParams {
  double speed_mps = 0.5;  // a mobility scooter indoors
  double yaw_rate_radps = 0.6;
  double accel_mps2 = 0.5;  // speed ramps, forward and in yaw (rad/s^2 for yaw)
  double staging_m = 0.7;   // the last straight roll-in to the parking spot
  double control_period_s = 0.02;
  double position_tolerance_m = 0.02;
  double yaw_tolerance_rad = 0.015;
  double timeout_factor = 3;  // a leg gives up after this times its nominal duration
  RouteParams route;
};

/// Straight legs across the room: the scooter turns in place at each waypoint and drives
/// straight to the next.
struct Route {
  bool found = false;
  std::vector<Eigen::Vector2d> waypoints;  // after `from`; the last is `to`
  bool straight_line = false;              // the direct leg was free, nothing was planned
  std::size_t checks = 0;                  // footprint checks spent
  std::string detail;                      // why none was found
};

struct DriveResult {
  bool arrived = false;
  double duration_s = 0;  // twin time
  double path_m = 0;      // distance the base travelled
  Pose2d final_pose;
  std::string detail;          // which leg stopped short, when one did
  Route route;                 // the way to the staging point the user took
  double parked_beside_m = 0;  // how far beside the goal asked for the user parked (no way there)
};

/// How far ahead of the arm's base a user who knows the robot stops with the object: the middle
/// of a UR5's reach (0.85 m from the shoulder) where the gripper, 0.14 m past the wrist, can
/// come at it from above or from the front.
constexpr double kComfortableReach_m = 0.5;

/// The parking pose in front of `surface`: facing it (the surface's yaw), the vehicle's origin
/// `standoff_m` back from the front edge, `x_along_m` along the front edge from its centre.
Pose2d parkingPose(const Surface& surface, double x_along_m, double standoff_m);

/// The nearest standoff (in 1 cm steps, from 1.5 m in, past any furniture the scooter's rear
/// meets at first) at which the scooter with its arm at home, parked at `x_along_m`, touches
/// nothing, plus `margin_m`: how close a person can roll up
/// (the arm's pedestal does not fit under a coffee table or a shelf's lower board). The base is
/// put back where it was.
/// `carried`: the object in the hand, which must clear the furniture too.
double clearStandoff(World& world, const Surface& surface, double x_along_m, double margin_m = 0.03,
                     const std::string& carried = "");

/// Where a person parks to reach p_W on `surface`: at p_W's place along the front edge, facing
/// the surface, with p_W kComfortableReach_m ahead of the arm's base, but never closer than the
/// scooter, and what it carries, fit (clearStandoff); then `error_m_rad` (along the edge, away
/// from it, heading) added, the person's parking error.
Pose2d reachParking(World& world, const Surface& surface, const Eigen::Vector3d& p_W,
                    const Eigen::Vector3d& error_m_rad = Eigen::Vector3d::Zero(),
                    const std::string& carried = "");

/// reachParking, moved along the surface's edge (0.15 m steps, at most max_shift_m) or 0.15 m
/// further back, nearest first, to the first pose from where `sees` holds, evaluated with the
/// scooter put there
/// (a person parks where they can also point at what they want: the arm at home, the scooter's
/// posts or another object may stand in the beam's way). The unmoved pose when none does; the
/// base is put back where it was.
Pose2d reachParkingInSight(World& world, const Surface& surface, const Eigen::Vector3d& p_W,
                           const Eigen::Vector3d& error_m_rad, const std::string& carried,
                           const std::function<bool(World&)>& sees, double max_shift_m = 0.45);

/// A way for the scooter (arm as it is, `carried` in the hand) from `from` to `to`'s position,
/// then turning to `to`'s heading, that touches nothing: the direct leg if it is free, else an
/// RRT-Connect search (OMPL) over the floor whose waypoints are places the scooter can turn
/// around in, shortcut greedily. A person sees the room, so this is the twin's ground truth.
/// The scooter is put back where it was.
Route planRoute(World& world, const Pose2d& from, const Pose2d& to, const std::string& carried = "",
                const RouteParams& params = {});

/// Where the roll-in to `goal` starts: `staging_m` straight back from it, or closer (down to
/// 0.2 m, in 0.1 m steps) where furniture stands there; the scooter must fit there facing the
/// goal and roll in touching nothing. With no such point, `staging_m` back all the same and
/// *rolls_in (if given) false. The scooter is put back where it was.
Pose2d stagingPose(World& world, const Pose2d& goal, double staging_m,
                   const std::string& carried = "", const RouteParams& params = {},
                   bool* rolls_in = nullptr);

/// Drives from where the scooter stands to `goal` (turn, straight legs round the furniture
/// (planRoute), turn, roll in, align). With no way to the goal's staging point, the user backs
/// away (from a parking spot with no room to turn) and, if still none, parks up to 0.3 m beside
/// the goal, along the surface's edge. A leg
/// that stops short says where and, if the scooter (or `carried`, in its hand) touches
/// something, what.
DriveResult driveTo(World& world, const Pose2d& goal, const DriveParams& params = {},
                    const std::string& carried = "");

}  // namespace scooter::twin
