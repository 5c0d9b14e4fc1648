// Physics tests: every catalogue object rests on the 46 cm table; the gripper holds a box and a
// can through a lift. Label: physics.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <limits>

#include "../common/test_ik.hpp"
#include "scooter/motion/kinematics.hpp"
#include "scooter/motion/ur5_ik.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

std::filesystem::path isolation() { return wire::projectRoot() / "scenes" / "isolation.xml"; }

TEST(Physics, EveryObjectDroppedUprightOnTheTableRestsAndStays) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(isolation(), catalogue.objects());
  const Surface& table = scene->surface("table46");
  for (const auto& object : catalogue.objects()) {
    SCOPED_TRACE(object.name);
    World world(scene);
    world.placeOnSurface(object.name, table, 0.05, 0.02, 0.3);
    const Eigen::Isometry3d start = world.objectPose(object.name);
    ASSERT_TRUE(world.stepFor(2.0));
    const Eigen::Isometry3d end = world.objectPose(object.name);
    EXPECT_LT(world.objectLinearVelocity(object.name).norm(), 0.01);
    EXPECT_LT((end.translation() - start.translation()).norm(), 0.01);  // stayed where placed
    EXPECT_NEAR(end.translation().z(), 0.46 + object.size_m.z() / 2, 0.005);
    EXPECT_GT(end.linear().col(2).z(), std::cos(5 * M_PI / 180));  // still upright
  }
}

// A diverging step (here a velocity MuJoCo rejects) fails, and leaves every object where it was
// before it, at rest; the world steps on from there. (MuJoCo's own reset put them all at the
// model's origin before 7a44a65: the judge then counted five later attempts of 8.2's trial 3
// "wrong object".)
TEST(Physics, ADivergingStepLeavesTheObjectsWhereTheyWere) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("soda_can"), catalogue.get("mug")});
  const Surface& table = scene->surface("table46");
  World world(scene);
  world.placeOnSurface("soda_can", table, 0.05, 0.02, 0.0);
  world.placeOnSurface("mug", table, -0.20, 0.05, 0.0);
  ASSERT_TRUE(world.stepFor(0.5));
  const Eigen::Vector3d can = world.objectPose("soda_can").translation();
  const Eigen::Vector3d mug = world.objectPose("mug").translation();
  const int dof =
      world.model()->jnt_dofadr[world.model()->body_jntadr[scene->object("soda_can").body]];
  world.data()->qvel[dof + 2] = 1e12;  // beyond mjMAXVAL: MuJoCo resets
  EXPECT_FALSE(world.step());
  EXPECT_TRUE(world.diverged());
  EXPECT_LT((world.objectPose("soda_can").translation() - can).norm(), 1e-9);
  EXPECT_LT((world.objectPose("mug").translation() - mug).norm(), 1e-9);
  EXPECT_LT(world.objectLinearVelocity("soda_can").norm(), 1e-9);
  EXPECT_TRUE(world.stepFor(0.2));
  EXPECT_LT((world.objectPose("soda_can").translation() - can).norm(), 0.002);
}

enum class Approach { kTopDown, kSide };

