// The `motion:` section of the stack's parameter file.

#include "scooter/motion/params.hpp"

#include <yaml-cpp/yaml.h>

#include "scooter/common/yaml_errors.hpp"
#include "scooter/wire/validate.hpp"

namespace scooter::motion {

void validate(const SelectionParams& p) {
  wire::requirePositive(p.width_window_m, "motion.selection.width_window_m");
  wire::requireInRange(p.min_width_m, 0, p.max_width_m, "motion.selection.min_width_m");
  wire::requirePositive(p.max_width_m, "motion.selection.max_width_m");
  wire::requirePositive(p.joint_range_rad, "motion.selection.joint_range_rad");
  wire::requireInRange(p.side_axis_z, 0, 1, "motion.selection.side_axis_z");
  wire::requirePositive(p.gripper_length_m, "motion.selection.gripper_length_m");
  wire::requireInRange(p.laser_threshold_m, 0, 10, "motion.selection.laser_threshold_m");
  wire::requireInRange(p.laser_gain, 0, 1e3, "motion.selection.laser_gain");
  wire::requireInRange(p.pregrasp_distance_m, 0, 0.5, "motion.selection.pregrasp_distance_m");
  wire::requireInRange(p.pregrasp_margin_m, 0, 0.1, "motion.selection.pregrasp_margin_m");
  wire::requirePositive(p.max_branch_jump_rad, "motion.selection.max_branch_jump_rad");
  wire::requirePositive(p.cluster_distance_m, "motion.selection.cluster_distance_m");
}

MotionParams loadMotionParams(const std::filesystem::path& path) {
  const YAML::Node root = yaml::load(path, "the parameter file");
  yaml::checkSections(path, root);
  MotionParams p;
  const YAML::Node section = root["motion"];
  if (!section) return p;
  using yaml::field;
  auto& c = p.collision;
  auto& s = p.selection;
  auto& m = p.planner;
  std::vector<double> rim;
  yaml::apply(path, section, "motion",
              {{"collision",
                [&](const YAML::Node& n) {
                  yaml::apply(path, n, "motion.collision",
                              {{"voxel_m", field(&c.voxel_m)},
                               {"self_filter_padding_m", field(&c.self_filter_padding_m)},
                               {"target_padding_m", field(&c.target_padding_m)},
                               {"target_voxel_m", field(&c.target_voxel_m)},
                               {"near_target_m", field(&c.near_target_m)},
                               {"held_padding_m", field(&c.held_padding_m)},
                               {"held_max_tilt_deg", field(&c.held_max_tilt_deg)},
                               {"min_height_m", field(&c.min_height_m)}});
                }},
               {"selection",
                [&](const YAML::Node& n) {
                  yaml::apply(path, n, "motion.selection",
                              {{"width_window_m", field(&s.width_window_m)},
                               {"min_width_m", field(&s.min_width_m)},
                               {"max_width_m", field(&s.max_width_m)},
                               {"joint_range_rad", field(&s.joint_range_rad)},
                               {"side_axis_z", field(&s.side_axis_z)},
                               {"gripper_length_m", field(&s.gripper_length_m)},
                               {"laser_threshold_m", field(&s.laser_threshold_m)},
                               {"laser_gain", field(&s.laser_gain)},
                               {"pregrasp_distance_m", field(&s.pregrasp_distance_m)},
                               {"pregrasp_margin_m", field(&s.pregrasp_margin_m)},
                               {"max_branch_jump_rad", field(&s.max_branch_jump_rad)},
                               {"cluster_distance_m", field(&s.cluster_distance_m)}});
                }},
               {"planner", [&](const YAML::Node& n) {
                  yaml::apply(path, n, "motion.planner",
                              {{"max_velocity_radps", field(&m.max_velocity_radps)},
                               {"max_acceleration_radps2", field(&m.max_acceleration_radps2)},
                               {"sample_period_s", field(&m.sample_period_s)},
                               {"check_displacement_m", field(&m.check_displacement_m)},
                               {"cartesian_step_m", field(&m.cartesian_step_m)},
                               {"max_joint_step_rad", field(&m.max_joint_step_rad)},
                               {"check_budget", field(&m.check_budget)},
                               {"range_rad", field(&m.range_rad)},
                               {"max_grasps", field(&m.max_grasps)},
                               {"lift_m", field(&m.lift_m)},
                               {"min_lift_m", field(&m.min_lift_m)},
                               {"basket_rim_V", field(&rim)},
                               {"drop_clearance_m", field(&m.drop_clearance_m)},
                               {"release_width_m", field(&m.release_width_m)},
                               {"release_dwell_s", field(&m.release_dwell_s)},
                               {"grasp_force_n", field(&m.grasp_force_n)}});
                  if (n["basket_rim_V"]) {
                    if (rim.size() != 3)
                      yaml::failAt(path, n["basket_rim_V"],
                                   "motion.planner.basket_rim_V must be [x, y, z]");
                    m.basket_rim_V = Eigen::Vector3d(rim[0], rim[1], rim[2]);
                  }
                  if (!(m.min_lift_m > 0 && m.min_lift_m <= m.lift_m))
                    yaml::failAt(path, n["min_lift_m"] ? n["min_lift_m"] : n,
                                 "motion.planner.min_lift_m must be > 0 and at most lift_m");
                }}});
  try {  // the rules live in the constructors and validate()
    validate(s);
    const Kinematics k = Kinematics::loadDefault();
    const CollisionWorld world(k, {}, c);
    const Ur5Ik ik(k);
    MotionPlanner check(ik, world, m);
  } catch (const std::invalid_argument& e) {
    yaml::failRule(path, root, e.what());
  }
  return p;
}

}  // namespace scooter::motion
