#include "scooter/workflow/pick_workflow.hpp"

#include "scooter/interface/monitor.hpp"
#include "scooter/interface/projector.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <utility>

namespace scooter::workflow {

namespace {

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

}  // namespace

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
      ik_(std::make_unique<motion::Ur5Ik>(kinematics)) {}

PickWorkflow::~PickWorkflow() = default;

/// One attempt's bookkeeping: its record, the monitor, the stage clocks, and the laser dialogue
/// and execution both halves of a task share.
class PickWorkflow::Attempt {
 public:
  struct Clock {
    ComputeTimer compute;
    double robot_start;
  };
  explicit Attempt(PickWorkflow& flow) : flow_(flow), robot_(flow.robot_) {}

  AttemptRecord rec;
  wire::MonitorFrame monitor;

  Clock start() const { return Clock{ComputeTimer(), robot_.now_s()}; }
  bool finish(Stage stage, const Clock& c, bool ok, std::string detail = {}) {
    rec.stages.push_back(
        {stage, ok, c.compute.elapsed_s(), robot_.now_s() - c.robot_start, std::move(detail)});
    return ok;
  }
  void show(const std::string& status) {
    monitor.status = status;
    if (flow_.params_.draw_monitor)
      monitor.image = interface::drawMonitor(monitor, cloud_, interface::monitorViewpoint());
    robot_.showMonitor(monitor);
  }
  AttemptRecord fail(Failure f, const std::string& detail) {
    rec.failure = f;
    rec.detail = detail;
    monitor.clusters.clear();
    monitor.current = -1;
    show("failed: " + detail);
    return rec;
  }

  /// What the confirming capture saw.
  struct Capture {
    perception::PointCloud cloud;
    wire::JointState joints;
  };
  /// The user aims one beam at `what` and presses; the sensors look, one by one, and find the
  /// spot; the user lights the second beam to confirm and presses again; the sensors look again.
  /// Sets rec.laser_V, or fails the attempt (nothing returned, rec is final).
  std::optional<Capture> laserDialogue(const std::string& what) {
    show("point the laser at " + what + " and press");
    auto userPresses = [&] {
      const auto key = robot_.waitForKey();
      return key && key->key == wire::Key::kConfirm;
    };
    if (!userPresses()) return fail(Failure::kDetectLaser, "the user did not aim"), std::nullopt;
    // A bright area on the robot itself (its pale arm close to a sensor) is never the spot.
    const motion::CollisionWorld self(flow_.kinematics_, flow_.params_.motion.collision);
    const auto on_robot = self.onRobotAt(robot_.jointState().q_rad);
    Clock c = start();
    const std::vector<wire::SensorFrame> aim_frames = robot_.captureSensors();
    finish(Stage::kAcquire, c, !aim_frames.empty(), "aiming");
    c = start();
    const perception::LaserDetection aiming =
        flow_.perception_.laser().compute(aim_frames, on_robot);
    finish(Stage::kDetectLaser, c, aiming.detected(),
           aiming.detected() ? "aiming" : "aiming: " + aiming.reason);
    show(aiming.detected() ? "light the second beam to confirm and press"
                           : "no spot seen: confirm or aim again");
    if (!userPresses())
      return fail(Failure::kDetectLaser, "the user did not confirm"), std::nullopt;
    c = start();
    const std::vector<wire::SensorFrame> frames = robot_.captureSensors();
    Capture capture;
    capture.joints = robot_.jointState();
    finish(Stage::kAcquire, c, !frames.empty(), "confirming");

    c = start();
    capture.cloud = flow_.perception_.fusion().compute(frames);
    if (flow_.params_.draw_monitor) cloud_ = capture.cloud;
    const perception::LaserDetection laser = flow_.perception_.laser().compute(frames, on_robot);
    if (flow_.params_.keep_artifacts) rec.laser = laser;
    rec.cloud_points = capture.cloud.size();
    // The point of interest: the confirming capture's spot nearest the aiming one (or the aiming
    // spot itself when the pair was not seen again).
    std::optional<Eigen::Vector3d> previous;
    if (aiming.detected()) previous = aiming.pointOfInterest();
    if (laser.detected())
      rec.laser_V = laser.pointOfInterest(previous ? &*previous : nullptr);
    else
      rec.laser_V = previous;
    if (!finish(Stage::kDetectLaser, c, rec.laser_V.has_value(),
                laser.detected() ? "confirming"
                                 : (previous ? "confirming: pair not seen, aiming spot kept"
                                             : "confirming: " + laser.reason)))
      return fail(Failure::kDetectLaser, "no laser point found (aiming: " + aiming.reason +
                                             "; confirming: " + laser.reason + ")"),
             std::nullopt;
    monitor.laser_V = rec.laser_V;
    return capture;
  }