/// Grasp of `object` on the table by joint commands, from above or from behind it (the hand
/// horizontal, as the workflow grasps cans and bottles); returns the slip (m) of the object
/// relative to the hand between the start of the lift and `hold_s` of holding it 20 cm up.
double liftAndHold(const std::string& object, double* lifted_m,
                   Approach approach = Approach::kTopDown, double hold_s = 5.0) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(isolation(), {catalogue.get(object)});
  World world(scene);
  const Surface& table = scene->surface("table46");
  // Far enough out that the upper arm leans forward, clear of the basket behind it.
  world.placeOnSurface(object, table, 0.05, 0.12);
  world.stepFor(0.5);
  const motion::Kinematics k = motion::Kinematics::loadDefault();

  const Eigen::Isometry3d X_VW = world.X_WV().inverse();
  const Eigen::Vector3d p_V = X_VW * world.objectPose(object).translation();
  // Top down: tcp z = -V z, closing along V x. Side: tcp z = V y (forward), closing along V x,
  // the hand axis up.
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  const double half_height = catalogue.get(object).size_m.z() / 2;
  if (approach == Approach::kTopDown) {
    grasp.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // columns: x = V y, y = V x, z = -V z
    grasp.translation() = p_V + Eigen::Vector3d(0, 0, std::max(0.0, half_height - 0.02));
  } else {
    grasp.linear() << 0, 1, 0, 0, 0, 1, 1, 0, 0;  // columns: x = V z, y = V x, z = V y
    grasp.translation() = p_V;
  }
  // Back along the approach (15 cm from above, 12 cm from the side), 20 cm straight up.
  Eigen::Isometry3d pre = grasp, lift = grasp;
  pre.translation() -= (approach == Approach::kTopDown ? 0.15 : 0.12) * grasp.linear().col(2);
  lift.translation().z() += 0.20;
  const wire::ArmVector seed =
      approach == Approach::kTopDown
          ? (wire::ArmVector() << 0, -1.3, 1.9, -2.17, -1.5708, 0).finished()
          : (wire::ArmVector() << 0, -1.3, 1.9, -0.6, 1.5708, 0).finished();
  const motion::Ur5Ik ik(k);
  auto nearest = [&](const Eigen::Isometry3d& X, const wire::ArmVector& near) {
    const auto solutions = ik.solveNear(X, near);
    EXPECT_FALSE(solutions.empty()) << "no IK at " << X.translation().transpose();
    return solutions.empty() ? near : solutions.front();
  };
  const wire::ArmVector q_pre = nearest(pre, seed);
  const wire::ArmVector q_grasp = nearest(grasp, q_pre);
  const wire::ArmVector q_lift = nearest(lift, q_grasp);
  EXPECT_LT((k.linkPose("tcp", q_grasp).translation() - grasp.translation()).norm(), 1e-4);

  world.setGripperWidth(0.085);
  world.setArmConfiguration(q_pre);
  const auto descend = world.executeTrajectory(testing_ik::line(q_pre, q_grasp, 2.0));
  EXPECT_EQ(descend.status, wire::MotionStatus::kSucceeded)
      << descend.reason << "\nq_pre " << q_pre.transpose() << "\nq_grasp " << q_grasp.transpose();
  world.runGripper({0.0, 0.05, 100});
  EXPECT_EQ(world.gripperState(), GripperDriver::State::kHolding);

  const Eigen::Isometry3d start_rel = world.X_WTcp().inverse() * world.objectPose(object);
  const double z0 = world.objectPose(object).translation().z();
  const auto up = world.executeTrajectory(testing_ik::line(q_grasp, q_lift, 2.0));
  EXPECT_EQ(up.status, wire::MotionStatus::kSucceeded)
      << up.reason << "\nq_lift " << q_lift.transpose() << "\nq "
      << world.armPositions().transpose();
  world.stepFor(hold_s);
  *lifted_m = world.objectPose(object).translation().z() - z0;
  const Eigen::Isometry3d end_rel = world.X_WTcp().inverse() * world.objectPose(object);
  return (end_rel.translation() - start_rel.translation()).norm();
}

TEST(Physics, GripperLiftsAndHoldsA50mmBox) {
  double lifted = 0;
  const double slip = liftAndHold("toy_block", &lifted);
  EXPECT_NEAR(lifted, 0.20, 0.01);
  EXPECT_LT(slip, 0.005);
  RecordProperty("slip_m", std::to_string(slip));
}

TEST(Physics, GripperLiftsAndHoldsA66mmCan) {
  double lifted = 0;
  const double slip = liftAndHold("soda_can", &lifted);
  EXPECT_NEAR(lifted, 0.20, 0.01);
  EXPECT_LT(slip, 0.005);
  RecordProperty("slip_m", std::to_string(slip));
}

