// The `grasping:` section of the stack's parameter file.

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <string>
#include <vector>

#include "scooter/common/yaml_errors.hpp"
#include "scooter/grasping/grasp_detector.hpp"

namespace scooter::grasping {

DetectorParams loadDetectorParams(const std::filesystem::path& path) {
  const YAML::Node root = yaml::load(path, "the parameter file");
  yaml::checkSections(path, root);
  DetectorParams p;
  const YAML::Node section = root["grasping"];
  if (!section) return p;
  using yaml::field;
  std::string normals = "toward_viewpoint";
  std::vector<std::vector<double>> calibration;
  yaml::apply(path, section, "grasping",
              {{"hand",
                [&](const YAML::Node& n) {
                  auto& h = p.hand;
                  yaml::apply(path, n, "grasping.hand",
                              {{"max_opening_m", field(&h.max_opening_m)},
                               {"finger_width_m", field(&h.finger_width_m)},
                               {"finger_height_m", field(&h.finger_height_m)},
                               {"hand_depth_m", field(&h.hand_depth_m)},
                               {"palm_depth_m", field(&h.palm_depth_m)},
                               {"palm_width_m", field(&h.palm_width_m)},
                               {"palm_height_m", field(&h.palm_height_m)},
                               {"pad_center_m", field(&h.pad_center_m)}});
                }},
               {"seeds", field(&p.seeds)},
               {"seed", field(&p.seed)},
               {"max_object_points", field(&p.max_object_points)},
               {"normal_radius_m", field(&p.normal_radius_m)},
               {"orientations", field(&p.orientations)},
               {"lateral_steps", field(&p.lateral_steps)},
               {"min_closing_points", field(&p.min_closing_points)},
               {"width_margin_m", field(&p.width_margin_m)},
               {"collision_voxel_m", field(&p.collision_voxel_m)},
               {"occlusion_check", field(&p.occlusion_check)},
               {"occlusion_margin_m", field(&p.occlusion_margin_m)},
               {"unseen_estimate", field(&p.unseen_estimate)},
               {"approach_sweep_m", field(&p.approach_sweep_m)},
               {"friction", field(&p.friction)},
               {"hidden_contact", field(&p.hidden_contact)},
               {"unseen_max_tilt_deg", field(&p.unseen_max_tilt_deg)},
               {"support_clearance_m", field(&p.support_clearance_m)},
               {"min_score", field(&p.min_score)},
               {"score_calibration", field(&calibration)},
               {"dedupe_distance_m", field(&p.dedupe_distance_m)},
               {"dedupe_angle_deg", field(&p.dedupe_angle_deg)},
               {"max_grasps", field(&p.max_grasps)},
               {"normals", field(&normals)}});
  for (std::size_t i = 0; i < calibration.size(); ++i) {
    const auto& step = calibration[i];
    const std::string at = "grasping.score_calibration[" + std::to_string(i) + "]";
    const auto fail = [&](const std::string& why) {
      yaml::failAt(path, section["score_calibration"][i], at + " " + why);
    };
    if (step.size() != 2 || !std::isfinite(step[0]) || !std::isfinite(step[1]))
      fail("must be [score, success], two numbers");
    if (!(step[0] >= 0 && step[0] <= 1 && step[1] >= 0 && step[1] <= 1))
      fail("must be [score, success], each in [0, 1]");
    if (i > 0 && !(step[0] > calibration[i - 1][0])) fail("has a score not above the one before");
    if (i > 0 && !(step[1] >= calibration[i - 1][1]))
      fail("has a success below the one before (the fit does not fall)");
    p.score_calibration.emplace_back(step[0], step[1]);
  }
  if (normals == "outward_from_centroid")
    p.normals = DetectorParams::Normals::kOutwardFromCentroid;
  else if (normals != "toward_viewpoint")
    yaml::failAt(
        path, section["normals"],
        "grasping.normals = '" + normals + "'; must be toward_viewpoint or outward_from_centroid");
  try {
    OurGraspDetector check(p);  // the rules live in the detector's constructor
  } catch (const std::invalid_argument& e) {
    yaml::failRule(path, root, e.what());
  }
  return p;
}

}  // namespace scooter::grasping
