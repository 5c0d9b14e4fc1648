// The `perception:` section of the stack's parameter file.

#include <yaml-cpp/yaml.h>

#include "scooter/common/yaml_errors.hpp"

#include <stdexcept>

#include "scooter/perception/perception.hpp"

namespace scooter::perception {
namespace {

namespace fs = std::filesystem;

using yaml::apply;
using yaml::field;

}  // namespace

PerceptionParams loadPerceptionParams(const fs::path& path) {
  YAML::Node root;
  root = yaml::load(path, "the parameter file");
  PerceptionParams p;
  yaml::checkSections(path, root);
  const YAML::Node section = root["perception"];
  if (!section) return p;
  apply(path, section, "perception",
        {{"fusion",
          [&](const YAML::Node& n) {
            apply(path, n, "perception.fusion",
                  {{"voxel_leaf_m", field(&p.fusion.voxel_leaf_m)},
                   {"stride_px", field(&p.fusion.stride_px)}});
          }},
         {"laser",
          [&](const YAML::Node& n) {
            auto& l = p.laser;
            apply(path, n, "perception.laser",
                  {{"blur_sigma_px", field(&l.blur_sigma_px)},
                   {"background_sigma_px", field(&l.background_sigma_px)},
                   {"min_contrast", field(&l.min_contrast)},
                   {"min_contrast_fraction", field(&l.min_contrast_fraction)},
                   {"min_headroom", field(&l.min_headroom)},
                   {"washed_out_min_area_px", field(&l.washed_out_min_area_px)},
                   {"min_peak", field(&l.min_peak)},
                   {"accept_single_if_unique", field(&l.accept_single_if_unique)},
                   {"min_area_px", field(&l.min_area_px)},
                   {"max_area_px", field(&l.max_area_px)},
                   {"depth_window_px", field(&l.depth_window_px)},
                   {"agree_m", field(&l.agree_m)},
                   {"min_sensors", field(&l.min_sensors)},
                   {"pair_min_m", field(&l.pair_min_m)},
                   {"pair_max_m", field(&l.pair_max_m)},
                   {"robot_padding_m", field(&l.robot_padding_m)}});
          }},
         {"segment", [&](const YAML::Node& n) {
            auto& s = p.segment;
            apply(path, n, "perception.segment",
                  {{"plane_distance_m", field(&s.plane_distance_m)},
                   {"plane_max_angle_deg", field(&s.plane_max_angle_deg)},
                   {"plane_min_inliers", field(&s.plane_min_inliers)},
                   {"max_removed_fraction", field(&s.max_removed_fraction)},
                   {"max_planes", field(&s.max_planes)},
                   {"ransac_sample_points", field(&s.ransac_sample_points)},
                   {"ransac_iterations", field(&s.ransac_iterations)},
                   {"cluster_tolerance_m", field(&s.cluster_tolerance_m)},
                   {"min_cluster_points", field(&s.min_cluster_points)},
                   {"ball_radius_m", field(&s.ball_radius_m)},
                   {"crop_half_extent_m", field(&s.crop_half_extent_m)},
                   {"surface_sigmas", field(&s.surface_sigmas)},
                   {"regrow_in_band", field(&s.regrow_in_band)},
                   {"max_band_spread", field(&s.max_band_spread)},
                   {"refit_planes", field(&s.refit_planes)}});
          }}});
  // The rules live in the steps' constructors; re-throw their messages with the file's name.
  try {
    Perception check(p);
  } catch (const std::invalid_argument& e) {
    yaml::failRule(path, root, e.what());
  }
  return p;
}

}  // namespace scooter::perception