// Held from the side for as long as a drive to another surface takes: the pads must not creep
// along the object (a can was once seen to slide out of the hand while held over the basket).
TEST(Physics, GripperHoldsObjectsFromTheSideThroughADrive) {
  for (const std::string object : {"soup_can", "soda_can", "mustard_bottle", "cracker_box"}) {
    SCOPED_TRACE(object);
    double lifted = 0;
    const double slip = liftAndHold(object, &lifted, Approach::kSide, 15.0);
    EXPECT_NEAR(lifted, 0.20, 0.01);
    EXPECT_LT(slip, 0.005);
    RecordProperty(object + "_slip_m", std::to_string(slip));
  }
}

/// The toy block closed in the hand at 100 N over the table, the arm's pan turned 1 rad and back
/// twice (the hand 0.5 m from the axis, up to 1 m/s); how far the block moved in the hand and
/// how often the pads' friction gave way.
struct TurnResult {
  double slip_m = 0;
  int gave_way = 0;
  bool stuck = false;
};
TurnResult turnHolding(bool static_friction) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  World world(SceneModel::load(isolation(), {catalogue.get("toy_block")}));
  world.grip().setStaticFriction(static_friction);
  const wire::ArmVector a = (wire::ArmVector() << 0, -1.3, 1.5, -1.77, -1.5708, 0).finished();
  wire::ArmVector b = a;
  b[0] -= 1.0;
  world.setArmConfiguration(a);
  world.setGripperWidth(0.05);  // the block's width: the close takes hold before it can fall
  world.forward();
  world.placeObject("toy_block", world.X_WTcp());
  world.forward();
  world.runGripper({0.0, 0.05, 100});
  TurnResult r;
  r.stuck = world.grip().stuckInHand() == "toy_block";
  const Eigen::Isometry3d X_TcpO_0 = world.X_WTcp().inverse() * world.objectPose("toy_block");
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(world.executeTrajectory(testing_ik::line(a, b, 1.0)).status,
              wire::MotionStatus::kSucceeded);
    EXPECT_EQ(world.executeTrajectory(testing_ik::line(b, a, 1.0)).status,
              wire::MotionStatus::kSucceeded);
  }
  world.stepFor(0.2);
  const Eigen::Isometry3d X_TcpO = world.X_WTcp().inverse() * world.objectPose("toy_block");
  r.slip_m = (X_TcpO.translation() - X_TcpO_0.translation()).norm();
  r.gave_way = world.grip().slips();
  return r;
}

// MuJoCo's friction alone lets a held object drift in the hand while the hand turns (it has no
// stick state); the pads' static friction holds it where it closed (src/twin/grip.cpp).
TEST(Physics, PadsHoldAnObjectStillInTheHandThroughTurnsOfTheArm) {
  const TurnResult sliding = turnHolding(false), sticking = turnHolding(true);
  RecordProperty("slip_without_m", std::to_string(sliding.slip_m));
  RecordProperty("slip_with_m", std::to_string(sticking.slip_m));
  EXPECT_FALSE(sliding.stuck);
  // The drift the model removes: measured 0.52 mm with the pads' stiff contacts (2.6 mm with
  // the softer ones before), against 0.002 mm sticking.
  EXPECT_GT(sliding.slip_m, 0.0003);
  EXPECT_TRUE(sticking.stuck);
  EXPECT_EQ(sticking.gave_way, 0);
  EXPECT_LT(sticking.slip_m, 0.0001);
}

