#include "scooter/twin/scene_check.hpp"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "mj_convert.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {
namespace {

/// The static geom (welded to the world body) that holds p_W, or -1.
int staticGeomAt(const World& world, const Eigen::Vector3d& p_W) {
  const mjModel* m = world.model();
  const mjData* d = world.data();
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_weldid[m->geom_bodyid[g]] != 0) continue;  // moves: the robot, an object
    const Eigen::Isometry3d X_WG = mj::pose(d->geom_xpos + 3 * g, d->geom_xmat + 9 * g);
    const Eigen::Vector3d p_G = X_WG.inverse() * p_W;
    if (m->geom_type[g] == mjGEOM_PLANE) {
      if (p_G.z() <= 0) return g;  // below the floor
      continue;
    }
    std::optional<Primitive> shape = Primitive::fromGeom(m, g);
    if (!shape) continue;  // a mesh or a height field
    shape->X_OP = Eigen::Isometry3d::Identity();
    if (shape->contains(p_G)) return g;
  }
  return -1;
}

std::string at(const Eigen::Vector3d& p_W) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.3f, %.3f, %.3f)", p_W.x(), p_W.y(), p_W.z());
  return text;
}

void checkSurface(World& world, const Surface& surface, const std::string& file) {
  const Eigen::Vector2d h = 0.5 * surface.half_extent_m;
  const Eigen::Vector3d up = surface.X_WS.linear().col(2);
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(h.x(), h.y()), Eigen::Vector2d(-h.x(), h.y()),
        Eigen::Vector2d(h.x(), -h.y()), Eigen::Vector2d(-h.x(), -h.y())}) {
    const Eigen::Vector3d p_W = surface.X_WS * Eigen::Vector3d(xy.x(), xy.y(), 0);
    const std::string where = file + ": site surface_" + surface.name + " at " + at(p_W);
    if (const int g = staticGeomAt(world, p_W + kSurfaceTolerance_m * up); g >= 0)
      throw std::runtime_error(
          where + ": 5 mm above it is inside geom '" + world.geomName(g) +
          "' (expected the site on the top face of the furniture it names, nothing standing on "
          "it: objects would be placed inside)");
    if (staticGeomAt(world, p_W - kSurfaceTolerance_m * up) < 0) {
      const auto below = world.laser().castBeam(p_W, -up);
      char what[160];
      if (below)
        std::snprintf(what, sizeof what, "the first thing below is '%s', %.3f m down",
                      world.geomName(below->geom).c_str(), (below->p_W - p_W).norm());
      else
        std::snprintf(what, sizeof what, "nothing is below it");
      throw std::runtime_error(where +
                               ": no furniture within 5 mm under it (expected the top face of a "
                               "static geom: objects would drop or fall; " +
                               std::string(what) + ")");
    }
  }
}

}  // namespace

void checkScene(const std::shared_ptr<const SceneModel>& scene,
                const std::filesystem::path& scene_file) {
  const std::string file = scene_file.string();
  if (scene->surfaces().empty())
    throw std::runtime_error(file +
                             ": no site named surface_* (the protocols place their objects on "
                             "a scene's surfaces: scenes/README.md)");
  if (scene->startPoints().empty())
    throw std::runtime_error(file +
                             ": no site named start_point* (where the scooter starts; without one "
                             "it would start at the origin: scenes/README.md)");
  World world(scene);  // every object stowed, the arm at home
  world.forward();
  for (const Surface& surface : scene->surfaces()) checkSurface(world, surface, file);
  for (const auto& [name, pose] : scene->startPoints()) {
    double depth_m = 0;
    if (const auto touching =
            world.probeScooterAt(pose, "", Eigen::Isometry3d::Identity(), &depth_m)) {
      double yaw_deg = pose.yaw_rad * 180 / M_PI;
      if (yaw_deg == 0) yaw_deg = 0;  // not "-0"
      char text[96];
      std::snprintf(text, sizeof text, " (%.0f mm deep) at (%.2f, %.2f, %.0f deg)", 1000 * depth_m,
                    pose.x_m, pose.y_m, yaw_deg);
      throw std::runtime_error(
          file + ": site " + name +
          ": the scooter with its arm at home touches furniture there: " + *touching + text +
          " (expected the start clear of everything: move the site or the "
          "furniture)");
    }
  }
  world.setBasePose(scene->defaultStart());
}

}  // namespace scooter::twin
