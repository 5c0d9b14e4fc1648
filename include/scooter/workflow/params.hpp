#pragma once
// The stack's parameters and calibration as an application on the robot loads them: the
// parameter file (params/stack.yaml) read into the workflow's parameters, and the projector
// calibrated by the paper's wall procedure (§5.1). Links no simulator: the twin and a real robot
// load the stack alike.

#include <filesystem>

#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/wall_measurement.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::workflow {

/// The rules of the workflow's own parameters; a broken one throws std::invalid_argument naming
/// the field ("workflow.aim_looks = 0; must be in [1, 100]").
void validate(const WorkflowParams& params);

/// The parameter file read: its perception:, grasping: and motion: sections by each module's
/// loader, its workflow: section here (aim_looks, empty_hand_width_m, place_clearance_m,
/// support_gap_m, home). A key left out keeps its default; a section or key no loader reads, a
/// key given twice, a wrong type or a broken rule throws std::runtime_error naming the file and
/// the line. The projector stays uncalibrated (calibratedProjector).
WorkflowParams loadWorkflowParams(const std::filesystem::path& file);

/// The projector as mounted (its pose on the scooter, from the robot's description) with its
/// intrinsics from a wall measurement (interface::calibrateProjector).
wire::CameraModel calibratedProjector(wire::CameraModel mounted, const wire::WallMeasurement& wall);

}  // namespace scooter::workflow
