#include "scooter/twin/scene_model.hpp"

#include <mujoco/mujoco.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "scooter/twin/scene_check.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;
namespace fs = std::filesystem;

fs::path scene(const std::string& name) { return wire::projectRoot() / "scenes" / name; }

TEST(SceneModel, EverySceneLoadsWithItsSurfacesAndStartPoints) {
  struct Expect {
    const char* file;
    std::vector<std::string> surfaces;
    std::vector<std::string> starts;
    size_t tags;
  };
  const std::vector<Expect> scenes = {
      {"isolation.xml", {"table46"}, {"start_point"}, 0},
      {"kitchen_insitu.xml",
       {"table73", "table31", "shelf_top", "shelf_middle"},
       {"start_point_1"},
       0},
      {"kitchen_pnp.xml",
       {"table73", "table31", "shelf_top", "shelf_middle", "table108", "counter87", "ground"},
       {"start_point_1", "start_point_2"},
       28},
  };
  for (const auto& e : scenes) {
    SCOPED_TRACE(e.file);
    const auto model = SceneModel::load(scene(e.file));
    EXPECT_EQ(model->robot().sensor_cameras.size(), 5u);
    for (const auto& s : e.surfaces) EXPECT_NO_THROW(model->surface(s));
    for (const auto& s : e.starts) EXPECT_TRUE(model->startPoint(s));
    EXPECT_EQ(model->tags().size(), e.tags);
  }
  const auto isolation = SceneModel::load(scene("isolation.xml"));
  EXPECT_NEAR(isolation->surface("table46").X_WS.translation().z(), 0.46, 1e-9);
  const auto insitu = SceneModel::load(scene("kitchen_insitu.xml"));
  EXPECT_NEAR(insitu->surface("shelf_top").X_WS.translation().z(), 1.00, 1e-9);
  EXPECT_NEAR(insitu->surface("shelf_middle").X_WS.translation().z(), 0.69, 1e-9);
  EXPECT_NEAR(insitu->surface("table31").X_WS.translation().z(), 0.31, 1e-9);
  EXPECT_NEAR(insitu->surface("table73").X_WS.translation().z(), 0.73, 1e-9);
  const auto pnp = SceneModel::load(scene("kitchen_pnp.xml"));
  EXPECT_NEAR(pnp->surface("table108").X_WS.translation().z(), 1.08, 1e-9);
  EXPECT_NEAR(pnp->surface("counter87").X_WS.translation().z(), 0.87, 1e-9);
}

/// scenes/isolation.xml with `from` replaced by `to`, written beside the tests' files (its
/// include made relative to there: MuJoCo includes relative paths only).
fs::path isolationWith(const std::string& name, const std::string& from, const std::string& to) {
  std::stringstream in;
  in << std::ifstream(scene("isolation.xml")).rdbuf();
  std::string text = in.str();
  const std::string include = "file=\"../models/";
  const fs::path dir = fs::path(testing::TempDir());
  text.replace(text.find(include), include.size(),
               "file=\"" + fs::relative(wire::projectRoot() / "models", dir).string() + "/");
  if (!from.empty()) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path path = dir / (name + ".xml");
  std::ofstream(path) << text;
  return path;
}

