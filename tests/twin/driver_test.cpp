// Driving tests: the user parks the scooter in front of each kitchen surface from Start Point 1,
// in physics, within tolerance, and the drive's time and path are what a 0.5 m/s scooter takes.
// Label: physics.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "scooter/twin/driver.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

std::shared_ptr<const SceneModel> kitchen() {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  return SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_insitu.xml",
                          {catalogue.get("soda_can")});
}

TEST(Driver, ParkingPoseFacesTheSurfaceFromItsFrontEdge) {
  const auto scene = kitchen();
  for (const char* name : {"table73", "table31", "shelf_top", "shelf_middle"}) {
    SCOPED_TRACE(name);
    const Surface& s = scene->surface(name);
    const Pose2d p = parkingPose(s, 0.1, 0.75);
    // In the surface frame: 0.1 along its front edge, 0.75 in front of it.
    const Eigen::Vector3d p_S =
        s.X_WS.inverse() * Eigen::Vector3d(p.x_m, p.y_m, s.X_WS.translation().z());
    EXPECT_NEAR(p_S.x(), 0.1, 1e-9);
    EXPECT_NEAR(p_S.y(), -s.half_extent_m.y() - 0.75, 1e-9);
    // The vehicle's forward (+y) is the surface's +y: it looks across the surface.
    const Eigen::Vector3d forward(-std::sin(p.yaw_rad), std::cos(p.yaw_rad), 0);
    EXPECT_GT(forward.dot(s.X_WS.linear().col(1)), 1 - 1e-9);
  }
}

TEST(Driver, ParksInFrontOfEverySurfaceFromStartPoint1) {
  const auto scene = kitchen();
  const Pose2d start = scene->startPoint("start_point_1").value();
  for (const char* name : {"table73", "table31", "shelf_top", "shelf_middle"}) {
    SCOPED_TRACE(name);
    World world(scene);
    world.setBasePose(start);
    ASSERT_TRUE(world.stepFor(0.2));
    const Surface& surface = scene->surface(name);
    // An object 15 cm behind the edge, 5 cm along: the user stops with it in comfortable reach
    // of the arm's base, or as close as the scooter fits.
    const Eigen::Vector3d p_W =
        surface.X_WS * Eigen::Vector3d(0.05, -surface.half_extent_m.y() + 0.15, 0);
    const Pose2d goal = reachParking(world, surface, p_W);
    {
      World probe(scene);
      probe.setBasePose(goal);
      const Eigen::Vector3d ahead =
          probe.X_WV().inverse() * p_W - probe.X_WV().inverse() * probe.armBase_W();
      EXPECT_NEAR(ahead.x(), 0.0, 1e-6);
      EXPECT_GE(ahead.y(), kComfortableReach_m - 1e-6);
      EXPECT_FALSE(probe.scooterContact());
    }
    const double t0 = world.time_s();
    const DriveResult r = driveTo(world, goal);
    ASSERT_TRUE(r.arrived) << r.detail;
    const Pose2d end = world.basePose();
    EXPECT_LT(std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m), 0.03);
    EXPECT_LT(std::abs(std::remainder(end.yaw_rad - goal.yaw_rad, 2 * M_PI)), 0.03);
    // The clock charged the drive, and it took at least the time at top speed over the path
    // (plus the turns), no more than a slow person's three times that.
    const double straight = std::hypot(goal.x_m - start.x_m, goal.y_m - start.y_m);
    EXPECT_NEAR(r.duration_s, world.time_s() - t0, 1e-9);
    EXPECT_GE(r.path_m, straight - 0.03);
    EXPECT_LT(r.path_m, straight + 2 * DriveParams{}.staging_m);
    EXPECT_GT(r.duration_s, r.path_m / DriveParams{}.speed_mps);
    EXPECT_LT(r.duration_s,
              3 * (r.path_m / DriveParams{}.speed_mps) + 3 * M_PI / DriveParams{}.yaw_rate_radps);
    // Stopped: the base is at rest.
    ASSERT_TRUE(world.stepFor(0.5));
    const Pose2d later = world.basePose();
    EXPECT_LT(std::hypot(later.x_m - end.x_m, later.y_m - end.y_m), 0.002);
  }
}

