#include "scooter/motion/kinematics.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "scooter/motion/ur5_ik.hpp"

namespace scooter::motion {
namespace {

TEST(Kinematics, LoadsTheRobotUrdf) {
  const Kinematics k = Kinematics::loadDefault();
  EXPECT_EQ(k.rootLink(), "vehicle");
  for (const auto& j : Kinematics::armJointNames()) {
    EXPECT_NEAR(k.limits(j).upper, j == "elbow" ? M_PI : 2 * M_PI, 1e-9) << j;  // as ur_description
    EXPECT_NEAR(k.limits(j).velocity, M_PI, 1e-4) << j;                         // 180 deg/s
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

// FK(IK(T)) = T against the URDF's own forward kinematics (urdfdom), for 1000 poses the arm
// reaches (made by FK of random configurations); every solution within limits; the
// configuration that made the pose among the solutions.
TEST(Ur5Ik, EverySolutionReachesThePoseOnTheUrdf) {
  const Kinematics k = Kinematics::loadDefault();
  const Ur5Ik ik(k);
  EXPECT_NEAR(ik.dh().d1, 0.089159, 1e-9);
  EXPECT_NEAR(ik.dh().a2, -0.425, 1e-9);
  EXPECT_NEAR(ik.dh().a3, -0.39225, 1e-9);
  EXPECT_NEAR(ik.dh().d4, 0.10915, 1e-9);
  EXPECT_NEAR(ik.dh().d5, 0.09465, 1e-9);
  EXPECT_NEAR(ik.dh().d6, 0.0823, 1e-9);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double worst_p = 0, worst_r = 0;
  size_t solutions = 0, eight = 0;
  for (int n = 0; n < 1000; ++n) {
    wire::ArmVector q0;
    for (int i = 0; i < 6; ++i) q0[i] = angle(rng);
    const Eigen::Isometry3d target = k.linkPose("tcp", q0);
    const auto all = ik.solve(target);
    ASSERT_FALSE(all.empty()) << q0.transpose();
    solutions += all.size();
    eight += all.size() == 8;
    double nearest = 1e9;
    for (const auto& q : all) {
      EXPECT_TRUE(ik.withinLimits(q));
      const Eigen::Isometry3d X = k.linkPose("tcp", q);
      worst_p = std::max(worst_p, (X.translation() - target.translation()).norm());
      worst_r =
          std::max(worst_r, Eigen::AngleAxisd(X.linear().transpose() * target.linear()).angle());
      wire::ArmVector d = q - q0;
      for (int i = 0; i < 6; ++i) d[i] = std::remainder(d[i], 2 * M_PI);
      nearest = std::min(nearest, d.norm());
    }
    EXPECT_LT(nearest, 1e-6) << "the configuration that made the pose is not among the solutions";
  }
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_r, 1e-6);
  EXPECT_GT(eight, 500u);  // most poses: all eight branches within reach
  std::printf("1000 poses: %zu solutions, %zu with all 8; worst error %.2g m, %.2g rad\n",
              solutions, eight, worst_p, worst_r);
}

TEST(Ur5Ik, UnreachablePosesHaveNoSolutionAndNearestComesFirst) {
  const Kinematics k = Kinematics::loadDefault();
  const Ur5Ik ik(k);
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 3.0, 1.0);  // 2.3 m from the shoulder
  EXPECT_TRUE(ik.solve(far).empty());
  wire::ArmVector ref;
  ref << 0.3, -1.2, 1.5, -1.9, -1.57, -0.4;
  const auto near = ik.solveNear(k.linkPose("tcp", ref), ref);
  ASSERT_FALSE(near.empty());
  EXPECT_LT((near.front() - ref).norm(), 1e-6);
  // 2 pi-equivalents: a reference near +2 pi on the wrist gets the solution moved there.
  wire::ArmVector ref2 = ref;
  ref2[5] += 2 * M_PI;
  EXPECT_NEAR(ik.solveNear(k.linkPose("tcp", ref), ref2).front()[5], ref2[5], 1e-6);
  EXPECT_TRUE(ik.forward(ref).isApprox(k.linkPose("tcp", ref), 1e-9));
}

}  // namespace
}  // namespace scooter::motion
