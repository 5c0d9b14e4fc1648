// The judge's detection (issue 25): what lies between the fingers, from the grasp's pose and the
// objects' true shapes, whatever the detector reported (an external detector's grasps carry no
// closing points). Label: quick.

#include "scooter/experiment/scoring.hpp"

#include <gtest/gtest.h>

#include "scooter/grasping/grasp.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

/// A top-down hand over p_V closing along x, opening `width_m`, no closing points.
grasping::Grasp topDown(const Eigen::Vector3d& p_V, double width_m) {
  grasping::Grasp g;
  g.X_VG = grasping::handFrame(p_V, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(1, 0, 0));
  g.width_m = width_m;
  return g;
}

TEST(Judge, WhatLiesBetweenTheFingersIsWorkedOutFromTheTrueShapes) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml",
                                            {catalogue.get("soda_can"), catalogue.get("mug")});
  // The can (66 mm wide, 122 mm tall) stands with its centre at (0, 1, 0.521); the mug 12 cm to
  // its right.
  Poses_V poses;
  poses["soda_can"] = Eigen::Translation3d(0, 1, 0.521) * Eigen::Isometry3d::Identity();
  poses["mug"] = Eigen::Translation3d(0.12, 1, 0.5) * Eigen::Isometry3d::Identity();
  // Across the can's top, the pads 3 cm below its rim: on the can, nothing else.
  const grasping::Grasp on_can = topDown({0, 1, 0.552}, 0.074);
  const BetweenFingers b = betweenFingers(on_can, *scene, poses, "soda_can");
  EXPECT_GT(b.target, 100);
  EXPECT_EQ(b.others, 0);
  EXPECT_TRUE(graspOnTarget(on_can, *scene, poses, "soda_can"));
  EXPECT_FALSE(graspOnTarget(on_can, *scene, poses, "mug"));
  // 15 cm above the can: nothing between the fingers.
  EXPECT_FALSE(graspOnTarget(topDown({0, 1, 0.75}, 0.074), *scene, poses, "soda_can"));
  // Over the mug: the neighbour, not the target.
  const grasping::Grasp on_mug = topDown({0.12, 1, 0.53}, 0.08);
  EXPECT_GT(betweenFingers(on_mug, *scene, poses, "soda_can").others, 0);
  EXPECT_FALSE(graspOnTarget(on_mug, *scene, poses, "soda_can"));
  // Where the objects were, not where they are now: the can moved away, the grasp still judged
  // against the poses given.
  Poses_V moved = poses;
  moved["soda_can"].translation().x() += 0.3;
  EXPECT_FALSE(graspOnTarget(on_can, *scene, moved, "soda_can"));
}

// A pick that lifted anything but the target is a wrong object whatever the stack reported
// (issue 21 item 5): the mug carried 10 cm up while the stack says its plan failed; the can
// knocked over (lower than it stood) is not lifted.
TEST(Judge, APickThatLiftedAnotherObjectIsAWrongObjectWhateverTheStackSays) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml",
                                            {catalogue.get("soda_can"), catalogue.get("mug")});
  twin::World world(scene);
  world.placeOnSurface("soda_can", scene->surface("table46"), 0.05, 0.10);
  world.placeOnSurface("mug", scene->surface("table46"), -0.20, 0.10);
  ASSERT_TRUE(world.stepFor(0.5));
  const Poses_V then = objectPoses_V(world);
  workflow::AttemptRecord record;
  record.failure = workflow::Failure::kIkOrPlanning;
  EXPECT_EQ(liftedOther(world, then, "soda_can"), "");
  EXPECT_EQ(judgePick(world, record, "soda_can", then).failure, workflow::Failure::kIkOrPlanning);
  Eigen::Isometry3d knocked = world.objectPose("soda_can");
  knocked.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  knocked.translation().z() = 0.46 + 0.034;
  world.placeObject("soda_can", knocked);
  Eigen::Isometry3d up = world.objectPose("mug");
  up.translation().z() += 0.10;
  world.placeObject("mug", up);
  world.forward();
  EXPECT_EQ(liftedOther(world, then, "soda_can"), "mug");
  EXPECT_EQ(liftedOther(world, then, "mug"), "");  // the can lies lower than it stood
  EXPECT_EQ(judgePick(world, record, "soda_can", then).failure, workflow::Failure::kWrongObject);
  EXPECT_EQ(judgeHold(world, record, "soda_can", then).failure, workflow::Failure::kWrongObject);
}

}  // namespace
}  // namespace scooter::experiment
