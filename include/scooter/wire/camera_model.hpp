#pragma once
// A calibrated pinhole camera: intrinsics and the pose of its optical frame in the vehicle frame.

#include <Eigen/Geometry>
#include <optional>

namespace scooter::wire {

/// Pinhole intrinsics in pixels for a width_px x height_px image (no distortion).
struct Intrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0;
  double fy_px = 0;
  double cx_px = 0;
  double cy_px = 0;
};

/// A calibrated camera. The optical frame S follows the computer-vision convention: x right,
/// y down, z along the viewing direction. X_VS is the pose of S in the vehicle frame V.
struct CameraModel {
  Intrinsics intrinsics;
  Eigen::Isometry3d X_VS = Eigen::Isometry3d::Identity();

  /// The 3D point in S at pixel (u, v) (pixel centres at integer + 0.5) and depth z_m along the
  /// optical axis.
  Eigen::Vector3d backProject(double u_px, double v_px, double z_m) const;
  /// Pixel coordinates of a point given in S, or nothing if it is behind the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_S) const;
  /// Pixel coordinates of a point given in V, or nothing if it is behind the camera.
  std::optional<Eigen::Vector2d> projectFromVehicle(const Eigen::Vector3d& p_V) const;
};

/// Validates intrinsics; throws std::invalid_argument naming the field and the rule.
void validate(const Intrinsics& k, const char* where);

}  // namespace scooter::wire
