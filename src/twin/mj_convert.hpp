#pragma once
// The one place that converts between MuJoCo's arrays and Eigen. MuJoCo quaternions are
// (w, x, y, z); Eigen's coeffs() are (x, y, z, w).

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

namespace scooter::twin::mj {

inline Eigen::Quaterniond toQuat(const mjtNum* wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}
inline void fromQuat(const Eigen::Quaterniond& q, mjtNum* wxyz) {
  wxyz[0] = q.w();
  wxyz[1] = q.x();
  wxyz[2] = q.y();
  wxyz[3] = q.z();
}
inline Eigen::Vector3d toVec(const mjtNum* v) { return {v[0], v[1], v[2]}; }
inline void fromVec(const Eigen::Vector3d& v, mjtNum* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
/// A row-major 3x3 MuJoCo matrix (xmat, cam_xmat, site_xmat).
inline Eigen::Matrix3d toMat(const mjtNum* m9) {
  Eigen::Matrix3d r;
  r << m9[0], m9[1], m9[2], m9[3], m9[4], m9[5], m9[6], m9[7], m9[8];
  return r;
}
inline Eigen::Isometry3d pose(const mjtNum* pos, const mjtNum* mat9) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = toMat(mat9);
  X.translation() = toVec(pos);
  return X;
}

}  // namespace scooter::twin::mj
