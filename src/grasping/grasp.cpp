#include "scooter/grasping/grasp.hpp"

#include <stdexcept>

namespace scooter::grasping {

Eigen::Isometry3d handFrame(const Eigen::Vector3d& position, const Eigen::Vector3d& approach,
                            const Eigen::Vector3d& closing) {
  const double a_norm = approach.norm();
  if (!(a_norm > 1e-12)) throw std::invalid_argument("[grasping::handFrame] approach is zero");
  const Eigen::Vector3d x = approach / a_norm;
  const Eigen::Vector3d y_raw = closing - closing.dot(x) * x;  // Gram-Schmidt
  if (!(y_raw.norm() > 1e-9 * std::max(1.0, closing.norm())))
    throw std::invalid_argument("[grasping::handFrame] closing direction parallel to approach");
  const Eigen::Vector3d y = y_raw.normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, y, x.cross(y);
  X.translation() = position;
  return X;
}

}  // namespace scooter::grasping
