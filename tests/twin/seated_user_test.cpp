// twin::SeatedUser, a value of the scooter's pose alone (no simulator): where models/README.md's
// "The seated user" puts the body, and that it moves with the scooter.
#include "scooter/twin/seated_user.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace scooter::twin {
namespace {

Eigen::Isometry3d scooterAt(double x_m, double y_m, double yaw_rad) {
  Eigen::Isometry3d X_WV = Eigen::Isometry3d::Identity();
  X_WV.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WV.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  return X_WV;
}

// models/README.md: the eyes at (0, -0.26, 1.43) m, the left acromion at (-0.20, -0.34, 1.235) m
// in the vehicle frame.
TEST(SeatedUser, SitsWhereTheReadmeSaysInTheVehicleFrame) {
  const SeatedUser user(Eigen::Isometry3d::Identity());
  EXPECT_LT((user.eye_W() - Eigen::Vector3d(0.0, -0.26, 1.43)).norm(), 1e-12);
  EXPECT_LT((user.shoulder_W() - Eigen::Vector3d(-0.20, -0.34, 1.235)).norm(), 1e-12);
}

TEST(SeatedUser, MovesWithTheScooter) {
  const SeatedUser at_origin(Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d X_WV = scooterAt(1.5, -2.0, 0.7);
  const SeatedUser moved(X_WV);
  EXPECT_LT((moved.eye_W() - X_WV * at_origin.eye_W()).norm(), 1e-12);
  EXPECT_LT((moved.shoulder_W() - X_WV * at_origin.shoulder_W()).norm(), 1e-12);
  EXPECT_LT((moved.handAtRest_W() - X_WV * at_origin.handAtRest_W()).norm(), 1e-12);
  const Eigen::Vector3d target_V(0.38, 1.06, 0.50);
  for (int p = 0; p < SeatedUser::kHandPostures; ++p)
    EXPECT_LT(
        (moved.handFor_W(X_WV * target_V, p) - X_WV * at_origin.handFor_W(target_V, p)).norm(),
        1e-12)
        << "posture " << p;
}

TEST(SeatedUser, PosturesWrapAroundTheirNumber) {
  const SeatedUser user(scooterAt(0.3, 0.4, -1.2));
  const Eigen::Vector3d target_W(1.0, 1.0, 0.5);
  for (int p : {0, 1, 17, 63}) {
    EXPECT_EQ(user.handFor_W(target_W, p), user.handFor_W(target_W, p + SeatedUser::kHandPostures));
    EXPECT_EQ(user.handFor_W(target_W, p), user.handFor_W(target_W, p - SeatedUser::kHandPostures));
  }
}

// At rest the hand points at the floor 1.5 m ahead: posture 0 on the eyes' line to that point,
// the pointing reach (0.60 m) from the shoulder.
TEST(SeatedUser, TheHandAtRestPointsAtTheFloorAheadFromTheArmsReach) {
  const Eigen::Isometry3d X_WV = scooterAt(-0.5, 2.0, 2.1);
  const SeatedUser user(X_WV);
  const Eigen::Vector3d floor_W = X_WV * Eigen::Vector3d(0.0, 1.5, 0.0);
  const Eigen::Vector3d hand = user.handAtRest_W(), eye = user.eye_W();
  const Eigen::Vector3d u = (floor_W - eye).normalized();
  EXPECT_LT(((hand - eye) - (hand - eye).dot(u) * u).norm(), 1e-9);
  EXPECT_GT((hand - eye).dot(u), 0.0);
  EXPECT_NEAR((hand - user.shoulder_W()).norm(), 0.60, 1e-9);
}

}  // namespace
}  // namespace scooter::twin
