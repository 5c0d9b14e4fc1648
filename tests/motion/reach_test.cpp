#include "scooter/motion/reach.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/ur5_ik.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::motion {
namespace {

const Kinematics& robot() {
  static const Kinematics k = Kinematics::loadDefault();
  return k;
}

/// The mount the twin had before models/README.md derived today's (flange 0.45 m on a pedestal
/// box, 0.70 m ahead: a guess): the project's URDF with that mount.
const Kinematics& guessedMount() {
  static const Kinematics k =
      Kinematics::loadUrdf(wire::projectRoot() / "tests" / "data" / "ur5_2f85_mount_045.urdf");
  return k;
}

/// Whether a surface of every height in q has a reachable hand at every distance of q.
std::string unreachedSurfaces(const Kinematics& k, const ReachQuery& q) {
  const ReachTable table = reachTable(k, q);
  std::string out;
  for (double h : q.heights_m)
    for (double d : q.ahead_m) {
      int reachable = 0;
      for (const ReachCell& c : table.cells)
        if (c.height_m == h && c.ahead_m == d && !c.over_edge) reachable += c.reachable;
      if (reachable == 0)
        out += std::to_string(h).substr(0, 4) + " m at " + std::to_string(d).substr(0, 4) + " m; ";
    }
  return out;
}

TEST(Reach, APoseOfTheTableIsTheHandAskedFor) {
  const Eigen::Isometry3d X = reachPose(robot(), 0.87, 0.5, HandOrientation::kTopDown, 0.0, 0.10);
  const Eigen::Vector3d base = robot().linkPose("base_link", wire::armHome_rad()).translation();
  EXPECT_NEAR(X.translation().z(), 0.97, 1e-12);
  EXPECT_NEAR(X.translation().y() - base.y(), 0.5, 1e-12);
  EXPECT_NEAR(X.linear().col(2).z(), -1, 1e-12);  // the tcp's z is the approach: down
  const Eigen::Isometry3d side =
      reachPose(robot(), 0.87, 0.5, HandOrientation::kTilted45, M_PI / 3, 0.10);
  EXPECT_NEAR(side.linear().col(2).z(), -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR((side.linear().transpose() * side.linear() - Eigen::Matrix3d::Identity()).norm(), 0,
              1e-12);
}

// Each reachable cell has a turn with an IK solution whose forward kinematics is the pose asked
// for (position and the approach axis) and that is free of collisions with the scooter and the
// arm itself (a world without the surface): the filter's verdict re-checked with the IK and the
// collision world called directly.
TEST(Reach, EveryReachableCellIsReachedByForwardKinematics) {
  ReachQuery q;
  q.heights_m = {0.46, 1.08};
  q.ahead_m = {0.4, 0.6};
  q.rotations = 2;
  const ReachTable table = reachTable(robot(), q);
  ASSERT_EQ(table.cells.size(), 2u * 2u * 3u);
  const Ur5Ik ik(robot());
  const CollisionWorld bare(robot());
  int checked = 0;
  for (const ReachCell& c : table.cells) {
    if (c.reachable == 0) continue;
    bool found = false;
    for (int k = 0; k < q.rotations && !found; ++k) {
      const Eigen::Isometry3d X =
          reachPose(robot(), c.height_m, c.ahead_m, c.orientation, M_PI * k / q.rotations, 0.10);
      for (const auto& sol : ik.solve(X)) {
        const Eigen::Isometry3d tcp = robot().linkPose("tcp", sol);
        if ((tcp.translation() - X.translation()).norm() < 1e-6 &&
            tcp.linear().col(2).dot(X.linear().col(2)) > 1 - 1e-9 && !bare.collides(sol))
          found = true;
      }
    }
    EXPECT_TRUE(found) << c.height_m << " m, " << c.ahead_m << " m, " << name(c.orientation);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// The paper's robot picked and placed on every surface of 8.3, from the ground up to the 108 cm
// table, from where the user parks (the object about 0.4-0.5 m ahead of the arm's base): each
// surface has a reachable hand at both distances, top-down or at 45 degrees (models/README.md).
// The derived mount (the twin's) meets it; the guessed one it replaced (flange 0.45 m) does not,
// above 0.87 m.
TEST(Reach, EverySurfaceOfTheKitchenIsReachableFromTheDerivedMountNotFromTheGuessedOne) {
  ReachQuery q;
  q.ahead_m = {0.4, 0.5};
  q.orientations = {HandOrientation::kTopDown, HandOrientation::kTilted45};
  EXPECT_EQ(unreachedSurfaces(robot(), q), "");
  EXPECT_NEAR(robot().linkPose("base_link", wire::armHome_rad()).translation().z(), 0.70, 1e-9);
  const std::string guessed = unreachedSurfaces(guessedMount(), q);
  EXPECT_NE(guessed.find("1.08 m at 0.50 m"), std::string::npos) << guessed;
  EXPECT_NE(guessed.find("1.00 m at 0.40 m"), std::string::npos) << guessed;
}

// The expert's top-down ceiling (twin::ExpertUser::PlaceIntent::top_down_reach_m): the highest
// tcp of the table's top-down column at a distance, as the whole column in 1 cm steps gives it
// (the function scans in 5 cm steps and refines: no gap may hide a higher reach), a 45 degree
// hand reaching there; farther ahead the arm reaches less high.
TEST(Reach, TheTopDownReachIsTheTopDownColumnsHighestTcp) {
  const double at_half_m = topDownReach_m(robot(), 0.5);
  ASSERT_TRUE(std::isfinite(at_half_m));
  ReachQuery column;
  column.heights_m.clear();
  for (int cm = 80; cm <= 130; ++cm) column.heights_m.push_back(cm / 100.0);
  column.ahead_m = {0.5};
  column.orientations = {HandOrientation::kTopDown};
  double highest = 0;
  for (const ReachCell& cell : reachTable(robot(), column).cells)
    if (cell.reachable > 0) highest = cell.height_m + column.tcp_above_m;
  EXPECT_NEAR(at_half_m, highest, 1e-9);
  ReachQuery tilted = column;
  tilted.heights_m = {at_half_m - tilted.tcp_above_m + 0.01};
  tilted.orientations = {HandOrientation::kTilted45};
  EXPECT_GT(reachTable(robot(), tilted).cells.front().reachable, 0);  // 1 cm over the ceiling
  EXPECT_GT(topDownReach_m(robot(), 0.4), at_half_m);
  // On the derived mount (models/README.md): 1.10 m, the 100 cm board's top-down cell.
  EXPECT_NEAR(at_half_m, 1.10, 0.005);
}

}  // namespace
}  // namespace scooter::motion
