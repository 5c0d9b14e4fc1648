// The task-level plans: pick-and-drop, pick-and-hold and place, each a sequence of arm and
// gripper steps built from joint moves and Cartesian lines (MotionPlanner::planPick, planPlace).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "scooter/motion/planner.hpp"

namespace scooter::motion {
namespace {

/// "<stage>: <failure> (<detail>)", the reason a task plan records.
std::string describe(const std::string& stage, const PathResult& r) {
  return stage + ": " + toString(r.failure) + (r.detail.empty() ? "" : " (" + r.detail + ")");
}

}  // namespace

const char* name(TaskStep::Step step) {
  using Step = TaskStep::Step;
  switch (step) {
    case Step::kOpen:
      return "open";
    case Step::kReach:
      return "reach";
    case Step::kApproach:
      return "approach";
    case Step::kClose:
      return "close";
    case Step::kLift:
      return "lift";
    case Step::kStow:
      return "stow";
    case Step::kCarry:
      return "carry";
    case Step::kLower:
      return "lower";
    case Step::kRelease:
      return "release";
    case Step::kWait:
      return "wait";
    case Step::kRetreat:
      return "retreat";
    case Step::kHome:
      return "home";
  }
  return "?";
}

bool endsInContact(TaskStep::Step step) {
  // The wait holds the lowering's planned end, which a lowering stopped by the surface never
  // reached: still short of it after the release is the same contact, not a failure.
  return step == TaskStep::Step::kApproach || step == TaskStep::Step::kLower ||
         step == TaskStep::Step::kWait;
}

TaskStep MotionPlanner::armStep(TaskStep::Step kind, const PathResult& r,
                                std::size_t* since) const {
  TaskStep step;
  step.step = kind;
  step.trajectory = timeParameterise(r.path);
  step.sampled = r.used_sampling;
  step.detail = r.detail;
  step.checks = world_.checks() - *since;
  *since = world_.checks();
  return step;
}

TaskStep MotionPlanner::waitStep(const wire::ArmVector& q) const {
  TaskStep step;
  step.step = TaskStep::Step::kWait;
  step.trajectory.points = {{0.0, q, wire::ArmVector::Zero()},
                            {params_.release_dwell_s, q, wire::ArmVector::Zero()}};
  return step;
}

TaskStep MotionPlanner::gripperStep(TaskStep::Step kind, double width) const {
  TaskStep step;
  step.step = kind;
  step.kind = TaskStep::Kind::kGripper;
  step.gripper = {width, 0.05, params_.grasp_force_n};
  return step;
}

TaskPlan MotionPlanner::planPickAndDrop(const std::vector<ReachableGrasp>& ranked,
                                        const wire::ArmVector& q_now,
                                        const OrientedBox& target) const {
  return planPick(ranked, q_now, target, false);
}

TaskPlan MotionPlanner::planPickAndHold(const std::vector<ReachableGrasp>& ranked,
                                        const wire::ArmVector& q_now,
                                        const OrientedBox& target) const {
  return planPick(ranked, q_now, target, true);
}

PathResult MotionPlanner::planLift(const wire::ArmVector& q_grasp, const Eigen::Isometry3d& X_grasp,
                                   const Hand& held) const {
  PathResult lift;
  for (double up = params_.lift_m;; up = std::max(up / 2, params_.min_lift_m)) {
    Eigen::Isometry3d X_lift = X_grasp;
    X_lift.translation().z() += up;
    PathResult attempt = planCartesian(q_grasp, X_lift, held);
    const bool full = up == params_.lift_m;
    if (full || attempt.ok()) lift = std::move(attempt);  // if all fail: the full lift's reason
    if (lift.ok() || up <= params_.min_lift_m) break;
  }
  return lift;
}

PathResult MotionPlanner::planOverBasket(const wire::ArmVector& q_lift,
                                         const Eigen::Isometry3d& X_TcpO,
                                         const Eigen::Vector3d& half_extents, const Hand& held,
                                         std::uint64_t salt) const {
  const Eigen::Isometry3d X_lift = ik_.forward(q_lift);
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
    const Eigen::Isometry3d X_obj = X_drop * X_TcpO;
    double lowest = 1e9;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner((c & 1 ? 1 : -1) * half_extents.x(),
                                   (c & 2 ? 1 : -1) * half_extents.y(),
                                   (c & 4 ? 1 : -1) * half_extents.z());
      lowest = std::min(lowest, (X_obj * corner).z());
    }
    X_drop.translation().head<2>() +=
        params_.basket_rim_V.head<2>() - X_obj.translation().head<2>();
    X_drop.translation().z() += params_.basket_rim_V.z() + params_.drop_clearance_m - lowest;
    for (const auto& q_drop : ik_.solveNear(X_drop, q_lift))
      if (!world_.collides(q_drop, held)) drops.push_back(q_drop);
  }
  if (!drops.empty()) carry = planJointToAny(q_lift, drops, held, salt);
  return carry;
}

