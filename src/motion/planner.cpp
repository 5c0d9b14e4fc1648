#include "scooter/motion/planner.hpp"

#include "scooter/wire/seed.hpp"
#include "scooter/wire/validate.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include "scooter/common/ompl_seeded_sampler.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

namespace scooter::motion {
namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace {

// The farthest any robot point lies from each joint's axis (arm links, gripper and fingers), m:
// a joint step dq moves no point farther than sum(r_i |dq_i|). A held object adds its reach.
constexpr double kLever[6] = {1.15, 1.15, 0.75, 0.40, 0.35, 0.30};
constexpr double kHeldLever = 0.15;

wire::ArmVector toArm(const ob::State* s) {
  const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
  wire::ArmVector q;
  for (int i = 0; i < 6; ++i) q[i] = v->values[i];
  return q;
}

/// Motions checked at the planner's displacement resolution (the same rule as segmentFree).
class LeverMotionValidator : public ob::MotionValidator {
 public:
  LeverMotionValidator(const ob::SpaceInformationPtr& si, const MotionPlanner& planner,
                       const Hand& hand)
      : ob::MotionValidator(si), planner_(planner), hand_(hand) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = planner_.segmentFree(toArm(s1), toArm(s2), hand_);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last) const override {
    // Only the answer is used by RRTConnect; the last valid state is the start (conservative).
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last.first) si_->copyState(last.first, s1);
      last.second = 0;
    }
    return ok;
  }

 private:
  const MotionPlanner& planner_;
  Hand hand_;
};

double leverDisplacement(const wire::ArmVector& d, bool holding) {
  double m = 0;
  for (int i = 0; i < 6; ++i) m += (kLever[i] + (holding ? kHeldLever : 0)) * std::abs(d[i]);
  return m;
}

}  // namespace

const char* toString(PlanFailure f) {
  switch (f) {
    case PlanFailure::kNone:
      return "none";
    case PlanFailure::kNoIk:
      return "no IK";
    case PlanFailure::kCollision:
      return "collision";
    case PlanFailure::kBudget:
      return "planner budget spent";
  }
  return "?";
}

