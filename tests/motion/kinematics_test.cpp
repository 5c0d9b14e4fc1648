#include "scooter/motion/kinematics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace scooter::motion {
namespace {

TEST(Kinematics, LoadsTheRobotUrdf) {
  const Kinematics k = Kinematics::loadDefault();
  EXPECT_EQ(k.rootLink(), "vehicle");
  for (const auto& j : Kinematics::armJointNames()) {
    EXPECT_NEAR(k.limits(j).upper, 2 * M_PI, 1e-9) << j;
    EXPECT_NEAR(k.limits(j).velocity, M_PI, 1e-4) << j;  // 180 deg/s
  }
}

// The UR5's DH parameters (DESIGN §2): at q = 0 the arm is stretched out along the base's x
// axis, so the flange lies |a2| + |a3| out, d4 + d6 to the side and d1 - d5 up.
TEST(Kinematics, MatchesTheUr5DhTable) {
  const Kinematics k = Kinematics::loadDefault();
  const wire::ArmVector q = wire::ArmVector::Zero();
  const Eigen::Isometry3d X_VB = k.linkPose("base_link", q);
  const Eigen::Vector3d p_B = X_VB.inverse() * k.linkPose("tool0", q).translation();
  // Horizontal reach along base x: |a2| + |a3|; lateral offset d4 + d6; height d1 - d5.
  EXPECT_NEAR(p_B.x(), 0.425 + 0.39225, 1e-9);
  EXPECT_NEAR(p_B.y(), 0.10915 + 0.0823, 1e-9);
  EXPECT_NEAR(p_B.z(), 0.089159 - 0.09465, 1e-9);
}

TEST(Kinematics, UnknownLinkAndBadFileAreClearErrors) {
  const Kinematics k = Kinematics::loadDefault();
  EXPECT_THROW(k.linkPose("no_such_link", wire::ArmVector::Zero()), std::out_of_range);
  EXPECT_THAT([] { Kinematics::loadUrdf("/nonexistent.urdf"); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("/nonexistent.urdf")));
  const std::string path = testing::TempDir() + "/broken.urdf";
  std::ofstream(path) << "<robot name='x'><link name='a'/><joint name='j' type='revolute'>";
  EXPECT_THAT([&] { Kinematics::loadUrdf(path); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("broken.urdf")));
}

}  // namespace
}  // namespace scooter::motion
