// The motion stack on what the robot perceived (issue 5), then executed in the twin's physics as
// a first look at issue 6: each of the 30 objects alone on the isolation table; the grasps
// detected, filtered (collision-free IK), ranked by C, the pick-and-drop planned and run by the
// arm's actuators and the force-limited gripper. The twin's ground truth only judges the end:
// is the object in the handlebar basket. Label: physics.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "scooter/experiment/perceive.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/planner.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

TEST(TaskPlan, PickAndDropPlansAndRunsOnTheIsolationTable) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const grasping::OurGraspDetector detector;
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  const motion::Ur5Ik ik(kinematics);
  const motion::SelectionParams selection;
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  int planned = 0, in_basket = 0;
  std::vector<double> compute_ms;
  std::string report;
  for (const auto& object : catalogue.objects()) {
    PerceiveTrial trial;
    trial.target = object.name;
    trial.seed = 77;
    trial.score = false;
    const PerceiveReport r = session.run(trial);
    twin::World& world = session.world();
    const wire::ArmVector q_now = world.jointState().q_rad;
    const auto grasps = detector.detect(r.perception.cloud, r.perception.segment_cloud);

    // The stack's motion stage: collision world, filter, rank, plan.
    const auto started = std::chrono::steady_clock::now();
    motion::CollisionWorld collision(kinematics);
    const motion::OrientedBox target = motion::OrientedBox::aroundSegment(r.perception.segment_cloud);
    collision.setTarget(target);
    collision.setCloud(r.perception.cloud, q_now);
    std::vector<motion::RejectedGrasp> rejected;
    auto reachable = motion::filterGrasps(grasps, ik, collision, q_now, selection, &rejected);
    motion::rankGrasps(&reachable, q_now, r.perception.segment_cloud, r.laser_V.value_or(Eigen::Vector3d::Zero()),
                       selection);
    motion::PlannerParams params;
    params.seed = 77;
    const motion::MotionPlanner planner(ik, collision, params);
    const motion::TaskPlan plan = planner.planPickAndDrop(reachable, q_now, target);
    compute_ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    char line[256];
    if (!plan.ok()) {
      std::snprintf(line, sizeof line, "\n  %s: no plan (%zu grasps, %zu reachable; %s)", object.name.c_str(),
                    grasps.size(), reachable.size(), plan.detail.c_str());
      report += line;
      if (!rejected.empty()) report += "; the filter's last: " + rejected.back().reason;
      continue;
    }
    ++planned;
    // Execute in physics.
    std::string outcome = "in the basket";
    for (const auto& step : plan.steps) {
      if (step.kind == motion::TaskStep::Kind::kArm) {
        const auto m = world.executeTrajectory(step.trajectory);
        if (m.status == wire::MotionStatus::kDiverged) { outcome = "diverged in " + step.name; break; }
        if (m.status != wire::MotionStatus::kSucceeded && step.name != "approach") {
          outcome = step.name + ": " + m.reason;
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
    std::snprintf(line, sizeof line, "\n  %s: grasp %zu of %zu reachable, %zu checks, %.0f ms; %s", object.name.c_str(),
                  plan.grasp, reachable.size(), plan.collision_checks, compute_ms.back(), outcome.c_str());
    report += line;
    world.setArmConfiguration(twin::homeConfiguration());
  }
  std::sort(compute_ms.begin(), compute_ms.end());
  std::printf("planned %d of 30, in the basket %d; filter + select + plan median %.0f ms:%s\n", planned,
              in_basket, compute_ms[compute_ms.size() / 2], report.c_str());
  // Measured by this build: 26 planned, 17 in the basket (the note of issue 5 says why the
  // others fail). Floors against regressions; issue 6 owns the execution's success rate.
  EXPECT_GE(planned, 24) << report;
  EXPECT_GE(in_basket, 14) << report;
}

}  // namespace
}  // namespace scooter::experiment