  /// The DSAR image on the projector: the segment, or a place spot, or dark (both null). Without
  /// a projector calibration the projector stays dark.
  void project(const perception::PointCloud* segment, const Eigen::Vector3d* spot) {
    const auto& projector = flow_.params_.projector;
    if (!projector) return;
    if (segment)
      robot_.showProjectorImage(interface::dsarImage(*projector, *segment));
    else if (spot)
      robot_.showProjectorImage(interface::dsarSpot(*projector, *spot));
    else
      robot_.showProjectorImage(wire::ProjectorImage());
  }

  /// Runs a plan's steps on the robot and records the execute stage; false (rec failed) if a step
  /// stopped short or the physics diverged.
  /// If holding, the hand's encoders are read after each arm step once the hand has closed, and
  /// the run stops at the first step after which the fingers are shut on nothing (empty_after).
  bool execute(const motion::TaskPlan& task, bool holding = false,
               std::string* empty_after = nullptr) {
    show("executing");
    const Clock c = start();
    std::string trouble;
    bool closed = false;
    for (const auto& step : task.steps) {
      if (holding && closed && step.kind == motion::TaskStep::Kind::kArm && empty_after &&
          !empty_after->empty())
        break;
      const wire::MotionResult m = step.kind == motion::TaskStep::Kind::kArm
                                       ? robot_.execute(step.trajectory)
                                       : robot_.commandGripper(step.gripper);
      if (step.kind == motion::TaskStep::Kind::kGripper)
        closed = step.step == motion::TaskStep::Step::kClose;
      if (holding && closed && step.kind == motion::TaskStep::Kind::kArm && empty_after &&
          empty_after->empty() &&
          robot_.jointState().gripper_width_m < flow_.params_.empty_hand_width_m)
        *empty_after = motion::name(step.step);
      if (m.status == wire::MotionStatus::kDiverged) {
        finish(Stage::kExecute, c, false, std::string(motion::name(step.step)) + ": " + m.reason);
        fail(Failure::kSimulation, std::string(motion::name(step.step)) + ": " + m.reason);
        return false;
      }
      // The approach and the lowering end in contact by design; any other arm step that stops
      // short is a failure.
      if (m.status != wire::MotionStatus::kSucceeded && step.kind == motion::TaskStep::Kind::kArm &&
          !motion::endsInContact(step.step)) {
        trouble = std::string(motion::name(step.step)) + ": " + m.reason;
        break;
      }
    }
    rec.executed = trouble.empty();
    finish(Stage::kExecute, c, rec.executed, trouble);
    if (!rec.executed) fail(Failure::kExecute, trouble);
    return rec.executed;
  }

  /// What the laser pointed at: the segment, its points and the box around them.
  struct Target {
    perception::Segment segment;
    perception::PointCloud cloud;
    motion::OrientedBox box;
  };
  /// The segment at the laser point; nothing (the attempt failed) when it is empty.
  std::optional<Target> segment(const Capture& capture) {
    const Clock c = start();
    Target target;
    target.segment = flow_.perception_.segmenter().compute(capture.cloud, *rec.laser_V);
    target.cloud = perception::select(capture.cloud, target.segment.indices);
    rec.segment_points = target.cloud.size();
    if (flow_.params_.keep_artifacts)
      rec.segment_cloud = std::make_shared<const perception::PointCloud>(target.cloud);
    if (!finish(Stage::kSegment, c, !target.cloud.empty()))
      return fail(Failure::kDetectGrasp, "the segment at the laser point is empty"), std::nullopt;
    target.box = motion::OrientedBox::aroundSegment(target.cloud);
    return target;
  }

  /// The detector's grasps on the target; nothing (the attempt failed) when there are none or
  /// the detector failed.
  std::optional<std::vector<grasping::Grasp>> detectGrasps(const Capture& capture,
                                                           const Target& target) {
    const Clock c = start();
    std::vector<grasping::Grasp> grasps;
    std::string error;
    try {
      grasps = flow_.detector_->detect(capture.cloud, target.cloud);
    } catch (const std::exception& e) {
      error = e.what();
    }
    rec.grasps = grasps.size();
    if (flow_.params_.keep_artifacts) rec.candidates = grasps;
    if (!finish(Stage::kDetectGrasps, c, !grasps.empty(), error))
      return fail(Failure::kDetectGrasp,
                  error.empty() ? "no grasp on the segment" : "grasp detector failed: " + error),
             std::nullopt;
    return grasps;
  }

