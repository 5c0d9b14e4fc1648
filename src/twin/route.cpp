// The user's way across the room (driver.hpp, planRoute): OMPL's RRT-Connect over the floor,
// every state and leg checked with the scooter's own geometry in MuJoCo.

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "scooter/common/ompl_seeded_sampler.hpp"
#include "scooter/twin/driver.hpp"
#include "scooter/wire/seed.hpp"

#include "angle.hpp"

namespace scooter::twin {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

double heading(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::atan2(b.y() - a.y(), b.x() - a.x()) - M_PI / 2;
}

std::uint64_t bits(double x) {
  std::uint64_t u = 0;
  std::memcpy(&u, &x, sizeof u);
  return u;
}

/// The scooter put at poses to see whether it touches anything; puts it back on destruction.
class Footprint {
 public:
  Footprint(World& world, const std::string& carried, const RouteParams& p)
      : world_(world), carried_(carried), p_(p), was_(world.basePose()) {
    if (!carried.empty()) {
      X_WO_was_ = world.objectPose(carried);
      X_TcpO_ = world.X_WTcp().inverse() * X_WO_was_;
    }
  }
  ~Footprint() {
    world_.setBasePose(was_);
    if (!carried_.empty()) world_.placeObject(carried_, X_WO_was_), world_.forward();
  }

  bool free(const Eigen::Vector2d& xy, double yaw) {
    ++checks_;
    return !world_.probeScooterAt({xy.x(), xy.y(), yaw}, carried_, X_TcpO_);
  }
  /// Turning in place from yaw a to yaw b the short way (as the driver turns).
  bool turnFree(const Eigen::Vector2d& xy, double a, double b) {
    const double sweep = wrapAngle(b - a);
    const int n = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / p_.turn_step_rad)));
    for (int k = 0; k <= n; ++k)
      if (!free(xy, a + sweep * k / n)) return false;
    return true;
  }
  /// The scooter fits here facing one of eight directions at least.
  bool fitsSomeWay(const Eigen::Vector2d& xy) {
    for (int k = 0; k < 8; ++k)
      if (free(xy, M_PI / 4 * k)) return true;
    return false;
  }
  /// Driving straight from a to b, facing b.
  bool legFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double yaw = heading(a, b);
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / p_.check_step_m)));
    for (int k = 0; k <= n; ++k)
      if (!free(a + (b - a) * (static_cast<double>(k) / n), yaw)) return false;
    return true;
  }
  std::size_t checks() const { return checks_; }

 private:
  World& world_;
  const std::string& carried_;
  const RouteParams& p_;
  Pose2d was_;
  Eigen::Isometry3d X_WO_was_ = Eigen::Isometry3d::Identity(),
                    X_TcpO_ = Eigen::Isometry3d::Identity();
  std::size_t checks_ = 0;
};

Eigen::Vector2d toXy(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1]};
}

/// The legs of a route from `from` to `to`, checked on the footprint as the driver drives them.
class RouteLegs {
 public:
  RouteLegs(Footprint& footprint, const Pose2d& from, const Pose2d& to)
      : footprint_(footprint),
        from_(from),
        to_(to),
        start_(from.x_m, from.y_m),
        goal_(to.x_m, to.y_m) {}
  const Eigen::Vector2d& start() const { return start_; }
  const Eigen::Vector2d& goal() const { return goal_; }
  bool isStart(const Eigen::Vector2d& q) const { return (q - start_).norm() < 1e-9; }
  bool isGoal(const Eigen::Vector2d& q) const { return (q - goal_).norm() < 1e-9; }
  /// A leg a -> b as the driver drives it, arriving at a facing `yaw_in`: turn at a to face b,
  /// straight, and at the goal the turn to its heading.
  bool drivable(const Eigen::Vector2d& a, double yaw_in, const Eigen::Vector2d& b) const {
    const double yaw = heading(a, b);
    if (!footprint_.turnFree(a, yaw_in, yaw) || !footprint_.legFree(a, b)) return false;
    return !isGoal(b) || footprint_.turnFree(b, yaw, to_.yaw_rad);
  }
  /// For the search, where the heading on arrival is not known: the turns at the ends only.
  bool searchable(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const double yaw = heading(a, b);
    if (isStart(a) && !footprint_.turnFree(a, from_.yaw_rad, yaw)) return false;
    if (!footprint_.legFree(a, b)) return false;
    return !isGoal(b) || footprint_.turnFree(b, yaw, to_.yaw_rad);
  }

 private:
  Footprint& footprint_;
  const Pose2d from_, to_;
  const Eigen::Vector2d start_, goal_;
};

/// OMPL's check of a leg between two states: RouteLegs::searchable.
class RouteLegValidator : public ob::MotionValidator {
 public:
  RouteLegValidator(const ob::SpaceInformationPtr& si, const RouteLegs& legs)
      : ob::MotionValidator(si), legs_(legs) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = legs_.searchable(toXy(a), toXy(b));
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b,
                   std::pair<ob::State*, double>& last) const override {
    const bool ok = checkMotion(a, b);  // RRTConnect uses only the answer
    if (!ok) {
      if (last.first) si_->copyState(last.first, a);
      last.second = 0;
    }
    return ok;
  }

 private:
  const RouteLegs& legs_;
};

