#include "scooter/twin/projector.hpp"

#include <mujoco/mujoco.h>

#include <cmath>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/sensor_rig.hpp"

namespace scooter::twin {

wire::CameraModel projectorModel(const World& world) {
  return cameraModelOf(world, world.scene().robot().projector_camera, kProjectorWidth_px, kProjectorHeight_px);
}

interface::WallMeasurement measureOnWall(const World& world, double distance_m) {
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
  const Eigen::Vector3d top_left = onWall(-1, 1), top_right = onWall(1, 1), bottom_left = onWall(-1, -1);
  const Eigen::Vector3d foot = onWall(0, 0);  // where the optical axis meets the wall
  interface::WallMeasurement w;
  w.width_px = kProjectorWidth_px;
  w.height_px = kProjectorHeight_px;
  w.distance_m = distance_m;
  w.width_m = (top_right - top_left).norm();
  w.height_m = (bottom_left - top_left).norm();
  w.principal_x_m = (foot - top_left).dot((top_right - top_left).normalized());
  w.principal_y_m = (foot - top_left).dot((bottom_left - top_left).normalized());
  return w;
}

}  // namespace scooter::twin