  /// The grasps with a collision-free IK solution for the grasp and its pre-grasp; nothing (the
  /// attempt failed, the rejections counted by reason) when none is. `c`: the stage's clock.
  std::optional<std::vector<motion::ReachableGrasp>> filterGrasps(
      const std::vector<grasping::Grasp>& grasps, const motion::CollisionWorld& world,
      const wire::JointState& joints, const Clock& c) {
    std::vector<motion::RejectedGrasp> filtered_out;
    auto reachable = motion::filterGrasps(grasps, *flow_.ik_, world, joints.q_rad,
                                          flow_.params_.motion.selection, &filtered_out);
    rec.reachable = reachable.size();
    const std::string why = reachable.empty() ? rejectionSummary(filtered_out) : "";
    if (!finish(Stage::kFilterGrasps, c, !reachable.empty(), why))
      return fail(Failure::kIkOrPlanning,
                  "no grasp with a collision-free IK solution (" + why + ")"),
             std::nullopt;
    return reachable;
  }

  /// What the stack keeps of the object it now holds, taken with `grasp`.
  Held heldObject(const grasping::Grasp& grasp, const Target& target) const {
    const Eigen::Isometry3d X_V_tcp_grasp = motion::tcpPose(grasp);
    Held h;
    h.X_V_tcp_grasp = X_V_tcp_grasp;
    h.X_tcp_box = X_V_tcp_grasp.inverse() * target.box.X_VB;
    h.half_extents = target.box.half_extents;
    // The surface it stood on: the removed plane under the object's box (the segment stops a
    // plane's inlier distance above it), else the box's bottom.
    const Eigen::Vector3d bottom =
        target.box.X_VB.translation() - Eigen::Vector3d(0, 0, target.box.half_extents.z());
    const double plane_z =
        perception::supportHeightBelow(target.segment.planes, bottom, flow_.params_.support_gap_m);
    h.support_height_m = std::isfinite(plane_z) ? plane_z : bottom.z();
    h.opening_m = std::clamp(grasp.width_m / 2, 0.0, flow_.kinematics_.maxFingerOpening_m());
    return h;
  }

  /// Plans the whole task for grasps given best first.
  using Planner = std::function<motion::TaskPlan(const std::vector<motion::ReachableGrasp>&)>;

  /// Automatic selection: the ranked grasps planned best first. `c`: the selection's clock.
  std::optional<motion::TaskPlan> selectAutomatically(
      const std::vector<motion::ReachableGrasp>& ranked, const Planner& plan, const Clock& c) {
    finish(Stage::kSelectGrasp, c, true, "auto");
    show("planning");
    motion::TaskPlan task = planAndRecord(ranked, plan);
    if (!task.ok()) return fail(Failure::kIkOrPlanning, task.detail), std::nullopt;
    return task;
  }

  /// Manual selection: the clusters of the reachable grasps, best-ranked first, on the monitor;
  /// the user toggles and confirms one; the plan is for its grasps. When the chosen cluster has
  /// no plan, the monitor says so and the user chooses again among the rest.
  std::optional<motion::TaskPlan> selectManually(const std::vector<motion::ReachableGrasp>& ranked,
                                                 const Planner& plan, Clock c) {
    std::vector<Eigen::Vector3d> positions;
    for (const auto& r : ranked) positions.push_back(r.grasp.position());
    auto clusters = motion::clusterCompleteLinkage(
        positions, flow_.params_.motion.selection.cluster_distance_m);
    rec.clusters = clusters.size();
    std::string note;
    motion::TaskPlan task;
    for (int round = 0; round == 0 || !task.ok(); ++round) {
      if (clusters.empty())
        return fail(Failure::kIkOrPlanning, "no chosen grasp has a plan: " + task.detail),
               std::nullopt;
      if (round > 0) c = start();
      monitor.clusters.clear();
      for (const auto& members : clusters)
        monitor.clusters.push_back({motion::tcpPose(ranked[members.front()].grasp),
                                    ranked[members.front()].grasp.width_m,
                                    static_cast<int>(members.size())});
      const std::optional<std::size_t> choice = userChoice(clusters.size(), note, c);
      if (!choice)
        return fail(Failure::kCancelled, "the user did not confirm a grasp"), std::nullopt;
      std::vector<motion::ReachableGrasp> chosen;
      for (std::size_t i : clusters[*choice]) chosen.push_back(ranked[i]);
      show("planning the chosen grasp");
      task = planAndRecord(chosen, plan);
      clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(*choice));
      note = "no plan for that grasp, choose another: ";
    }
    return task;
  }

