#pragma once
// One attempt's bookkeeping, shared by the pick (pick_workflow.cpp) and the place and the
// "home" key (place_and_home.cpp): its record, the monitor, the stage clocks, the laser dialogue
// and execution, and the pick's stages. Private to src/workflow.

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scooter/interface/monitor.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::workflow {

/// Why the filter turned the grasps down, most frequent first: "of 7: 4 no IK; 3 collision at
/// the grasp: forearm_link / octree".
std::string rejectionSummary(const std::vector<motion::RejectedGrasp>& rejected);

/// One attempt's bookkeeping: its record, the monitor, the stage clocks, and the laser dialogue
/// and execution both halves of a task share.
class PickWorkflow::Attempt {
 public:
  struct Clock {
    ComputeTimer compute;
    double robot_start;
  };
  explicit Attempt(PickWorkflow& flow)
      : flow_(flow),
        robot_(flow.robot_),
        self_(flow.kinematics_, {}, flow.params_.motion.collision) {}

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
    const auto on_robot = self_.onRobotAt(robot_.jointState().q_rad);
    perception::LaserDetection aiming;
    for (int look = 1;; ++look) {
      Clock c = start();
      const std::vector<wire::SensorFrame> aim_frames = robot_.captureSensors();
      finish(Stage::kAcquire, c, !aim_frames.empty(), "aiming");
      c = start();
      aiming = flow_.perception_.laser().compute(aim_frames, on_robot);
      finish(Stage::kDetectLaser, c, aiming.detected(),
             aiming.detected() ? "aiming" : "aiming: " + aiming.reason);
      // (With a laser oracle the point of interest is the oracle's: no look asks for another.)
      if (aiming.detected() || flow_.oracles_.laser || look >= flow_.params_.aim_looks) break;
      show(wire::kMonitorAimAgain);
      if (!userPresses())
        return fail(Failure::kDetectLaser,
                    "the user gave up aiming (no spot seen in " + std::to_string(look) +
                        (look == 1 ? " look: " : " looks: ") + aiming.reason + ")"),
               std::nullopt;
    }
    show(aiming.detected() ? "light the second beam to confirm and press"
                           : "no spot seen: confirm or aim again");
    if (!userPresses())
      return fail(Failure::kDetectLaser, "the user did not confirm"), std::nullopt;
    Clock c = start();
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
    const auto& oracle = flow_.oracles_.laser;
    if (oracle) rec.laser_V = oracle();
    if (!finish(Stage::kDetectLaser, c, rec.laser_V.has_value(),
                oracle             ? "confirming: oracle"
                : laser.detected() ? "confirming"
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
      rec.steps_run.push_back(step.step);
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
    /// The removed plane it stands on (the segment stops that plane's surface above it), if any.
    std::optional<perception::Plane> support;
  };
  /// The surfaces at the laser point: the segmenter's plane removal over the capture (the
  /// robot's points left out, as for a segment; its second pass drawing below the point), for
  /// the collision world to hold as planes (CollisionScene::supports) rather than as the
  /// octree's 1 cm cubes of them. The place's (the pick's come with its segment).
  std::vector<perception::Plane> surfaces(const Capture& capture) {
    std::vector<perception::Plane> planes;
    flow_.perception_.segmenter().removePlanes(
        capture.cloud, &planes, self_.robotPoints(capture.cloud, capture.joints.q_rad),
        &*rec.laser_V, &rec.slices);
    rec.planes = planes;
    return planes;
  }
  /// The segment at the laser point; nothing (the attempt failed) when it is empty.
  std::optional<Target> segment(const Capture& capture) {
    const Clock c = start();
    Target target;
    // The robot's own points (its arm as the capture saw it, the scooter) are no plane and no
    // object: the self filter the planner applies, applied first.
    target.segment = flow_.perception_.segmenter().compute(
        capture.cloud, *rec.laser_V, self_.robotPoints(capture.cloud, capture.joints.q_rad));
    if (flow_.oracles_.segment) target.segment.indices = oracleSegment(capture, target.segment);
    target.cloud = perception::select(capture.cloud, target.segment.indices);
    rec.segment_points = target.cloud.size();
    rec.planes = target.segment.planes;
    rec.slices = target.segment.slices;
    if (flow_.params_.keep_artifacts)
      rec.segment_cloud = std::make_shared<const perception::PointCloud>(target.cloud);
    const bool found = finish(Stage::kSegment, c, !target.cloud.empty());
    // After the stage's clock: the watcher's time is not the stack's.
    if (flow_.oracles_.watch_segment)
      flow_.oracles_.watch_segment(capture.cloud, target.segment.indices);
    if (!found)
      return fail(Failure::kDetectGrasp, "the segment at the laser point is empty"), std::nullopt;
    target.box = motion::OrientedBox::aroundSegment(target.cloud);
    const Eigen::Vector3d bottom =
        target.box.X_VB.translation() - Eigen::Vector3d(0, 0, target.box.half_extents.z());
    target.support =
        perception::supportBelow(target.segment.planes, bottom, flow_.params_.support_gap_m);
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
      grasps = target.support
                   ? flow_.detector_->detectOn(capture.cloud, target.cloud, *target.support)
                   : flow_.detector_->detect(capture.cloud, target.cloud);
    } catch (const std::exception& e) {
      error = e.what();
    }
    rec.grasps = grasps.size();
    for (const auto& g : grasps) rec.candidate_scores.push_back(static_cast<float>(g.score));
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
    rec.filtered_out = filtered_out;
    const std::string why = reachable.empty() ? rejectionSummary(filtered_out) : "";
    if (!finish(Stage::kFilterGrasps, c, !reachable.empty(), why))
      return fail(Failure::kIkOrPlanning,
                  "no grasp with a collision-free IK solution (" + why + ")"),
             std::nullopt;
    return reachable;
  }

  /// What the stack keeps of the object it now holds, taken with `grasp`.
  Held heldObject(const grasping::Grasp& grasp, const Target& target) const {
    const Eigen::Isometry3d X_VTcp_grasp = motion::tcpPose(grasp);
    Held h;
    h.X_VTcp_grasp = X_VTcp_grasp;
    h.X_tcp_box = X_VTcp_grasp.inverse() * target.box.X_VB;
    h.half_extents = target.box.half_extents;
    // The surface it stood on: the removed plane under the object's box (the segment stops
    // above that plane's surface), else the box's bottom.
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
  /// The segment oracle's points of the target, off the planes the segmenter removed: the oracle
  /// decides which points are the target's, the plane removal stays the stack's (what comes
  /// after takes a segment that stops a plane's inlier distance above its support).
  std::vector<int> oracleSegment(const Capture& capture, const perception::Segment& own) const {
    const double band = flow_.perception_.segmenter().params().plane_distance_m;
    std::vector<int> out;
    for (int i : flow_.oracles_.segment(capture.cloud)) {
      const Eigen::Vector3d p = capture.cloud.points_V[static_cast<std::size_t>(i)].cast<double>();
      bool on_plane = false;
      for (const auto& plane : own.planes)
        on_plane = on_plane || std::abs(plane.normal.dot(p) + plane.d) <= band;
      if (!on_plane) out.push_back(i);
    }
    return out;
  }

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
  // The robot's body alone (no cloud): the self filter of the laser and the segmenter.
  const motion::CollisionWorld self_;
  perception::PointCloud cloud_;  // what the monitor draws, once captured
};

}  // namespace scooter::workflow
