#pragma once
// What a scene must be before a trial runs on it (twin side: it reads the compiled model): each
// surface a face its objects can stand on, and the scooter free where it starts. A scene that
// says one thing in its sites and another in its geoms ran without a word before: objects placed
// inside a slab on the table, dropped onto a site 30 cm above it or falling from one under it,
// the arm's base and post inside a desk at the start pose.
// Tests: SceneCheck.* (tests/twin/scene_model_test.cpp).

#include <filesystem>
#include <memory>

#include "scooter/twin/scene_model.hpp"

namespace scooter::twin {

/// How far from a surface's site its furniture's top face may be (m): a site 5 mm above the top
/// or below it is the author's rounding, one further is a surface that is not there.
constexpr double kSurfaceTolerance_m = 0.005;

/// Checks the scene (`file` names it in the messages) and throws std::runtime_error saying the
/// file, the site or geoms, and what was expected, at the first of:
/// - no `surface_*` site, or no `start_point*` site;
/// - a `surface_*` site with, at its centre or at one of four points halfway to its edges, no
///   static geom (furniture welded to the world, or the floor) just below it
///   (kSurfaceTolerance_m), or one just above it (something standing on the surface, or the site
///   under the top);
/// - a start point (every `start_point*` site) where the scooter, with the arm at home, touches
///   anything (both geoms named, and how deep).
/// A mesh or height field is not looked inside: only primitives and planes.
void checkScene(const std::shared_ptr<const SceneModel>& scene, const std::filesystem::path& file);

}  // namespace scooter::twin
