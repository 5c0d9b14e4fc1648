// The workflow on the wire alone (DESIGN §1): PickWorkflow driving a scripted robot
// (tests/workflow/scripted_robot.hpp), no simulator linked. Its sensors see a table with a box on
// it, its user presses the keys the script says, its arm and gripper do what they are told and
// report what the script says. One test per way an attempt ends: what a driver author reads to
// learn what the stack asks of a robot, and what each answer does.

#include "scooter/workflow/pick_workflow.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "scooter/motion/kinematics.hpp"
#include "scripted_robot.hpp"

namespace scooter::workflow {
namespace {

using testing::Box;
using ::testing::HasSubstr;
using testing::Press;
using testing::ScriptedRobot;

// The isolation table's top (46 cm), the floor, and a 6 x 6 x 12 cm box standing on the table
// 0.5 m ahead of the arm's base (the base is at (0, 0.70, 0.45) in the vehicle frame).
constexpr double kTableTop_m = 0.46;
const Box kFloor{{-3, -1, -0.05}, {3, 4, 0}};
const Box kTable{{-0.6, 0.95, kTableTop_m - 0.03}, {0.6, 1.55, kTableTop_m}};
const Box kCan{{0.07, 1.17, kTableTop_m}, {0.13, 1.23, kTableTop_m + 0.12}};
// The first beam on the box's top (the second lands 3 cm to its +x, on the top too).
const Eigen::Vector3d kAimOnCan(0.085, 1.20, kTableTop_m + 0.12);

const motion::Kinematics& kinematics() {
  static const motion::Kinematics k = motion::Kinematics::loadDefault();
  return k;
}

/// Aim, press; light both beams, press: the two presses of every attempt.
std::deque<Press> aimAndConfirm() { return {{wire::Key::kConfirm, 1}, {wire::Key::kConfirm, 2}}; }

ScriptedRobot robotWith(std::vector<Box> scene, const Eigen::Vector3d& aim = kAimOnCan) {
  ScriptedRobot robot(std::move(scene), aim, WorkflowParams().home);
  robot.presses = aimAndConfirm();
  return robot;
}

const StageRecord* stage(const AttemptRecord& rec, Stage s) { return rec.find(s); }

TEST(PickWorkflow, PicksTheBoxAndDropsItInTheBasket) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  EXPECT_TRUE(rec.executed);
  // The laser point, from the confirming capture: the aiming spot on the box's top.
  ASSERT_TRUE(rec.laser_V);
  EXPECT_LT((*rec.laser_V - kAimOnCan).norm(), 0.01);
  EXPECT_EQ(robot.captures, 2);  // aiming, confirming
  EXPECT_GT(rec.segment_points, 500u);
  EXPECT_GT(rec.grasps, 0u);
  EXPECT_GT(rec.reachable, 0u);
  for (Stage s : {Stage::kAcquire, Stage::kDetectLaser, Stage::kSegment, Stage::kDetectGrasps,
                  Stage::kFilterGrasps, Stage::kSelectGrasp, Stage::kPlan, Stage::kExecute}) {
    ASSERT_NE(stage(rec, s), nullptr) << name(s);
    EXPECT_TRUE(stage(rec, s)->ok) << name(s);
  }
  // The selected grasp closes on the box: its centre within the box grown 1 cm.
  ASSERT_TRUE(rec.selected);
  const Eigen::Vector3d p = rec.selected->position();
  EXPECT_TRUE((p.array() > kCan.lo.array() - 0.01).all() &&
              (p.array() < kCan.hi.array() + 0.01).all())
      << p.transpose();
  // What the robot was asked: trajectories that each start where the arm is, in time order,
  // within the planner's joint speed; the gripper closed, then released; the projector lit the
  // target during execution and went dark after.
  ASSERT_GE(robot.trajectories.size(), 4u);  // reach, approach, lift, carry, (home)
  const double max_speed = WorkflowParams().motion.planner.max_velocity_radps;
  for (std::size_t k = 0; k < robot.trajectories.size(); ++k) {
    const auto& points = robot.trajectories[k].points;
    ASSERT_GE(points.size(), 2u);
    EXPECT_LT((points.front().q_rad - robot.trajectory_starts[k]).cwiseAbs().maxCoeff(), 1e-6)
        << "trajectory " << k;
    for (std::size_t i = 1; i < points.size(); ++i) {
      EXPECT_GT(points[i].t_s, points[i - 1].t_s);
      EXPECT_LE(points[i].qd_radps.cwiseAbs().maxCoeff(), max_speed + 1e-6);
    }
  }
  // Opened to the box's 6 cm and the pre-grasp margin on each side (at most the stroke), closed,
  // released.
  ASSERT_EQ(robot.gripper_commands.size(), 3u);
  const motion::SelectionParams selection = WorkflowParams().motion.selection;
  EXPECT_GE(robot.gripper_commands[0].width_m,
            std::min(0.06 + 2 * selection.pregrasp_margin_m, wire::kGripperStroke_m));
  EXPECT_LE(robot.gripper_commands[0].width_m, wire::kGripperStroke_m + 1e-9);
  EXPECT_LT(robot.gripper_commands[1].width_m, 0.01);  // close
  EXPECT_GT(robot.gripper_commands[2].width_m, 0.06);  // release over the basket
  EXPECT_DOUBLE_EQ(robot.gripper_commands[1].force_N,
                   WorkflowParams().motion.planner.grasp_force_n);
  EXPECT_TRUE(
      robot.projector_images.empty());  // no projector calibration: the projector stays dark
  EXPECT_FALSE(robot.monitor_frames.empty());
  EXPECT_EQ(robot.monitor_frames.back().status, "done");
}

TEST(PickWorkflow, TheProjectorLightsTheTargetWhileTheArmMoves) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  WorkflowParams params;
  wire::CameraModel projector;  // a projector on the crossbar, looking at the table
  projector.intrinsics = {1920, 1080, 1800.0, 1800.0, 960.0, 540.0};
  const Eigen::Vector3d z =
      (Eigen::Vector3d(0, 1.2, 0.46) - Eigen::Vector3d(0, 0.36, 1.45)).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  projector.X_VS.linear() << x, z.cross(x), z;
  projector.X_VS.translation() = Eigen::Vector3d(0, 0.36, 1.45);
  params.projector = projector;
  PickWorkflow flow(robot, kinematics(), params);
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  ASSERT_EQ(robot.projector_images.size(), 2u);  // lit for the execution, dark after
  const auto& lit = robot.projector_images[0];
  ASSERT_EQ(lit.width_px, 1920);
  const long white = std::count(lit.data.begin(), lit.data.end(), std::uint8_t{255});
  EXPECT_GT(white, 100);                                     // the box's top and front
  EXPECT_LT(white, static_cast<long>(lit.data.size() / 4));  // not the whole table
  EXPECT_TRUE(robot.projector_images[1].empty());
}