// Past the friction limit the pads let go: the soda can held 3 cm from its bottom by a top-down
// hand is pushed down into the table until the arm's push exceeds mu N; the can slides up in the
// hand (and, once the push stops, sticks again), as silicone pads slide.
TEST(Physics, PadsLetGoOfAnObjectPushedPastTheirFrictionLimit) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(isolation(), {catalogue.get("soda_can")});
  World world(scene);
  world.placeOnSurface("soda_can", scene->surface("table46"), 0.05, 0.12);
  world.stepFor(0.5);
  const motion::Kinematics k = motion::Kinematics::loadDefault();
  const motion::Ur5Ik ik(k);
  const Eigen::Vector3d p_V = world.X_WV().inverse() * world.objectPose("soda_can").translation();
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // top-down, closing along V x
  grasp.translation() = p_V + Eigen::Vector3d(0, 0, 0.03);
  Eigen::Isometry3d pushed = grasp;
  pushed.translation().z() -= 0.04;  // 4 cm into the table, the can standing on it
  const wire::ArmVector seed = (wire::ArmVector() << 0, -1.3, 1.9, -2.17, -1.5708, 0).finished();
  const auto q_grasp = ik.solveNear(grasp, seed), q_pushed = ik.solveNear(pushed, seed);
  ASSERT_FALSE(q_grasp.empty());
  ASSERT_FALSE(q_pushed.empty());
  world.setArmConfiguration(q_grasp.front());
  world.setGripperWidth(0.085);
  world.forward();
  world.runGripper({0.0, 0.05, 100});
  world.stepFor(0.1);
  ASSERT_EQ(world.grip().stuckInHand(), "soda_can");
  const Eigen::Isometry3d X_TcpO_0 = world.X_WTcp().inverse() * world.objectPose("soda_can");
  const double tcp_z0 = world.X_WTcp().translation().z();
  world.executeTrajectory(testing_ik::line(q_grasp.front(), q_pushed.front(), 2.0));
  world.stepFor(0.3);
  const Eigen::Isometry3d X_TcpO = world.X_WTcp().inverse() * world.objectPose("soda_can");
  const double descent = tcp_z0 - world.X_WTcp().translation().z();
  RecordProperty("descent_m", std::to_string(descent));
  EXPECT_GE(world.grip().slips(), 1);
  // The hand went down (until its fingertips met the table), the can stayed on the table: it
  // moved up in the hand as far as the hand went down.
  EXPECT_GT(descent, 0.005);
  EXPECT_NEAR((X_TcpO.translation() - X_TcpO_0.translation()).norm(), descent, 0.003);
  // Its box's lowest corner: the can tips a little under the pads (7 mm on the derived mount).
  EXPECT_NEAR(world.lowestCorner_z("soda_can"), 0.46, 0.01);
}

TEST(Physics, BaseDrivesOnTheFloor) {
  const auto scene = SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_insitu.xml");
  World world(scene);
  const Pose2d start = world.basePose();
  world.driveBase(0.5, 0.0);
  ASSERT_TRUE(world.stepFor(2.0));
  world.driveBase(0.0, 0.0);
  ASSERT_TRUE(world.stepFor(0.5));
  const Pose2d end = world.basePose();
  const Eigen::Vector2d forward(-std::sin(start.yaw_rad), std::cos(start.yaw_rad));
  const double travelled = (Eigen::Vector2d(end.x_m - start.x_m, end.y_m - start.y_m)).dot(forward);
  EXPECT_NEAR(travelled, 1.0, 0.05);
  world.driveBase(0.0, 0.5);
  ASSERT_TRUE(world.stepFor(2.0));
  world.driveBase(0.0, 0.0);
  ASSERT_TRUE(world.stepFor(0.5));
  EXPECT_NEAR(world.basePose().yaw_rad - end.yaw_rad, 1.0, 0.05);
}

