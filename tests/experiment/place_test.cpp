// Pick-and-place end to end: in the 8.3 kitchen, the user drives from Start Point 2 to
// the 31 cm coffee table, points at an object; the stack picks it and keeps it in the hand; the
// user drives to the 87 cm counter and points at a tag; the stack places the object there. The
// judge is physics: the object rests on the counter within 5 cm of the tag. Overview renders
// before, holding and after go to the test's temp dir. Label: physics.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "scooter/experiment/scoring.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/twin/driver.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

const twin::Tag& tag(const twin::SceneModel& scene, const std::string& name) {
  for (const auto& t : scene.tags())
    if (t.name == name) return t;
  throw std::out_of_range("no tag " + name);
}

/// Parks in front of `surface` at the along-coordinate of world point p_W (plus an error along,
/// across and in heading).
twin::DriveResult parkAt(twin::World& world, const twin::Surface& surface,
                         const Eigen::Vector3d& p_W, const std::string& carried = "",
                         const Eigen::Vector3d& error = Eigen::Vector3d::Zero()) {
  return twin::driveTo(world, twin::reachParking(world, surface, p_W, error, carried));
}

TEST(Place, FromTheCoffeeTableOntoTheCounterAtATag) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::string object = "toy_block";
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                            {catalogue.get(object)});
  twin::World world(scene);
  twin::Renderer renderer(scene->model());
  const twin::Surface& table = scene->surface("table31");
  const twin::Surface& counter = scene->surface("counter87");
  world.placeOnSurface(object, table, 0.0, -table.half_extent_m.y() + 0.12, 0.4);
  world.setBasePose(scene->startPoint("start_point_2").value());
  ASSERT_TRUE(world.stepFor(1.0));
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "place_test";
  std::filesystem::create_directories(out);
  auto snap = [&](const std::string& name) {
    interface::writePng(
        out / (name + ".png"),
        renderer.renderFree(world, twin::Renderer::overviewCamera(world), 960, 540).rgb);
  };

  twin::SensorRigOptions rig;
  rig.seed = 3;
  // By day: at night the twin's projector dots saturate on the white coffee table seen from
  // 0.8 m and the laser spot does not stand out (a sensor-model effect, see the issue notes).
  rig.sunlight = true;
  TwinRobot robot(world, renderer, rig);
  twin::ExpertUser user(world, 3);
  robot.setUser([&] { return user.press(robot.monitor()); });
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  workflow::PickWorkflow flow(robot, kinematics, calibratedParams(world));

  const twin::DriveResult to_table = parkAt(world, table, world.objectPose(object).translation());
  ASSERT_TRUE(to_table.arrived) << to_table.detail;
  snap("0_before");
  const Poses_V poses_V = objectPoses_V(world);
  user.pointAt(object);
  const workflow::AttemptRecord pick = flow.pickAndHold(11);
  world.laser().setBeams(0);
  ASSERT_TRUE(world.stepFor(0.5));
  const PickJudgement held = judgeHold(world, pick, object, poses_V);
  snap("1_holding");
  ASSERT_EQ(pick.failure, workflow::Failure::kNone) << pick.detail;
  ASSERT_TRUE(flow.holding());
  ASSERT_TRUE(held.grasped) << "the stack thinks it holds the object, the judge sees it at "
                            << world.objectPose(object).translation().transpose() << ", the tcp at "
                            << world.X_WTcp().translation().transpose();

  const twin::Tag& spot = tag(*scene, "tag_counter87_2");
  const twin::DriveResult to_counter = parkAt(world, counter, spot.p_W, object);
  ASSERT_TRUE(to_counter.arrived) << to_counter.detail;
  EXPECT_TRUE(inHand(world, object)) << "dropped while driving";
  user.pointAtSpot(spot.p_W);
  const workflow::AttemptRecord place = flow.place(12);
  world.laser().setBeams(0);
  ASSERT_TRUE(world.stepFor(1.0));
  snap("2_after");
  const PlaceJudgement judged = judgePlace(world, place, object, counter, spot.p_W);
  EXPECT_EQ(place.failure, workflow::Failure::kNone) << place.detail;
  EXPECT_TRUE(judged.placed) << judged.detail;
  EXPECT_LT(judged.error_m, 0.05);
  EXPECT_FALSE(flow.holding());
  // Both halves recorded their stages; the place found the tag's spot with the laser.
  ASSERT_TRUE(place.laser_V.has_value());
  EXPECT_LT((world.X_WV() * *place.laser_V - spot.p_W).norm(), 0.03);
  EXPECT_TRUE(place.find(workflow::Stage::kExecute));
  // The place's collision world had the counter as a plane (the one under the spot, within its
  // band), not as the octree's cubes.
  bool counter_plane = false;
  for (const perception::Plane& plane : place.planes)
    counter_plane |= plane.normal.z() > std::cos(5 * M_PI / 180) &&
                     std::abs(plane.signedDistance(*place.laser_V)) <= plane.band_m;
  EXPECT_TRUE(counter_plane) << place.planes.size() << " planes";
}

