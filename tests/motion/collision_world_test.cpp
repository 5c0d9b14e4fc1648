#include "scooter/motion/collision_world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <utility>

#include "scooter/motion/ur5_ik.hpp"

namespace scooter::motion {
namespace {

// The home pose the twin starts in (twin::homeConfiguration; the stack knows it as a number).

/// A wall of points (a 1 cm grid) across x in [x0, x1], z in [z0, z1] at y.
perception::PointCloud wall(double x0, double x1, double y, double z0, double z1) {
  perception::PointCloud c;
  for (double x = x0; x <= x1; x += 0.01)
    for (double z = z0; z <= z1; z += 0.01) c.points_V.emplace_back(x, y, z);
  return c;
}

TEST(CollisionWorld, HomeIsFreeAndTheArmMeetsTheScooterTheFloorAndItself) {
  const Kinematics k = Kinematics::loadDefault();
  const CollisionWorld world(k);
  EXPECT_FALSE(world.collision(wire::armHome_rad()))
      << world.collision(wire::armHome_rad())->a << " / "
      << world.collision(wire::armHome_rad())->b;
  // Shoulder lift folded down onto the chassis side: the arm goes into the scooter or the floor.
  wire::ArmVector down = wire::armHome_rad();
  down[1] = 1.2;
  ASSERT_TRUE(world.collision(down));
  // Elbow folded fully: the forearm meets the upper arm's neighbours (self-collision).
  wire::ArmVector folded = wire::ArmVector::Zero();
  folded[1] = -M_PI / 2;
  folded[2] = 3.0;
  const auto self = world.collision(folded);
  ASSERT_TRUE(self);
  EXPECT_GT(world.checks(), 2u);
}

TEST(CollisionWorld, TheCloudIsAnObstacleButNotTheRobotOrTheTarget) {
  const Kinematics k = Kinematics::loadDefault();
  const Ur5Ik ik(k);
  const CollisionWorld world(k);
  // A tcp pose in front of the robot, hand pointing down.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // tcp z (approach) along -z
  X.translation() = Eigen::Vector3d(0.0, 1.1, 0.6);
  const auto solutions = ik.solveNear(X, wire::armHome_rad());
  ASSERT_FALSE(solutions.empty());
  wire::ArmVector q;
  bool found = false;
  for (const auto& s : solutions)
    if (!world.collides(s)) {
      q = s;
      found = true;
      break;
    }
  ASSERT_TRUE(found);
  // A wall through the hand: collision with the octree.
  const perception::PointCloud through = wall(-0.3, 0.3, 1.1, 0.3, 0.9);
  const CollisionWorld walled(k, {&through, wire::armHome_rad()});
  const auto hit = walled.collision(q);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->b, "octree");
  EXPECT_GT(walled.occupiedVoxels(), 1000u);
  // The same points seen while the arm stood there are the arm itself (self filter).
  perception::PointCloud on_arm;
  for (const char* link : {"forearm_link", "wrist_2_link", "gripper_base"})
    on_arm.points_V.push_back(k.linkPose(link, q).translation().cast<float>());
  const CollisionWorld self_seen(k, {&on_arm, q});
  EXPECT_EQ(self_seen.occupiedVoxels(), 0u);
  // A target box between the fingers (up to 3 cm behind the tcp, short of the palm): its points
  // leave the octree; held, it collides with a wall.
  OrientedBox box;
  box.X_VB.translation() = X.translation();
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.05);
  perception::PointCloud object;
  for (double z = -0.05; z <= 0.03; z += 0.005)
    object.points_V.emplace_back(0.0f, 1.1f, static_cast<float>(0.6 + z));
  const CollisionWorld grasping(k, {&object, wire::armHome_rad(), box});
  EXPECT_EQ(grasping.occupiedVoxels(), 0u);
  EXPECT_FALSE(grasping.collides(q, 0.02));
  const Hand holding = grasping.holding(q, 0.02);
  EXPECT_TRUE(holding.holds());
  EXPECT_FALSE(grasping.collides(q, holding));
  // Carried over a small table 3 cm below it: lowered 4 cm, the held box hits the table first.
  perception::PointCloud table;
  for (double x = -0.1; x <= 0.1; x += 0.01)
    for (double y = 1.0; y <= 1.2; y += 0.01) table.points_V.emplace_back(x, y, 0.515);
  const CollisionWorld carrying(k, {&table, wire::armHome_rad(), box});
  Eigen::Isometry3d lower = X;
  lower.translation().z() -= 0.04;
  bool target_hits = false;
  for (const auto& s : ik.solveNear(X, wire::armHome_rad())) {
    if (carrying.collides(s, 0.02)) continue;
    const wire::ArmVector s_low = ik.solveNear(lower, s).front();
    if (carrying.collides(s_low, 0.02)) continue;  // the hand alone clears the table
    const Hand carried = carrying.holding(s, 0.02);
    EXPECT_FALSE(carrying.collides(s, carried));
    const auto hit_low = carrying.collision(s_low, carried);
    ASSERT_TRUE(hit_low);
    EXPECT_EQ(hit_low->a, "target");
    target_hits = true;
    // Let go, the box no longer rides with the hand.
    EXPECT_FALSE(carrying.collides(s_low, carried.released(0.02)));
    break;
  }
  EXPECT_TRUE(target_hits);
}