// Sleeping (World::setSleeping): still objects leave the solver and come back when needed.
TEST(Physics, AnObjectAtRestSleepsWhereItCameToRestAndStowedOnesFloatStill) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("cereal_box"), catalogue.get("soda_can")});
  World world(scene);
  // The table's far corner, beyond the reach of the robot's bounding spheres.
  const Surface& table = scene->surface("table46");
  world.placeOnSurface("cereal_box", table, -table.half_extent_m.x() + 0.1,
                       table.half_extent_m.y() - 0.1);
  ASSERT_TRUE(world.stepFor(1.0));
  ASSERT_TRUE(world.asleep("cereal_box"));
  const Eigen::Isometry3d rest = world.objectPose("cereal_box");
  EXPECT_NEAR(rest.translation().z(), 0.46 + catalogue.get("cereal_box").size_m.z() / 2, 0.005);
  const Eigen::Vector3d stowed = world.objectPose("soda_can").translation();
  ASSERT_TRUE(world.stepFor(5.0));
  EXPECT_TRUE(world.asleep("cereal_box"));
  EXPECT_LT((world.objectPose("cereal_box").translation() - rest.translation()).norm(), 1e-9);
  EXPECT_LT((world.objectPose("soda_can").translation() - stowed).norm(),
            1e-6);  // weight cancelled
  world.setSleeping(false);
  EXPECT_FALSE(world.asleep("cereal_box"));
  ASSERT_TRUE(world.stepFor(1.0));
  EXPECT_LT((world.objectPose("cereal_box").translation() - rest.translation()).norm(),
            0.002);  // still on the table
}

TEST(Physics, AFallingObjectWakesTheOneItLandsOnAndStopsOnIt) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("cereal_box"), catalogue.get("tea_box")});
  const Surface& table = scene->surface("table46");
  const Eigen::Vector2d corner(-table.half_extent_m.x() + 0.1, table.half_extent_m.y() - 0.1);
  double landed_on_sleeper = 0, landed_awake = 0;
  for (const bool sleeping : {true, false}) {
    World world(scene);
    world.setSleeping(sleeping);
    world.placeOnSurface("cereal_box", table, corner.x(), corner.y());
    ASSERT_TRUE(world.stepFor(1.0));
    ASSERT_EQ(world.asleep("cereal_box"), sleeping);
    // The tea box let go 15 cm above the cereal box, lying flat.
    Eigen::Isometry3d X = world.objectPose("cereal_box");
    X.translation().z() += catalogue.get("cereal_box").size_m.z() / 2 + 0.15;
    X.linear() =
        X.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    world.placeObject("tea_box", X);
    ASSERT_TRUE(world.stepFor(2.0));
    (sleeping ? landed_on_sleeper : landed_awake) = world.objectPose("tea_box").translation().z();
  }
  // On the cereal box (not through it to the table), as with sleeping off.
  EXPECT_GT(landed_on_sleeper, 0.46 + catalogue.get("cereal_box").size_m.z());
  EXPECT_NEAR(landed_on_sleeper, landed_awake, 0.01);
}

}  // namespace
}  // namespace scooter::twin

namespace scooter::twin {
namespace {

// The grasp oracle's scratch world: a copy of a world's state steps exactly as the world does.
TEST(Physics, ACopyOfAWorldStepsAsTheWorldDoes) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("soda_can"), catalogue.get("tea_box")});
  const Surface& table = scene->surface("table46");
  World world(scene), copy(scene);
  world.placeOnSurface("soda_can", table, 0.05, 0.10);
  world.placeOnSurface("tea_box", table, -0.15, 0.05, 0.4);
  ASSERT_TRUE(world.stepFor(1.0));  // both asleep by now
  copy.copyStateFrom(world);
  const wire::ArmVector q0 = world.armPositions(), q1 = q0 + wire::ArmVector::Constant(0.1);
  for (World* w : {&world, &copy}) {
    w->executeTrajectory(testing_ik::line(q0, q1, 1.0));
    ASSERT_TRUE(w->stepFor(0.5));
  }
  EXPECT_EQ(copy.time_s(), world.time_s());
  EXPECT_EQ(copy.armPositions(), world.armPositions());
  for (const char* object : {"soda_can", "tea_box"}) {
    EXPECT_EQ(copy.objectPose(object).matrix(), world.objectPose(object).matrix()) << object;
    EXPECT_EQ(copy.asleep(object), world.asleep(object)) << object;
  }
  World other(SceneModel::load(isolation(), {catalogue.get("soda_can")}));
  EXPECT_THROW(other.copyStateFrom(world), std::invalid_argument);
}

