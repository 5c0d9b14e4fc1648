#include "scooter/experiment/placement.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace scooter::experiment {
namespace {

/// How far a footprint keeps from a surface's edges (randomPlacements, sideBySidePlacements).
constexpr double kPlacementEdgeMargin_m = 0.03;

/// The radius of an object's footprint's bounding circle: what it covers at any yaw.
double footprintRadius_m(const twin::SceneModel& scene, const std::string& object) {
  const auto& size = scene.object(object).spec.size_m;
  return 0.5 * std::hypot(size.x(), size.y());
}

/// "W x D m", a surface's or a footprint's size, or "L m", to the centimetre.
std::string sizeText(double x_m, double y_m) {
  char text[48];
  std::snprintf(text, sizeof text, "%.2f x %.2f m", x_m, y_m);
  return text;
}
std::string sizeText(double length_m) {
  char text[24];
  std::snprintf(text, sizeof text, "%.2f m", length_m);
  return text;
}

/// The start of a message on `surface` of the scene in `file`.
std::string surfaceText(const std::filesystem::path& file, const twin::Surface& surface) {
  return file.string() + ": surface site 'surface_" + surface.name + "' (" +
         sizeText(2 * surface.half_extent_m.x(), 2 * surface.half_extent_m.y()) + ")";
}

/// What an object covers, for a message.
std::string footprintText(const twin::SceneModel& scene, const std::string& object) {
  const auto& size = scene.object(object).spec.size_m;
  return "'" + object + "' (footprint " + sizeText(size.x(), size.y()) + ", " +
         sizeText(2 * footprintRadius_m(scene, object)) + " across at some yaw)";
}

}  // namespace

std::vector<Placement> randomPlacements(const twin::SceneModel& scene, const twin::Surface& surface,
                                        const std::vector<std::string>& objects, double gap_m,
                                        std::mt19937_64& rng, double front_band_m) {
  std::vector<Placement> placed;
  std::vector<double> radii;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const auto& name : objects) {
    const double radius = footprintRadius_m(scene, name);
    const double hx = surface.half_extent_m.x() - radius - kPlacementEdgeMargin_m;
    const double hy = surface.half_extent_m.y() - radius - kPlacementEdgeMargin_m;
    if (hx <= 0 || hy <= 0) continue;  // not even alone: left out
    bool ok = false;
    for (int attempt = 0; attempt < 2000 && !ok; ++attempt) {
      Placement p{name, (2 * unit(rng) - 1) * hx, (2 * unit(rng) - 1) * hy,
                  (2 * unit(rng) - 1) * M_PI};
      // In the front band: the same draw mapped onto [-hy, front edge + band].
      if (front_band_m > 0)
        p.y_m = -hy + 0.5 * (p.y_m / hy + 1) *
                          (std::min(hy, front_band_m - surface.half_extent_m.y()) + hy);
      ok = true;
      for (size_t i = 0; i < placed.size() && ok; ++i)
        ok = std::hypot(p.x_m - placed[i].x_m, p.y_m - placed[i].y_m) >= radius + radii[i] + gap_m;
      if (ok) {
        placed.push_back(p);
        radii.push_back(radius);
      }
    }
    // No room beside the ones placed before it in 2000 draws: left out, and the trial holds
    // fewer (its lines name those left out; the surface holds each one alone: checkSurfaceHolds).
  }
  return placed;
}

std::vector<std::string> notPlaced(const std::vector<std::string>& objects,
                                   const std::vector<Placement>& placed) {
  std::vector<std::string> out;
  for (const auto& name : objects)
    if (std::none_of(placed.begin(), placed.end(),
                     [&](const Placement& p) { return p.object == name; }))
      out.push_back(name);
  return out;
}

void checkSurfaceHolds(const twin::SceneModel& scene, const std::filesystem::path& file,
                       const twin::Surface& surface, const std::vector<std::string>& objects,
                       const std::string& why) {
  // The widest first, so that the message names the object that needs the most room.
  std::vector<std::string> widest = objects;
  std::stable_sort(widest.begin(), widest.end(), [&](const std::string& a, const std::string& b) {
    return footprintRadius_m(scene, a) > footprintRadius_m(scene, b);
  });
  for (const auto& name : widest) {
    const double radius = footprintRadius_m(scene, name);
    if (surface.half_extent_m.x() - radius - kPlacementEdgeMargin_m <= 0 ||
        surface.half_extent_m.y() - radius - kPlacementEdgeMargin_m <= 0)
      throw std::runtime_error(surfaceText(file, surface) + " cannot hold object " +
                               footprintText(scene, name) + " alone, " +
                               sizeText(kPlacementEdgeMargin_m) + " from its edges; " + why);
  }
}

