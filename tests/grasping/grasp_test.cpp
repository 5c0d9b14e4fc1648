#include "scooter/grasping/grasp.hpp"

#include <gtest/gtest.h>

namespace scooter::grasping {
namespace {

TEST(HandFrame, IsRightHandedAndOrthonormal) {
  const auto X = handFrame({1, 2, 3}, {0, 0, -2}, {1, 0.3, 0.5});
  const Eigen::Matrix3d R = X.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1, 1e-12);
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d(0, 0, -1)));
  EXPECT_NEAR(R.col(1).z(), 0, 1e-12);  // the closing direction lost its approach component
  Grasp g;
  g.X_VG = X;
  EXPECT_TRUE(g.position().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(g.handAxis().isApprox(g.approach().cross(g.closing())));
}

TEST(HandFrame, RejectsDegenerateDirections) {
  EXPECT_THROW(handFrame({0, 0, 0}, {0, 0, 0}, {1, 0, 0}), std::invalid_argument);
  EXPECT_THROW(handFrame({0, 0, 0}, {1, 0, 0}, {2, 0, 0}), std::invalid_argument);
}

}  // namespace
}  // namespace scooter::grasping