/// The arm's solution for a top-down tcp at p (closing along the vehicle's -y) nearest home that
/// is free in `world`.
std::optional<wire::ArmVector> topDownAt(const Ur5Ik& ik, const CollisionWorld& world,
                                         const Eigen::Vector3d& p, double opening) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = p;
  for (const auto& q : ik.solveNear(X, wire::armHome_rad()))
    if (!world.collides(q, opening)) return q;
  return std::nullopt;
}

TEST(CollisionWorld, TheTargetIsAnObstacleButBetweenTheFingers) {
  const Kinematics k = Kinematics::loadDefault();
  const Ur5Ik ik(k);
  // A bar 2 x 2 cm, 7 cm tall (z 0.55 .. 0.62), its points every 2.5 mm.
  perception::PointCloud bar;
  for (double x = -0.01; x <= 0.01; x += 0.0025)
    for (double y = 1.09; y <= 1.11; y += 0.0025)
      for (double z = 0.55; z <= 0.62; z += 0.0025)
        bar.points_V.emplace_back(static_cast<float>(x), static_cast<float>(y),
                                  static_cast<float>(z));
  OrientedBox box = OrientedBox::aroundSegment(bar);
  const CollisionWorld empty(k), world(k, {&bar, wire::armHome_rad(), box});
  EXPECT_EQ(world.occupiedVoxels(), 0u);  // all of it the target's
  const double open = k.maxFingerOpening_m();
  // The grasp: the tcp at the bar's upper part, the bar between the open fingers; the pads'
  // inner faces 3 cm off it, the palm's front (4 cm behind the tcp) 1.5 cm above its top.
  const auto grasp = topDownAt(ik, empty, {0, 1.1, 0.595}, open);
  ASSERT_TRUE(grasp);
  EXPECT_FALSE(world.collision(*grasp, open)) << world.collision(*grasp, open)->a;
  // 5 cm lower the palm is in the bar; 5 cm aside a finger is.
  const auto lower = topDownAt(ik, empty, {0, 1.1, 0.545}, open);
  const auto aside = topDownAt(ik, empty, {0, 1.15, 0.595}, open);
  ASSERT_TRUE(lower && aside);
  const auto palm = world.collision(*lower, open);
  ASSERT_TRUE(palm);
  EXPECT_EQ(palm->a, "gripper_base");
  EXPECT_EQ(palm->b, "target");
  const auto finger = world.collision(*aside, open);
  ASSERT_TRUE(finger);
  EXPECT_TRUE(finger->a == "finger_left" || finger->a == "finger_right") << finger->a;
  EXPECT_EQ(finger->b, "target");
  // The closing region itself: a block 82 mm across the closing direction has its faces 1.5 mm
  // inside the open pads' inner faces, its 3 mm voxels reaching into the pads, and is between
  // the fingers; one 100 mm across is 7.5 mm into each pad.
  for (const auto& [width, into_pads] : {std::pair{0.082, false}, std::pair{0.100, true}}) {
    perception::PointCloud block;
    const int n = static_cast<int>(std::lround(width / 0.0025));
    for (double x = -0.01; x <= 0.01; x += 0.0025)
      for (int j = 0; j <= n; ++j)
        for (double z = 0.55; z <= 0.62; z += 0.0025)
          block.points_V.emplace_back(static_cast<float>(x),
                                      static_cast<float>(1.1 - width / 2 + width * j / n),
                                      static_cast<float>(z));
    const CollisionWorld held(k, {&block, wire::armHome_rad(), OrientedBox::aroundSegment(block)});
    const auto hit = held.collision(*grasp, open);
    EXPECT_EQ(hit.has_value(), into_pads) << width << " m: " << (hit ? hit->a : "");
    if (hit) {
      EXPECT_TRUE(hit->a == "finger_left" || hit->a == "finger_right") << hit->a;
      EXPECT_EQ(hit->b, "target");
    }
  }
  // Taken, its points are gone from where it stood (the held box rides with the hand); let go
  // elsewhere, they are still gone; the world itself does not change: standing, the target is
  // where it was seen.
  EXPECT_FALSE(world.collision(*aside, world.holding(*grasp, open)));
  EXPECT_FALSE(world.collision(*aside, world.holding(*grasp, open).released(open)));
  EXPECT_TRUE(world.collision(*aside, open));
}