// The execution oracle: an object fixed to the hand moves with it, where it was in the hand,
// until freed; an object not in the scene has no weld.
TEST(Physics, AnObjectFixedToTheHandStaysWhereItIsInTheHandUntilFreed) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(isolation(), {catalogue.get("soda_can")});
  World world(scene);
  world.placeOnSurface("soda_can", scene->surface("table46"), 0.05, 0.10);
  ASSERT_TRUE(world.stepFor(0.5));
  ASSERT_TRUE(world.grip().fixToHand("soda_can"));
  EXPECT_EQ(world.grip().fixedToHand(), "soda_can");
  const Eigen::Isometry3d X_TcpO = world.X_WTcp().inverse() * world.objectPose("soda_can");
  const double z0 = world.objectPose("soda_can").translation().z();
  const double tcp_z0 = world.X_WTcp().translation().z();
  const wire::ArmVector q_start = world.armPositions();
  wire::ArmVector q1 = q_start;
  q1[1] -= 0.4;  // the shoulder lifts: the hand goes up
  q1[0] += 0.3;  // and the arm turns
  ASSERT_EQ(world.executeTrajectory(testing_ik::line(world.armPositions(), q1, 1.5)).status,
            wire::MotionStatus::kSucceeded);
  const double tcp_rise = world.X_WTcp().translation().z() - tcp_z0;
  ASSERT_GT(tcp_rise, 0.05);
  const Eigen::Isometry3d X_TcpO_after = world.X_WTcp().inverse() * world.objectPose("soda_can");
  EXPECT_LT((X_TcpO_after.translation() - X_TcpO.translation()).norm(), 0.002);
  // Rigidly with the hand (the can is half a metre from the tcp here: the hand's turn swings it).
  EXPECT_GT(std::abs(world.objectPose("soda_can").translation().z() - z0), 0.05);
  world.grip().freeFromHand();
  EXPECT_EQ(world.grip().fixedToHand(), "");
  const Eigen::Vector3d p_left = world.objectPose("soda_can").translation();
  world.executeTrajectory(testing_ik::line(world.armPositions(), q_start, 1.5));
  // The hand went back; the can, free, did not go with it (it lies where it was let go, or fell).
  const Eigen::Isometry3d X_TcpO_freed = world.X_WTcp().inverse() * world.objectPose("soda_can");
  EXPECT_GT((X_TcpO_freed.translation() - X_TcpO.translation()).norm(), 0.05);
  EXPECT_LT(world.objectPose("soda_can").translation().z(), p_left.z() + 0.01);
  World plain(SceneModel::load(isolation(), {catalogue.get("mug")}));
  EXPECT_FALSE(plain.grip().fixToHand("soda_can"));
}

}  // namespace
}  // namespace scooter::twin

