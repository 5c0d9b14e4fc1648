#pragma once
// 8.3's layout (DESIGN §4): 28 objects on the kitchen's 28 tags, upright or on their side, spread
// along each surface's line of tags where wide ones would overlap; the free spots a person points
// at to put something down, and the neighbour that stands in the way of a pick.

#include <Eigen/Geometry>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "scooter/twin/scene_model.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::experiment {

/// 8.3: an object on a tag, upright or on its side: its pose on the surface with the narrower
/// side along the tags' line (as a person lines things up), and its footprint there.
struct OnTag {
  std::string object, tag, surface;
  bool upright = true;
  Eigen::Matrix3d R_SO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_S = Eigen::Vector3d::Zero();  // the posed box's half extents, surface axes
  double x_S = 0, y_S = 0;
};

/// The object on the tag, posed: the narrower side along the tags' line (as a person lines
/// things up), on the tag, but not hanging over the surface's front or back edge.
OnTag poseOnTag(const twin::SceneModel& scene, const twin::Tag& tag, const std::string& object,
                bool upright);

/// Spreads a surface's objects along its tags' line where wide ones would overlap (at least 5 mm
/// apart), keeping their order, and inside the surface.
void spreadAlongLine(std::vector<OnTag*>& row, const twin::Surface& surface);

/// A spot on `surface` a person would point at to put `object` down: in the front 25 cm, its
/// footprint's circle at least 3 cm from every other object's there (and, if `seen` is given,
/// one it accepts). Nothing if none is free.
std::optional<Eigen::Vector3d> freeSpot(
    const twin::World& world, const twin::Surface& surface, const std::string& object,
    const std::vector<std::string>& others, std::mt19937_64& rng,
    const std::function<bool(const Eigen::Vector3d&)>& seen = {});

/// The nearest other object on the same surface closer than `gap_m` to `target` (their boxes'
/// centres' horizontal distance less the two half diagonals), or "".
std::string blockingNeighbour(const twin::World& world, const std::string& target,
                              const std::vector<std::string>& objects, double gap_m);

}  // namespace scooter::experiment
