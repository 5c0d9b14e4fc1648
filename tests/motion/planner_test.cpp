#include "scooter/motion/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

namespace scooter::motion {
namespace {

/// A top-down tcp pose at (x, y, z).
Eigen::Isometry3d down(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// Whether the path collides anywhere when checked every 1 mm of robot motion and 0.5 deg.
bool collidesDensely(const CollisionWorld& world, const JointPath& path, double opening) {
  constexpr double kLever[6] = {1.15, 1.15, 0.75, 0.40, 0.35, 0.30};
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const wire::ArmVector d = path[i + 1] - path[i];
    double move = 0;
    for (int j = 0; j < 6; ++j) move += kLever[j] * std::abs(d[j]);
    const int n =
        std::max({1, static_cast<int>(std::ceil(move / 0.001)),
                  static_cast<int>(std::ceil(d.cwiseAbs().maxCoeff() / (0.5 * M_PI / 180)))});
    for (int k = 0; k <= n; ++k)
      if (world.collides(path[i] + d * (static_cast<double>(k) / n), opening)) return true;
  }
  return false;
}

struct Fixture {
  Kinematics k = Kinematics::loadDefault();
  Ur5Ik ik{k};
  wire::ArmVector solve(const CollisionWorld& world, const Eigen::Isometry3d& X,
                        const wire::ArmVector& near = wire::armHome_rad()) const {
    for (const auto& q : ik.solveNear(X, near))
      if (!world.collides(q)) return q;
    ADD_FAILURE() << "no free IK solution at " << X.translation().transpose();
    return wire::armHome_rad();
  }
};

TEST(MotionPlanner, GoesAroundAWallAndTheSameSeedGivesTheSamePath) {
  Fixture f;
  // A wall (1 cm points) across x = 0 in front of the robot, 1.0 .. 1.3 m ahead, up to 0.8 m.
  perception::PointCloud wall;
  for (double y = 1.0; y <= 1.3; y += 0.01)
    for (double z = 0.30; z <= 0.80; z += 0.01)
      wall.points_V.emplace_back(0.0f, static_cast<float>(y), static_cast<float>(z));
  const CollisionWorld world(f.k, {&wall, wire::armHome_rad()});
  const wire::ArmVector a = f.solve(world, down(-0.25, 1.15, 0.6));
  const wire::ArmVector b = f.solve(world, down(0.25, 1.15, 0.6), a);  // the same IK branch
  PlannerParams params;
  params.seed = 11;
  MotionPlanner planner(f.ik, world, params);
  ASSERT_FALSE(planner.segmentFree(a, b, Hand{0.0425})) << "the line must cross the wall";
  const std::size_t before = world.checks();
  const PathResult r = planner.planJoint(a, b, Hand{0.0425}, 1);
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_TRUE(r.used_sampling);
  std::printf("around the wall: %zu waypoints, %zu collision checks\n", r.path.size(),
              world.checks() - before);
  EXPECT_TRUE(r.path.front().isApprox(a));
  EXPECT_TRUE(r.path.back().isApprox(b));
  EXPECT_FALSE(collidesDensely(world, r.path, 0.0425));
  // Reproducible: same seed and salt, same path; the trajectory respects the limits.
  const PathResult again = planner.planJoint(a, b, Hand{0.0425}, 1);
  ASSERT_EQ(again.path.size(), r.path.size());
  for (std::size_t i = 0; i < r.path.size(); ++i) EXPECT_EQ(again.path[i], r.path[i]);
  const wire::JointTrajectory t = planner.timeParameterise(r.path);
  ASSERT_GE(t.points.size(), 3u);
  EXPECT_TRUE(t.points.back().q_rad.isApprox(b));
  for (std::size_t i = 1; i < t.points.size(); ++i) {
    const double dt = t.points[i].t_s - t.points[i - 1].t_s;
    ASSERT_GT(dt, 0);
    EXPECT_LE(t.points[i].qd_radps.cwiseAbs().maxCoeff(), params.max_velocity_radps + 1e-9);
    EXPECT_LE((t.points[i].qd_radps - t.points[i - 1].qd_radps).cwiseAbs().maxCoeff() / dt,
              params.max_acceleration_radps2 * 1.05);
    EXPECT_LE(((t.points[i].q_rad - t.points[i - 1].q_rad) / dt).cwiseAbs().maxCoeff(),
              params.max_velocity_radps * 1.05);
  }
}

TEST(MotionPlanner, ToAnyOfSeveralGoalsTheLineFirstThenOneQueryTowardAll) {
  Fixture f;
  perception::PointCloud wall;  // as above: across x = 0, 1.0 .. 1.3 m ahead, up to 0.8 m
  for (double y = 1.0; y <= 1.3; y += 0.01)
    for (double z = 0.30; z <= 0.80; z += 0.01)
      wall.points_V.emplace_back(0.0f, static_cast<float>(y), static_cast<float>(z));
  const CollisionWorld world(f.k, {&wall, wire::armHome_rad()});
  const wire::ArmVector a = f.solve(world, down(-0.25, 1.15, 0.6));
  const wire::ArmVector b = f.solve(world, down(0.25, 1.15, 0.6), a);
  const wire::ArmVector b2 = f.solve(world, down(0.25, 1.05, 0.5), a);
  const wire::ArmVector near = f.solve(world, down(-0.25, 1.05, 0.5), a);  // same side as a
  PlannerParams params;
  params.seed = 11;
  MotionPlanner planner(f.ik, world, params);
  ASSERT_FALSE(planner.segmentFree(a, b, Hand{0.0425}));
  ASSERT_FALSE(planner.segmentFree(a, b2, Hand{0.0425}));
  ASSERT_TRUE(planner.segmentFree(a, near, Hand{0.0425}));
  // One goal: exactly planJoint's path.
  const PathResult one = planner.planJointToAny(a, {b}, Hand{0.0425}, 1),
                   joint = planner.planJoint(a, b, Hand{0.0425}, 1);
  ASSERT_TRUE(one.ok()) << one.detail;
  ASSERT_EQ(one.path.size(), joint.path.size());
  for (std::size_t i = 0; i < one.path.size(); ++i) EXPECT_EQ(one.path[i], joint.path[i]);
  // A free line to a later goal wins over sampling toward an earlier one.
  const PathResult line = planner.planJointToAny(a, {b, near}, Hand{0.0425}, 1);
  ASSERT_TRUE(line.ok()) << line.detail;
  EXPECT_FALSE(line.used_sampling);
  EXPECT_TRUE(line.path.back().isApprox(near));
  // Both behind the wall: one query, within one budget, ends at one of them, free, reproducible.
  const std::size_t before = world.checks();
  const PathResult both = planner.planJointToAny(a, {b, b2}, Hand{0.0425}, 3);
  ASSERT_TRUE(both.ok()) << both.detail;
  EXPECT_TRUE(both.used_sampling);
  EXPECT_LE(world.checks() - before, static_cast<std::size_t>(params.check_budget) + 2000u);
  EXPECT_TRUE(both.path.back().isApprox(b) || both.path.back().isApprox(b2));
  EXPECT_TRUE(both.path.front().isApprox(a));
  EXPECT_FALSE(collidesDensely(world, both.path, 0.0425));
  const PathResult again = planner.planJointToAny(a, {b, b2}, Hand{0.0425}, 3);
  ASSERT_EQ(again.path.size(), both.path.size());
  for (std::size_t i = 0; i < both.path.size(); ++i) EXPECT_EQ(again.path[i], both.path[i]);
  EXPECT_THROW(planner.planJointToAny(a, {}, Hand{0.0425}, 3), std::invalid_argument);
}

TEST(MotionPlanner, AnEnclosedGoalFailsWithinTheBudget) {
  Fixture f;
  CollisionWorldParams tight;
  tight.self_filter_padding_m = 0.01;
  const CollisionWorld free_world(f.k, {}, tight);
  const Eigen::Isometry3d X_goal = down(0.0, 1.1, 0.6);
  const wire::ArmVector goal = f.solve(free_world, X_goal);
  // A closed box (1 cm points) around the hand at the goal; the self filter cuts the snug hole
  // the wrist passes through at the goal, too small for the open hand.
  perception::PointCloud cage;
  const Eigen::Vector3d c = X_goal.translation() + Eigen::Vector3d(0, 0, 0.05);
  const double h = 0.16;
  for (double u = -h; u <= h + 1e-9; u += 0.01)
    for (double v = -h; v <= h + 1e-9; v += 0.01)
      for (int axis = 0; axis < 3; ++axis)
        for (double side : {-h, h}) {
          Eigen::Vector3d p;
          p[axis] = side, p[(axis + 1) % 3] = u, p[(axis + 2) % 3] = v;
          cage.points_V.push_back((c + p).cast<float>());
        }
  const CollisionWorld world(f.k, {&cage, goal}, tight);
  ASSERT_FALSE(world.collides(goal))
      << world.collision(goal)->a << " / " << world.collision(goal)->b;
  ASSERT_FALSE(world.collides(wire::armHome_rad()));
  PlannerParams params;
  params.check_budget = 3000;
  MotionPlanner planner(f.ik, world, params);
  const std::size_t before = world.checks();
  const PathResult r = planner.planJoint(wire::armHome_rad(), goal, Hand{0.0425}, 7);
  EXPECT_EQ(r.failure, PlanFailure::kBudget) << r.detail;
  EXPECT_FALSE(r.ok());
  // Stops on the count (one motion check may overrun it by its own steps).
  EXPECT_LE(world.checks() - before, 3000u + 2000u);
  // Toward the enclosed goal and a free one: the free one's line, at once.
  wire::ArmVector open_goal = wire::armHome_rad();
  open_goal[5] += 1.0;  // the hand turned about its axis at home: far from the cage
  ASSERT_FALSE(world.collides(open_goal))
      << world.collision(open_goal)->a << " / " << world.collision(open_goal)->b;
  ASSERT_TRUE(planner.segmentFree(wire::armHome_rad(), open_goal, Hand{0.0425}));
  const PathResult either =
      planner.planJointToAny(wire::armHome_rad(), {goal, open_goal}, Hand{0.0425}, 7);
  ASSERT_TRUE(either.ok()) << either.detail;
  EXPECT_TRUE(either.path.back().isApprox(open_goal));
}

TEST(MotionPlanner, CartesianLinesKeepTheToolStraight) {
  Fixture f;
  const CollisionWorld world(f.k);
  const wire::ArmVector a = f.solve(world, down(0.1, 1.05, 0.7));
  MotionPlanner planner(f.ik, world);
  const PathResult r = planner.planCartesian(a, down(0.1, 1.05, 0.55), Hand{0.0425});
  ASSERT_TRUE(r.ok()) << r.detail;
  EXPECT_GE(r.path.size(), 30u);  // 15 cm in 5 mm steps
  for (const auto& q : r.path) {
    const Eigen::Vector3d p = f.ik.forward(q).translation();
    EXPECT_NEAR(p.x(), 0.1, 1e-6);
    EXPECT_NEAR(p.y(), 1.05, 1e-6);
  }
  // Into a table: the line stops with a collision.
  perception::PointCloud table;
  for (double x = -0.3; x <= 0.5; x += 0.01)
    for (double y = 0.85; y <= 1.35; y += 0.01) table.points_V.emplace_back(x, y, 0.55);
  const CollisionWorld blocked(f.k, {&table, wire::armHome_rad()});
  MotionPlanner blocked_planner(f.ik, blocked);
  EXPECT_EQ(blocked_planner.planCartesian(a, down(0.1, 1.05, 0.52), Hand{0.0425}).failure,
            PlanFailure::kCollision);
}

// On a shelf (69 cm, the next board 26 cm above; the kitchen's bookshelf has 31 cm): the full
// 20 cm lift would put the held object's top (0.79 m) into the board, whatever the arm;
// the planner lifts as far as it fits and carries the object out from there, the hand turned
// to point down into the basket (pointing forward, as it took the object, it fits nowhere).
TEST(MotionPlanner, LiftsAsFarAsTheBoardAboveAllows) {
  Fixture f;
  perception::PointCloud shelf;
  for (double x = -0.4; x <= 0.4; x += 0.01)
    for (double y = 1.17; y <= 1.55; y += 0.01)
      for (double z : {0.69, 0.95}) shelf.points_V.emplace_back(x, y, z);
  OrientedBox box;
  box.X_VB.translation() = Eigen::Vector3d(0.0, 1.25, 0.74);
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.05);
  // From the front: approach along V y, closing along V x, the hand axis down.
  grasping::Grasp g;
  g.X_VG.linear() << 0, 1, 0, 1, 0, 0, 0, 0, -1;  // columns: approach, closing, hand axis
  g.X_VG.translation() = box.X_VB.translation();
  g.width_m = 0.04;
  for (double board : {0.95, 2.0}) {
    SCOPED_TRACE(board);
    perception::PointCloud cloud;
    for (const auto& p : shelf.points_V)
      if (p.z() < 0.9 || board < 1.5) cloud.points_V.push_back(p);
    const CollisionWorld world(f.k, {&cloud, wire::armHome_rad(), box});
    ReachableGrasp r;
    r.grasp = g;
    r.q_grasp = f.solve(world, tcpPose(g));
    r.q_pre = f.solve(world, preGraspPose(g, 0.08), r.q_grasp);
    const std::vector<ReachableGrasp> reachable = {r};
    const MotionPlanner planner(f.ik, world);
    const TaskPlan plan = planner.planPickAndDrop(reachable, wire::armHome_rad(), box);
    ASSERT_TRUE(plan.ok()) << plan.detail;
    const auto lift = std::find_if(plan.steps.begin(), plan.steps.end(),
                                   [](const auto& s) { return s.step == TaskStep::Step::kLift; });
    ASSERT_NE(lift, plan.steps.end());
    const double up = f.ik.forward(lift->trajectory.points.back().q_rad).translation().z() - 0.74;
    if (board < 1.5) {
      EXPECT_LT(up, 0.20);
      EXPECT_GE(up, PlannerParams{}.min_lift_m - 1e-6);
    } else {
      EXPECT_NEAR(up, 0.20, 1e-6);  // nothing above: the full lift
    }
  }
}

TEST(MotionPlanner, PlacesAHeldObjectOnATableAndBacksAway) {
  Fixture f;
  // A table top (1 cm points) at 0.46 m; the held box (4 x 4 x 10 cm) hangs from a top-down
  // hand 5 cm above its centre, taken from the table's left; placed on its right.
  perception::PointCloud table;
  for (double x = -0.4; x <= 0.4; x += 0.01)
    for (double y = 0.85; y <= 1.35; y += 0.01) table.points_V.emplace_back(x, y, 0.46);
  OrientedBox box;
  box.X_VB.translation() = Eigen::Vector3d(-0.2, 1.05, 0.51 + 0.015);
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.05 - 0.015);  // the segment misses the bottom
  const CollisionWorld world(f.k, {&table, wire::armHome_rad(), box});
  const Eigen::Isometry3d X_grasp = down(-0.2, 1.05, 0.56);
  const wire::ArmVector q_grasp = f.solve(world, X_grasp);
  MotionPlanner planner(f.ik, world);
  const Eigen::Isometry3d X_place = placePose(X_grasp, 0.46, {0.2, 1.1, 0.46});
  const TaskPlan plan =
      planner.planPlace(q_grasp, X_place, world.holding(q_grasp, 0.02), wire::armHome_rad());
  ASSERT_TRUE(plan.ok()) << plan.detail;
  std::vector<std::string> names;
  for (const auto& s : plan.steps) names.push_back(name(s.step));
  EXPECT_EQ(names,
            (std::vector<std::string>{"carry", "lower", "release", "wait", "retreat", "home"}));
  // The lowered tcp is at the place pose; the retreat backs 10 cm up.
  const auto& lower = plan.steps[1].trajectory.points.back().q_rad;
  EXPECT_LT((f.ik.forward(lower).translation() - X_place.translation()).norm(), 1e-6);
  const auto& back = plan.steps[4].trajectory.points.back().q_rad;
  EXPECT_NEAR(f.ik.forward(back).translation().z(), X_place.translation().z() + 0.10, 1e-6);
  EXPECT_TRUE(plan.steps[5].trajectory.points.back().q_rad.isApprox(wire::armHome_rad()));
}

