#include "scooter/wire/camera_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace scooter::wire {

Eigen::Vector3d CameraModel::backProject(double u_px, double v_px, double z_m) const {
  const Intrinsics& k = intrinsics;
  return {(u_px - k.cx_px) * z_m / k.fx_px, (v_px - k.cy_px) * z_m / k.fy_px, z_m};
}

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_S) const {
  if (!(p_S.z() > 1e-9)) return std::nullopt;
  const Intrinsics& k = intrinsics;
  return Eigen::Vector2d(k.fx_px * p_S.x() / p_S.z() + k.cx_px,
                         k.fy_px * p_S.y() / p_S.z() + k.cy_px);
}

std::optional<Eigen::Vector2d> CameraModel::projectFromVehicle(const Eigen::Vector3d& p_V) const {
  return project(X_VS.inverse() * p_V);
}

void validate(const Intrinsics& k, const char* where) {
  auto fail = [&](const std::string& field, double value, const char* rule) {
    throw std::invalid_argument(std::string(where) + ": intrinsics." + field + " = " +
                                std::to_string(value) + "; " + rule);
  };
  if (k.width_px <= 0) fail("width_px", k.width_px, "must be > 0");
  if (k.height_px <= 0) fail("height_px", k.height_px, "must be > 0");
  if (!(std::isfinite(k.fx_px) && k.fx_px > 0)) fail("fx_px", k.fx_px, "must be finite and > 0");
  if (!(std::isfinite(k.fy_px) && k.fy_px > 0)) fail("fy_px", k.fy_px, "must be finite and > 0");
  if (!std::isfinite(k.cx_px)) fail("cx_px", k.cx_px, "must be finite");
  if (!std::isfinite(k.cy_px)) fail("cy_px", k.cy_px, "must be finite");
}

}  // namespace scooter::wire
