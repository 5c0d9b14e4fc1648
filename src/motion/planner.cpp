#include "scooter/wire/seed.hpp"
#include "scooter/motion/planner.hpp"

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
  LeverMotionValidator(const ob::SpaceInformationPtr& si, const MotionPlanner& planner, double opening)
      : ob::MotionValidator(si), planner_(planner), opening_(opening) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = planner_.segmentFree(toArm(s1), toArm(s2), opening_);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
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
  double opening_;
};

double leverDisplacement(const wire::ArmVector& d, bool holding) {
  double m = 0;
  for (int i = 0; i < 6; ++i) m += (kLever[i] + (holding ? kHeldLever : 0)) * std::abs(d[i]);
  return m;
}

}  // namespace

namespace {
/// "<stage>: <failure> (<detail>)", the reason a task plan records.
std::string describe(const std::string& stage, const PathResult& r) {
  return stage + ": " + toString(r.failure) + (r.detail.empty() ? "" : " (" + r.detail + ")");
}
}  // namespace

const char* toString(PlanFailure f) {
  switch (f) {
    case PlanFailure::kNone: return "none";
    case PlanFailure::kNoIk: return "no IK";
    case PlanFailure::kCollision: return "collision";
    case PlanFailure::kBudget: return "planner budget spent";
  }
  return "?";
}

