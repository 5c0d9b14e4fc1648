// Every failure type the results can hold is provoked once, through what would cause it on the
// real robot, and the judge records it as that type. One scene (a soda can and a mug on
// the 46 cm table), reset before each case:
//   detect_laser  the user presses without lighting the laser;
//   detect_grasp  the (external) detector finds no grasp;
//   ik_planning   a bowl (top-down grasps only) on the kitchen bookshelf's middle shelf: the
//                 shelf above leaves no room for the hand (why the paper keeps such objects off
//                 it);
//   wrong_object  the user aims at the mug while the can is wanted;
//   execute       someone takes the can away once the arm starts moving;
//   simulation    the physics blows up while the arm moves;
//   cancelled     in manual selection the user presses cancel;
//   none          nothing is tampered with: the can ends in the basket (of three seeds, at
//                 least one: an untouched grasp can still slip, and that is execute).
// Label: physics.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/scoring.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

using workflow::Failure;

/// The twin robot with a hook before each arm motion (the world changes under the stack).
class Tampered : public wire::Robot {
 public:
  explicit Tampered(TwinRobot& robot) : robot_(robot) {}
  std::vector<wire::SensorFrame> captureSensors() override { return robot_.captureSensors(); }
  wire::JointState jointState() override { return robot_.jointState(); }
  wire::MotionResult execute(const wire::JointTrajectory& t) override {
    if (before_motion) before_motion();
    return robot_.execute(t);
  }
  wire::MotionResult commandGripper(const wire::GripperCommand& c) override {
    return robot_.commandGripper(c);
  }
  void showProjectorImage(const wire::ProjectorImage& image) override {
    robot_.showProjectorImage(image);
  }
  void showMonitor(const wire::MonitorFrame& frame) override { robot_.showMonitor(frame); }
  std::optional<wire::KeyEvent> waitForKey() override { return user(); }
  double now_s() override { return robot_.now_s(); }

  std::function<void()> before_motion;
  std::function<std::optional<wire::KeyEvent>()> user;
  const wire::MonitorFrame& monitor() const { return robot_.monitor(); }

 private:
  TwinRobot& robot_;
};

class FailureTypes : public testing::Test {
 protected:
  struct Scene {
    std::shared_ptr<const twin::SceneModel> model;
    std::unique_ptr<twin::World> world;
    std::unique_ptr<twin::Renderer> renderer;
  };
  Scene& scene(const std::string& name) {
    Scene& s = scenes_[name];
    if (!s.model) {
      const auto catalogue = twin::ObjectCatalogue::loadDefault();
      s.model = twin::SceneModel::load(
          wire::projectRoot() / "scenes" / (name + ".xml"),
          {catalogue.get("soda_can"), catalogue.get("mug"), catalogue.get("bowl")});
      s.world = std::make_unique<twin::World>(s.model);
      s.renderer = std::make_unique<twin::Renderer>(s.model->model());
    }
    return s;
  }

  struct Case {
    double can_x = -0.15, can_y = -0.05;  // on the table, surface frame
    std::string aim_at = "soda_can";
    bool light_laser = true;
    std::shared_ptr<const grasping::GraspDetector> detector;
    workflow::Selection selection = workflow::Selection::kAutomatic;
    std::function<void(twin::World&)> before_motion;
    bool cancel_selection = false;
    bool bowl_on_middle_shelf = false;  // in the kitchen, the scooter parked before the shelf
    std::uint64_t seed = 11;            // the workflow's
    std::uint64_t sensor_seed = 3;      // the sensors' noise
  };

  PickJudgement run(const Case& c, workflow::AttemptRecord* out = nullptr) {
    Scene& sc = scene(c.bowl_on_middle_shelf ? "kitchen_insitu" : "isolation");
    twin::World& world = *sc.world;
    world.reset();
    std::string target = "soda_can";
    if (c.bowl_on_middle_shelf) {
      target = "bowl";
      const twin::Surface& shelf = sc.model->surface("shelf_middle");
      world.setBasePose({shelf.X_WS.translation().x(),
                         shelf.X_WS.translation().y() - shelf.half_extent_m.y() - 0.8, 0});
      world.placeOnSurface("bowl", shelf, 0, 0, 0);
    } else {
      const twin::Surface& table = nearestSurface(world);
      world.placeOnSurface("soda_can", table, c.can_x, c.can_y, 0);
      world.placeOnSurface("mug", table, 0.15, -0.05, 0.5);
    }
    EXPECT_TRUE(world.stepFor(1.0));
    twin::SensorRigOptions rig;
    rig.seed = c.sensor_seed;
    TwinRobot twin_robot(world, *sc.renderer, rig);
    Tampered robot(twin_robot);
    twin::ExpertUser user(world, 3);
    user.pointAt(c.bowl_on_middle_shelf ? target : c.aim_at);
    int presses = 0;
    robot.user = [&]() -> std::optional<wire::KeyEvent> {
      ++presses;
      if (!c.light_laser) return wire::KeyEvent{wire::Key::kConfirm, world.time_s()};
      if (c.cancel_selection && presses > 2)
        return wire::KeyEvent{wire::Key::kCancel, world.time_s()};
      return user.press(robot.monitor());
    };
    if (c.before_motion) robot.before_motion = [&] { c.before_motion(world); };
    const Poses_V poses_V = objectPoses_V(world);
    workflow::PickWorkflow flow(robot, kinematics_, {}, c.detector);
    const workflow::AttemptRecord rec = flow.pickAndDrop(c.seed, c.selection);
    world.laser().setBeams(0);
    world.stepFor(1.0);
    if (out) *out = rec;
    return judgePick(world, rec, target, poses_V);
  }