/// A level plane at height z as the segmenter gives it for 2 mm depth noise: its surface 3
/// sigmas, its band the paper's 15 mm.
perception::Plane levelPlane(double z) {
  perception::Plane plane;
  plane.d = -z;
  plane.noise_m = 0.002;
  plane.surface_m = 0.006;
  plane.band_m = 0.015;
  return plane;
}

TEST(CollisionWorld, ASupportPlaneIsExactWhereTheOctreeIsCubes) {
  // A table top at 0.46 m ahead of the arm (2 mm depth noise, a point every 4 mm) with a flat
  // object (15 mm) standing on it. A top-down hand whose fingertips (the URDF's finger boxes end
  // 21.5 mm ahead of the tcp) are 1.5 mm above the table, beside the object: the octree's 1 cm
  // cubes of the table meet the fingers, the plane given as a support does not; the hand pushed
  // 3 mm into the table meets the support.
  std::mt19937_64 rng(9);
  std::normal_distribution<float> noise(0, 0.002f);
  perception::PointCloud cloud;
  for (double x = -0.3; x <= 0.3; x += 0.004)
    for (double y = 0.85; y <= 1.25; y += 0.004)
      cloud.points_V.emplace_back(x, y, 0.46f + noise(rng));
  for (double x = 0.1; x <= 0.2; x += 0.004)  // the flat object's top, 15 mm up
    for (double y = 1.0; y <= 1.05; y += 0.004) cloud.points_V.emplace_back(x, y, 0.475);
  const perception::Plane table = levelPlane(0.46);
  const Kinematics k = Kinematics::loadDefault();
  const Ur5Ik ik(k);
  const wire::ArmVector home = wire::armHome_rad();
  const CollisionWorld bare(k);
  const auto topDown = [&](double tips_z) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(-0.05, 1.0, tips_z + 0.0215);
    // The nearest branch free of the scooter and itself.
    for (const auto& q : ik.solveNear(X, home))
      if (!bare.collision(q, 0.04)) return q;
    ADD_FAILURE() << "no free IK branch at " << tips_z;
    return home;
  };
  CollisionScene seen{&cloud, home};
  const CollisionWorld cubes(k, seen);
  seen.supports = {table};
  const CollisionWorld exact(k, seen);
  const wire::ArmVector above = topDown(0.4615), into = topDown(0.457);
  const auto hit = cubes.collision(above, 0.04);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->b, "octree");
  EXPECT_FALSE(exact.collision(above, 0.04))
      << exact.collision(above, 0.04)->a << " / " << exact.collision(above, 0.04)->b;
  const auto into_hit = exact.collision(into, 0.04);
  ASSERT_TRUE(into_hit);
  EXPECT_EQ(into_hit->b, "support");
  // The table's surface left the octree; the object on it stayed.
  EXPECT_LT(exact.occupiedVoxels(), cubes.occupiedVoxels() / 10);
  EXPECT_GT(exact.occupiedVoxels(), 0u);
  // The boxes cover the table's 60 x 40 cm (5 cm cells) and no more than a cell beyond.
  double area = 0;
  for (const auto& box : exact.supportBoxes()) {
    area += 4 * box.half_extents.x() * box.half_extents.y();
    EXPECT_NEAR(box.X_VB.translation().z() + box.half_extents.z(), 0.46, 1e-9);
  }
  EXPECT_GT(area, 0.6 * 0.4 * 0.9);
  EXPECT_LT(area, 0.7 * 0.5);
}