/// RRT-Connect on the floor around both ends, within the footprint-check budget: the solution
/// path's states, or nothing when it found none.
std::optional<std::vector<Eigen::Vector2d>> searchRoute(const RouteLegs& legs, Footprint& footprint,
                                                        const RouteParams& p) {
  const Eigen::Vector2d &start = legs.start(), &goal = legs.goal();
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  for (int i = 0; i < 2; ++i) {
    bounds.setLow(i, std::min(start[i], goal[i]) - 4.0);
    bounds.setHigh(i, std::max(start[i], goal[i]) + 4.0);
  }
  space->setBounds(bounds);
  const std::uint64_t seed = wire::deriveSeed(
      wire::deriveSeed(wire::deriveSeed(p.seed, bits(start.x()) ^ bits(start.y())), bits(goal.x())),
      bits(goal.y()));
  auto allocations = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, allocations](const ob::StateSpace* s) {
    return std::make_shared<ompl_seeded::SeededSampler>(s,
                                                        wire::deriveSeed(seed, (*allocations)++));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) {
    const Eigen::Vector2d q = toXy(s);
    return legs.isStart(q) || legs.isGoal(q) || footprint.fitsSomeWay(q);
  });
  si->setMotionValidator(std::make_shared<RouteLegValidator>(si, legs));
  si->setup();
  ob::ScopedState<> s0(space), s1(space);
  s0[0] = start.x(), s0[1] = start.y(), s1[0] = goal.x(), s1[1] = goal.y();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->setStartAndGoalStates(s0, s1);
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(p.range_m);
  planner->setProblemDefinition(pdef);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();
  const std::size_t budget = static_cast<std::size_t>(p.check_budget);
  const ob::PlannerTerminationCondition stop([&] { return footprint.checks() >= budget; });
  if (planner->solve(stop) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  std::vector<Eigen::Vector2d> states;
  for (const ob::State* s : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    states.push_back(toXy(s));
  return states;
}

/// Deterministic shortcut, with the turns as they will be driven: from each kept waypoint, on to
/// the farthest one of `path` a drivable leg reaches, starting out facing `start_yaw_rad`. False
/// when none is reached from one (`waypoints` then holds those kept before it).
bool shortcutRoute(const RouteLegs& legs, double start_yaw_rad,
                   const std::vector<Eigen::Vector2d>& path,
                   std::vector<Eigen::Vector2d>* waypoints) {
  double yaw_in = start_yaw_rad;
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = path.size() - 1;
    while (j > i && !legs.drivable(path[i], yaw_in, path[j])) --j;
    if (j == i) return false;
    waypoints->push_back(path[j]);
    yaw_in = heading(path[i], path[j]);
    i = j;
  }
  return true;
}

}  // namespace

Pose2d stagingPose(World& world, const Pose2d& goal, double staging_m, const std::string& carried,
                   const RouteParams& p, bool* rolls_in) {
  Footprint footprint(world, carried, p);
  const Eigen::Vector2d g(goal.x_m, goal.y_m),
      back(std::sin(goal.yaw_rad), -std::cos(goal.yaw_rad));
  if (rolls_in) *rolls_in = true;
  for (double d = staging_m; d >= 0.2 - 1e-9; d -= 0.1) {
    const Eigen::Vector2d s = g + d * back;
    if (footprint.free(s, goal.yaw_rad) && footprint.legFree(s, g))
      return {s.x(), s.y(), goal.yaw_rad};
  }
  if (rolls_in) *rolls_in = false;
  const Eigen::Vector2d s = g + staging_m * back;
  return {s.x(), s.y(), goal.yaw_rad};
}

Route planRoute(World& world, const Pose2d& from, const Pose2d& to, const std::string& carried,
                const RouteParams& p) {
  Route route;
  Footprint footprint(world, carried, p);
  const RouteLegs legs(footprint, from, to);
  const Eigen::Vector2d &start = legs.start(), &goal = legs.goal();
  auto finish = [&](bool found, const std::string& detail) {
    route.found = found;
    route.checks = footprint.checks();
    route.detail = detail;
    return route;
  };
  // 1. What needs no search: no way to go, the straight line, no room at either end.
  if ((goal - start).norm() < 1e-6) {
    route.waypoints = {goal};
    route.straight_line = true;
    return finish(footprint.turnFree(goal, from.yaw_rad, to.yaw_rad),
                  "no room to turn to the goal's heading");
  }
  if (legs.searchable(start, goal)) {
    route.waypoints = {goal};
    route.straight_line = true;
    return finish(true, "");
  }
  if (!footprint.free(goal, to.yaw_rad)) return finish(false, "the goal itself is not free");
  // Parked close to furniture, the scooter may not turn at all (the search would spend its
  // budget finding that out): a quarter turn either way, at least.
  if (!footprint.turnFree(start, from.yaw_rad, from.yaw_rad + M_PI / 2) &&
      !footprint.turnFree(start, from.yaw_rad, from.yaw_rad - M_PI / 2))
    return finish(false, "no room to turn where it stands");
  // 2. The search.
  const std::optional<std::vector<Eigen::Vector2d>> path = searchRoute(legs, footprint, p);
  if (!path)
    return finish(false, "no way found within " +
                             std::to_string(static_cast<std::size_t>(p.check_budget)) +
                             " footprint checks");
  // 3. Its path shortened to the legs the driver drives.
  if (!shortcutRoute(legs, from.yaw_rad, *path, &route.waypoints))
    return finish(false, "no room to turn at waypoint " + std::to_string(route.waypoints.size()));
  return finish(true, "");
}

}  // namespace scooter::twin