// A shelf: the held box (4 x 4 x 10 cm) in a level hand pointing ahead, to be set down on a
// board at 0.90 m with the next board at 1.11 m. From above, the box would meet the next board 10
// cm over the spot; the hand comes from the front instead, 10 cm back along its approach, and
// slides in.
TEST(MotionPlanner, PlacesUnderABoardFromTheFront) {
  Fixture f;
  perception::PointCloud shelf;
  for (double x = 0.0; x <= 0.4; x += 0.01)  // the shelf to the right; the box was taken at left
    for (double y = 1.05; y <= 1.4; y += 0.01) {
      shelf.points_V.emplace_back(x, y, 0.90);
      if (y >= 1.15) shelf.points_V.emplace_back(x, y, 1.11);  // the next board, set back
    }
  OrientedBox box;
  box.X_VB.translation() = Eigen::Vector3d(-0.15, 1.2, 0.96);
  box.half_extents = Eigen::Vector3d(0.02, 0.02, 0.05);
  const CollisionWorld world(f.k, {&shelf, wire::armHome_rad(), box});
  Eigen::Isometry3d X_grasp = Eigen::Isometry3d::Identity();  // approach +y, closing along x
  X_grasp.linear().col(0) = Eigen::Vector3d::UnitZ();
  X_grasp.linear().col(1) = Eigen::Vector3d::UnitX();
  X_grasp.linear().col(2) = Eigen::Vector3d::UnitY();
  X_grasp.translation() = box.X_VB.translation();
  const wire::ArmVector q_grasp = f.solve(world, X_grasp);
  const MotionPlanner planner(f.ik, world);
  const Eigen::Isometry3d X_place = placePose(X_grasp, 0.89, {0.15, 1.2, 0.90});
  const TaskPlan plan =
      planner.planPlace(q_grasp, X_place, world.holding(q_grasp, 0.04, true), wire::armHome_rad());
  ASSERT_TRUE(plan.ok()) << plan.detail;
  ASSERT_GE(plan.steps.size(), 2u);
  ASSERT_EQ(plan.steps[1].step, TaskStep::Step::kLower);
  const Eigen::Vector3d from =
      f.ik.forward(plan.steps[1].trajectory.points.front().q_rad).translation();
  const double back = PlannerParams{}.place_approach_m;
  EXPECT_LT((from - (X_place.translation() - back * Eigen::Vector3d::UnitY())).norm(), 1e-3)
      << from.transpose();
}