TEST(CollisionWorld, NoSupportWhereTheRobotIs) {
  // A plane seen at the basket's floor (0.70 m) reaching under the arm at home and over the
  // scooter, as a shelf's plane in the kitchen takes in the scooter's own flat parts: the
  // supports keep out of the robot, and home stays free (before, a support box under the upper
  // arm at home failed every reach of 8.2).
  perception::PointCloud cloud;
  for (double x = -0.4; x <= 0.4; x += 0.004)
    for (double y = 0.2; y <= 1.4; y += 0.004) cloud.points_V.emplace_back(x, y, 0.70);
  const perception::Plane shelf = levelPlane(0.70);
  const Kinematics k = Kinematics::loadDefault();
  CollisionScene seen{&cloud, wire::armHome_rad()};
  seen.supports = {shelf};
  const CollisionWorld world(k, seen);
  EXPECT_FALSE(world.collision(wire::armHome_rad()))
      << world.collision(wire::armHome_rad())->a << " / "
      << world.collision(wire::armHome_rad())->b;
  EXPECT_FALSE(world.supportBoxes().empty());  // the part away from the robot is a support
}

TEST(CollisionWorld, ASupportEndsAtTheBoardsEdgeNotAtItsCell) {
  // A board whose far edge (y 1.53 m) and side (x 0.13 m) fall inside the 5 cm cells: the
  // boxes end at its points (a point every 4 mm), not up to a cell beyond, where a finger
  // reaching down in front of the board would meet a box that is not there; inside, the rows'
  // boxes meet. (Away from the arm's base, 0.75 m ahead at the board's height.)
  perception::PointCloud cloud;
  for (double x = -0.2; x <= 0.13; x += 0.004)
    for (double y = 1.2; y <= 1.53; y += 0.004) cloud.points_V.emplace_back(x, y, 0.69);
  const Kinematics k = Kinematics::loadDefault();
  CollisionScene seen{&cloud, wire::armHome_rad()};
  seen.supports = {levelPlane(0.69)};
  const CollisionWorld world(k, seen);
  ASSERT_FALSE(world.supportBoxes().empty());
  double area = 0, y_max = -1, x_max = -1;
  for (const auto& box : world.supportBoxes()) {
    area += 4 * box.half_extents.x() * box.half_extents.y();
    y_max = std::max(y_max, box.X_VB.translation().y() + box.half_extents.y());
    x_max = std::max(x_max, box.X_VB.translation().x() + box.half_extents.x());
  }
  EXPECT_NEAR(y_max, 1.53, 0.004);
  EXPECT_NEAR(x_max, 0.13, 0.004);
  // No gaps between the rows: the area the points span (x from -0.2 m, the float steps leaving
  // the last column at 0.128 m; y from 1.2 to 1.528 m), less the first column, which falls in the
  // cell before, of too few points to be surface.
  const double spanned = (0.128 - (-0.2 + 0.004)) * (1.528 - 1.2);
  EXPECT_NEAR(area, spanned, spanned * 0.01);
}

