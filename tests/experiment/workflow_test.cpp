// The closed loop, one isolation trial (the end-to-end check): six random objects on the
// 46 cm table; for each, nearest the robot first, the simulated user aims the laser and
// confirms, the stack's workflow runs on the wire (TwinRobot), and the twin's judge looks: is
// the target in the basket. Overview renders of the table after each attempt go to the test's
// temp dir. Label: physics.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

TEST(Workflow, OneIsolationTrialPicksSixObjectsIntoTheBasket) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::vector<std::string> names = {"soda_can", "mug",       "tea_box",
                                          "apple",    "toy_block", "tape_roll"};
  std::vector<twin::ObjectSpec> specs;
  for (const auto& n : names) specs.push_back(catalogue.get(n));
  const auto scene =
      twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml", specs);
  twin::World world(scene);
  twin::Renderer renderer(scene->model());
  std::mt19937_64 rng(5);
  const twin::Surface& table = nearestSurface(world);
  for (const auto& p : randomPlacements(*scene, table, names, 0.02, rng))
    world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
  ASSERT_TRUE(world.stepFor(1.0));

  twin::SensorRigOptions rig;
  rig.seed = 5;
  TwinRobot robot(world, renderer, rig);
  twin::ExpertUser user(world, 5);
  robot.setUser([&] { return user.press(); });
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  workflow::PickWorkflow flow(robot, kinematics);

  const std::vector<std::string> order = twin::ExpertUser::order(world, names);
  int picked = 0;
  std::string report;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::string& target = order[i];
    user.pointAt(target);
    const workflow::AttemptRecord rec = flow.pickAndDrop(100 + i);
    world.laser().setBeams(0);
    world.stepFor(1.0);
    const bool basket = world.inBasket(target);
    picked += basket;
    char line[320];
    std::snprintf(
        line, sizeof line, "\n  %s: %s%s%s; %zu grasps, %zu reachable; stages:", target.c_str(),
        basket ? "in the basket" : "not retrieved",
        rec.failure == workflow::Failure::kNone ? "" : ", stack: ",
        rec.failure == workflow::Failure::kNone
            ? ""
            : (std::string(workflow::name(rec.failure)) + " (" + rec.detail + ")").c_str(),
        rec.grasps, rec.reachable);
    report += line;
    for (const auto& s : rec.stages) {
      std::snprintf(line, sizeof line, " %s %.2f/%.1f s", workflow::name(s.stage), s.compute_s,
                    s.robot_s);
      report += line;
    }
    // The stack's own record is complete and honest: a stage for each step it reached.
    ASSERT_FALSE(rec.stages.empty());
    EXPECT_EQ(rec.stages.front().stage, workflow::Stage::kAcquire);
    // The judge and the stack agree where they can: a retrieved object had no stack failure, and
    // an attempt the stack gave up before moving left the object on the table.
    if (basket) {
      EXPECT_EQ(rec.failure, workflow::Failure::kNone) << target;
    }
    if (!rec.find(workflow::Stage::kExecute)) {
      EXPECT_FALSE(basket) << target;
    }
    // The user empties the basket; what was not retrieved stays where it is.
    if (basket) world.stowObject(target);
  }
  std::printf("picked %d of 6:%s\n", picked, report.c_str());
  // Measured with seed 5: 3 of 6 in the basket. The trial is deterministic, so the bound is the
  // measurement: a change that loses one of them fails here (one meant to move it updates it,
  // and says why in its commit); the protocols measure the rates.
  EXPECT_GE(picked, 3) << report;
}

}  // namespace
}  // namespace scooter::experiment
