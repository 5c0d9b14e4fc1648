// The motion stack on what the robot perceived, then executed in the twin's physics: each of the 30
// objects alone on the isolation table; the grasps detected, filtered (collision-free IK), ranked
// by C, the pick-and-drop planned and run by the arm's actuators and the force-limited gripper. The
// twin's ground truth only judges the end: is the object in the handlebar basket. Label: physics.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <set>

#include "scooter/experiment/perceive.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/planner.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

// The stack's motion stage for one object alone on the isolation table, perceived with seed 77:
// grasps detected, filtered (collision-free IK), ranked, and a pick planned (dropped in the
// basket, or held when `hold`).
struct PlannedPick {
  std::vector<grasping::Grasp> grasps;
  std::vector<motion::ReachableGrasp> reachable;
  std::vector<motion::RejectedGrasp> rejected;
  motion::TaskPlan plan;
  double compute_ms = 0;  // filter + rank + plan
};

PlannedPick planPick(PerceiveSession& session, const std::string& object, bool hold,
                     motion::PlannerParams params = {}, bool lying = false) {
  static const grasping::OurGraspDetector detector;
  static const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  static const motion::Ur5Ik ik(kinematics);
  const motion::SelectionParams selection;
  PerceiveTrial trial;
  trial.target = object;
  trial.seed = 77;
  trial.score = false;
  trial.lying = lying;
  const PerceiveReport r = session.run(trial);
  const wire::ArmVector q_now = session.world().jointState().q_rad;
  PlannedPick out;
  out.grasps = detector.detect(r.perception.cloud, r.perception.segment_cloud);
  const auto started = std::chrono::steady_clock::now();
  const motion::OrientedBox target = motion::OrientedBox::aroundSegment(r.perception.segment_cloud);
  const motion::CollisionWorld collision(kinematics, {&r.perception.cloud, q_now, target});
  out.reachable = motion::filterGrasps(out.grasps, ik, collision, q_now, selection, &out.rejected);
  motion::rankGrasps(&out.reachable, q_now, r.perception.segment_cloud,
                     r.laser_V.value_or(Eigen::Vector3d::Zero()), selection);
  params.seed = 77;
  const motion::MotionPlanner planner(ik, collision, params);
  out.plan = hold ? planner.planPickAndHold(out.reachable, q_now, target)
                  : planner.planPickAndDrop(out.reachable, q_now, target);
  out.compute_ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return out;
}

TEST(TaskPlan, PickAndDropPlansAndRunsOnTheIsolationTable) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  int planned = 0, in_basket = 0;
  std::vector<double> compute_ms;
  std::string report;
  for (const auto& object : catalogue.objects()) {
    const PlannedPick pick = planPick(session, object.name, false);
    const motion::TaskPlan& plan = pick.plan;
    const auto& reachable = pick.reachable;
    twin::World& world = session.world();
    compute_ms.push_back(pick.compute_ms);
    char line[256];
    if (!plan.ok()) {
      std::snprintf(line, sizeof line, "\n  %s: no plan (%zu grasps, %zu reachable; %s)",
                    object.name.c_str(), pick.grasps.size(), reachable.size(), plan.detail.c_str());
      report += line;
      if (!pick.rejected.empty()) report += "; the filter's last: " + pick.rejected.back().reason;
      continue;
    }
    ++planned;
    // Execute in physics.
    std::string outcome = "in the basket";
    for (const auto& step : plan.steps) {
      if (step.kind == motion::TaskStep::Kind::kArm) {
        const auto m = world.executeTrajectory(step.trajectory);
        if (m.status == wire::MotionStatus::kDiverged) {
          outcome = std::string("diverged in ") + motion::name(step.step);
          break;
        }
        if (m.status != wire::MotionStatus::kSucceeded &&
            step.step != motion::TaskStep::Step::kApproach) {
          outcome = std::string(motion::name(step.step)) + ": " + m.reason;
          break;
        }
      } else {
        world.runGripper(step.gripper);
      }
    }
    world.stepFor(1.0);
    const bool basket = world.inBasket(object.name);
    if (outcome == "in the basket" && !basket) outcome = "not in the basket";
    in_basket += basket;
    std::snprintf(line, sizeof line, "\n  %s: grasp %zu of %zu reachable, %zu checks, %.0f ms; %s",
                  object.name.c_str(), plan.grasp, reachable.size(), plan.collision_checks,
                  compute_ms.back(), outcome.c_str());
    report += line;
    world.setArmConfiguration(twin::homeConfiguration());
  }
  std::sort(compute_ms.begin(), compute_ms.end());
  std::printf("planned %d of 30, in the basket %d; filter + select + plan median %.0f ms:%s\n",
              planned, in_basket, compute_ms[compute_ms.size() / 2], report.c_str());
  // Measured by this build: 26 planned, 17 in the basket. Floors against regressions; the
  // protocols measure the execution's success rate.
  EXPECT_GE(planned, 24) << report;
  EXPECT_GE(in_basket, 14) << report;
}

