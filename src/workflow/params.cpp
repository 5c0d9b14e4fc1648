// The stack's parameter file read into the workflow's parameters, and the projector's
// calibration (workflow/params.hpp).
#include "scooter/workflow/params.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "scooter/common/yaml_errors.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/wire/validate.hpp"

namespace scooter::workflow {

void validate(const WorkflowParams& p) {
  wire::requireInRange(p.aim_looks, 1, 100, "workflow.aim_looks");
  wire::requireInRange(p.empty_hand_width_m, 0, wire::kGripperStroke_m,
                       "workflow.empty_hand_width_m");
  wire::requireInRange(p.place_clearance_m, 0, 0.1, "workflow.place_clearance_m");
  wire::requireInRange(p.support_gap_m, 0, 0.5, "workflow.support_gap_m");
  for (int i = 0; i < 6; ++i)
    wire::requireInRange(p.home[i], -2 * M_PI, 2 * M_PI,
                         "workflow.home[" + std::to_string(i) + "] (rad)");
}

WorkflowParams loadWorkflowParams(const std::filesystem::path& file) {
  WorkflowParams p;
  p.perception = perception::loadPerceptionParams(file);
  p.detector = grasping::loadDetectorParams(file);
  p.motion = motion::loadMotionParams(file);
  const YAML::Node root = yaml::load(file, "the parameter file");
  const YAML::Node section = root["workflow"];
  if (!section) return p;
  using yaml::field;
  std::vector<double> home;
  bool home_given = false;
  yaml::apply(file, section, "workflow",
              {{"aim_looks", field(&p.aim_looks)},
               {"empty_hand_width_m", field(&p.empty_hand_width_m)},
               {"place_clearance_m", field(&p.place_clearance_m)},
               {"support_gap_m", field(&p.support_gap_m)},
               {"home", [&](const YAML::Node& n) {
                  field (&home)(n);
                  home_given = true;
                  if (home.size() != 6)
                    yaml::failAt(file, n, "workflow.home must be six joint angles [rad]");
                }}});
  if (home_given)
    for (int i = 0; i < 6; ++i) p.home[i] = home[i];
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    yaml::failRule(file, root, e.what());
  }
  return p;
}

wire::CameraModel calibratedProjector(wire::CameraModel mounted,
                                      const wire::WallMeasurement& wall) {
  mounted.intrinsics = interface::calibrateProjector(wall);
  return mounted;
}

}  // namespace scooter::workflow