// A person parks where they can also point at the object: with a tall box between the user's
// hand and a can, they stop further along the table's edge, from where the beam reaches it.
TEST(Driver, TheUserParksWhereTheBeamReachesTheObject) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_insitu.xml",
                                      {catalogue.get("soda_can"), catalogue.get("cracker_box")});
  World world(scene);
  const Surface& table = scene->surface("table73");
  const double y_can = -table.half_extent_m.y() + 0.25;
  world.placeOnSurface("soda_can", table, 0.0, y_can, 0.0);
  world.forward();
  const Eigen::Vector3d p_W = world.objectPose("soda_can").translation();
  const Pose2d plain = reachParking(world, table, p_W);
  world.setBasePose(plain);
  ASSERT_TRUE(canPoint(world, p_W, "soda_can"));
  // The box just before the can on the line from the user's eyes, broadside (16 cm wide, 21 cm
  // tall against the can's 12): leaning or raising the hand does not show the can past it; a
  // person sees it from further along the table's edge.
  const Eigen::Vector3d eye_S = table.X_WS.inverse() * world.user().eye_W();
  const Eigen::Vector2d towards = (eye_S.head<2>() - Eigen::Vector2d(0.0, y_can)).normalized();
  const Eigen::Vector2d box = Eigen::Vector2d(0.0, y_can) + 0.10 * towards;
  world.placeOnSurface("cracker_box", table, box.x(), box.y(),
                       std::atan2(towards.y(), towards.x()));
  world.forward();
  ASSERT_FALSE(canPoint(world, p_W, "soda_can"));

  const Pose2d start = scene->startPoint("start_point_1").value();
  world.setBasePose(start);
  const auto sees = [&](World& w) { return canPoint(w, p_W, "soda_can"); };
  const Pose2d goal = reachParkingInSight(world, table, p_W, Eigen::Vector3d::Zero(), "", sees);
  const Pose2d after = world.basePose();
  EXPECT_EQ(std::tie(after.x_m, after.y_m, after.yaw_rad),
            std::tie(start.x_m, start.y_m, start.yaw_rad));
  EXPECT_GT(std::hypot(goal.x_m - plain.x_m, goal.y_m - plain.y_m), 0.1);
  world.setBasePose(goal);
  EXPECT_TRUE(canPoint(world, p_W, "soda_can"));
  EXPECT_FALSE(world.scooterContact());
  // Nothing in the way: the plain pose.
  world.placeOnSurface("cracker_box", table, 0.6, y_can, 0.0);
  world.forward();
  world.setBasePose(start);
  const Pose2d free = reachParkingInSight(world, table, p_W, Eigen::Vector3d::Zero(), "", sees);
  EXPECT_NEAR(std::hypot(free.x_m - plain.x_m, free.y_m - plain.y_m), 0.0, 1e-9);
}

TEST(Driver, TheClearStandoffTouchesNothingAndACloserOneDoes) {
  const auto scene = kitchen();
  World world(scene);
  for (const char* name : {"table73", "table31", "shelf_top", "shelf_middle"}) {
    SCOPED_TRACE(name);
    const Surface& surface = scene->surface(name);
    const double clear = clearStandoff(world, surface, 0.0, 0.0);
    world.setBasePose(parkingPose(surface, 0.0, clear));
    EXPECT_FALSE(world.scooterContact()) << *world.scooterContact();
    world.setBasePose(parkingPose(surface, 0.0, clear - 0.02));
    EXPECT_TRUE(world.scooterContact());
  }
  // The coffee table is lower than the arm's pedestal: the scooter stops short of it.
  EXPECT_GT(clearStandoff(world, scene->surface("table31"), 0.0), 0.8);
}

