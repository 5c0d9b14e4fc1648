#include "scooter/grasping/hand_geometry.hpp"

#include <algorithm>
#include <array>

namespace scooter::grasping {
namespace {

struct HandBox {
  float x0, x1, y0, y1, z0, z1;
  bool contains(const Eigen::Vector3f& p) const {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1 && p.z() >= z0 && p.z() <= z1;
  }
};

/// The hand's three boxes in the tcp frame, fingers open at `opening`.
std::array<HandBox, 3> handBoxes(const HandGeometry& h, double opening, float tol) {
  const float tip = static_cast<float>(h.pad_center_m),
              base = static_cast<float>(h.pad_center_m - h.hand_depth_m);
  const float half = static_cast<float>(opening / 2), fw = static_cast<float>(h.finger_width_m);
  const float fz = static_cast<float>(h.finger_height_m / 2);
  const float py = std::max(static_cast<float>(h.palm_width_m / 2), half + fw);
  const float pz = static_cast<float>(h.palm_height_m / 2);
  return {HandBox{base - tol, tip + tol, -half - fw - tol, -half + tol, -fz - tol, fz + tol},
          HandBox{base - tol, tip + tol, half - tol, half + fw + tol, -fz - tol, fz + tol},
          HandBox{base - static_cast<float>(h.palm_depth_m) - tol, base + tol, -py - tol, py + tol,
                  -pz - tol, pz + tol}};
}

}  // namespace

bool handCollides(const HandGeometry& hand, const Eigen::Isometry3d& X_VG, double opening_m,
                  const std::vector<Eigen::Vector3f>& cloud_V, double tolerance_m) {
  const auto boxes = handBoxes(hand, opening_m, static_cast<float>(-tolerance_m));
  const Eigen::Matrix3f R = X_VG.linear().cast<float>().transpose();
  const Eigen::Vector3f t = X_VG.translation().cast<float>();
  for (const auto& p : cloud_V) {
    const Eigen::Vector3f q = R * (p - t);
    for (const auto& b : boxes)
      if (b.contains(q)) return true;
  }
  return false;
}

}  // namespace scooter::grasping