TEST(PickWorkflow, AUserWhoDoesNotAimIsALaserFailureBeforeAnyCapture) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.presses.clear();
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kDetectLaser);
  EXPECT_EQ(rec.detail, "the user did not aim");
  EXPECT_EQ(robot.captures, 0);
  EXPECT_TRUE(robot.trajectories.empty());
}

TEST(PickWorkflow, NoSpotInTheImagesIsALaserFailure) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  // The beam lands nowhere seen: at the first aim, at each of the two aims again the monitor asks
  // for, and when confirming.
  robot.presses = {{wire::Key::kConfirm, 0},
                   {wire::Key::kConfirm, 0},
                   {wire::Key::kConfirm, 0},
                   {wire::Key::kConfirm, 0}};
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kDetectLaser);
  EXPECT_THAT(rec.detail, HasSubstr("no laser point found"));
  EXPECT_FALSE(rec.laser_V);
  EXPECT_EQ(robot.captures, WorkflowParams().aim_looks + 1);
  EXPECT_TRUE(robot.trajectories.empty());
  const auto prompts =
      std::count_if(robot.monitor_frames.begin(), robot.monitor_frames.end(),
                    [](const wire::MonitorFrame& f) { return f.status == wire::kMonitorAimAgain; });
  EXPECT_EQ(prompts, WorkflowParams().aim_looks - 1);
}

// The sensors saw no spot at the first aim (the dot on a face none of them sees): the monitor
// says so, the user aims again and presses, the next look sees it, and the attempt goes on. A
// user who cancels at the prompt has given up: a laser failure.
TEST(PickWorkflow, NoSpotSeenTheUserAimsAgainWhenTheMonitorSaysSo) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.presses = {{wire::Key::kConfirm, 0}, {wire::Key::kConfirm, 1}, {wire::Key::kConfirm, 2}};
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_TRUE(rec.laser_V) << rec.detail;
  EXPECT_LT((*rec.laser_V - kAimOnCan).norm(), 0.01);
  EXPECT_EQ(robot.captures, 3);
  ASSERT_GE(robot.monitor_frames.size(), 2u);
  EXPECT_EQ(robot.monitor_frames[1].status, wire::kMonitorAimAgain);

  ScriptedRobot gives_up = robotWith({kFloor, kTable, kCan});
  gives_up.presses = {{wire::Key::kConfirm, 0}, {wire::Key::kCancel, 0}};
  PickWorkflow flow2(gives_up, kinematics());
  const AttemptRecord rec2 = flow2.pickAndDrop(1);
  EXPECT_EQ(rec2.failure, Failure::kDetectLaser);
  EXPECT_THAT(rec2.detail, HasSubstr("the user gave up aiming (no spot seen in 1 look:"));
  EXPECT_EQ(gives_up.captures, 1);
}

