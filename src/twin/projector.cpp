#include "scooter/twin/projector.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/sensor_rig.hpp"

namespace scooter::twin {

wire::CameraModel projectorModel(const World& world) {
  return cameraModelOf(world, world.scene().robot().projector_camera, kProjectorWidth_px,
                       kProjectorHeight_px);
}

wire::WallMeasurement measureOnWall(const World& world, double distance_m) {
  if (!(distance_m > 0)) throw std::invalid_argument("measureOnWall: distance_m must be > 0");
  const mjModel* m = world.model();
  const mjData* d = world.data();
  const int cam = world.scene().robot().projector_camera;
  // MuJoCo's camera frame: x right, y up, looking along -z.
  const Eigen::Isometry3d X_WC = mj::pose(d->cam_xpos + 3 * cam, d->cam_xmat + 9 * cam);
  const Eigen::Vector3d centre = X_WC.translation(), axis = -X_WC.linear().col(2);
  const Eigen::Vector3d right = X_WC.linear().col(0), up = X_WC.linear().col(1);
  const double half_h = std::tan(m->cam_fovy[cam] * M_PI / 360.0);
  const double half_w = half_h * kProjectorWidth_px / kProjectorHeight_px;
  // The wall: the plane distance_m along the axis, square to it.
  const Eigen::Vector3d wall_point = centre + distance_m * axis;
  auto onWall = [&](double sx, double sy) {  // frustum coordinates in [-1, 1], y up
    const Eigen::Vector3d ray = (axis + sx * half_w * right + sy * half_h * up).normalized();
    const double t = (wall_point - centre).dot(axis) / ray.dot(axis);
    return Eigen::Vector3d(centre + t * ray);
  };
  const Eigen::Vector3d top_left = onWall(-1, 1), top_right = onWall(1, 1),
                        bottom_left = onWall(-1, -1);
  const Eigen::Vector3d foot = onWall(0, 0);  // where the optical axis meets the wall
  wire::WallMeasurement w;
  w.width_px = kProjectorWidth_px;
  w.height_px = kProjectorHeight_px;
  w.distance_m = distance_m;
  w.width_m = (top_right - top_left).norm();
  w.height_m = (bottom_left - top_left).norm();
  w.principal_x_m = (foot - top_left).dot((top_right - top_left).normalized());
  w.principal_y_m = (foot - top_left).dot((bottom_left - top_left).normalized());
  return w;
}

LitScene renderLitScene(Renderer& renderer, const World& world, const FreeCamera& camera,
                        const wire::ProjectorImage& image, int width_px, int height_px) {
  LitScene out;
  out.view = renderer.renderFree(world, camera, width_px, height_px);
  out.rgb = out.view.rgb;
  const int w = out.view.depth.width_px, h = out.view.depth.height_px;
  out.lit = wire::Image<std::uint8_t>(w, h, 0);
  const bool dark = image.width_px <= 0 || image.height_px <= 0 ||
                    image.data.size() != static_cast<std::size_t>(image.width_px) * image.height_px;
  if (dark) return out;
  // The projector's true geometry (the stack drew its image with its own calibration), and
  // what it sees, at a quarter of its resolution, for the shadows.
  const wire::CameraModel projector = projectorModel(world);
  const Eigen::Isometry3d X_PW = (world.X_WV() * projector.X_VS).inverse();
  const wire::Intrinsics& kp = projector.intrinsics;
  constexpr int kShadowScale = 4;
  const RenderedView from_projector =
      renderer.renderCamera(world, world.scene().robot().projector_camera,
                            kp.width_px / kShadowScale, kp.height_px / kShadowScale);
  const wire::Intrinsics& k = out.view.intrinsics;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double z = out.view.depth.at(u, v);
      if (z <= 0) continue;
      const Eigen::Vector3d p_C((u + 0.5 - k.cx_px) / k.fx_px * z,
                                (v + 0.5 - k.cy_px) / k.fy_px * z, z);
      const Eigen::Vector3d p_P = X_PW * (out.view.X_WC * p_C);
      if (p_P.z() <= 0) continue;
      const double up = kp.fx_px * p_P.x() / p_P.z() + kp.cx_px,
                   vp = kp.fy_px * p_P.y() / p_P.z() + kp.cy_px;
      const int iu = static_cast<int>(std::floor(up)), iv = static_cast<int>(std::floor(vp));
      if (!image.contains(iu, iv) || image.at(iu, iv) == 0) continue;
      const int su = iu / kShadowScale, sv = iv / kShadowScale;
      if (!from_projector.depth.contains(su, sv)) continue;
      const double seen = from_projector.depth.at(su, sv);
      if (seen <= 0 || p_P.z() > seen + 0.02 + 0.01 * seen) continue;  // in the shadow
      out.lit.at(u, v) = 1;
      std::uint8_t* c = out.rgb.data.data() + 3 * (static_cast<std::size_t>(v) * w + u);
      for (int i = 0; i < 3; ++i)
        c[i] = static_cast<std::uint8_t>(std::min(255.0, 1.35 * c[i] + 70));
    }
  return out;
}

}  // namespace scooter::twin