TEST(Driver, DrivesRoundFurnitureInTheWayAndBacksAwayFromAParkingSpot) {
  // 8.3's kitchen: parked at the coffee table, then to the counter's right end, by the east wall.
  // The straight line to the counter runs through the coffee table (a drive along it stops
  // at its leg); the user backs away, goes round it and parks beside the spot asked for if that
  // cannot be got to.
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                      {catalogue.get("soda_can")});
  const Surface& table = scene->surface("table31");
  const Surface& counter = scene->surface("counter87");
  auto drive = [&](World& world) {
    world.setBasePose(reachParking(world, table, table.X_WS * Eigen::Vector3d(0.3, 0.0, 0)));
    EXPECT_FALSE(world.scooterContact());
    EXPECT_TRUE(world.stepFor(0.2));
    const Pose2d goal = reachParking(world, counter, counter.X_WS * Eigen::Vector3d(0.5, 0.0, 0));
    return std::pair{goal, driveTo(world, goal)};
  };
  World world(scene);
  const Pose2d start = world.basePose();
  const auto [goal, r] = drive(world);
  ASSERT_TRUE(r.arrived) << r.detail;
  EXPECT_TRUE(r.route.found) << r.route.detail;
  EXPECT_FALSE(r.route.straight_line);
  EXPECT_GE(r.route.waypoints.size(), 2u);
  EXPECT_LE(r.parked_beside_m, 0.3 + 1e-9);
  const Pose2d end = world.basePose();
  EXPECT_LT(std::hypot(end.x_m - goal.x_m, end.y_m - goal.y_m), r.parked_beside_m + 0.03);
  EXPECT_LT(std::abs(std::remainder(end.yaw_rad - goal.yaw_rad, 2 * M_PI)), 0.03);
  EXPECT_FALSE(world.scooterContact());
  EXPECT_GT(r.path_m, std::hypot(goal.x_m - start.x_m, goal.y_m - start.y_m));
  // The same drive in another world takes the same way (the planner's samples are seeded).
  World again(scene);
  const auto [goal2, r2] = drive(again);
  ASSERT_EQ(r2.route.waypoints.size(), r.route.waypoints.size());
  for (std::size_t k = 0; k < r.route.waypoints.size(); ++k)
    EXPECT_EQ(r2.route.waypoints[k], r.route.waypoints[k]);
  EXPECT_EQ(r2.path_m, r.path_m);
}

TEST(Driver, ABlockedDriveStopsAndSaysWhere) {
  const auto scene = kitchen();
  World world(scene);
  world.setBasePose(scene->startPoint("start_point_1").value());
  // A goal beyond the wall behind the bookshelf: the scooter cannot get there.
  const Surface& shelf = scene->surface("shelf_top");
  Pose2d goal = parkingPose(shelf, 0.0, -1.5);
  const DriveResult r = driveTo(world, goal);
  EXPECT_FALSE(r.arrived);
  EXPECT_NE(r.detail.find("blocked"), std::string::npos) << r.detail;
  EXPECT_FALSE(r.route.found);
  // Where it stopped and what it touches.
  EXPECT_NE(r.detail.find(" at ("), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("/"), std::string::npos) << r.detail;
  EXPECT_FALSE(world.diverged());
}