TEST(CollisionWorld, AHeldObjectsOwnPointsMakeNoSupport) {
  // Held for a place: a bowl's flat bottom (10 x 10 cm, a point every 4 mm) carried at the
  // height of a shelf's board seen elsewhere (a plane at 0.69 m, 40 cm to its left). The plane
  // covers the board, not the bowl: a support box in the held object collides with it wherever
  // the arm goes (8.3's "target / support at 0%"). The same box standing on a table (a pick's
  // target): the table's points around and under it are the support's.
  perception::PointCloud cloud;
  for (double x = -0.6; x <= -0.3; x += 0.004)
    for (double y = 1.0; y <= 1.3; y += 0.004) cloud.points_V.emplace_back(x, y, 0.69);
  OrientedBox bowl;
  bowl.X_VB.translation() = Eigen::Vector3d(0.1, 1.1, 0.72);
  bowl.half_extents = Eigen::Vector3d(0.05, 0.05, 0.03);
  for (double x = 0.05; x <= 0.15; x += 0.004)
    for (double y = 1.05; y <= 1.15; y += 0.004) cloud.points_V.emplace_back(x, y, 0.69);
  const Kinematics k = Kinematics::loadDefault();
  CollisionScene seen{&cloud, wire::armHome_rad(), bowl};
  seen.supports = {levelPlane(0.69)};
  const CollisionWorld standing(k, seen);
  seen.target_held = true;
  const CollisionWorld held(k, seen);
  const auto boxesOver = [](const CollisionWorld& w, double x_lo, double x_hi) {
    int n = 0;
    for (const auto& box : w.supportBoxes()) {
      const double x = box.X_VB.translation().x();
      n += x + box.half_extents.x() > x_lo && x - box.half_extents.x() < x_hi;
    }
    return n;
  };
  EXPECT_EQ(boxesOver(held, 0.05, 0.15), 0);
  EXPECT_GT(boxesOver(held, -0.6, -0.3), 0);  // the board's are a support
  EXPECT_GT(boxesOver(standing, 0.05, 0.15), 0);
  double under = 0;  // the standing target's footprint is covered
  for (const auto& box : standing.supportBoxes())
    if (box.X_VB.translation().x() > 0) under += 4 * box.half_extents.x() * box.half_extents.y();
  EXPECT_GT(under, 0.8 * 0.1 * 0.1);  // (the edge cells of too few points aside)
}

TEST(CollisionWorld, APointOnTheArmOrTheScooterIsOnTheRobot) {
  const Kinematics k = Kinematics::loadDefault();
  const CollisionWorld world(k);
  const Eigen::Vector3d hand =
      k.linkPose("tcp", wire::armHome_rad()) * Eigen::Vector3d(0, 0, -0.08);  // the gripper's body
  const Eigen::Vector3d wrist = k.linkPose("wrist_2_link", wire::armHome_rad()).translation();
  EXPECT_TRUE(world.onRobot(wrist, wire::armHome_rad(), 0.03));
  EXPECT_TRUE(world.onRobot(hand, wire::armHome_rad(), 0.03));
  EXPECT_FALSE(world.onRobot(Eigen::Vector3d(0, 1.5, 0.8), wire::armHome_rad(),
                             0.03));  // over a table ahead
  // The arm elsewhere: its old place is free.
  wire::ArmVector turned = wire::armHome_rad();
  turned[0] += 1.2;
  EXPECT_FALSE(world.onRobot(wrist, turned, 0.03));
  // The many-point form (link poses computed once) answers alike.
  const auto at_home = world.onRobotAt(wire::armHome_rad()), at_turned = world.onRobotAt(turned);
  EXPECT_TRUE(at_home(wrist, 0.03));
  EXPECT_TRUE(at_home(hand, 0.03));
  EXPECT_FALSE(at_home(Eigen::Vector3d(0, 1.5, 0.8), 0.03));
  EXPECT_FALSE(at_turned(wrist, 0.03));
}

