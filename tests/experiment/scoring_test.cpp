// The judge: its detection, what lies between the fingers, from the grasp's pose and the objects'
// true shapes, whatever the detector reported (an external detector's grasps carry no closing
// points); its pick-and-place rules, held is held and placed is on top of the surface. Label:
// quick.

#include "scooter/experiment/scoring.hpp"
#include "scooter/experiment/attempt_line.hpp"
#include "scooter/experiment/pnp_layout.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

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

// A pick that lifted anything but the target is a wrong object whatever the stack reported:
// the mug carried 10 cm up while the stack says its plan failed; the can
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

/// The block in the closed hand wherever the arm's home pose holds it: put between the open
/// pads, the gripper closed on it, a second of physics.
void closeOnBlock(twin::World& world) {
  world.setGripperWidth(0.052);  // the pads 1 mm off the 50 mm block's faces
  world.placeObject("toy_block", world.X_WTcp());
  world.forward();
  world.runGripper({0.0, 0.05, 100});
  ASSERT_TRUE(world.stepFor(1.0));
  const auto contacts = world.objectContacts("toy_block");
  std::string touching;
  for (const auto& c : contacts) touching += c + " ";
  SCOPED_TRACE("block at " + std::to_string(world.objectPose("toy_block").translation().z()) +
               " m, touching: " + touching);
  EXPECT_TRUE(heldInHand(world, "toy_block"));
}

// Held is held (8.3): a pick from the 1.00 m top shelf or the 1.08 m table whose object is in the
// closed hand lower than it stood (the arm's home holds the tcp below both, as the stow over the
// basket does) succeeds; the rule before it, "3 cm above where it stood", failed them all.
TEST(Judge, AnObjectInTheClosedHandIsHeldHoweverLowTheArmHoldsIt) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                            {catalogue.get("toy_block")});
  for (const char* from : {"shelf_top", "table108"}) {
    SCOPED_TRACE(from);
    twin::World world(scene);
    const twin::Surface& surface = scene->surface(from);
    world.placeOnSurface("toy_block", surface, 0.0, 0.0);
    ASSERT_TRUE(world.stepFor(0.3));
    const Poses_V then = objectPoses_V(world);
    const Eigen::Vector3d stood_V = then.at("toy_block").translation();
    workflow::AttemptRecord record;
    record.selected = topDown(stood_V, 0.06);
    ASSERT_TRUE(graspOnTarget(*record.selected, *scene, then, "toy_block"));
    closeOnBlock(world);
    const double z = world.objectPose("toy_block").translation().z();
    ASSERT_LT(z, surface.X_WS.translation().z()) << "the hand holds it below the surface";
    EXPECT_TRUE(heldInHand(world, "toy_block"));
    const PickJudgement j = judgeHold(world, record, "toy_block", then);
    EXPECT_TRUE(j.grasped);
    EXPECT_EQ(j.failure, workflow::Failure::kNone);
  }
}

// Not held: the object left standing on its surface (the hand closed on nothing beside it), or
// lying in the scooter's basket with the hand closed above it.
TEST(Judge, AnObjectOnItsSurfaceOrOnTheScooterIsNotHeld) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                            {catalogue.get("toy_block")});
  twin::World world(scene);
  world.setSleeping(false);  // contacts computed for a still object too
  world.placeOnSurface("toy_block", scene->surface("table108"), 0.0, 0.0);
  world.runGripper({0.0, 0.05, 100});
  ASSERT_TRUE(world.stepFor(0.5));
  const Poses_V then = objectPoses_V(world);
  workflow::AttemptRecord record;
  record.selected = topDown(then.at("toy_block").translation(), 0.06);
  EXPECT_FALSE(world.objectContacts("toy_block").empty()) << "it rests on the table";
  EXPECT_FALSE(heldInHand(world, "toy_block"));
  EXPECT_EQ(judgeHold(world, record, "toy_block", then).failure, workflow::Failure::kExecute);
  // Into the basket (the MJCF's basket_volume site), the hand closed.
  const int site = mj_name2id(world.model(), mjOBJ_SITE, "basket_volume");
  ASSERT_GE(site, 0);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Map<const Eigen::Vector3d>(world.data()->site_xpos + 3 * site);
  world.placeObject("toy_block", X_WO);
  ASSERT_TRUE(world.stepFor(1.0));
  EXPECT_TRUE(world.inBasket("toy_block"));
  EXPECT_FALSE(heldInHand(world, "toy_block"));
  EXPECT_FALSE(judgeHold(world, record, "toy_block", then).grasped);
  // Out of the basket into the closed hand: held (the same world, the same contacts' rule).
  closeOnBlock(world);
  EXPECT_TRUE(heldInHand(world, "toy_block"));
}