MotionPlanner::MotionPlanner(const Ur5Ik& ik, CollisionWorld& world, PlannerParams params)
    : ik_(ik), world_(world), params_(params) {
  if (!(params_.max_velocity_radps > 0 && params_.max_acceleration_radps2 > 0 &&
        params_.sample_period_s > 0 && params_.check_displacement_m > 0 && params_.cartesian_step_m > 0 &&
        params_.check_budget > 0 && params_.range_rad > 0))
    throw std::invalid_argument("motion planner: speeds, steps, budget and range must be > 0");
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

std::optional<std::string> MotionPlanner::firstCollision(const wire::ArmVector& a, const wire::ArmVector& b,
                                                         double opening) const {
  const int n = std::max(1, static_cast<int>(std::ceil(leverDisplacement(b - a, world_.holding()) /
                                                       params_.check_displacement_m)));
  for (int k = 1; k <= n; ++k)
    if (const auto hit = world_.collision(a + (b - a) * (static_cast<double>(k) / n), opening))
      return hit->a + " / " + hit->b + " at " + std::to_string(100 * k / n) + "%";
  return std::nullopt;
}

const char* name(TaskStep::Step step) {
  using Step = TaskStep::Step;
  switch (step) {
    case Step::kReach: return "reach";
    case Step::kApproach: return "approach";
    case Step::kClose: return "close";
    case Step::kLift: return "lift";
    case Step::kStow: return "stow";
    case Step::kCarry: return "carry";
    case Step::kLower: return "lower";
    case Step::kRelease: return "release";
    case Step::kRetreat: return "retreat";
    case Step::kHome: return "home";
  }
  return "?";
}

bool endsInContact(TaskStep::Step step) { return step == TaskStep::Step::kApproach || step == TaskStep::Step::kLower; }

TaskStep MotionPlanner::armStep(TaskStep::Step kind, const PathResult& r, std::size_t* since) const {
  TaskStep step;
  step.step = kind;
  step.trajectory = timeParameterise(r.path);
  step.sampled = r.used_sampling;
  step.detail = r.detail;
  step.checks = world_.checks() - *since;
  *since = world_.checks();
  return step;
}

TaskStep MotionPlanner::gripperStep(TaskStep::Step kind, double width) const {
  TaskStep step;
  step.step = kind;
  step.kind = TaskStep::Kind::kGripper;
  step.gripper = {width, 0.05, params_.grasp_force_n};
  return step;
}

PathResult MotionPlanner::planJoint(const wire::ArmVector& a, const wire::ArmVector& b, double opening,
                                    std::uint64_t salt) const {
  if (const auto hit = world_.collision(b, opening)) {
    PathResult r;
    r.failure = PlanFailure::kCollision;
    r.detail = "goal in collision: " + hit->a + " / " + hit->b;
    return r;
  }
  return planJointToAny(a, {b}, opening, salt);
}

PathResult MotionPlanner::planJointToAny(const wire::ArmVector& a, const std::vector<wire::ArmVector>& goals,
                                         double opening, std::uint64_t salt) const {
  PathResult r;
  if (goals.empty()) throw std::invalid_argument("planJointToAny: no goal");
  std::optional<std::string> blocked;  // what the first goal's line meets, for the record
  // Whether a `via` is free and its line from a is: the same for every goal, checked once, when
  // the first goal's line is blocked.
  std::vector<char> via_reachable;
  for (const auto& b : goals) {
    const auto hit = firstCollision(a, b, opening);
    if (!hit) {
      r.path = {a, b};
      return r;
    }
    if (!blocked) {
      blocked = hit;
      for (const auto& via : params_.via)
        via_reachable.push_back(!world_.collides(via, opening) && segmentFree(a, via, opening));
    }
    for (std::size_t k = 0; k < params_.via.size(); ++k)
      if (via_reachable[k] && segmentFree(params_.via[k], b, opening)) {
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
    return std::make_shared<ompl_seeded::SeededSampler>(s, wire::deriveSeed(seed, (*allocations)++));
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([this, opening](const ob::State* s) { return !world_.collides(toArm(s), opening); });
  si->setMotionValidator(std::make_shared<LeverMotionValidator>(si, *this, opening));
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
  const std::string goals_text = goals.size() == 1 ? "" : " (toward " + std::to_string(goals.size()) + " goals)";
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    r.failure = PlanFailure::kBudget;
    r.detail = "no joint path within " + std::to_string(budget) + " collision checks" + goals_text +
               "; the line meets " + *blocked;
    return r;
  }
  JointPath raw;
  for (const ob::State* s : pdef->getSolutionPath()->as<og::PathGeometric>()->getStates()) raw.push_back(toArm(s));
  // Deterministic shortcut: from each kept waypoint, jump to the farthest one in free line.
  r.path = {raw.front()};
  for (std::size_t i = 0; i + 1 < raw.size();) {
    std::size_t j = raw.size() - 1;
    while (j > i + 1 && !segmentFree(raw[i], raw[j], opening)) --j;
    r.path.push_back(raw[j]);
    i = j;
  }
  r.used_sampling = true;
  r.detail = "the line meets " + *blocked + goals_text;
  return r;
}

PathResult MotionPlanner::planCartesian(const wire::ArmVector& q_from, const Eigen::Isometry3d& to,
                                        double opening) const {
  PathResult r;
  const Eigen::Isometry3d from = ik_.forward(q_from);
  const double angle = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
  const int n = std::max({1, static_cast<int>(std::ceil((to.translation() - from.translation()).norm() /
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
      r.detail = "no continuous IK along the line at " + std::to_string(static_cast<int>(100 * s)) + "%";
      return r;
    }
    if (const auto hit = firstCollision(r.path.back(), solutions.front(), opening)) {
      r.failure = PlanFailure::kCollision;
      r.detail = "line collides at " + std::to_string(static_cast<int>(100 * s)) + "%: " + *hit;
      return r;
    }
    r.path.push_back(solutions.front());
  }
  return r;
}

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
    const double v = params_.max_velocity_radps / worst, a = params_.max_acceleration_radps2 / worst;
    const double t_acc = std::min(v / a, std::sqrt(L / a));
    const double v_peak = a * t_acc;
    const double t_cruise = std::max(0.0, (L - a * t_acc * t_acc) / v_peak);
    const double T = 2 * t_acc + t_cruise;
    auto at = [&](double t, double* speed) {
      if (t < t_acc) { *speed = a * t; return 0.5 * a * t * t; }
      if (t < t_acc + t_cruise) { *speed = v_peak; return 0.5 * a * t_acc * t_acc + v_peak * (t - t_acc); }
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
      const wire::ArmVector qd = i == samples ? wire::ArmVector::Zero() : wire::ArmVector(d.normalized() * speed);
      out.points.push_back({t0 + t, q, qd});
    }
    t0 += T;
    begin = end;
  }
  return out;
}

TaskPlan MotionPlanner::planPickAndDrop(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                                        const OrientedBox& target) const {
  return planPick(ranked, q_now, target, false);
}

TaskPlan MotionPlanner::planPickAndHold(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                                        const OrientedBox& target) const {
  return planPick(ranked, q_now, target, true);
}

TaskPlan MotionPlanner::planPick(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                                 const OrientedBox& target, bool hold) const {
  const auto started = std::chrono::steady_clock::now();
  const std::size_t first_check = world_.checks();
  TaskPlan plan;
  plan.failure = PlanFailure::kNoIk;
  plan.detail = "no grasp to plan for";
  const double open = world_.kinematics().maxFingerOpening_m();
  const std::size_t tries = std::min<std::size_t>(ranked.size(), std::max(0, params_.max_grasps));
  for (std::size_t g = 0; g < tries; ++g) {
    const ReachableGrasp& rg = ranked[g];
    const double holding_opening = std::clamp(rg.grasp.width_m / 2, 0.0, open);
    std::vector<TaskStep> steps;
    auto reject = [&](const std::string& stage, const PathResult& r) {
      plan.rejected.push_back({rg.index, describe(stage, r)});
      plan.failure = r.failure;
      plan.detail = plan.rejected.back().reason;
      world_.detachTarget();
    };
    std::size_t step_start = world_.checks();
    auto arm = [&](TaskStep::Step step, const PathResult& r) { steps.push_back(armStep(step, r, &step_start)); };
    auto gripper = [&](TaskStep::Step step, double width) { steps.push_back(gripperStep(step, width)); };
    const PathResult reach = planJoint(q_now, rg.q_pre, open, 8 * g + 1);
    if (!reach.ok()) { reject("reach", reach); continue; }
    arm(TaskStep::Step::kReach, reach);
    const PathResult approach = planCartesian(rg.q_pre, tcpPose(rg.grasp), open);
    if (!approach.ok()) { reject("approach", approach); continue; }
    arm(TaskStep::Step::kApproach, approach);
    gripper(TaskStep::Step::kClose, 0.0);
    const wire::ArmVector q_grasp = approach.path.back();
    world_.attachTarget(q_grasp, hold);  // held for a drive: carried upright
    // Straight up by lift_m, or as far as the space above allows (halving, down to min_lift_m):
    // under a shelf's board the object comes up a little and the carry takes it out.
    PathResult lift;
    for (double up = params_.lift_m;; up = std::max(up / 2, params_.min_lift_m)) {
      Eigen::Isometry3d X_lift = tcpPose(rg.grasp);
      X_lift.translation().z() += up;
      PathResult attempt = planCartesian(q_grasp, X_lift, holding_opening);
      const bool full = up == params_.lift_m;
      if (full || attempt.ok()) lift = std::move(attempt);  // if all fail: the full lift's reason
      if (lift.ok() || up <= params_.min_lift_m) break;
    }
    if (!lift.ok()) { reject("lift", lift); continue; }
    arm(TaskStep::Step::kLift, lift);
    const Eigen::Isometry3d X_lift = ik_.forward(lift.path.back());
    // Above the basket: the object's box centred over the rim, its lowest corner clear of it,
    // the hand turned about the vertical as needed, and if that does not fit, tilted about the
    // closing axis too (a hand that took the object from the front cannot point forward or
    // sideways over the basket, behind the arm, between the posts: it points down into it).
    const Eigen::Isometry3d X_tcp_obj = tcpPose(rg.grasp).inverse() * target.X_VB;
    PathResult carry;
    carry.failure = PlanFailure::kNoIk;
    carry.detail = "no IK above the basket";
    std::vector<Eigen::Matrix3d> turns;
    for (double tilt : {0.0, M_PI / 4, -M_PI / 4, M_PI / 2, -M_PI / 2})
      for (double yaw : {0.0, M_PI / 2, -M_PI / 2, M_PI})
        turns.push_back(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * X_lift.linear() *
                        Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix());
    std::vector<wire::ArmVector> drops;  // every free IK solution of every turn, in that order
    for (const Eigen::Matrix3d& R : turns) {
      Eigen::Isometry3d X_drop = X_lift;
      X_drop.linear() = R;
      const Eigen::Isometry3d X_obj = X_drop * X_tcp_obj;
      double lowest = 1e9;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner((c & 1 ? 1 : -1) * target.half_extents.x(),
                                     (c & 2 ? 1 : -1) * target.half_extents.y(),
                                     (c & 4 ? 1 : -1) * target.half_extents.z());
        lowest = std::min(lowest, (X_obj * corner).z());
      }
      X_drop.translation().head<2>() += params_.basket_rim_V.head<2>() - X_obj.translation().head<2>();
      X_drop.translation().z() += params_.basket_rim_V.z() + params_.drop_clearance_m - lowest;
      for (const auto& q_drop : ik_.solveNear(X_drop, lift.path.back()))
        if (!world_.collides(q_drop, holding_opening)) drops.push_back(q_drop);
    }
    if (!drops.empty()) carry = planJointToAny(lift.path.back(), drops, holding_opening, 8 * g + 2);
    if (!carry.ok()) { reject(hold ? "stow" : "carry", carry); continue; }
    if (hold) {
      // Held over the basket, inside the scooter's footprint, for the drive (and attached in the
      // world).
      arm(TaskStep::Step::kStow, carry);
    } else {
      arm(TaskStep::Step::kCarry, carry);
      gripper(TaskStep::Step::kRelease, params_.release_width_m);
      world_.detachTarget();
      // Nothing below the hand to back away from: straight home.
      const PathResult back = planJoint(carry.path.back(), q_now, open, 8 * g + 3);
      if (!back.ok()) { reject("home", back); continue; }
      arm(TaskStep::Step::kHome, back);
    }
    plan.failure = PlanFailure::kNone;
    plan.detail.clear();
    plan.grasp = g;
    plan.steps = std::move(steps);
    break;
  }
  plan.collision_checks = world_.checks() - first_check;
  plan.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return plan;
}

TaskPlan MotionPlanner::planPlace(const wire::ArmVector& q_now, const Eigen::Isometry3d& X_place,
                                  double holding_opening, const wire::ArmVector& q_home) const {
  const auto started = std::chrono::steady_clock::now();
  const std::size_t first_check = world_.checks();
  TaskPlan plan;
  const double open = world_.kinematics().maxFingerOpening_m();
  std::size_t step_start = world_.checks();
  auto fail = [&](const std::string& stage, const PathResult& r) {
    plan.failure = r.failure;
    plan.detail = describe(stage, r);
    plan.steps.clear();
    plan.collision_checks = world_.checks() - first_check;
    plan.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return plan;
  };
  auto arm = [&](TaskStep::Step step, const PathResult& r) { plan.steps.push_back(armStep(step, r, &step_start)); };
  if (!world_.holding()) throw std::logic_error("planPlace: the world holds no object");
  Eigen::Isometry3d X_above = X_place;
  X_above.translation().z() += params_.place_approach_m;
  PathResult carry;
  carry.failure = PlanFailure::kNoIk;
  carry.detail = "no IK above the place spot";
  std::vector<wire::ArmVector> above;
  for (const auto& q : ik_.solveNear(X_above, q_now)) {
    if (world_.collides(q, holding_opening)) {
      carry.failure = PlanFailure::kCollision;
      carry.detail = "above the place spot in collision";
      continue;
    }
    above.push_back(q);
  }
  if (!above.empty()) carry = planJointToAny(q_now, above, holding_opening, 101);
  if (!carry.ok()) return fail("carry", carry);
  arm(TaskStep::Step::kCarry, carry);
  const PathResult lower = planCartesian(carry.path.back(), X_place, holding_opening);
  if (!lower.ok()) return fail("lower", lower);
  arm(TaskStep::Step::kLower, lower);
  plan.steps.push_back(gripperStep(TaskStep::Step::kRelease, params_.release_width_m));
  world_.detachTarget();
  Eigen::Isometry3d X_back = X_place;
  X_back.translation() -= params_.retreat_m * X_place.linear().col(2);  // tcp z is the approach
  const PathResult retreat = planCartesian(lower.path.back(), X_back, open);
  if (!retreat.ok()) return fail("retreat", retreat);
  arm(TaskStep::Step::kRetreat, retreat);
  const PathResult back = planJoint(retreat.path.back(), q_home, open, 102);
  if (!back.ok()) return fail("home", back);
  arm(TaskStep::Step::kHome, back);
  plan.collision_checks = world_.checks() - first_check;
  plan.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return plan;
}

}  // namespace scooter::motion