// The self filter over a whole cloud (what the segmenter ignores) agrees point by point with
// onRobot at the self filter's padding, give or take the voxel it decides at a time: the points
// on the arm and the scooter in, those over a table ahead out.
TEST(CollisionWorld, TheRobotsPointsOfACloudAreWhatOnRobotSays) {
  const Kinematics k = Kinematics::loadDefault();
  const CollisionWorld world(k);
  const wire::ArmVector q = wire::armHome_rad();
  perception::PointCloud cloud;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> x(-0.6f, 0.6f), y(-0.6f, 1.6f), z(0.0f, 1.6f);
  for (int i = 0; i < 20000; ++i) cloud.points_V.emplace_back(x(rng), y(rng), z(rng));
  const Eigen::Vector3d wrist = k.linkPose("wrist_2_link", q).translation();
  cloud.points_V.push_back(wrist.cast<float>());
  cloud.points_V.emplace_back(0.0f, 1.5f, 0.8f);  // over a table ahead
  cloud.points_V.emplace_back(std::nanf(""), 0.0f, 0.0f);
  const std::vector<bool> robot = world.robotPoints(cloud, q);
  ASSERT_EQ(robot.size(), cloud.size());
  EXPECT_TRUE(robot[20000]);
  EXPECT_FALSE(robot[20001]);
  EXPECT_FALSE(robot[20002]);
  const double pad = world.params().self_filter_padding_m, voxel = world.params().voxel_m;
  int on = 0, disagree = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d p = cloud.points_V[i].cast<double>();
    on += robot[i];
    // Away from the boundary by more than a voxel's diagonal, the two answer alike.
    const bool inner = world.onRobot(p, q, pad - std::sqrt(3.0) * voxel);
    const bool outer = world.onRobot(p, q, pad + std::sqrt(3.0) * voxel);
    if ((inner && !robot[i]) || (!outer && robot[i])) ++disagree;
  }
  EXPECT_EQ(disagree, 0);
  EXPECT_GT(on, 500);  // the scooter and the seated user fill much of the box sampled
  EXPECT_LT(on, 20000 - 5000);
}

// Held for a drive and a place, the object is carried upright: a configuration that tips it
// more than held_max_tilt_deg is no better than one that collides.
TEST(CollisionWorld, AnObjectHeldUprightMayNotBeTippedOver) {
  const Kinematics k = Kinematics::loadDefault();
  const wire::ArmVector q = wire::armHome_rad();
  OrientedBox box;
  box.X_VB.translation() = k.linkPose("tcp", q).translation();
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.05);
  const CollisionWorld world(k, {nullptr, q, box});
  Hand hand;
  auto tilted = [&](const wire::ArmVector& at) {
    const auto hit = world.collision(at, hand);
    return hit && hit->b == "tilted";
  };
  wire::ArmVector tipped = q;
  tipped[4] += 1.3;  // wrist 2: the hand swings the object over
  const double tip = std::acos(std::abs(
      (k.linkPose("tcp", q).linear().transpose() * k.linkPose("tcp", tipped).linear())(2, 2)));
  ASSERT_GT(tip, 0.9);  // the test's premise: wrist 2 tips the tool here
  hand = world.holding(q, 0.02, true);
  EXPECT_FALSE(tilted(q));
  EXPECT_TRUE(tilted(tipped));
  hand = world.holding(q, 0.02, false);  // dropped into the basket soon: it may tip
  EXPECT_FALSE(tilted(tipped));
}

TEST(OrientedBox, FitsARotatedSegment) {
  perception::PointCloud seg;
  const double yaw = 0.4;
  for (int i = -20; i <= 20; ++i)
    for (int j = -5; j <= 5; ++j)
      for (int k = 0; k <= 10; ++k) {
        const double u = 0.004 * i, v = 0.004 * j;
        seg.points_V.emplace_back(static_cast<float>(std::cos(yaw) * u - std::sin(yaw) * v + 0.1),
                                  static_cast<float>(std::sin(yaw) * u + std::cos(yaw) * v + 1.0),
                                  static_cast<float>(0.5 + 0.01 * k));
      }
  const OrientedBox b = OrientedBox::aroundSegment(seg);
  EXPECT_NEAR(b.half_extents.x(), 0.08, 0.003);
  EXPECT_NEAR(b.half_extents.y(), 0.02, 0.003);
  EXPECT_NEAR(b.half_extents.z(), 0.05, 0.003);
  EXPECT_NEAR(
      std::abs(b.X_VB.linear().col(0).dot(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0))), 1,
      1e-3);
  EXPECT_TRUE(b.X_VB.translation().isApprox(Eigen::Vector3d(0.1, 1.0, 0.55), 1e-3));
}

}  // namespace
}  // namespace scooter::motion
