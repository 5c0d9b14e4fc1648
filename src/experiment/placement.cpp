#include "scooter/experiment/placement.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace scooter::experiment {

std::vector<Placement> randomPlacements(const twin::SceneModel& scene, const twin::Surface& surface,
                                        const std::vector<std::string>& objects, double gap_m,
                                        std::mt19937_64& rng, double front_band_m) {
  std::vector<Placement> placed;
  std::vector<double> radii;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kEdgeMargin_m = 0.03;
  for (const auto& name : objects) {
    const auto& size = scene.object(name).spec.size_m;
    const double radius = 0.5 * std::hypot(size.x(), size.y());
    const double hx = surface.half_extent_m.x() - radius - kEdgeMargin_m;
    const double hy = surface.half_extent_m.y() - radius - kEdgeMargin_m;
    if (hx <= 0 || hy <= 0)
      throw std::runtime_error("object '" + name + "' does not fit on surface '" + surface.name +
                               "'");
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
    if (!ok)
      throw std::runtime_error("cannot place object '" + name + "' on surface '" + surface.name +
                               "' at least " + std::to_string(gap_m) + " m from the others");
  }
  return placed;
}

std::vector<Placement> sideBySidePlacements(const twin::SceneModel& scene,
                                            const twin::Surface& surface, const std::string& left,
                                            const std::string& right, double min_gap_m,
                                            double max_gap_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kEdgeMargin_m = 0.03;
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
  const double span_x = surface.half_extent_m.x() - kEdgeMargin_m - 0.5 * pair;
  const double span_y = surface.half_extent_m.y() - kEdgeMargin_m - std::max(ha.y(), hb.y());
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
  const auto& surfaces = world.scene().surfaces();
  if (surfaces.empty())
    throw std::runtime_error(world.scene().scenePath().string() +
                             ": the scene has no surface_* sites to place objects on");
  const Eigen::Vector3d origin = world.X_WV().translation();
  const twin::Surface* best = &surfaces.front();
  for (const auto& s : surfaces)
    if ((s.X_WS.translation() - origin).head<2>().norm() <
        (best->X_WS.translation() - origin).head<2>().norm())
      best = &s;
  return *best;
}

}  // namespace scooter::experiment