// Placed is on top of the target surface (§8.3: "the object was placed on top of" it), wherever
// on it: 12 cm from the spot is placed, the distance reported beside; on the floor below it is
// not; still in the hand is not.
TEST(Judge, APlaceSucceedsOnTopOfTheSurfaceWhereverOnIt) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                            {catalogue.get("toy_block")});
  twin::World world(scene);
  const twin::Surface& counter = scene->surface("counter87");
  const Eigen::Vector3d spot_W = counter.X_WS * Eigen::Vector3d(0.0, 0.0, 0.0);
  world.placeOnSurface("toy_block", counter, 0.12, 0.0);
  ASSERT_TRUE(world.stepFor(1.0));
  workflow::AttemptRecord record;  // the stack thought it placed it
  PlaceJudgement j = judgePlace(world, record, "toy_block", counter, spot_W);
  EXPECT_TRUE(j.placed) << j.detail;
  EXPECT_NEAR(j.error_m, 0.12, 0.01);
  EXPECT_GT(j.error_m, kPlaceSpotRadius_m);
  // On the floor in front of the counter.
  Eigen::Isometry3d X_WO = world.objectPose("toy_block");
  X_WO.translation() = counter.X_WS * Eigen::Vector3d(0, -counter.half_extent_m.y() - 0.3, 0);
  X_WO.translation().z() = 0.03;
  world.placeObject("toy_block", X_WO);
  ASSERT_TRUE(world.stepFor(1.0));
  j = judgePlace(world, record, "toy_block", counter, spot_W);
  EXPECT_FALSE(j.placed);
  EXPECT_EQ(j.failure, workflow::Failure::kExecute);
  EXPECT_EQ(j.detail, "not on counter87");
  // In the hand.
  closeOnBlock(world);
  j = judgePlace(world, record, "toy_block", counter, spot_W);
  EXPECT_FALSE(j.placed);
  EXPECT_EQ(j.detail, "still in the hand");
}

// The neighbour a person clears before the first trigger (8.3): the cracker box (60 x 160 mm
// footprint) is grasped across its 60 mm only, so a can 1 cm beside that side is in the hand's
// way, and 3 cm beside it (more than the 20 mm finger) is not; the can (66 x 66 mm) can be grasped
// across either side, so one box beside it leaves the other side free, and a second one in front
// blocks that one too.
TEST(Judge, TheUserClearsANeighbourOnlyWhereTheHandMustGo) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(
      wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
      {catalogue.get("cracker_box"), catalogue.get("soda_can"), catalogue.get("toy_block")});
  const std::vector<std::string> all = {"cracker_box", "soda_can", "toy_block"};
  const twin::Surface& table = scene->surface("table73");
  twin::World world(scene);
  auto put = [&](double can_x, double block_y) {
    world.placeOnSurface("cracker_box", table, 0.0, 0.0);
    world.placeOnSurface("soda_can", table, can_x, 0.0);
    world.placeOnSurface("toy_block", table, -0.3, block_y);
    world.forward();
  };
  constexpr double kStroke = 0.085, kFinger = 0.020;
  put(0.030 + 0.033 + 0.010, 0.0);  // the can 1 cm beside the box's 60 mm side
  EXPECT_EQ(neighbourInTheWay(world, "cracker_box", all, kStroke, kFinger), "soda_can");
  EXPECT_EQ(neighbourInTheWay(world, "soda_can", all, kStroke, kFinger), "");
  put(0.030 + 0.033 + 0.030, 0.0);  // 3 cm beside it
  EXPECT_EQ(neighbourInTheWay(world, "cracker_box", all, kStroke, kFinger), "");
  // The block moved 1 cm in front of the can (the can 1 cm beside the box again): both of the
  // can's sides blocked, the nearer neighbour cleared.
  world.placeOnSurface("cracker_box", table, 0.0, 0.0);
  world.placeOnSurface("soda_can", table, 0.073, 0.0);
  world.placeOnSurface("toy_block", table, 0.073, -(0.033 + 0.025 + 0.005));
  world.forward();
  EXPECT_EQ(neighbourInTheWay(world, "soda_can", all, kStroke, kFinger), "toy_block");
}

}  // namespace
}  // namespace scooter::experiment