// The seated user's hand (models/README.md, "The seated user"): pointing, on the line from the
// eyes to the target at 0.60 m from the shoulder; sitting up, the other postures on the pointing
// arm's sphere about the shoulder; leaning, on the leaning shoulder's (within 0.60 m of where it
// leans to: at most 0.30 m forward and 0.155 m to a side), the leaning eyes' line further ahead.
TEST(Driver, TheSeatedUsersHandPointsAlongTheEyesLineWithinTheArmsReach) {
  World world(kitchen());
  const Eigen::Vector3d eye = world.user().eye_W(), shoulder = world.user().shoulder_W();
  const Eigen::Isometry3d X_WV = world.X_WV();
  const double lean_m = std::hypot(0.30, 0.155, 0.10);
  constexpr int kPerLean = SeatedUser::kHandPostures / 4;
  // The table's front right, the floor ahead, a 108 cm table, and far to the left.
  for (const Eigen::Vector3d& t_V :
       {Eigen::Vector3d(0.38, 1.06, 0.50), Eigen::Vector3d(0.0, 1.5, 0.0),
        Eigen::Vector3d(-0.2, 1.2, 1.10), Eigen::Vector3d(-1.0, 0.8, 0.4)}) {
    SCOPED_TRACE(t_V.transpose());
    const Eigen::Vector3d t = X_WV * t_V;
    const Eigen::Vector3d h0 = world.user().handFor_W(t, 0);
    const Eigen::Vector3d u = (t - eye).normalized();
    EXPECT_LT(((h0 - eye) - (h0 - eye).dot(u) * u).norm(), 1e-9);  // on the eye's line
    EXPECT_GT((h0 - eye).dot(u), 0.0);                             // ahead of the eyes
    EXPECT_NEAR((h0 - shoulder).norm(), 0.60, 1e-9);
    for (int p = 1; p < SeatedUser::kHandPostures; ++p) {
      const Eigen::Vector3d h = world.user().handFor_W(t, p);
      if (p < kPerLean)
        EXPECT_NEAR((h - shoulder).norm(), 0.60, 1e-9) << "posture " << p;
      else
        EXPECT_LE((h - shoulder).norm(), 0.60 + lean_m + 1e-9) << "posture " << p;
    }
    const Eigen::Vector3d leaning = world.user().handFor_W(t, kPerLean);  // forward, eye's line
    EXPECT_GT((X_WV.inverse() * leaning).y(), (X_WV.inverse() * h0).y() + 0.2);
  }
  // The hand at rest points at the floor 1.5 m ahead (the device's place between aims).
  EXPECT_LT(
      (world.user().handAtRest_W() - world.user().handFor_W(X_WV * Eigen::Vector3d(0, 1.5, 0)))
          .norm(),
      1e-12);
}

// Traced from the fixed hand the twin had before the seated user (-0.46, 0.56, 1.10 m, 0.84 m from
// a seated person's shoulder, beyond any arm's reach), every beam at an object on the isolation
// table's front right met the UR5's base or shoulder. A person points from where they reach,
// along what they see, and moves the hand when the beam meets something: the bottle is aimed at.
TEST(Driver, TheUserPointsPastTheArmAtAnObjectOnTheTablesFrontRight) {
  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto scene = SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml",
                                      {catalogue.get("mustard_bottle")});
  World world(scene);
  const Surface& table = scene->surface("table46");
  const Eigen::Vector3d at_S =
      table.X_WS.inverse() * (world.X_WV() * Eigen::Vector3d(0.38, 1.06, 0));
  world.placeOnSurface("mustard_bottle", table, at_S.x(), at_S.y(), 0.0);
  world.forward();
  const Eigen::Vector3d bottle = world.objectPose("mustard_bottle").translation();
  const int body = scene->object("mustard_bottle").body;
  const Eigen::Vector3d old_hand = world.X_WV() * Eigen::Vector3d(-0.46, 0.56, 1.10);
  world.laser().set(old_hand, bottle - old_hand, 1);
  const auto hits = world.laser().hits();
  ASSERT_FALSE(hits.empty());
  EXPECT_NE(hits.front().body, body) << "the old hand's beam now reaches the bottle";
  const std::string met = world.geomName(hits.front().geom);
  EXPECT_TRUE(met.find("ur5_base") != std::string::npos ||
              met.find("shoulder_link") != std::string::npos)
      << met;

  ExpertUser user(world, 1);
  const Aim aim = user.aimAt("mustard_bottle", 1);
  EXPECT_TRUE(aim.on_target) << aim.tries << " tries, last on " << aim.hit_geom;
  EXPECT_LE(aim.tries, 10);
  EXPECT_LE((aim.hand_W - world.user().shoulder_W()).norm(),
            0.60 + std::hypot(0.30, 0.155, 0.10) + 0.02);
  EXPECT_TRUE(canPoint(world, bottle, "mustard_bottle"));
}

}  // namespace
}  // namespace scooter::twin
