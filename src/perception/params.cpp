// The `perception:` section of the stack's parameter file.

#include <yaml-cpp/yaml.h>

#include "../common/yaml_errors.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "scooter/perception/perception.hpp"

namespace scooter::perception {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const YAML::Node& node, const std::string& what) {
  yaml::failAt(file, node, what);
}

using Setter = std::function<void(const YAML::Node&)>;

template <typename T>
Setter field(T* target) {
  return [target](const YAML::Node& node) { *target = node.as<T>(); };
}

/// Applies a mapping's keys through the setters; unknown keys and bad types are errors.
void apply(const fs::path& file, const YAML::Node& section, const std::string& prefix,
           const std::map<std::string, Setter>& setters) {
  if (!section.IsMap()) fail(file, section, prefix + " must be a mapping");
  for (const auto& kv : section) {
    const auto key = kv.first.as<std::string>();
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [k, _] : setters) known += (known.empty() ? "" : ", ") + k;
      fail(file, kv.first, "unknown key " + prefix + "." + key + " (known: " + known + ")");
    }
    try {
      it->second(kv.second);
    } catch (const YAML::Exception&) {
      fail(file, kv.second, prefix + "." + key + " has the wrong type");
    }
  }
}

}  // namespace

PerceptionParams loadPerceptionParams(const fs::path& path) {
  YAML::Node root;
  root = yaml::load(path, "the parameter file");
  PerceptionParams p;
  if (!root.IsMap()) fail(path, root, "expected a mapping of module sections");
  static const char* kModules[] = {"perception", "grasping", "motion", "interface", "workflow"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (std::find(std::begin(kModules), std::end(kModules), key) == std::end(kModules))
      fail(path, kv.first, "unknown section '" + key +
                               "' (known: perception, grasping, motion, interface, workflow)");
  }
  const YAML::Node section = root["perception"];
  if (!section) return p;
  apply(path, section, "perception",
        {{"fusion", [&](const YAML::Node& n) {
            apply(path, n, "perception.fusion",
                  {{"voxel_leaf_m", field(&p.fusion.voxel_leaf_m)},
                   {"stride_px", field(&p.fusion.stride_px)}});
          }},
         {"laser", [&](const YAML::Node& n) {
            auto& l = p.laser;
            apply(path, n, "perception.laser",
                  {{"blur_sigma_px", field(&l.blur_sigma_px)},
                   {"background_sigma_px", field(&l.background_sigma_px)},
                   {"min_contrast", field(&l.min_contrast)},
                   {"min_contrast_fraction", field(&l.min_contrast_fraction)},
                   {"min_peak", field(&l.min_peak)},
                   {"accept_single_if_unique", field(&l.accept_single_if_unique)},
                   {"min_area_px", field(&l.min_area_px)},
                   {"max_area_px", field(&l.max_area_px)},
                   {"depth_window_px", field(&l.depth_window_px)},
                   {"agree_m", field(&l.agree_m)},
                   {"min_sensors", field(&l.min_sensors)},
                   {"pair_min_m", field(&l.pair_min_m)},
                   {"pair_max_m", field(&l.pair_max_m)}});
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
                   {"crop_half_extent_m", field(&s.crop_half_extent_m)}});
          }}});
  // The rules live in the steps' constructors; re-throw their messages with the file's name.
  try {
    Perception check(p);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  return p;
}

}  // namespace scooter::perception
