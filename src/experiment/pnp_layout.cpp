#include "scooter/experiment/pnp_layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scooter::experiment {

OnTag poseOnTag(const twin::SceneModel& scene, const twin::Tag& tag, const std::string& object,
                bool upright) {
  OnTag p{object, tag.name, tag.surface, upright};
  const twin::Surface& surface = scene.surface(tag.surface);
  const Eigen::Vector3d size = scene.object(object).spec.size_m;
  const Eigen::Matrix3d lie =
      upright ? Eigen::Matrix3d::Identity()
              : Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (double yaw : {0.0, M_PI / 2}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * lie;
    const Eigen::Vector3d half = 0.5 * (R.cwiseAbs() * size);
    if (yaw == 0.0 || half.x() < p.half_S.x()) p.R_SO = R, p.half_S = half;
  }
  const Eigen::Vector3d t_S = surface.X_WS.inverse() * tag.p_W;
  p.x_S = t_S.x();
  // On the tag, but not hanging over the front or back edge.
  p.y_S = std::clamp(t_S.y(), -surface.half_extent_m.y() + p.half_S.y() + 0.01,
                     surface.half_extent_m.y() - p.half_S.y() - 0.01);
  return p;
}

/// Spreads a surface's objects along its tags' line where wide ones would overlap (at least 5 mm
/// apart), keeping their order, and inside the surface.
void spreadAlongLine(std::vector<OnTag*>& row, const twin::Surface& surface) {
  std::sort(row.begin(), row.end(), [](const OnTag* a, const OnTag* b) { return a->x_S < b->x_S; });
  for (int pass = 0; pass < 200; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i + 1 < row.size(); ++i) {
      const double need = row[i]->half_S.x() + row[i + 1]->half_S.x() + 0.005;
      const double gap = row[i + 1]->x_S - row[i]->x_S;
      if (gap < need - 1e-9) {
        row[i]->x_S -= 0.5 * (need - gap);
        row[i + 1]->x_S += 0.5 * (need - gap);
        moved = true;
      }
    }
    if (!row.empty()) {  // the row inside the surface
      const double lo = -surface.half_extent_m.x() + 0.01, hi = surface.half_extent_m.x() - 0.01;
      const double under = lo - (row.front()->x_S - row.front()->half_S.x());
      const double over = (row.back()->x_S + row.back()->half_S.x()) - hi;
      const double shift = under > 0 ? under : over > 0 ? -over : 0.0;
      for (OnTag* p : row) p->x_S += shift;
    }
    if (!moved) break;
  }
}

std::optional<Eigen::Vector3d> freeSpot(const twin::World& world, const twin::Surface& surface,
                                        const std::string& object,
                                        const std::vector<std::string>& others,
                                        std::mt19937_64& rng,
                                        const std::function<bool(const Eigen::Vector3d&)>& seen,
                                        double front_m) {
  const auto& scene = world.scene();
  const double radius = 0.5 * scene.object(object).spec.size_m.head<2>().norm();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double hx = surface.half_extent_m.x() - radius - 0.02,
               hy = surface.half_extent_m.y() - radius - 0.02;
  if (hx <= 0 || hy <= 0) return std::nullopt;
  const double y_hi = std::min(hy, -surface.half_extent_m.y() + front_m);
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d p_S((2 * unit(rng) - 1) * hx, -hy + unit(rng) * (y_hi + hy), 0);
    const Eigen::Vector3d p_W = surface.X_WS * p_S;
    bool free = true;
    for (const auto& other : others) {
      if (other == object) continue;
      // Objects standing on this surface (not on the shelf above or below it), by footprint.
      const Eigen::Isometry3d X_WQ = world.objectPose(other);
      const Eigen::Vector3d q = X_WQ.translation();
      const double dz = q.z() - p_W.z();
      if (dz < -0.05 || dz > 0.25) continue;
      const Eigen::Vector3d extent = X_WQ.linear().cwiseAbs() * scene.object(other).spec.size_m;
      if ((q - p_W).head<2>().norm() < radius + 0.5 * extent.head<2>().norm() + 0.03) free = false;
    }
    if (free && (!seen || seen(p_W))) return p_W;
  }
  return std::nullopt;
}