// Placing as a person places: a bottle held from the side (a level hand pointing ahead, the
// bottle's axis 4 cm deeper in the hand than the tcp) goes down with its centre, not the tcp, over
// the spot on a table; the hand may turn about the vertical but stays level (the bottle upright).
TEST(MotionPlanner, PlacesASideHeldObjectCentredOverTheSpot) {
  Fixture f;
  perception::PointCloud table;  // a counter top at 0.90 m to the right; the bottle was at left
  for (double x = 0.0; x <= 0.4; x += 0.01)
    for (double y = 1.05; y <= 1.4; y += 0.01) table.points_V.emplace_back(x, y, 0.90);
  Eigen::Isometry3d X_grasp = Eigen::Isometry3d::Identity();  // approach +y, closing along x
  X_grasp.linear().col(0) = Eigen::Vector3d::UnitZ();
  X_grasp.linear().col(1) = Eigen::Vector3d::UnitX();
  X_grasp.linear().col(2) = Eigen::Vector3d::UnitY();
  X_grasp.translation() = Eigen::Vector3d(-0.15, 1.16, 1.00);
  OrientedBox bottle;  // 7 cm across, 20 cm tall, standing on a 0.90 m surface, 4 cm beyond the tcp
  bottle.X_VB.translation() = Eigen::Vector3d(-0.15, 1.20, 1.00);
  bottle.half_extents = Eigen::Vector3d(0.035, 0.035, 0.10);
  const Eigen::Isometry3d X_TcpB = X_grasp.inverse() * bottle.X_VB;
  const Eigen::Vector3d spot(0.2, 1.25, 0.90);
  const double clearance = 0.003;  // let go this far above the surface (WorkflowParams)
  const std::vector<Eigen::Isometry3d> poses = placePoses(X_grasp, 0.90 - clearance, spot, X_TcpB);
  ASSERT_EQ(poses.size(), 8u);
  EXPECT_TRUE(poses[0].linear().isApprox(X_grasp.linear()));  // the grasp's orientation first
  for (const auto& X : poses) {
    const Eigen::Vector3d centre = (X * X_TcpB).translation();
    EXPECT_NEAR((centre - spot).head<2>().norm(), 0, 1e-9);
    EXPECT_NEAR(X.linear().col(0).z(), 1, 1e-9);  // the hand's x (the bottle's axis) vertical
    EXPECT_NEAR(X.translation().z(), 1.00 + clearance, 1e-9);  // the grasp's height, and the gap
  }
  // The tcp alone at the spot (the paper's rule) would leave the bottle 4 cm off it.
  EXPECT_NEAR(((placePose(X_grasp, 0.90, spot) * X_TcpB).translation() - spot).head<2>().norm(),
              0.04, 1e-9);
  // The table as the segmenter gives it, a plane (the place's world holds the surfaces so).
  perception::Plane top;
  top.d = -0.90;
  top.noise_m = 0.002;
  top.surface_m = 0.006;
  top.band_m = 0.015;
  CollisionScene seen{&table, wire::armHome_rad(), bottle};
  seen.target_held = true;
  seen.supports = {top};
  const CollisionWorld world(f.k, seen);
  const wire::ArmVector q_grasp = f.solve(world, X_grasp);
  const MotionPlanner planner(f.ik, world);
  const TaskPlan plan =
      planner.planPlace(q_grasp, poses, world.holding(q_grasp, 0.035, true), wire::armHome_rad());
  ASSERT_TRUE(plan.ok()) << plan.detail;
  ASSERT_EQ(plan.steps[1].step, TaskStep::Step::kLower);
  const Eigen::Isometry3d X_low = f.ik.forward(plan.steps[1].trajectory.points.back().q_rad);
  EXPECT_LT(((X_low * X_TcpB).translation() - spot).head<2>().norm(), 0.02);
}

}  // namespace
}  // namespace scooter::motion