/// An arm left out (a pick that lost its object leaves it over the basket, where it stood in the
/// user's beam in an 8.3 run before 57a5dac) goes home along a collision-free path when the user
/// presses "home", and the user aims at the object on the middle shelf.
TEST(Place, HomeTakesAnArmLeftOutBack) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::string object = "tea_box";
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_pnp.xml",
                                            {catalogue.get(object)});
  twin::World world(scene);
  twin::Renderer renderer(scene->model());
  const twin::Surface& shelf = scene->surface("shelf_middle");
  world.placeOnSurface(object, shelf, 0.25, -shelf.half_extent_m.y() + 0.10, 0.0);
  world.setBasePose(scene->startPoint("start_point_2").value());
  ASSERT_TRUE(world.stepFor(0.5));
  ASSERT_TRUE(parkAt(world, shelf, world.objectPose(object).translation()).arrived);
  // The arm straight up.
  const wire::ArmVector out =
      (wire::ArmVector() << -1.5708, -1.5708, 0.0, -1.5708, 0.0, 0.0).finished();
  world.setArmConfiguration(out);
  ASSERT_FALSE(world.scooterContact()) << *world.scooterContact();
  ASSERT_TRUE(world.stepFor(0.5));
  twin::ExpertUser probe(world, 5);

  twin::SensorRigOptions rig;
  rig.seed = 5;
  TwinRobot robot(world, renderer, rig);
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  const workflow::WorkflowParams params = calibratedParams(world);
  workflow::PickWorkflow flow(robot, kinematics, params);
  std::string why;
  ASSERT_TRUE(flow.goHome(7, &why)) << why;
  EXPECT_LT((world.armPositions() - params.home).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_FALSE(world.scooterContact());
  EXPECT_TRUE(probe.aimAt(object, 1).on_target);
  // At home already: nothing to do.
  const double t = world.time_s();
  EXPECT_TRUE(flow.goHome(8));
  EXPECT_EQ(world.time_s(), t);
}

/// The stack knows nothing of where the scooter parked: from three seeded parking errors (σ 4 cm
/// along and across, 0.04 rad in heading, as the protocols draw them) it perceives anew and
/// picks the same object (a toy block on the coffee table, by day) each time.
TEST(Place, ParkingErrorDoesNotBreakPerception) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::string object = "toy_block";
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "kitchen_insitu.xml",
                                            {catalogue.get(object)});
  const twin::Surface& table = scene->surface("table31");
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  twin::World world(scene);
  twin::Renderer renderer(scene->model());
  std::vector<twin::Pose2d> parked;
  for (std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("parking seed " + std::to_string(seed));
    world.reset();
    world.placeOnSurface(object, table, 0.05, -table.half_extent_m.y() + 0.12, 0.3);
    world.setBasePose(scene->startPoint("start_point_1").value());
    ASSERT_TRUE(world.stepFor(1.0));
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d error(0.04 * n(rng), 0.04 * n(rng), 0.04 * n(rng));
    const twin::DriveResult drive =
        parkAt(world, table, world.objectPose(object).translation(), "", error);
    ASSERT_TRUE(drive.arrived) << drive.detail;
    parked.push_back(world.basePose());
    interface::writePng(
        std::filesystem::path(testing::TempDir()) / ("parking_" + std::to_string(seed) + ".png"),
        renderer.renderFree(world, twin::Renderer::overviewCamera(world), 960, 540).rgb);
    twin::SensorRigOptions rig;
    rig.seed = seed;
    rig.sunlight = true;  // 8.2's daylight
    TwinRobot robot(world, renderer, rig);
    twin::ExpertUser user(world, seed);
    robot.setUser([&] { return user.press(robot.monitor()); });
    workflow::PickWorkflow flow(robot, kinematics, calibratedParams(world));
    user.pointAt(object);
    const Poses_V poses_V = objectPoses_V(world);
    const workflow::AttemptRecord rec = flow.pickAndDrop(seed);
    world.laser().setBeams(0);
    world.stepFor(1.0);
    const PickJudgement judged = judgePick(world, rec, object, poses_V);
    std::string why;
    for (const auto& st : rec.stages)
      why += std::string(" ") + workflow::name(st.stage) +
             (st.ok ? "" : "(failed: " + st.detail + ")");
    EXPECT_TRUE(judged.grasped) << workflow::name(judged.failure) << ": " << rec.detail << ";"
                                << why << "; " << rec.grasps << " grasps, " << rec.reachable
                                << " reachable";
  }
  // Three different parking poses, really.
  for (std::size_t i = 1; i < parked.size(); ++i)
    EXPECT_GT(std::hypot(parked[i].x_m - parked[0].x_m, parked[i].y_m - parked[0].y_m), 0.005);
}

}  // namespace
}  // namespace scooter::experiment