TEST(PickWorkflow, ALaserOnTheBareTableIsAGraspDetectionFailure) {
  // The spot on the table, more than the segmenter's 0.3 m crop away from the box and the table's
  // visible front edge: the plane is removed, nothing is left there. (Nearer the front edge, the
  // stack takes the edge's strip of points for the object and finds no grasp on it.)
  ScriptedRobot robot =
      robotWith({kFloor, kTable, kCan}, Eigen::Vector3d(-0.30, 1.40, kTableTop_m));
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kDetectGrasp) << rec.detail;
  EXPECT_EQ(rec.detail, "the segment at the laser point is empty");
  ASSERT_TRUE(rec.laser_V);
  EXPECT_TRUE(robot.trajectories.empty());
}

TEST(PickWorkflow, ABoxWiderThanTheGripperEverywayHasNoGrasp) {
  // 20 x 20 x 12 cm: wider than the 2F-85's 85 mm stroke across every pair of faces.
  const Box wide{{-0.05, 1.10, kTableTop_m}, {0.15, 1.30, kTableTop_m + 0.12}};
  ScriptedRobot robot =
      robotWith({kFloor, kTable, wide}, Eigen::Vector3d(0.035, 1.20, kTableTop_m + 0.12));
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kDetectGrasp) << rec.detail;
  EXPECT_EQ(rec.detail, "no grasp on the segment");
  EXPECT_GT(rec.segment_points, 500u);
  EXPECT_TRUE(robot.trajectories.empty());
}

TEST(PickWorkflow, ABoxOutOfTheArmsReachIsAnIkFailureWithReasons) {
  // A can 1.25 m ahead of the arm's base, on a deeper table: a UR5's wrist reaches 0.85 m, the
  // tcp (the wrist, the flange and the 2F-85) about 1.05 m.
  const Box deep_table{{-0.6, 0.95, kTableTop_m - 0.03}, {0.6, 2.3, kTableTop_m}};
  const Box far_can{{0.07, 1.97, kTableTop_m}, {0.13, 2.03, kTableTop_m + 0.12}};
  ScriptedRobot robot({kFloor, deep_table, far_can},
                      Eigen::Vector3d(0.085, 2.00, kTableTop_m + 0.12), WorkflowParams().home,
                      Eigen::Vector3d(0.0, 2.0, 0.46));
  robot.presses = aimAndConfirm();
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kIkOrPlanning) << rec.detail;
  EXPECT_THAT(rec.detail, HasSubstr("no grasp with a collision-free IK solution"));
  EXPECT_THAT(rec.detail, HasSubstr("no IK"));
  EXPECT_GT(rec.grasps, 0u);
  EXPECT_EQ(rec.reachable, 0u);
  EXPECT_TRUE(robot.trajectories.empty());
}

TEST(PickWorkflow, AnArmThatStopsShortIsAnExecutionFailureNamingTheStep) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.fail_arm_step = 0;  // the reach
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kExecute);
  EXPECT_EQ(rec.detail, "reach: protective stop");
  EXPECT_FALSE(rec.executed);
  EXPECT_EQ(robot.trajectories.size(), 1u);  // nothing after the step that stopped
  ASSERT_NE(stage(rec, Stage::kExecute), nullptr);
  EXPECT_FALSE(stage(rec, Stage::kExecute)->ok);
}

TEST(PickWorkflow, AnApproachThatEndsInContactIsNotAFailure) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.fail_arm_step = 1;  // the approach stops at the object, as it may by design
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kNone) << rec.detail;
  EXPECT_TRUE(rec.executed);
}

TEST(PickWorkflow, ADriverThatLosesTheArmIsASimulationFailure) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.fail_arm_step = 2;  // the lift
  robot.fail_status = wire::MotionStatus::kDiverged;
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1);
  EXPECT_EQ(rec.failure, Failure::kSimulation);
  EXPECT_EQ(rec.detail, "lift: the driver lost the arm");
}

TEST(PickWorkflow, ManualSelectionShowsClustersAndPlansTheConfirmedOne) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.presses.push_back({wire::Key::kConfirm, 2});  // the first cluster shown
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1, Selection::kManual);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  EXPECT_GE(rec.clusters, 1u);
  EXPECT_EQ(rec.key_presses, 1);
  bool shown = false;
  for (const auto& frame : robot.monitor_frames) shown = shown || !frame.clusters.empty();
  EXPECT_TRUE(shown);
}