  std::map<std::string, Scene> scenes_;
  const motion::Kinematics kinematics_ = motion::Kinematics::loadDefault();
};

TEST_F(FailureTypes, EachIsProvokedAndRecordedAsItself) {
  auto expect = [&](const char* label, const Case& c, Failure wanted) {
    workflow::AttemptRecord rec;
    const PickJudgement j = run(c, &rec);
    EXPECT_EQ(workflow::name(j.failure), std::string(workflow::name(wanted)))
        << label << ": the stack said " << workflow::name(rec.failure) << " (" << rec.detail << ")";
    return rec;
  };

  // Untouched, the pick may still fail by physics (a grasp that slips is execute, rightly): of
  // three seeds (the workflow's and the sensors'), at least one puts the can in the basket, and
  // each that does is "none".
  int in_basket = 0;
  for (std::uint64_t seed : {11, 12, 13}) {
    Case untouched;
    untouched.seed = seed;
    untouched.sensor_seed = seed - 8;
    workflow::AttemptRecord rec;
    const PickJudgement j = run(untouched, &rec);
    if (!j.grasped) continue;
    ++in_basket;
    EXPECT_EQ(workflow::name(j.failure), std::string("none"))
        << "untouched, seed " << seed << ": " << rec.detail;
  }
  EXPECT_GE(in_basket, 1) << "no untouched pick of the can ended in the basket";

  Case dark;
  dark.light_laser = false;
  expect("no laser lit", dark, Failure::kDetectLaser);

  Case nothing;
  nothing.detector = std::make_shared<grasping::ExternalGraspDetector>(
      R"(echo '{"frame": "vehicle", "grasps": []}' > {out})");
  expect("a detector that finds nothing", nothing, Failure::kDetectGrasp);

  // A top-down-only bowl under a shelf: grasps are found, but none can be taken. Whether the
  // detector finds a grasp on the bowl's segment at all depends on the sensors' noise: of three
  // sensor seeds at least one must, and each that does is an IK/planning failure.
  int with_grasps = 0;
  for (std::uint64_t sensor_seed : {3, 4, 5}) {
    Case shelf;
    shelf.bowl_on_middle_shelf = true;
    shelf.sensor_seed = sensor_seed;
    workflow::AttemptRecord rec;
    const PickJudgement j = run(shelf, &rec);
    if (rec.grasps == 0) continue;
    ++with_grasps;
    EXPECT_EQ(workflow::name(j.failure), std::string("ik_planning"))
        << "a top-down-only bowl under a shelf, sensor seed " << sensor_seed << ": the stack said "
        << workflow::name(rec.failure) << " (" << rec.detail << ")";
  }
  EXPECT_GE(with_grasps, 1) << "no sensor seed gave a grasp on the bowl under the shelf";

  Case neighbour;
  neighbour.aim_at = "mug";
  expect("the user aims at the neighbour", neighbour, Failure::kWrongObject);

  Case taken;
  int motions = 0;
  taken.before_motion = [&](twin::World& w) {
    if (motions++ == 0) w.stowObject("soda_can");
  };
  expect("the can is taken away", taken, Failure::kExecute);

  Case blown;
  blown.before_motion = [&](twin::World& w) {
    const auto& mug = w.scene().object("mug");
    w.data()->qvel[mug.dof_adr] = std::numeric_limits<double>::quiet_NaN();
  };
  expect("the physics blows up", blown, Failure::kSimulation);

  Case cancelled;
  cancelled.selection = workflow::Selection::kManual;
  cancelled.cancel_selection = true;
  expect("the user cancels the manual selection", cancelled, Failure::kCancelled);
}

// Manual selection: the expert toggles to the cluster on the target and confirms it; the chosen
// grasp is on the target even when the automatic choice would be too.
TEST_F(FailureTypes, ManualSelectionConfirmsAClusterOnTheTarget) {
  Case manual;
  manual.selection = workflow::Selection::kManual;
  workflow::AttemptRecord rec;
  const PickJudgement j = run(manual, &rec);
  std::string stages;
  for (const auto& st : rec.stages)
    stages += std::string(" ") + workflow::name(st.stage) + (st.ok ? "" : "(failed)");
  EXPECT_GT(rec.clusters, 0u) << workflow::name(rec.failure) << " " << rec.detail << ";" << stages;
  EXPECT_GE(rec.key_presses, 1) << workflow::name(rec.failure) << " " << rec.detail << ";"
                                << stages;
  EXPECT_TRUE(j.detected) << rec.detail;
  const auto* select = rec.find(workflow::Stage::kSelectGrasp);
  ASSERT_NE(select, nullptr);
  EXPECT_TRUE(select->ok);
}

}  // namespace
}  // namespace scooter::experiment