std::string checkError(const fs::path& file) {
  try {
    checkScene(SceneModel::load(file), file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

// The project's scenes are what they say.
TEST(SceneCheck, TheProjectsScenesPass) {
  for (const char* name : {"isolation.xml", "kitchen_insitu.xml", "kitchen_pnp.xml"})
    EXPECT_EQ(checkError(scene(name)), "no error") << name;
  EXPECT_EQ(checkError(isolationWith("as_is", "", "")), "no error");
}

// A slab on the table where the site says its top is: objects would be placed inside it.
TEST(SceneCheck, SomethingStandingOnASurfaceIsAnError) {
  const fs::path file =
      isolationWith("slab", "<site name=\"surface_table46\"",
                    "<geom name=\"slab\" type=\"box\" pos=\"0 1.17 0.56\" size=\"0.2 0.15 0.1\"/>\n"
                    "    <site name=\"surface_table46\"");
  EXPECT_THAT(checkError(file),
              testing::AllOf(HasSubstr("slab.xml: site surface_table46 at (0.000, 1.170, 0.460)"),
                             HasSubstr("5 mm above it is inside geom 'slab'")));
}

// A site 30 cm above the table (objects dropped onto it), one under its top, one far from any
// furniture (objects fall to the floor).
TEST(SceneCheck, ASurfaceSiteOffItsFurnitureIsAnError) {
  const std::string site = "pos=\"0 1.17 0.46\" euler=\"0 0 0\" size=\"0.55 0.3 0.001\"";
  EXPECT_THAT(checkError(isolationWith("above", site,
                                       "pos=\"0 1.17 0.76\" euler=\"0 0 0\" size=\"0.55 "
                                       "0.3 0.001\"")),
              testing::AllOf(HasSubstr("no furniture within 5 mm under it"),
                             HasSubstr("the first thing below is 'table46_top', 0.300 m down")));
  EXPECT_THAT(checkError(isolationWith("under", site,
                                       "pos=\"0 1.17 0.44\" euler=\"0 0 0\" size=\"0.55 "
                                       "0.3 0.001\"")),
              HasSubstr("5 mm above it is inside geom 'table46_top'"));
  EXPECT_THAT(checkError(isolationWith("far", site,
                                       "pos=\"5 6 0.46\" euler=\"0 0 0\" size=\"0.55 "
                                       "0.3 0.001\"")),
              HasSubstr("the first thing below is 'floor', 0.460 m down"));
}

// The scooter started inside the table: both geoms and the depth named.
TEST(SceneCheck, AStartInsideFurnitureIsAnError) {
  const fs::path file =
      isolationWith("start_in_table", "pos=\"0 0 0\" euler=\"0 0 0\" size=\"0.05 0.001\"",
                    "pos=\"0 0.9 0\" euler=\"0 0 0\" size=\"0.05 0.001\"");
  EXPECT_THAT(
      checkError(file),
      testing::AllOf(HasSubstr("start_in_table.xml: site start_point: the scooter with its "
                               "arm at home touches furniture there: "),
                     HasSubstr(" / table46_"), HasSubstr(" mm deep) at (0.00, 0.90, 0 deg)")));
}

TEST(SceneModel, RobotModelAloneAndEveryObjectLoad) {
  char error[1000] = "";
  mjModel* robot =
      mj_loadXML((wire::projectRoot() / "models/robot.xml").c_str(), nullptr, error, sizeof error);
  ASSERT_TRUE(robot) << error;
  mj_deleteModel(robot);

  const ObjectCatalogue catalogue = ObjectCatalogue::loadDefault();
  const auto model = SceneModel::load(scene("isolation.xml"), catalogue.objects());
  ASSERT_EQ(model->objects().size(), 30u);
  for (const auto& object : model->objects()) {
    // The MJCF's mass is the catalogue's (within 1%).
    double mass = 0;
    for (int b = 0; b < model->model()->nbody; ++b)
      if (b == object.body || model->model()->body_parentid[b] == object.body)
        mass += model->model()->body_mass[b];
    EXPECT_NEAR(mass, object.spec.mass_kg, 0.01 * object.spec.mass_kg) << object.spec.name;
  }
}

TEST(SceneModel, MalformedSceneNamesTheFileAndLine) {
  const fs::path bad = fs::path(testing::TempDir()) / "bad_scene.xml";
  std::ofstream(bad) << "<mujoco>\n  <worldbody>\n    <geom type=\"box\" size=\"1 1\"/>\n  "
                        "</worldbody>\n</mujoco>\n";
  EXPECT_THAT([&] { SceneModel::load(bad); },
              ThrowsMessage<std::runtime_error>(
                  testing::AllOf(HasSubstr("bad_scene.xml"), HasSubstr("line = 3"))));
  EXPECT_THAT([&] { SceneModel::load("/no/such/scene.xml"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("/no/such/scene.xml")));
}

TEST(SceneModel, SceneWithoutTheRobotIsAClearError) {
  const fs::path bare = fs::path(testing::TempDir()) / "bare_scene.xml";
  std::ofstream(bare)
      << "<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>\n";
  EXPECT_THAT([&] { SceneModel::load(bare); },
              ThrowsMessage<std::runtime_error>(HasSubstr("must include models/robot.xml")));
}

TEST(SceneModel, MalformedObjectFileIsNamed) {
  const fs::path dir = fs::path(testing::TempDir()) / "objects";
  fs::create_directories(dir);
  const fs::path bad = dir / "broken_thing.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body name=\"broken_thing\"><freejoint/>"
                        "<geom type=\"sphere\" size=\"oops\"/></body></worldbody></mujoco>\n";
  ObjectSpec spec;
  spec.name = "broken_thing";
  spec.file = bad;
  spec.size_m = Eigen::Vector3d(0.05, 0.05, 0.05);
  spec.mass_kg = 0.1;
  EXPECT_THAT([&] { SceneModel::load(scene("isolation.xml"), {spec}); },
              ThrowsMessage<std::runtime_error>(HasSubstr("broken_thing.xml")));
}

TEST(SceneModel, AFreeHandIsTheGripperOffTheArmDrivenByItsTarget) {
  const auto model =
      SceneModel::load(scene("isolation.xml"), {ObjectCatalogue::loadDefault().get("soda_can")},
                       SceneOptions{/*free_hand=*/true});
  const mjModel* m = model->model();
  const RobotIndex& r = model->robot();
  ASSERT_TRUE(r.freeHand());
  EXPECT_EQ(m->body_parentid[r.gripper_body], 0);  // a body of the world, not of the flange
  EXPECT_EQ(r.pad_geoms.size(), 4u);
  // The same gripper as on the arm: its mass and its bodies.
  const auto plain = SceneModel::load(scene("isolation.xml"));
  EXPECT_EQ(m->body_subtreemass[r.gripper_body],
            plain->model()->body_subtreemass[plain->robot().gripper_body]);
  EXPECT_EQ(m->nbody, plain->model()->nbody + 1 + 1);  // the target and the soda can
  World world(model);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // down
  X.translation() = Eigen::Vector3d(0.1, 1.0, 0.8);
  world.placeFreeHand(X);
  EXPECT_TRUE(world.X_WTcp().isApprox(X, 1e-9));
  // Driven 10 cm along x and turned a quarter about the vertical, it follows within a few
  // steps and holds its weight there (sag under a millimetre).
  Eigen::Isometry3d Y = X;
  Y.translation().x() += 0.1;
  Y.linear() =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X.linear();
  for (int i = 1; i <= 250; ++i) {  // 0.5 s, the target moving for the first 0.4 s
    const double s = std::min(1.0, i / 200.0);
    Eigen::Isometry3d T = X;
    T.translation() = (1 - s) * X.translation() + s * Y.translation();
    T.linear() =
        Eigen::Quaterniond(X.linear()).slerp(s, Eigen::Quaterniond(Y.linear())).toRotationMatrix();
    world.driveFreeHand(T);
    ASSERT_TRUE(world.step());
  }
  EXPECT_LT((world.X_WTcp().translation() - Y.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(world.X_WTcp().linear().transpose() * Y.linear()).angle(), 0.01);
  // The arm's own world has no free hand to drive.
  World arm_world(plain);
  EXPECT_THROW(arm_world.placeFreeHand(X), std::logic_error);
}

TEST(SceneModel, AFreeHandNeedsTheRobotFile) {
  const fs::path bare = fs::path(testing::TempDir()) / "bare_free_hand.xml";
  std::ofstream(bare)
      << "<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>\n";
  EXPECT_THAT([&] { SceneModel::load(bare, {}, SceneOptions{true}); },
              ThrowsMessage<std::runtime_error>(
                  testing::AllOf(HasSubstr("bare_free_hand.xml"), HasSubstr("robot.xml"))));
}

TEST(World, StartsAtTheStartPointWithObjectsStowed) {
  const auto model =
      SceneModel::load(scene("kitchen_pnp.xml"), {ObjectCatalogue::loadDefault().get("soda_can")});
  World world(model);
  const Pose2d start = *model->startPoint("start_point_1");
  EXPECT_NEAR(world.basePose().x_m, start.x_m, 1e-12);
  EXPECT_GT(world.objectPose("soda_can").translation().x(), 50);
  world.setBasePose(*model->startPoint("start_point_2"));
  EXPECT_NEAR(world.X_WV().linear().col(1).dot(Eigen::Vector3d(-1, 0, 0)), 1, 1e-9);  // faces -x
}

}  // namespace
}  // namespace scooter::twin