 private:
  /// The toggle over `clusters` on the monitor until the user confirms one (its index) or gives
  /// up (nothing); records the selection stage, whose compute time is the clustering's (the
  /// user's own time is not the stack's).
  std::optional<std::size_t> userChoice(std::size_t clusters, const std::string& note,
                                        const Clock& c) {
    motion::ClusterCursor cursor(clusters);
    const double compute_s = c.compute.elapsed_s();
    const int max_presses = rec.key_presses + 3 * static_cast<int>(clusters) + 10;
    while (!cursor.confirmed() && rec.key_presses < max_presses) {
      monitor.current = static_cast<int>(cursor.current());
      show(note + "grasp " + std::to_string(cursor.current() + 1) + " of " +
           std::to_string(cursor.size()) + ": next / previous, confirm");
      const auto key = robot_.waitForKey();
      ++rec.key_presses;
      if (!key || key->key == wire::Key::kCancel) break;
      if (key->key == wire::Key::kNext)
        cursor.next();
      else if (key->key == wire::Key::kPrevious)
        cursor.previous();
      else
        cursor.confirm();
    }
    rec.stages.push_back({Stage::kSelectGrasp, cursor.confirmed(), compute_s,
                          robot_.now_s() - c.robot_start,
                          "manual: " + std::to_string(clusters) + " clusters"});
    if (!cursor.confirmed()) return std::nullopt;
    return cursor.current();
  }

  /// Plans the task for `candidates`, records the plan stage, the rejections and the grasp chosen.
  motion::TaskPlan planAndRecord(const std::vector<motion::ReachableGrasp>& candidates,
                                 const Planner& plan) {
    const Clock p = start();
    motion::TaskPlan task = plan(candidates);
    rec.rejected.insert(rec.rejected.end(), task.rejected.begin(), task.rejected.end());
    finish(Stage::kPlan, p, task.ok(), task.detail);
    if (task.ok()) rec.selected = candidates[task.grasp].grasp;
    return task;
  }

  PickWorkflow& flow_;
  wire::Robot& robot_;
  perception::PointCloud cloud_;  // what the monitor draws, once captured
};

AttemptRecord PickWorkflow::pickAndDrop(std::uint64_t seed, Selection selection) {
  return pick(seed, selection, false);
}

AttemptRecord PickWorkflow::pickAndHold(std::uint64_t seed, Selection selection) {
  return pick(seed, selection, true);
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
  motion::CollisionWorld world(kinematics_, params_.motion.collision);
  world.setTarget(target->box);
  world.setCloud(capture->cloud, capture->joints.q_rad);
  std::optional<std::vector<motion::ReachableGrasp>> reachable =
      a.filterGrasps(*grasps, world, capture->joints, filter_clock);
  if (!reachable) return a.rec;
  // 5. Ranked and selected (automatically or by the user), the whole task planned.
  const Attempt::Clock c = a.start();
  motion::rankGrasps(&*reachable, capture->joints.q_rad, target->cloud, *a.rec.laser_V,
                     params_.motion.selection);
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
  motion::CollisionWorld world(kinematics_, params_.motion.collision);
  world.setCloud(perception_.fusion().compute(frames), joints.q_rad);
  motion::PlannerParams planner_params = params_.motion.planner;
  planner_params.seed = seed;
  const motion::MotionPlanner planner(*ik_, world, planner_params);
  const motion::PathResult path =
      planner.planJoint(joints.q_rad, params_.home, params_.motion.selection.max_width_m / 2, 1);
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
  motion::CollisionWorld world(kinematics_, params_.motion.collision);
  motion::OrientedBox box;
  box.X_VB = kinematics_.linkPose("tcp", q) * held_->X_tcp_box;
  box.half_extents = held_->half_extents;
  world.setTarget(box);
  world.setCloud(capture->cloud, q);
  world.attachTarget(q, true);
  // Place selection (DESIGN §3): the grasp's height above its old surface carried to the spot,
  // the grasp's orientation kept (then turned about the vertical if that has no plan), the
  // object let go a little above the surface.
  const Eigen::Isometry3d X_place = motion::placePose(
      held_->X_V_tcp_grasp, held_->support_height_m - params_.place_clearance_m, *rec.laser_V);
  a.finish(Stage::kSelectGrasp, c, true, "place");

  motion::PlannerParams planner_params = params_.motion.planner;
  planner_params.seed = seed;
  const motion::MotionPlanner planner(*ik_, world, planner_params);
  a.show("planning the place");
  c = a.start();
  motion::TaskPlan task;
  for (double yaw : {0.0, M_PI / 2, -M_PI / 2, M_PI}) {
    Eigen::Isometry3d X = X_place;
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * X_place.linear();
    if (!world.holding()) world.attachTarget(q, true);
    task = planner.planPlace(q, X, held_->opening_m, params_.home);
    if (task.ok()) break;
  }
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