void checkSurfaceHoldsPair(const twin::SceneModel& scene, const std::filesystem::path& file,
                           const twin::Surface& surface, const std::vector<std::string>& objects,
                           double max_gap_m, const std::string& why) {
  // The two widest footprints, side by side at their worst yaws: every pair fits if they do.
  std::vector<std::string> widest = objects;
  std::stable_sort(widest.begin(), widest.end(), [&](const std::string& a, const std::string& b) {
    return footprintRadius_m(scene, a) > footprintRadius_m(scene, b);
  });
  if (widest.size() < 2) return;
  const double ra = footprintRadius_m(scene, widest[0]), rb = footprintRadius_m(scene, widest[1]);
  if (surface.half_extent_m.x() - kPlacementEdgeMargin_m <= ra + rb + 0.5 * max_gap_m ||
      surface.half_extent_m.y() - kPlacementEdgeMargin_m <= ra)
    throw std::runtime_error(surfaceText(file, surface) + " cannot hold objects " +
                             footprintText(scene, widest[0]) + " and " +
                             footprintText(scene, widest[1]) + " side by side, " +
                             sizeText(kPlacementEdgeMargin_m) + " from its edges; " + why);
}

std::vector<Placement> sideBySidePlacements(const twin::SceneModel& scene,
                                            const twin::Surface& surface, const std::string& left,
                                            const std::string& right, double min_gap_m,
                                            double max_gap_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Placement a{left, 0, 0, (2 * unit(rng) - 1) * M_PI}, b{right, 0, 0, (2 * unit(rng) - 1) * M_PI};
  // Half extents of a yawed footprint box along the surface's x and y.
  auto half = [&](const Placement& p) {
    const auto& size = scene.object(p.object).spec.size_m;
    const double c = std::abs(std::cos(p.yaw_rad)), s = std::abs(std::sin(p.yaw_rad));
    return Eigen::Vector2d(0.5 * (c * size.x() + s * size.y()),
                           0.5 * (s * size.x() + c * size.y()));
  };
  const Eigen::Vector2d ha = half(a), hb = half(b);
  const double gap = min_gap_m + (max_gap_m - min_gap_m) * unit(rng);
  const double pair = 2 * ha.x() + gap + 2 * hb.x();  // a's left edge to b's right edge
  const double span_x = surface.half_extent_m.x() - kPlacementEdgeMargin_m - 0.5 * pair;
  const double span_y =
      surface.half_extent_m.y() - kPlacementEdgeMargin_m - std::max(ha.y(), hb.y());
  if (span_x <= 0 || span_y <= 0)
    throw std::runtime_error("objects '" + left + "' and '" + right +
                             "' do not fit side by side on surface '" + surface.name + "'");
  const double cx = (2 * unit(rng) - 1) * span_x, cy = (2 * unit(rng) - 1) * span_y;
  a.x_m = cx - 0.5 * pair + ha.x();
  b.x_m = cx + 0.5 * pair - hb.x();
  a.y_m = b.y_m = cy;
  return {a, b};
}

void layOnSide(twin::World& world, const std::string& object, const twin::Surface& surface) {
  Eigen::Isometry3d X_WO = world.objectPose(object);
  X_WO.linear() =
      X_WO.linear() * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X_WO.translation().z() =
      surface.X_WS.translation().z() + 0.5 * world.scene().object(object).spec.size_m.y() + 0.002;
  world.placeObject(object, X_WO);
}

const twin::Surface& nearestSurface(const twin::World& world) {
  return nearestSurface(world.scene(), world.X_WV().translation().head<2>());
}

const twin::Surface& nearestSurface(const twin::SceneModel& scene, const Eigen::Vector2d& p_W) {
  const auto& surfaces = scene.surfaces();
  if (surfaces.empty())
    throw std::runtime_error(scene.scenePath().string() +
                             ": the scene has no surface_* sites to place objects on");
  const twin::Surface* best = &surfaces.front();
  for (const auto& s : surfaces)
    if ((s.X_WS.translation().head<2>() - p_W).norm() <
        (best->X_WS.translation().head<2>() - p_W).norm())
      best = &s;
  return *best;
}

}  // namespace scooter::experiment
