// The place (second half of pick-and-place) and the user's "home" key.
#include "scooter/workflow/pick_workflow.hpp"

#include <algorithm>
#include <cmath>

#include "attempt.hpp"

namespace scooter::workflow {

bool PickWorkflow::goHome(std::uint64_t seed, std::string* why) {
  auto failed = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const wire::JointState joints = robot_.jointState();
  if ((joints.q_rad - params_.home).cwiseAbs().maxCoeff() < 0.02)
    return true;  // home, as the controller holds it
  robot_.commandGripper(wire::GripperCommand{});
  held_.reset();
  const std::vector<wire::SensorFrame> frames = robot_.captureSensors();
  const perception::PointCloud cloud = perception_.fusion().compute(frames);
  const motion::CollisionWorld world(kinematics_, {&cloud, joints.q_rad}, params_.motion.collision);
  motion::PlannerParams planner_params = params_.motion.planner;
  planner_params.seed = seed;
  const motion::MotionPlanner planner(*ik_, world, planner_params);
  const motion::PathResult path = planner.planJoint(
      joints.q_rad, params_.home, motion::Hand{params_.motion.selection.max_width_m / 2}, 1);
  if (!path.ok())
    return failed("home: " + std::string(motion::toString(path.failure)) + " (" + path.detail +
                  ")");
  const wire::MotionResult m = robot_.execute(planner.timeParameterise(path.path));
  if (m.status != wire::MotionStatus::kSucceeded) return failed("home: " + m.reason);
  return true;
}

AttemptRecord PickWorkflow::place(std::uint64_t seed) {
  Attempt a(*this);
  AttemptRecord& rec = a.rec;
  if (!held_) throw std::logic_error("PickWorkflow::place: nothing is held (pickAndHold first)");
  std::optional<Attempt::Capture> capture = a.laserDialogue("the place spot");
  if (!capture) return rec;
  const wire::ArmVector& q = capture->joints.q_rad;

  // The held object where the hand is now (the vehicle has moved since the pick: the frame is
  // new, the hand's hold is not).
  Attempt::Clock c = a.start();
  motion::CollisionScene seen;
  seen.cloud = &capture->cloud;
  seen.q_seen = q;
  motion::OrientedBox box;
  box.X_VB = kinematics_.linkPose("tcp", q) * held_->X_tcp_box;
  box.half_extents = held_->half_extents;
  seen.target = box;
  seen.target_held = true;
  // The surface it goes on as a plane, as the pick's: the octree's cubes of it stand up to a
  // voxel above it, where the held object's bottom and a low hand's fingertips end.
  seen.supports = a.surfaces(*capture);
  const motion::CollisionWorld world(kinematics_, seen, params_.motion.collision);
  const motion::Hand held = world.holding(q, held_->opening_m, true);
  // Place selection (DESIGN §3, as a person places): the grasp's height above its old surface
  // carried to the spot, the hand upright as it took the object and turned about the vertical as
  // the arm needs, the object's centre (its box from the pick's segment, in the hand) over the
  // spot, let go a few mm above the surface.
  const std::vector<Eigen::Isometry3d> X_places =
      motion::placePoses(held_->X_VTcp_grasp, held_->support_height_m - params_.place_clearance_m,
                         *rec.laser_V, held_->X_tcp_box);
  a.finish(Stage::kSelectGrasp, c, true, "place");

  motion::PlannerParams planner_params = params_.motion.planner;
  planner_params.seed = seed;
  const motion::MotionPlanner planner(*ik_, world, planner_params);
  a.show("planning the place");
  c = a.start();
  const motion::TaskPlan task = planner.planPlace(q, X_places, held, params_.home);
  a.finish(Stage::kPlan, c, task.ok(), task.detail);
  if (!task.ok()) return a.fail(Failure::kIkOrPlanning, task.detail);
  a.project(nullptr, &*rec.laser_V);  // the spot it will put the object on
  const bool done = a.execute(task);
  a.project(nullptr, nullptr);
  held_.reset();  // let go, or lost track of: either way the next task starts empty-handed
  if (done) a.show("placed");
  return rec;
}

}  // namespace scooter::workflow
