// The arm's kinematics live twice: in MJCF for the twin and in the URDF for the stack. This test
// keeps them equal (DESIGN.md §2).

#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "scooter/motion/kinematics.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter {
namespace {

Eigen::Isometry3d bodyPose(const mjData* d, int b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d->xmat[9 * b + 3 * r + c];
  X.translation() = Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  return X;
}

TEST(KinematicsCrossCheck, UrdfForwardKinematicsEqualsMjcfAt200Configurations) {
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml");
  twin::World world(scene);
  const motion::Kinematics urdf = motion::Kinematics::loadDefault();
  const mjModel* m = world.model();
  // MJCF body <-> URDF link.
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"ur5_base", "base_link"},
      {"shoulder_link", "shoulder_link"},
      {"upper_arm_link", "upper_arm_link"},
      {"forearm_link", "forearm_link"},
      {"wrist_1_link", "wrist_1_link"},
      {"wrist_2_link", "wrist_2_link"},
      {"wrist_3_link", "wrist_3_link"},
      {"gripper_base", "tool0"},
      {"finger_left", "finger_left"},
      {"finger_right", "finger_right"}};

  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-2 * M_PI, 2 * M_PI), opening(0, 0.0425);
  std::uniform_real_distribution<double> floor_xy(-3, 3), yaw(-M_PI, M_PI);
  double worst_m = 0, worst_rad = 0;
  for (int trial = 0; trial < 200; ++trial) {
    wire::ArmVector q;
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    const double finger = opening(rng);
    // Anywhere on the floor: the URDF is in the vehicle frame, the MJCF in the world.
    world.setBasePose({floor_xy(rng), floor_xy(rng), yaw(rng)});
    world.setGripperWidth(2 * finger);
    world.setArmConfiguration(q);
    const Eigen::Isometry3d X_VW = world.X_WV().inverse();
    for (const auto& [body, link] : pairs) {
      const Eigen::Isometry3d mj =
          X_VW * bodyPose(world.data(), mj_name2id(m, mjOBJ_BODY, body.c_str()));
      const Eigen::Isometry3d ur = urdf.linkPose(link, q, finger);
      worst_m = std::max(worst_m, (mj.translation() - ur.translation()).norm());
      worst_rad =
          std::max(worst_rad, Eigen::AngleAxisd(mj.linear().transpose() * ur.linear()).angle());
    }
    const Eigen::Isometry3d tcp_mj = X_VW * world.X_WTcp();
    const Eigen::Isometry3d tcp_ur = urdf.linkPose("tcp", q, finger);
    worst_m = std::max(worst_m, (tcp_mj.translation() - tcp_ur.translation()).norm());
    worst_rad = std::max(worst_rad,
                         Eigen::AngleAxisd(tcp_mj.linear().transpose() * tcp_ur.linear()).angle());
  }
  EXPECT_LE(worst_m, 1e-3);
  EXPECT_LE(worst_rad, 0.1 * M_PI / 180);
  std::printf("worst position error %.3e m, worst angle error %.3e rad\n", worst_m, worst_rad);
}

TEST(KinematicsCrossCheck, InertiaAndLimitsAgree) {
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml");
  const mjModel* m = scene->model();
  const std::vector<std::pair<const char*, double>> masses = {
      {"shoulder_link", 3.7},  {"upper_arm_link", 8.393}, {"forearm_link", 2.275},
      {"wrist_1_link", 1.219}, {"wrist_2_link", 1.219},   {"wrist_3_link", 0.1879}};
  for (const auto& [body, mass] : masses)
    EXPECT_NEAR(m->body_mass[mj_name2id(m, mjOBJ_BODY, body)], mass, 1e-9) << body;
  const motion::Kinematics urdf = motion::Kinematics::loadDefault();
  for (const auto& name : motion::Kinematics::armJointNames()) {
    const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    EXPECT_NEAR(m->jnt_range[2 * j], urdf.limits(name).lower, 1e-9) << name;
    EXPECT_NEAR(m->jnt_range[2 * j + 1], urdf.limits(name).upper, 1e-9) << name;
  }
}

}  // namespace
}  // namespace scooter