// Pick and hold (8.3's pick) of eight objects of different shapes: the plan run in the twin's
// physics, and where along it the object leaves the hand, measured with the twin's ground truth
// (the object's pose in the tcp frame after each step once closed; printed per object).
TEST(TaskPlan, PickAndHoldWhereTheObjectIsLost) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::set<std::string> chosen = {"soda_can",    "mug",         "tea_box", "apple",
                                        "tennis_ball", "cracker_box", "banana",  "marker"};
  int planned = 0, held = 0;  // held: within 3 cm of where it was grasped, 3 s after the stow
  for (const auto& object : catalogue.objects()) {
    if (!chosen.count(object.name)) continue;
    const motion::PlannerParams params;
    const PlannedPick pick = planPick(session, object.name, true, params);
    const motion::TaskPlan& plan = pick.plan;
    if (!plan.ok()) continue;
    twin::World& world = session.world();
    {  // the chosen grasp in the object's frame (ground truth)
      const Eigen::Isometry3d X_OV =
          (world.X_WV().inverse() * world.objectPose(object.name)).inverse();
      const grasping::Grasp& g = pick.reachable[plan.grasp].grasp;
      const Eigen::Vector3d p = X_OV * g.position(), a = X_OV.linear() * g.approach();
      std::printf(
          "  %s: grasp at (%.3f %.3f %.3f) approach (%.2f %.2f %.2f) width %.3f in the object "
          "frame\n",
          object.name.c_str(), p.x(), p.y(), p.z(), a.x(), a.y(), a.z(), g.width_m);
    }
    std::string line = "\n  " + object.name + ":";
    bool closed = false;
    Eigen::Isometry3d rel0 = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d X_WO_last = world.objectPose(object.name);
    for (const auto& step : plan.steps) {
      if (!closed) {  // pushed before the hand closed on it
        const Eigen::Isometry3d X_WO = world.objectPose(object.name);
        const double pushed = (X_WO.translation() - X_WO_last.translation()).norm();
        if (pushed > 0.005) {
          char b[96];
          std::snprintf(b, sizeof b, " pushed %.3f m before %s;", pushed, motion::name(step.step));
          line += b;
        }
        X_WO_last = X_WO;
      }
      if (step.kind == motion::TaskStep::Kind::kArm) {
        std::set<std::string> touched;
        world.setObserver(
            [&] {
              for (const auto& g : world.objectContacts(object.name)) touched.insert(g);
            },
            0.01);
        const auto m = world.executeTrajectory(step.trajectory);
        world.setObserver(nullptr, 0.01);
        if (m.status != wire::MotionStatus::kSucceeded &&
            step.step != motion::TaskStep::Step::kApproach)
          line += " " + std::string(motion::name(step.step)) + " stopped;";
        if (closed) {  // how far the hand tilts from its grasp orientation along the step
          const Eigen::Matrix3d R0 =
              kinematics.linkPose("tcp", step.trajectory.points.front().q_rad).linear();
          double tilt = 0;
          for (const auto& pt : step.trajectory.points) {
            const Eigen::Matrix3d R = kinematics.linkPose("tcp", pt.q_rad).linear();
            const Eigen::Vector3d g0 = R0.transpose() * Eigen::Vector3d::UnitZ(),
                                  g = R.transpose() * Eigen::Vector3d::UnitZ();
            tilt = std::max(tilt, std::acos(std::clamp(g0.dot(g), -1.0, 1.0)) * 180 / M_PI);
          }
          char t[64];
          std::snprintf(t, sizeof t, " %s tilts up to %.0f deg (%zu points);",
                        motion::name(step.step), tilt, step.trajectory.points.size());
          line += t;
        }
        if (!touched.empty()) {
          line += " " + std::string(motion::name(step.step)) + " touched";
          for (const auto& g : touched) line += " " + g;
          line += ";";
        }
      } else {
        world.runGripper(step.gripper);
        closed = step.step == motion::TaskStep::Step::kClose;
        rel0 = world.X_WTcp().inverse() * world.objectPose(object.name);
      }
      if (closed && step.kind == motion::TaskStep::Kind::kArm) {
        const Eigen::Isometry3d rel = world.X_WTcp().inverse() * world.objectPose(object.name);
        char b[128];
        std::snprintf(
            b, sizeof b, " %s moved %.3f m turned %.0f deg, width %.3f;", motion::name(step.step),
            (rel.translation() - rel0.translation()).norm(),
            Eigen::AngleAxisd(rel0.linear().transpose() * rel.linear()).angle() * 180 / M_PI,
            world.jointState().gripper_width_m);
        line += b;
      }
    }
    world.stepFor(3.0);
    const Eigen::Isometry3d rel = world.X_WTcp().inverse() * world.objectPose(object.name);
    char b[96];
    std::snprintf(b, sizeof b, " after 3 s %.3f m",
                  (rel.translation() - rel0.translation()).norm());
    ++planned;
    held += (rel.translation() - rel0.translation()).norm() < 0.03;
    std::printf("%s%s\n", line.c_str(), b);
    std::fflush(stdout);
    world.setGripperWidth(0.085);
    world.stepFor(0.5);
    world.setArmConfiguration(twin::homeConfiguration());
  }
  std::printf("planned %d of %zu, held after the stow %d\n", planned, chosen.size(), held);
  // Measured (deterministic, perception seed 77): 5 of the 8 planned, 2 held after the stow (the
  // lines above say where each of the others left the hand: the grip loses them). The bounds are
  // the measurement: a change that loses one fails here; one meant to move it updates them.
  EXPECT_GE(planned, 5);
  EXPECT_GE(held, 2);
}

}  // namespace
}  // namespace scooter::experiment
