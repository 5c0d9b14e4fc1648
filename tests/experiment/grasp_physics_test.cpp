// The grasps' physics check: the best grasp ours finds on each of the 30 objects (alone on the
// isolation table, perceived by the stack), executed by joint commands in the twin: teleport the
// hand to a pre-grasp 10 cm back along the approach, approach and lift 20 cm along straight tcp
// lines (test IK on the URDF, no planner), close at 100 N, hold 1 s. Label: physics.

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../common/test_ik.hpp"
#include "scooter/experiment/perceive.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/grasp_selection.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

/// Whether the arm or gripper at q penetrates anything but `allowed` (a body) by over 3 mm.
bool armCollides(twin::World& world, const wire::ArmVector& q, int allowed = -1) {
  world.setArmConfiguration(q);
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int first_arm_body = mj_name2id(m, mjOBJ_BODY, "shoulder_link");
  for (int c = 0; c < d->ncon; ++c) {
    const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
    const bool arm = (b1 >= first_arm_body && b1 <= first_arm_body + 8) ||
                     (b2 >= first_arm_body && b2 <= first_arm_body + 8);
    if (arm && d->contact[c].dist < -0.003 && b1 != allowed && b2 != allowed) return true;
  }
  return false;
}

/// A collision-free IK solution near one of several seeds (elbow-up and elbow-down, wrist flips).
std::optional<wire::ArmVector> ik(const motion::Kinematics& k, const Eigen::Isometry3d& target,
                                  const wire::ArmVector& near, twin::World& world,
                                  int allowed = -1) {
  std::vector<wire::ArmVector> seeds = {near};
  for (double pan : {0.0, 0.5, -0.5})
    for (double wrist : {-1.5708, 1.5708}) {
      seeds.push_back((wire::ArmVector() << pan, -1.3, 1.9, -2.17, wrist, 0).finished());
      seeds.push_back((wire::ArmVector() << pan, -0.9, 1.2, -1.0, wrist, 0).finished());
    }
  for (const auto& seed : seeds) {
    const wire::ArmVector q = testing_ik::solveIk(k, target, seed);
    if (testing_ik::reaches(k, q, target) && !armCollides(world, q, allowed)) return q;
  }
  return std::nullopt;
}

TEST(GraspPhysics, TheBestGraspHoldsMostObjectsThroughALift) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const grasping::OurGraspDetector detector;
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  int held = 0;
  std::string report;
  for (const auto& object : catalogue.objects()) {
    PerceiveTrial trial;
    trial.target = object.name;
    trial.seed = 77;
    trial.score = false;
    const PerceiveReport r = session.run(trial);
    const auto grasps = detector.detect(r.perception.cloud, r.perception.segment_cloud);
    std::string outcome = "no grasp";
    // The best-scored grasp the arm can reach by the test IK (not motion::filterGrasps).
    for (size_t i = 0; i < std::min<size_t>(grasps.size(), 10) && outcome != "held"; ++i) {
      const Eigen::Isometry3d grasp = motion::tcpPose(grasps[i]);
      Eigen::Isometry3d pre = grasp, lift = grasp;
      pre.translation() -= 0.10 * grasps[i].approach();
      lift.translation().z() += 0.20;
      twin::World& world = session.world();
      const int target_body = world.scene().object(object.name).body;
      const auto q_pre = ik(kinematics, pre, twin::homeConfiguration(), world);
      if (!q_pre) {
        outcome = "no IK";
        continue;
      }
      // Approach and lift as straight tcp lines (a joint-space line would swing the fingers
      // through the object on the way in).
      const auto q_grasp = ik(kinematics, grasp, *q_pre, world, target_body);
      const auto in =
          q_grasp ? testing_ik::cartesianLine(kinematics, *q_pre, grasp, 3.0) : std::nullopt;
      if (!in || armCollides(world, in->points.back().q_rad, target_body)) {
        outcome = "no IK";
        continue;
      }
      const Eigen::Isometry3d X_start = world.objectPose(object.name);
      world.setGripperWidth(0.085);
      world.setArmConfiguration(*q_pre);
      const auto approach = world.executeTrajectory(*in);
      if (approach.status == wire::MotionStatus::kDiverged) {
        outcome = "diverged";
        break;
      }
      // Why a grasp fails, in the order it would: pushed or tipped on the way in, closed on
      // nothing, dropped in the lift.
      const Eigen::Isometry3d X_in = world.objectPose(object.name);
      const double pushed = (X_in.translation() - X_start.translation()).norm();
      const double tipped =
          std::acos(std::clamp(X_in.linear().col(2).dot(X_start.linear().col(2)), -1.0, 1.0));
      world.runGripper({0.0, 0.05, 100});
      const double closed_width = world.gripperWidth();
      const double held_at =
          (world.objectPose(object.name).translation() - world.X_WTcp().translation()).norm();
      const auto up = testing_ik::cartesianLine(kinematics, world.armPositions(), lift, 2.0);
      if (up) world.executeTrajectory(*up);
      world.stepFor(1.0);
      const Eigen::Vector3d end = world.objectPose(object.name).translation();
      // Held: lifted with the hand, and still where the fingers closed on it (within 2 cm).
      const double to_hand = (end - world.X_WTcp().translation()).norm();
      char why[96];
      std::snprintf(why, sizeof why, "(grasp %zu, score %.2f, width %.0f mm)", i, grasps[i].score,
                    1e3 * grasps[i].width_m);
      if (end.z() - X_start.translation().z() > 0.15 && std::abs(to_hand - held_at) < 0.02)
        outcome = "held";
      else if (pushed > 0.02 || tipped > 0.35)
        outcome = std::string("pushed on the way in ") + why;
      else if (closed_width < 0.002)
        outcome = std::string("closed on nothing ") + why;
      else if (!up)
        outcome = "no IK for the lift";
      else
        outcome = std::string("dropped in the lift ") + why;
      break;  // the reachable best grasp was tried
    }
    held += outcome == "held";
    report += "\n  " + object.name + ": " + outcome;
  }
  std::printf("held %d of 30:%s\n", held, report.c_str());
  // The floor: >= 24 of 30 held.
  EXPECT_GE(held, 24) << report;
}

}  // namespace
}  // namespace scooter::experiment