MotionPlanner::MotionPlanner(const Ur5Ik& ik, const CollisionWorld& world, PlannerParams params)
    : ik_(ik), world_(world), params_(params) {
  const std::string at = "motion.planner.";
  wire::requirePositive(params_.max_velocity_radps, at + "max_velocity_radps");
  wire::requirePositive(params_.max_acceleration_radps2, at + "max_acceleration_radps2");
  wire::requireInRange(params_.sample_period_s, 1e-3, 1, at + "sample_period_s");
  wire::requirePositive(params_.check_displacement_m, at + "check_displacement_m");
  wire::requirePositive(params_.cartesian_step_m, at + "cartesian_step_m");
  wire::requirePositive(params_.check_budget, at + "check_budget");
  wire::requirePositive(params_.range_rad, at + "range_rad");
  wire::requirePositive(params_.max_joint_step_rad, at + "max_joint_step_rad");
  wire::requireInRange(params_.max_grasps, 1, 1000, at + "max_grasps");
  wire::requireInRange(params_.drop_clearance_m, 0, 1, at + "drop_clearance_m");
  wire::requireInRange(params_.release_width_m, 0, 0.2, at + "release_width_m");
  wire::requireInRange(params_.release_dwell_s, 0, 10, at + "release_dwell_s");
  wire::requirePositive(params_.grasp_force_n, at + "grasp_force_n");
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

std::optional<std::string> MotionPlanner::firstCollision(const wire::ArmVector& a,
                                                         const wire::ArmVector& b,
                                                         const Hand& hand) const {
  const int n = std::max(1, static_cast<int>(std::ceil(leverDisplacement(b - a, hand.holds()) /
                                                       params_.check_displacement_m)));
  for (int k = 1; k <= n; ++k)
    if (const auto hit = world_.collision(a + (b - a) * (static_cast<double>(k) / n), hand))
      return hit->a + " / " + hit->b + " at " + std::to_string(100 * k / n) + "%";
  return std::nullopt;
}

PathResult MotionPlanner::planJoint(const wire::ArmVector& a, const wire::ArmVector& b,
                                    const Hand& hand, std::uint64_t salt) const {
  if (const auto hit = world_.collision(b, hand)) {
    PathResult r;
    r.failure = PlanFailure::kCollision;
    r.detail = "goal in collision: " + hit->a + " / " + hit->b;
    return r;
  }
  return planJointToAny(a, {b}, hand, salt);
}

PathResult MotionPlanner::planJointToAny(const wire::ArmVector& a,
                                         const std::vector<wire::ArmVector>& goals,
                                         const Hand& hand, std::uint64_t salt) const {
  PathResult r;
  if (goals.empty()) throw std::invalid_argument("planJointToAny: no goal");
  std::optional<std::string> blocked;  // what the first goal's line meets, for the record
  // Whether a `via` is free and its line from a is: the same for every goal, checked once, when
  // the first goal's line is blocked.
  std::vector<char> via_reachable;
  for (const auto& b : goals) {
    const auto hit = firstCollision(a, b, hand);
    if (!hit) {
      r.path = {a, b};
      return r;
    }
    if (!blocked) {
      blocked = hit;
      for (const auto& via : params_.via)
        via_reachable.push_back(!world_.collides(via, hand) && segmentFree(a, via, hand));
    }
    for (std::size_t k = 0; k < params_.via.size(); ++k)
      if (via_reachable[k] && segmentFree(params_.via[k], b, hand)) {
        r.path = {a, params_.via[k], b};
        return r;
      }
  }
  // RRTConnect in joint space, within pi of the ends on each joint (and the limits).
  auto space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  wire::ArmVector lo = a, hi = a;
  for (const auto& b : goals) lo = lo.cwiseMin(b), hi = hi.cwiseMax(b);
  for (int i = 0; i < 6; ++i) {
    bounds.setLow(i, std::max(lo[i] - M_PI, -2 * M_PI));
    bounds.setHigh(i, std::min(hi[i] + M_PI, 2 * M_PI));
  }
  space->setBounds(bounds);
  const std::uint64_t seed = wire::deriveSeed(params_.seed, salt);
  auto allocations = std::make_shared<std::uint64_t>(0);
  space->setStateSamplerAllocator([seed, allocations](const ob::StateSpace* s) {
    return std::make_shared<ompl_seeded::SeededSampler>(s,
                                                        wire::deriveSeed(seed, (*allocations)++));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [this, hand](const ob::State* s) { return !world_.collides(toArm(s), hand); });
  si->setMotionValidator(std::make_shared<LeverMotionValidator>(si, *this, hand));
  si->setup();
  ob::ScopedState<> start(space);
  for (int i = 0; i < 6; ++i) start[i] = a[i];
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(start);
  if (goals.size() == 1) {
    ob::ScopedState<> goal(space);
    for (int i = 0; i < 6; ++i) goal[i] = goals[0][i];
    pdef->setGoalState(goal);
  } else {
    auto targets = std::make_shared<ob::GoalStates>(si);
    for (const auto& b : goals) {
      ob::ScopedState<> goal(space);
      for (int i = 0; i < 6; ++i) goal[i] = b[i];
      targets->addState(goal);
    }
    pdef->setGoal(targets);
  }
  auto planner = std::make_shared<og::RRTConnect>(si);
  planner->setRange(params_.range_rad);
  planner->setProblemDefinition(pdef);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // (sets the planner up)
  const std::size_t first = world_.checks();
  const std::size_t budget = static_cast<std::size_t>(params_.check_budget);
  const ob::PlannerTerminationCondition stop([&] { return world_.checks() - first >= budget; });
  const ob::PlannerStatus status = planner->solve(stop);
  const std::string goals_text =
      goals.size() == 1 ? "" : " (toward " + std::to_string(goals.size()) + " goals)";
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.failure = PlanFailure::kBudget;
    r.detail = "no joint path within " + std::to_string(budget) + " collision checks" + goals_text +
               "; the line meets " + *blocked;
    return r;
  }
  JointPath raw;
  for (const ob::State* s : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates())
    raw.push_back(toArm(s));
  // Deterministic shortcut: from each kept waypoint, jump to the farthest one in free line.
  r.path = {raw.front()};
  for (std::size_t i = 0; i + 1 < raw.size();) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !segmentFree(raw[i], raw[j], hand)) --j;
    r.path.push_back(raw[j]);
    i = j;
  }
  r.used_sampling = true;
  r.detail = "the line meets " + *blocked + goals_text;
  return r;
}

}  // namespace scooter::motion