TaskPlan MotionPlanner::planPick(const std::vector<ReachableGrasp>& ranked,
                                 const wire::ArmVector& q_now, const OrientedBox& target,
                                 bool hold) const {
  const auto started = std::chrono::steady_clock::now();
  const std::size_t first_check = world_.checks();
  TaskPlan plan;
  plan.failure = PlanFailure::kNoIk;
  plan.detail = "no grasp to plan for";
  const Hand open = world_.openHand();  // the target standing where it was seen
  const std::size_t tries = std::min<std::size_t>(ranked.size(), std::max(0, params_.max_grasps));
  for (std::size_t g = 0; g < tries; ++g) {
    const ReachableGrasp& rg = ranked[g];
    const double holding_opening = std::clamp(rg.grasp.width_m / 2, 0.0, open.opening_m);
    std::vector<TaskStep> steps;
    auto reject = [&](const std::string& stage, const PathResult& r) {
      plan.rejected.push_back({rg.index, describe(stage, r)});
      plan.failure = r.failure;
      plan.detail = plan.rejected.back().reason;
    };
    std::size_t step_start = world_.checks();
    auto arm = [&](TaskStep::Step step, const PathResult& r) {
      steps.push_back(armStep(step, r, &step_start));
    };
    auto gripper = [&](TaskStep::Step step, double width) {
      steps.push_back(gripperStep(step, width));
    };
    // The fingers open to the grasp's width and a margin on the way in (the filter checked them
    // so), not wider than the stroke.
    const Hand coming{std::min(rg.opening_m, open.opening_m)};
    gripper(TaskStep::Step::kOpen, 2 * coming.opening_m);
    const PathResult reach = planJoint(q_now, rg.q_pre, coming, 8 * g + 1);
    if (!reach.ok()) {
      reject("reach", reach);
      continue;
    }
    arm(TaskStep::Step::kReach, reach);
    const PathResult approach = planCartesian(rg.q_pre, tcpPose(rg.grasp), coming);
    if (!approach.ok()) {
      reject("approach", approach);
      continue;
    }
    arm(TaskStep::Step::kApproach, approach);
    gripper(TaskStep::Step::kClose, 0.0);
    const wire::ArmVector q_grasp = approach.path.back();
    const Hand held = world_.holding(q_grasp, holding_opening, hold);  // for a drive: upright
    const PathResult lift = planLift(q_grasp, tcpPose(rg.grasp), held);
    if (!lift.ok()) {
      reject("lift", lift);
      continue;
    }
    arm(TaskStep::Step::kLift, lift);
    const PathResult carry =
        planOverBasket(lift.path.back(), tcpPose(rg.grasp).inverse() * target.X_VB,
                       target.half_extents, held, 8 * g + 2);
    if (!carry.ok()) {
      reject(hold ? "stow" : "carry", carry);
      continue;
    }
    if (hold) {
      // Held over the basket, inside the scooter's footprint, for the drive.
      arm(TaskStep::Step::kStow, carry);
    } else {
      arm(TaskStep::Step::kCarry, carry);
      gripper(TaskStep::Step::kRelease, params_.release_width_m);
      if (params_.release_dwell_s > 0) steps.push_back(waitStep(carry.path.back()));
      // Nothing below the hand to back away from: straight home.
      const PathResult back =
          planJoint(carry.path.back(), q_now, held.released(open.opening_m), 8 * g + 3);
      if (!back.ok()) {
        reject("home", back);
        continue;
      }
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

PathResult MotionPlanner::planCarryTo(const wire::ArmVector& q_now,
                                      const std::vector<Eigen::Isometry3d>& X_tos,
                                      const std::string& where, const Hand& held,
                                      std::uint64_t salt, std::size_t* reached) const {
  PathResult carry;
  carry.failure = PlanFailure::kNoIk;
  carry.detail = "no IK " + where;
  std::vector<wire::ArmVector> starts;
  std::vector<std::size_t> pose_of;  // each start's pose
  for (std::size_t k = 0; k < X_tos.size(); ++k)
    for (const auto& q : ik_.solveNear(X_tos[k], q_now)) {
      // The first (nearest) branch's pair names the collision, as the pick's filter does.
      if (const auto pair = world_.collision(q, held)) {
        if (carry.failure != PlanFailure::kCollision)
          carry.detail = where + " in collision: " + pair->a + " / " + pair->b;
        carry.failure = PlanFailure::kCollision;
        continue;
      }
      starts.push_back(q);
      pose_of.push_back(k);
    }
  if (starts.empty()) return carry;
  carry = planJointToAny(q_now, starts, held, salt);
  if (carry.ok() && reached)
    for (std::size_t i = 0; i < starts.size(); ++i)
      if (starts[i] == carry.path.back()) {
        *reached = pose_of[i];
        break;
      }
  return carry;
}

TaskPlan MotionPlanner::planPlace(const wire::ArmVector& q_now,
                                  const std::vector<Eigen::Isometry3d>& X_places, const Hand& held,
                                  const wire::ArmVector& q_home) const {
  const auto started = std::chrono::steady_clock::now();
  const std::size_t first_check = world_.checks();
  TaskPlan plan;
  const Hand gone = held.released(world_.kinematics().maxFingerOpening_m());
  std::size_t step_start = world_.checks();
  auto failWith = [&](PlanFailure failure, std::string detail) {
    plan.failure = failure;
    plan.detail = std::move(detail);
    plan.steps.clear();
    plan.collision_checks = world_.checks() - first_check;
    plan.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return plan;
  };
  // (The carry step is charged every check of the search over the poses and their set-downs.)
  auto arm = [&](TaskStep::Step step, const PathResult& r) {
    plan.steps.push_back(armStep(step, r, &step_start));
  };
  if (!held.holds()) throw std::logic_error("planPlace: the hand holds no object");
  if (X_places.empty()) throw std::invalid_argument("planPlace: no place pose");
  // Where the object is set down from: place_approach_m above the place pose, and for a hand
  // that is not top-down also that far back along its approach, as a person slides a thing onto a
  // shelf from the front (from above, the wrist over a level hand meets the board above).
  struct Way {
    std::string name, where;
    bool front;
  };
  const std::vector<Way> ways{{"", "above the place spot", false},
                              {"from the front: ", "in front of the place spot", true}};
  const auto from = [&](const Eigen::Isometry3d& X_place, bool front) {
    Eigen::Isometry3d X_from = X_place;
    const Eigen::Vector3d approach = X_place.linear().col(2);  // tcp z is the approach
    X_from.translation() += front ? Eigen::Vector3d(-params_.place_approach_m * approach)
                                  : Eigen::Vector3d(0, 0, params_.place_approach_m);
    return X_from;
  };
  PathResult carry, lower, retreat, back;
  std::size_t chosen = 0;
  bool in = false;
  PlanFailure first_failure = PlanFailure::kNone;  // the first way's names the plan's failure
  std::string failures;                            // each way's, in order: from above first
  auto failed = [&](PlanFailure failure, const std::string& why) {
    if (failures.empty()) first_failure = failure;
    failures += (failures.empty() ? "" : "; ") + why;
  };
  // Down the line to the pose the carry reached, let go, straight back along the approach, home:
  // the failing stage's reason, or nothing.
  const auto setDown = [&](std::size_t k) -> std::optional<std::pair<std::string, PathResult>> {
    lower = planCartesian(carry.path.back(), X_places[k], held);
    if (!lower.ok()) return std::make_pair(std::string("lower"), lower);
    Eigen::Isometry3d X_back = X_places[k];
    X_back.translation() -= params_.retreat_m * X_places[k].linear().col(2);  // tcp z: approach
    retreat = planCartesian(lower.path.back(), X_back, gone);
    if (!retreat.ok()) return std::make_pair(std::string("retreat"), retreat);
    back = planJoint(retreat.path.back(), q_home, gone, 102);
    if (!back.ok()) return std::make_pair(std::string("home"), back);
    return std::nullopt;
  };
  for (const Way& way : ways) {
    std::vector<std::size_t> open;  // the poses this way may still try
    for (std::size_t k = 0; k < X_places.size(); ++k)
      if (!way.front || X_places[k].linear().col(2).z() > -std::cos(M_PI / 8)) open.push_back(k);
    while (!open.empty() && !in) {
      std::vector<Eigen::Isometry3d> starts;
      for (std::size_t k : open) starts.push_back(from(X_places[k], way.front));
      std::size_t reached = 0;
      carry = planCarryTo(q_now, starts, way.where, held, 101, &reached);
      if (!carry.ok()) {
        failed(carry.failure, way.name + describe("carry", carry));
        break;
      }
      chosen = open[reached];
      const auto stopped = setDown(chosen);
      in = !stopped;
      if (stopped) {
        failed(stopped->second.failure, way.name + describe(stopped->first, stopped->second));
        open.erase(open.begin() + static_cast<std::ptrdiff_t>(reached));
      }
    }
    if (in) break;
  }
  if (!in) return failWith(first_failure, failures);
  arm(TaskStep::Step::kCarry, carry);
  arm(TaskStep::Step::kLower, lower);
  plan.steps.push_back(gripperStep(TaskStep::Step::kRelease, params_.release_width_m));
  if (params_.release_dwell_s > 0) plan.steps.push_back(waitStep(lower.path.back()));
  arm(TaskStep::Step::kRetreat, retreat);
  arm(TaskStep::Step::kHome, back);
  plan.grasp = chosen;
  plan.collision_checks = world_.checks() - first_check;
  plan.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return plan;
}

}  // namespace scooter::motion