namespace scooter::twin {
namespace {

// The judge's "in the basket" as a person would see it: at rest inside the walls, on the floor or
// leaning on a wall below the rim; not on the rim outside it (models/robot.xml: the basket's
// floor top at 0.708 m, its rim at 0.88 m, its inner walls x +-0.165, y 0.415 .. 0.625 in V).
TEST(Physics, TheBasketHoldsWhatRestsInsideItsWallsNotWhatRestsOnItsRim) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("soda_can"), catalogue.get("cracker_box"),
                                     catalogue.get("tea_box"), catalogue.get("toy_block")});
  World world(scene);
  ASSERT_TRUE(world.basePose().x_m == 0 && world.basePose().y_m == 0);
  auto at = [](double x, double y, double z, double roll_deg = 0, double yaw_deg = 0) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    X.linear() = (Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(roll_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    return X;
  };
  // Upright on the floor; leaning on the front wall (tipped 35 degrees towards it, its top end
  // against the wall); the toy block, out of the basket, on the floor of the room.
  world.placeObject("soda_can", at(-0.08, 0.48, 0.708 + 0.062));
  world.placeObject("cracker_box", at(0.08, 0.56, 0.708 + 0.095, -35));
  world.placeObject("tea_box", at(0.0, 1.8, 0.04, 90));
  world.placeObject("toy_block", at(0.0, 1.6, 0.03));
  world.forward();
  ASSERT_TRUE(world.stepFor(2.0));
  EXPECT_TRUE(world.inBasket("soda_can")) << world.objectPose("soda_can").translation().transpose();
  EXPECT_TRUE(world.inBasket("cracker_box"))
      << world.objectPose("cracker_box").translation().transpose() << ", lowest "
      << world.lowestCorner_z("cracker_box");
  EXPECT_FALSE(world.inBasket("toy_block"));
  // Lying on the rim (its lowest corner 5 mm above it), its centre over the basket: not in; its
  // centre behind the back wall, over the gap to the handlebar: not in; the same box 1 cm lower
  // inside (it cannot be there but through a wall: the rule looks at where it is).
  world.placeObject("tea_box", at(0.0, 0.50, 0.88 + 0.005 + 0.0375, 90));
  world.forward();
  EXPECT_FALSE(world.inBasket("tea_box")) << world.lowestCorner_z("tea_box");
  world.placeObject("tea_box", at(0.0, 0.40, 0.88 + 0.005 + 0.0375, 90));
  world.forward();
  EXPECT_FALSE(world.inBasket("tea_box"));
  world.placeObject("tea_box", at(0.0, 0.50, 0.86 - 0.0375, 90));
  world.forward();
  EXPECT_TRUE(world.inBasket("tea_box")) << world.lowestCorner_z("tea_box");
  // Its centre 3 mm inside the front wall's inner face (y 0.625) is inside the walls (the
  // basket_volume site stopped 5 mm short of them before df3a944); 3 mm into the wall is not.
  world.placeObject("tea_box", at(0.0, 0.622, 0.86 - 0.0375, 90));
  world.forward();
  EXPECT_TRUE(world.inBasket("tea_box"));
  world.placeObject("tea_box", at(0.0, 0.628, 0.86 - 0.0375, 90));
  world.forward();
  EXPECT_FALSE(world.inBasket("tea_box"));
  // In the basket but still moving (dropped in this instant) is not yet "in".
  world.placeObject("toy_block", at(0.0, 0.52, 0.80));
  world.forward();
  ASSERT_TRUE(world.stepFor(0.05));
  EXPECT_FALSE(world.inBasket("toy_block")) << world.objectLinearVelocity("toy_block").norm();
}

}  // namespace
}  // namespace scooter::twin

