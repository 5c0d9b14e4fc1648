// The stack's parameters and calibration as an application on the robot loads them
// (workflow/params.hpp): the parameter file into the workflow's parameters, every section and key
// read by a loader or refused naming its line; the projector calibrated from a wall measurement.
// Links `workflow` only, no simulator. Label: quick.

#include "scooter/workflow/params.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "scooter/interface/projector.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::workflow {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("workflow_params_" + name);
  std::ofstream(path) << text;
  return path;
}

TEST(WorkflowParams, TheCommittedFileLoadsAsTheDefaults) {
  const WorkflowParams p = loadWorkflowParams(wire::projectRoot() / "params" / "stack.yaml");
  const WorkflowParams defaults;
  EXPECT_EQ(p.aim_looks, defaults.aim_looks);
  EXPECT_DOUBLE_EQ(p.empty_hand_width_m, defaults.empty_hand_width_m);
  EXPECT_DOUBLE_EQ(p.place_clearance_m, defaults.place_clearance_m);
  EXPECT_DOUBLE_EQ(p.support_gap_m, defaults.support_gap_m);
  EXPECT_TRUE(p.home.isApprox(defaults.home));
  EXPECT_FALSE(p.projector);  // calibrated apart (calibratedProjector)
  // The modules' sections are their loaders'.
  EXPECT_DOUBLE_EQ(p.motion.selection.width_window_m,
                   motion::loadMotionParams(wire::projectRoot() / "params" / "stack.yaml")
                       .selection.width_window_m);
}

TEST(WorkflowParams, TheWorkflowSectionIsRead) {
  const WorkflowParams p =
      loadWorkflowParams(write("read.yaml",
                               "workflow:\n  aim_looks: 5\n  place_clearance_m: 0.02\n"
                               "  home: [-2.0, 0.3, 1.8, -3.6, -1.57, 0.1]\n"
                               "motion:\n  selection:\n    width_window_m: 0.02\n"));
  EXPECT_EQ(p.aim_looks, 5);
  EXPECT_DOUBLE_EQ(p.place_clearance_m, 0.02);
  EXPECT_DOUBLE_EQ(p.home[0], -2.0);
  EXPECT_DOUBLE_EQ(p.home[5], 0.1);
  EXPECT_DOUBLE_EQ(p.motion.selection.width_window_m, 0.02);
}

TEST(WorkflowParams, WhatNoLoaderReadsOrABrokenRuleNamesItsLine) {
  EXPECT_THAT([] { loadWorkflowParams(write("key.yaml", "workflow:\n  aim_loks: 5\n")); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("key.yaml:2"), HasSubstr("unknown key workflow.aim_loks"))));
  EXPECT_THAT([] { loadWorkflowParams(write("section.yaml", "interface:\n  close_px: 3\n")); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("section.yaml:1"), HasSubstr("section 'interface'"))));
  EXPECT_THAT(
      [] {
        loadWorkflowParams(
            write("rule.yaml", "workflow:\n  support_gap_m: 0.01\n  aim_looks: 0\n"));
      },
      ThrowsMessage<std::runtime_error>(AllOf(
          HasSubstr("rule.yaml:3"), HasSubstr("workflow.aim_looks = 0; must be in [1, 100]"))));
  EXPECT_THAT([] { loadWorkflowParams(write("home.yaml", "workflow:\n  home: [0, 1, 2]\n")); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("home.yaml:2"), HasSubstr("six joint angles"))));
  EXPECT_THAT(
      [] { loadWorkflowParams(write("far.yaml", "workflow:\n  home: [0, 0, 9, 0, 0, 0]\n")); },
      ThrowsMessage<std::runtime_error>(
          AllOf(HasSubstr("far.yaml:2"), HasSubstr("workflow.home[2] (rad) = 9"))));
  EXPECT_THAT(
      [] {
        loadWorkflowParams(write("twice.yaml", "workflow:\n  aim_looks: 2\n  aim_looks: 3\n"));
      },
      ThrowsMessage<std::runtime_error>(
          AllOf(HasSubstr("twice.yaml:3"), HasSubstr("given twice (first on line 2)"))));
  EXPECT_THAT([] { loadWorkflowParams(write("type.yaml", "workflow:\n  aim_looks: many\n")); },
              ThrowsMessage<std::runtime_error>(AllOf(
                  HasSubstr("type.yaml:2"), HasSubstr("workflow.aim_looks has the wrong type"))));
}

TEST(WorkflowParams, TheProjectorKeepsItsMountAndTakesTheWallsIntrinsics) {
  wire::CameraModel mounted;
  mounted.X_VS.translation() = Eigen::Vector3d(0.1, 0.8, 1.2);
  mounted.X_VS.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  wire::WallMeasurement wall;
  wall.distance_m = 2.0;
  wall.width_m = 1.6;
  wall.height_m = 0.9;
  wall.principal_x_m = 0.8;
  wall.principal_y_m = 0.9;
  const wire::CameraModel projector = calibratedProjector(mounted, wall);
  EXPECT_TRUE(projector.X_VS.isApprox(mounted.X_VS));
  const wire::Intrinsics k = interface::calibrateProjector(wall);
  EXPECT_DOUBLE_EQ(projector.intrinsics.fx_px, k.fx_px);
  EXPECT_DOUBLE_EQ(projector.intrinsics.cy_px, k.cy_px);
  EXPECT_NEAR(projector.intrinsics.fx_px, 1920 * 2.0 / 1.6, 1e-9);  // f = w Z / W
}

}  // namespace
}  // namespace scooter::workflow