/// The nearest other object on the same surface closer than `gap_m` to `target` (their boxes'
/// centres' horizontal distance less the two half diagonals), or "".
std::string blockingNeighbour(const twin::World& world, const std::string& target,
                              const std::vector<std::string>& objects, double gap_m) {
  const auto& scene = world.scene();
  const Eigen::Vector3d p = world.objectPose(target).translation();
  const double r = 0.5 * scene.object(target).spec.size_m.head<2>().norm();
  std::string best;
  double best_gap = gap_m;
  for (const auto& other : objects) {
    if (other == target) continue;
    const Eigen::Vector3d q = world.objectPose(other).translation();
    if (std::abs(q.z() - p.z()) > 0.15) continue;  // not on the same surface
    const double gap =
        (q - p).head<2>().norm() - r - 0.5 * scene.object(other).spec.size_m.head<2>().norm();
    if (gap < best_gap) best_gap = gap, best = other;
  }
  return best;
}

namespace {

/// A box's half extent along a horizontal unit direction u_W (its three axes projected).
double halfExtentAlong(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& size_m,
                       const Eigen::Vector3d& u_W) {
  return 0.5 * (X_WO.linear().transpose() * u_W).cwiseAbs().dot(size_m);
}

}  // namespace

std::string neighbourInTheWay(const twin::World& world, const std::string& target,
                              const std::vector<std::string>& objects, double stroke_m,
                              double finger_m, double margin_m) {
  const auto& scene = world.scene();
  const Eigen::Isometry3d X_WT = world.objectPose(target);
  const Eigen::Vector3d size = scene.object(target).spec.size_m;
  // The target's horizontal sides: its two box axes nearest level, projected onto the floor.
  int vertical = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(X_WT.linear()(2, i)) > std::abs(X_WT.linear()(2, vertical))) vertical = i;
  const double tilt = std::acos(std::min(1.0, std::abs(X_WT.linear()(2, vertical))));
  struct Side {
    Eigen::Vector3d u_W;
    bool closable = false, blocked = false;
  };
  std::vector<Side> sides;
  for (int i = 0; i < 3; ++i) {
    if (i == vertical) continue;
    Eigen::Vector3d u = X_WT.linear().col(i);
    u.z() = 0;
    if (u.norm() < 1e-6) continue;
    u.normalize();
    sides.push_back({u, 2 * halfExtentAlong(X_WT, size, u) + margin_m <= stroke_m});
  }
  const bool any_closable =
      std::any_of(sides.begin(), sides.end(), [](const Side& s) { return s.closable; });
  std::string nearest;
  double nearest_gap = std::numeric_limits<double>::infinity();
  bool leans = false;
  for (const auto& other : objects) {
    if (other == target) continue;
    const Eigen::Isometry3d X_WN = world.objectPose(other);
    const Eigen::Vector3d d = X_WN.translation() - X_WT.translation();
    if (std::abs(d.z()) > 0.15) continue;  // not on the same surface
    const Eigen::Vector3d other_size = scene.object(other).spec.size_m;
    // The side it stands on (the axis its centre lies most along) and the room between the two
    // boxes there.
    Side* side = nullptr;
    for (Side& s : sides)
      if (!side || std::abs(d.dot(s.u_W)) > std::abs(d.dot(side->u_W))) side = &s;
    if (!side) continue;
    const double gap = std::abs(d.dot(side->u_W)) - halfExtentAlong(X_WT, size, side->u_W) -
                       halfExtentAlong(X_WN, other_size, side->u_W);
    if (gap >= finger_m) continue;
    if (side->closable || !any_closable) side->blocked = true;
    if (tilt > 10 * M_PI / 180 && tilt < 80 * M_PI / 180 && gap < 0.005) leans = true;
    if ((side->closable || !any_closable || leans) && gap < nearest_gap)
      nearest_gap = gap, nearest = other;
  }
  const bool in_the_way =
      any_closable
          ? std::all_of(sides.begin(), sides.end(),
                        [](const Side& s) { return s.blocked || !s.closable; })
          : std::any_of(sides.begin(), sides.end(), [](const Side& s) { return s.blocked; });
  return in_the_way || leans ? nearest : "";
}

}  // namespace scooter::experiment