namespace scooter::twin {
namespace {

// The expert never confirms a grasp off the target: of the clusters shown, the
// first whose grip point lies on the target's box (grown 5 mm); none on it: -1 (the expert
// cancels, and the judge counts a grasp-detection failure). For a place where a hand from above
// would hold the object beyond the top-down hand's reach, the first on it with a hand more than
// 22.5 degrees from top-down, or gripping it low enough.
TEST(Physics, TheExpertChoosesOnlyAClusterOnTheTarget) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene =
      SceneModel::load(isolation(), {catalogue.get("soda_can"), catalogue.get("mug")});
  World world(scene);
  world.placeOnSurface("soda_can", scene->surface("table46"), 0.05, 0.10);
  world.placeOnSurface("mug", scene->surface("table46"), -0.20, 0.10);
  world.forward();
  const Eigen::Isometry3d X_VW = world.X_WV().inverse();
  auto grasp_at = [&](const std::string& object, double dz) {
    wire::MonitorGrasp g;
    g.X_VTcp.translation() =
        X_VW * world.objectPose(object).translation() + Eigen::Vector3d(0, 0, dz);
    return g;
  };
  wire::MonitorFrame monitor;
  monitor.clusters = {grasp_at("mug", 0.0), grasp_at("soda_can", 0.03)};
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor), 1);
  EXPECT_EQ(ExpertUser::chooseCluster(world, "mug", monitor), 0);
  monitor.clusters = {grasp_at("mug", 0.0), grasp_at("soda_can", 0.12)};  // 6 cm over the can
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor), -1);
  monitor.clusters.clear();
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor), -1);

  // Placing where a hand from above would stand over the top-down reach (1.10 m here), the
  // expert takes the first cluster on the target whose hand is not top-down, or whose grip
  // point (9 and 6 cm over the can's bottom, the can 12 cm tall) keeps the tcp within it; with
  // none such shown, the first on it.
  auto turned = [&](wire::MonitorGrasp g, double from_down_deg) {
    // tcp z (the approach) from straight down toward the vehicle's forward axis.
    const double a = from_down_deg * M_PI / 180;
    const Eigen::Vector3d z(0, std::sin(a), -std::cos(a)), y(1, 0, 0);
    g.X_VTcp.linear().col(0) = y.cross(z);
    g.X_VTcp.linear().col(1) = y;
    g.X_VTcp.linear().col(2) = z;
    return g;
  };
  monitor.clusters = {turned(grasp_at("soda_can", 0.03), 0), turned(grasp_at("mug", 0.0), 45),
                      turned(grasp_at("soda_can", 0.0), 20), turned(grasp_at("soda_can", 0.0), 45)};
  using Place = ExpertUser::PlaceIntent;
  const double inf = std::numeric_limits<double>::infinity(), reach = 1.10;
  const Place high{1.08, inf, 0.10, reach};  // the 108 cm table: 1.17 and 1.14 m over it
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, high), 3);
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, Place{1.02, inf, 0.10, reach}),
            2);  // the first's tcp at 1.11 m, the third's at 1.08 m
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, Place{0.87, inf, 0.10, reach}),
            0);  // the counter: 0.96 m
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor), 0);
  // Under a board 0.29 m over the surface (a shelf's), the hand nearest level on the target: a
  // hand from above would need the can's 12 cm, the hand's length to the wrist (the URDF's tcp
  // and tool flange) and the 10 cm it is lowered from.
  EXPECT_NEAR(world.tcpToWrist_m(), 0.1425 + 0.0823, 1e-6);
  const Place shelf{0.69, 0.29};
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, shelf), 3);
  monitor.clusters.push_back(turned(grasp_at("soda_can", 0.0), 80));
  monitor.clusters.push_back(turned(grasp_at("soda_can", 0.0), 60));
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, shelf), 4);
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, high), 3);
  // A board 1.5 m up leaves room for a hand from above: the first on the target.
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, Place{0.69, 1.5}), 0);
  monitor.clusters = {turned(grasp_at("soda_can", 0.03), 0), turned(grasp_at("soda_can", 0.0), 20)};
  // Only top-down-ish hands on the can: the first of them, under a board or up high.
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, high), 0);
  EXPECT_EQ(ExpertUser::chooseCluster(world, "soda_can", monitor, shelf), 0);
}

// The free height over a surface: to the shelf's next board (0.98 m over the middle board's
// 0.69), past the objects standing on it; the open sky over a table.
TEST(Physics, TheClearanceOverASurfaceIsToTheNextBoardPastTheObjects) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                      {catalogue.get("soda_can"), catalogue.get("mug")});
  World world(scene);
  const Surface& shelf = scene->surface("shelf_middle");
  world.placeOnSurface("soda_can", shelf, 0, 0);  // under the centre's ray
  world.placeOnSurface("mug", shelf, 0.19, 0.078);
  world.forward();
  EXPECT_NEAR(world.clearanceAbove_m(shelf), 0.29, 0.002);
  EXPECT_TRUE(std::isinf(world.clearanceAbove_m(scene->surface("table31"))));
}

}  // namespace
}  // namespace scooter::twin