TEST(PickWorkflow, AUserWhoCancelsTheManualChoiceCancelsTheAttempt) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.presses.push_back({wire::Key::kCancel, 2});
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndDrop(1, Selection::kManual);
  EXPECT_EQ(rec.failure, Failure::kCancelled);
  EXPECT_EQ(rec.detail, "the user did not confirm a grasp");
  EXPECT_TRUE(robot.trajectories.empty());
}

TEST(PickWorkflow, PickAndHoldFeelsAnEmptyHand) {
  // The fingers close to nothing (the object slipped away): the hand's encoders say so.
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.closed_width_m = 0.0;
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndHold(1);
  EXPECT_EQ(rec.failure, Failure::kExecute);
  EXPECT_THAT(rec.detail, HasSubstr("the hand is empty after the"));
  EXPECT_FALSE(flow.holding());
}

TEST(PickWorkflow, PickAndHoldKeepsTheObjectForThePlace) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  PickWorkflow flow(robot, kinematics());
  const AttemptRecord rec = flow.pickAndHold(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  EXPECT_TRUE(flow.holding());
  ASSERT_EQ(robot.gripper_commands.size(), 2u);  // opened to the pre-grasp, closed, not released
  EXPECT_LT(robot.gripper_commands[1].width_m, 0.01);
  flow.release();
  EXPECT_FALSE(flow.holding());
}

// Stage oracles (the experiment layer's `run --oracle`): each replaces exactly the stage it names.
TEST(PickWorkflow, ALaserOracleReplacesTheLaserDetection) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  robot.presses = {{wire::Key::kConfirm, 0}, {wire::Key::kConfirm, 0}};  // no spot seen
  PickWorkflow flow(robot, kinematics());
  StageOracles oracles;
  oracles.laser = [] { return std::optional<Eigen::Vector3d>(kAimOnCan); };
  flow.setOracles(oracles);
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  ASSERT_TRUE(rec.laser_V);
  EXPECT_EQ(*rec.laser_V, kAimOnCan);
  const auto confirming =
      std::find_if(rec.stages.rbegin(), rec.stages.rend(),
                   [](const StageRecord& r) { return r.stage == Stage::kDetectLaser; });
  ASSERT_NE(confirming, rec.stages.rend());
  EXPECT_EQ(confirming->detail, "confirming: oracle");  // the aiming capture's is the stack's
}

TEST(PickWorkflow, ASegmentOracleReplacesTheSegment) {
  // The laser on the bare table (an empty segment for the stack): the oracle gives the box.
  ScriptedRobot robot =
      robotWith({kFloor, kTable, kCan}, Eigen::Vector3d(-0.30, 1.40, kTableTop_m));
  PickWorkflow flow(robot, kinematics());
  StageOracles oracles;
  std::size_t on_box = 0;
  oracles.segment = [&](const perception::PointCloud& fused) {
    std::vector<int> indices;
    for (std::size_t i = 0; i < fused.size(); ++i) {
      const Eigen::Vector3d p = fused.points_V[i].cast<double>();
      if ((p.array() >= kCan.lo.array() - 0.002).all() &&
          (p.array() <= kCan.hi.array() + 0.002).all())
        indices.push_back(static_cast<int>(i));
    }
    on_box = indices.size();
    return indices;
  };
  flow.setOracles(oracles);
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  EXPECT_GT(on_box, 500u);
  // The box's points, less its lowest ones in the table's plane band (the stack's plane removal).
  EXPECT_LT(rec.segment_points, on_box);
  EXPECT_GT(rec.segment_points, 500u);
}

TEST(PickWorkflow, AGraspOracleReordersTheRankedGrasps) {
  ScriptedRobot robot = robotWith({kFloor, kTable, kCan});
  PickWorkflow flow(robot, kinematics());
  StageOracles oracles;
  std::optional<grasping::Grasp> put_first;
  oracles.grasps = [&](std::vector<motion::ReachableGrasp>* ranked) {
    ASSERT_GE(ranked->size(), 2u);
    std::reverse(ranked->begin(), ranked->end());
    put_first = ranked->front().grasp;
  };
  flow.setOracles(oracles);
  const AttemptRecord rec = flow.pickAndDrop(1);
  ASSERT_EQ(rec.failure, Failure::kNone) << rec.detail;
  ASSERT_TRUE(put_first && rec.selected);
  EXPECT_EQ(rec.selected->X_VG.matrix(), put_first->X_VG.matrix());  // planned first, and taken
}

}  // namespace
}  // namespace scooter::workflow
