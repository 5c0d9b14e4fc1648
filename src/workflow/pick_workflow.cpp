#include "scooter/workflow/pick_workflow.hpp"

#include "scooter/interface/monitor.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/workflow/params.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <utility>

#include "attempt.hpp"

namespace scooter::workflow {

/// Why the filter turned the grasps down, most frequent first: "of 7: 4 no IK; 3 collision at
/// the grasp: forearm_link / octree".
std::string rejectionSummary(const std::vector<motion::RejectedGrasp>& rejected) {
  std::map<std::string, int> count;
  for (const auto& r : rejected) ++count[r.reason];
  std::vector<std::pair<int, std::string>> sorted;
  for (const auto& [reason, n] : count) sorted.emplace_back(-n, reason);
  std::sort(sorted.begin(), sorted.end());
  std::string out = "of " + std::to_string(rejected.size()) + ":";
  for (std::size_t i = 0; i < sorted.size() && i < 3; ++i)
    out += (i ? "; " : " ") + std::to_string(-sorted[i].first) + " " + sorted[i].second;
  if (sorted.size() > 3) out += "; ...";
  return out;
}

const StageRecord* AttemptRecord::find(Stage s) const {
  for (const auto& r : stages)
    if (r.stage == s) return &r;
  return nullptr;
}

PickWorkflow::PickWorkflow(wire::Robot& robot, const motion::Kinematics& kinematics,
                           WorkflowParams params,
                           std::shared_ptr<const grasping::GraspDetector> detector)
    : robot_(robot),
      kinematics_(kinematics),
      params_(std::move(params)),
      detector_(detector ? std::move(detector)
                         : std::make_shared<grasping::OurGraspDetector>(params_.detector)),
      perception_(params_.perception),
      ik_(std::make_unique<motion::Ur5Ik>(kinematics)) {
  validate(params_);
}

PickWorkflow::~PickWorkflow() = default;

AttemptRecord PickWorkflow::pickAndDrop(std::uint64_t seed, Selection selection) {
  return pick(seed, selection, false);
}

AttemptRecord PickWorkflow::pickAndHold(std::uint64_t seed, Selection selection) {
  return pick(seed, selection, true);
}

AttemptRecord PickWorkflow::detect() {
  Attempt a(*this);
  const std::optional<Attempt::Capture> capture = a.laserDialogue("the object");
  if (!capture) return a.rec;
  a.show("detecting grasps");
  const std::optional<Attempt::Target> target = a.segment(*capture);
  if (!target) return a.rec;
  a.rec.segment_cloud = std::make_shared<const perception::PointCloud>(target->cloud);
  const std::optional<std::vector<grasping::Grasp>> grasps = a.detectGrasps(*capture, *target);
  if (!grasps) return a.rec;
  a.rec.candidates = *grasps;
  a.show("done");
  return a.rec;
}

AttemptRecord PickWorkflow::pick(std::uint64_t seed, Selection selection, bool hold) {
  held_.reset();
  Attempt a(*this);
  // 1. The laser dialogue: aim, capture, confirm, capture; the point of interest.
  const std::optional<Attempt::Capture> capture = a.laserDialogue("the object");
  if (!capture) return a.rec;
  a.show("detecting grasps");
  // 2. The segment at the laser point; 3. grasps on it.
  const std::optional<Attempt::Target> target = a.segment(*capture);
  if (!target) return a.rec;
  const std::optional<std::vector<grasping::Grasp>> grasps = a.detectGrasps(*capture, *target);
  if (!grasps) return a.rec;
  // 4. The grasps with a collision-free IK solution, in the collision world of what was seen
  // (its making is the filter stage's too).
  const Attempt::Clock filter_clock = a.start();
  motion::CollisionScene seen;
  seen.cloud = &capture->cloud;
  seen.q_seen = capture->joints.q_rad;
  seen.target = target->box;
  seen.supports = target->segment.planes;
  const motion::CollisionWorld world(kinematics_, seen, params_.motion.collision);
  std::optional<std::vector<motion::ReachableGrasp>> reachable =
      a.filterGrasps(*grasps, world, capture->joints, filter_clock);
  if (!reachable) return a.rec;
  // 5. Ranked and selected (automatically or by the user), the whole task planned.
  const Attempt::Clock c = a.start();
  motion::rankGrasps(&*reachable, capture->joints.q_rad, target->cloud, *a.rec.laser_V,
                     params_.motion.selection);
  if (oracles_.grasps) oracles_.grasps(&*reachable);
  motion::PlannerParams planner_params = params_.motion.planner;
  planner_params.seed = seed;
  const motion::MotionPlanner planner(*ik_, world, planner_params);
  const Attempt::Planner plan = [&](const std::vector<motion::ReachableGrasp>& candidates) {
    return hold ? planner.planPickAndHold(candidates, capture->joints.q_rad, target->box)
                : planner.planPickAndDrop(candidates, capture->joints.q_rad, target->box);
  };
  const std::optional<motion::TaskPlan> task = selection == Selection::kAutomatic
                                                   ? a.selectAutomatically(*reachable, plan, c)
                                                   : a.selectManually(*reachable, plan, c);
  if (!task) return a.rec;
  // 6. Executed, the projector lighting what the robot is about to grasp (the user sees it on
  // the object).
  a.project(&target->cloud, nullptr);
  std::string empty_after;
  const bool executed = a.execute(*task, hold, &empty_after);
  a.project(nullptr, nullptr);
  if (!executed) return a.rec;
  // 7. Holding: the hand's encoders still feel the object, and the stack keeps what the place
  // needs.
  if (hold) {
    if (empty_after.empty() && robot_.jointState().gripper_width_m < params_.empty_hand_width_m)
      empty_after = motion::name(task->steps.back().step);
    if (!empty_after.empty()) {
      a.rec.executed = false;
      a.rec.stages.back().ok = false;
      a.rec.stages.back().detail = "the hand is empty after the " + empty_after;
      return a.fail(Failure::kExecute, a.rec.stages.back().detail);
    }
    held_ = a.heldObject(*a.rec.selected, *target);
    a.show("holding: drive to the place and point at the spot");
    return a.rec;
  }
  a.show("done");
  return a.rec;
}

void PickWorkflow::release() {
  robot_.commandGripper(wire::GripperCommand{});
  held_.reset();
}

}  // namespace scooter::workflow
