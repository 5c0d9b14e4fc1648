#include "scooter/motion/grasp_selection.hpp"

#include <gmock/gmock.h>
#include <fstream>
#include "scooter/motion/params.hpp"
#include "scooter/wire/paths.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace scooter::motion {
namespace {

const SelectionParams kP;

TEST(SelectionFactors, WidthIsPenalisedNearTheGrippersLimits) {
  EXPECT_DOUBLE_EQ(widthFactor(0.050, kP), 1.0);                  // 35 mm from the nearest limit
  EXPECT_DOUBLE_EQ(widthFactor(0.070, kP), 1.0);                  // exactly Wd from Wmax
  EXPECT_NEAR(widthFactor(0.080, kP), 1 - 0.010 / 0.015, 1e-12);  // 5 mm from Wmax
  EXPECT_NEAR(widthFactor(0.0075, kP), 0.5, 1e-12);               // 7.5 mm from Wmin
  EXPECT_NEAR(widthFactor(0.085, kP), 0.0, 1e-12);                // at Wmax
  EXPECT_NEAR(widthFactor(0.0, kP), 0.0, 1e-12);                  // at Wmin
}

TEST(SelectionFactors, JointDistanceFromTheCurrentConfiguration) {
  const wire::ArmVector q = wire::ArmVector::Zero();
  wire::ArmVector g = q;
  EXPECT_DOUBLE_EQ(jointFactor(q, g, kP), 1.0);
  g[0] = 0.6, g[1] = 0.8;  // norm 1
  EXPECT_NEAR(jointFactor(q, g, kP), 1 - 1 / (2 * M_PI), 1e-12);
  g[0] = 7;  // beyond Jm
  EXPECT_DOUBLE_EQ(jointFactor(q, g, kP), 0.0);
}

TEST(SelectionFactors, SideGraspsPreferApproachingFromTheFront) {
  const Eigen::Vector3d vertical_just_above(0, std::sqrt(1 - 0.81 * 0.81), 0.81);
  const Eigen::Vector3d vertical_just_below(0, std::sqrt(1 - 0.79 * 0.79), 0.79);
  // A side grasp (|Gx[2]| = 0.81 > 0.8): 0.5 + 0.5 |Ga[1]|.
  EXPECT_NEAR(approachFactor({0, 1, 0}, vertical_just_above, kP), 1.0, 1e-12);
  EXPECT_NEAR(approachFactor({1, 0, 0}, vertical_just_above, kP), 0.5, 1e-12);
  EXPECT_NEAR(approachFactor({0.6, 0.8, 0}, vertical_just_above, kP), 0.9, 1e-12);
  EXPECT_NEAR(approachFactor({0.6, -0.8, 0}, {0, 0, -0.81}, kP), 0.9, 1e-12);
  // |Gx[2]| = 0.79: not a side grasp, no preference.
  EXPECT_DOUBLE_EQ(approachFactor({1, 0, 0}, vertical_just_below, kP), 1.0);
}

TEST(SelectionFactors, SurfaceAndLaserDistances) {
  perception::PointCloud sample;
  sample.points_V = {Eigen::Vector3f(0.01f, 0, 0), Eigen::Vector3f(0.5f, 0, 0)};
  EXPECT_NEAR(surfaceFactor({0, 0, 0}, sample, kP), 1 - 0.01 / 0.1425, 1e-6);
  EXPECT_NEAR(surfaceFactor({-0.2, 0, 0}, sample, kP), 0.0, 1e-12);  // beyond l
  EXPECT_DOUBLE_EQ(laserFactor({0, 0, 0}, {0.03, 0, 0}, kP), 1.0);   // below th
  EXPECT_DOUBLE_EQ(laserFactor({0, 0, 0}, {0.05, 0, 0}, kP), 1.0);   // at th
  EXPECT_NEAR(laserFactor({0, 0, 0}, {0, 0.15, 0}, kP), std::exp(-1.0), 1e-12);
  SelectionFactors f;
  f.width = 0.5, f.joint = 0.8, f.approach = 0.9, f.surface = 0.5, f.laser = 0.25;
  EXPECT_NEAR(f.total(), 0.5 * 0.8 * 0.9 * 0.5 * 0.25, 1e-12);
  f.grasp = 0.75;  // Cg, ours: the grasp's calibrated chance of holding
  EXPECT_NEAR(f.total(), 0.5 * 0.8 * 0.9 * 0.5 * 0.25 * 0.75, 1e-12);
}

TEST(SelectionFactors, AGraspMoreLikelyHeldRanksFirstAndWithoutACalibrationCIsThePapers) {
  // Two grasps alike in the paper's five factors, one nearer the laser: without a calibration
  // the nearer first; calibrated, the one more likely held.
  ReachableGrasp near, far;
  near.grasp.X_VG.translation() = Eigen::Vector3d(0, 1, 0.5);
  far.grasp.X_VG.translation() = Eigen::Vector3d(0, 1.02, 0.5);
  for (ReachableGrasp* r : {&near, &far}) {
    r->grasp.width_m = 0.04;
    r->grasp.bottom_V = r->grasp.X_VG.translation();
    r->q_grasp = wire::armHome_rad();
  }
  near.index = 0, far.index = 1;
  perception::PointCloud segment;
  segment.points_V = {Eigen::Vector3f(0, 1, 0.5), Eigen::Vector3f(0, 1.02f, 0.5)};
  const Eigen::Vector3d laser(0, 0.9, 0.5);  // 0.1 m from the near one, 0.12 from the far one
  std::vector<ReachableGrasp> grasps = {far, near};
  rankGrasps(&grasps, wire::armHome_rad(), segment, laser, kP);
  EXPECT_EQ(grasps.front().index, 0u);
  EXPECT_EQ(grasps.front().factors.grasp, 1);
  near.grasp.success = 0.75, far.grasp.success = 0.99;
  grasps = {near, far};
  rankGrasps(&grasps, wire::armHome_rad(), segment, laser, kP);
  EXPECT_EQ(grasps.front().index, 1u);
  EXPECT_EQ(grasps.front().factors.grasp, 0.99);
}

TEST(Clustering, CompleteLinkageKeepsEveryClusterWithinTheLimit) {
  // On a line at 0, 15, 30 mm: single linkage would chain all three; complete linkage cannot.
  const auto line = clusterCompleteLinkage({{0, 0, 0}, {0.015, 0, 0}, {0.03, 0, 0}}, 0.02);
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[0], (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(line[1], (std::vector<std::size_t>{2}));
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  std::vector<Eigen::Vector3d> x(150);
  for (auto& p : x) p = {u(rng), u(rng), u(rng) * 0.3};
  const auto clusters = clusterCompleteLinkage(x, 0.02);
  std::vector<int> seen(x.size(), 0);
  for (const auto& c : clusters)
    for (std::size_t i : c) {
      ++seen[i];
      for (std::size_t j : c) EXPECT_LE((x[i] - x[j]).norm(), 0.02 + 1e-12);
    }
  for (int s : seen) EXPECT_EQ(s, 1);  // every grasp in exactly one cluster
  EXPECT_LT(clusters.size(), x.size());
  EXPECT_TRUE(clusterCompleteLinkage({}, 0.02).empty());
}

TEST(ClusterCursor, TogglesWithWrapAroundAndConfirms) {
  ClusterCursor c(3);
  EXPECT_EQ(c.current(), 0u);
  c.previous();
  EXPECT_EQ(c.current(), 2u);
  c.next();
  c.next();
  EXPECT_EQ(c.current(), 1u);
  EXPECT_FALSE(c.confirmed());
  c.confirm();
  EXPECT_TRUE(c.confirmed());
  ClusterCursor none(0);
  none.next();
  none.confirm();
  EXPECT_FALSE(none.confirmed());
}

TEST(PlaceSelection, CarriesTheGraspHeightToTheLaserSpot) {
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
  grasp.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  grasp.translation() = Eigen::Vector3d(0.1, 1.1, 0.55);  // 9 cm above the 0.46 m table
  const Eigen::Isometry3d place = placePose(grasp, 0.46, {-0.2, 1.3, 0.87});
  EXPECT_TRUE(place.translation().isApprox(Eigen::Vector3d(-0.2, 1.3, 0.96), 1e-12));
  EXPECT_TRUE(place.linear().isApprox(grasp.linear()));
}

TEST(GraspPoses, TcpFrameAndPreGrasp) {
  grasping::Grasp g;
  g.X_VG = grasping::handFrame({0, 1, 0.5}, {0, 0, -1}, {1, 0, 0});
  const Eigen::Isometry3d X = tcpPose(g);
  EXPECT_TRUE(X.linear().col(2).isApprox(Eigen::Vector3d(0, 0, -1)));  // tcp z = approach
  EXPECT_TRUE(X.linear().col(1).isApprox(Eigen::Vector3d(1, 0, 0)));   // tcp y = closing
  EXPECT_NEAR(X.linear().determinant(), 1, 1e-12);
  EXPECT_TRUE(preGraspPose(g, 0.1).translation().isApprox(Eigen::Vector3d(0, 1, 0.6)));
}

TEST(GraspFilter, ARejectionNamesItsNearestIkBranchsReason) {
  // A top-down grasp ahead of the arm (at home) whose every IK branch is blocked: the nearest
  // ones by the scooter (the upper arm in the basket's front wall), every branch free of the
  // scooter by a blob of cloud at its upper arm. The rejection must name the nearest branch's
  // collision, not the last branch's.
  const Kinematics kinematics = Kinematics::loadDefault();
  const Ur5Ik ik(kinematics);
  const wire::ArmVector q_now = wire::armHome_rad();
  grasping::Grasp g;
  g.X_VG = grasping::handFrame({0.05, 1.0, 0.60}, {0, 0, -1}, {1, 0, 0});
  g.width_m = 0.05;
  std::vector<wire::ArmVector> branches;
  for (int flip = 0; flip < 2; ++flip) {
    grasping::Grasp h = g;
    if (flip) h.X_VG.linear().col(1) *= -1, h.X_VG.linear().col(2) *= -1;
    for (const auto& q : ik.solveNear(tcpPose(h), q_now)) branches.push_back(q);
  }
  ASSERT_GE(branches.size(), 4u);
  std::sort(branches.begin(), branches.end(),
            [&](const auto& a, const auto& b) { return (a - q_now).norm() < (b - q_now).norm(); });
  perception::PointCloud cloud;
  const auto blob = [&](const Eigen::Vector3d& c) {
    for (double dx = -0.02; dx <= 0.02; dx += 0.01)
      for (double dy = -0.02; dy <= 0.02; dy += 0.01)
        for (double dz = -0.02; dz <= 0.02; dz += 0.01)
          cloud.points_V.push_back((c + Eigen::Vector3d(dx, dy, dz)).cast<float>());
  };
  const auto middle = [&](const std::string& from, const std::string& to, const auto& q) {
    return Eigen::Vector3d(0.5 * (kinematics.linkPose(from, q).translation() +
                                  kinematics.linkPose(to, q).translation()));
  };
  const CollisionWorld scooter_only(kinematics);
  for (const auto& q : branches)
    if (!scooter_only.collision(q)) blob(middle("upper_arm_link", "forearm_link", q));
  const CollisionWorld world(kinematics, {&cloud, q_now});
  const auto nearest = world.collision(branches.front());
  ASSERT_TRUE(nearest);
  std::vector<RejectedGrasp> rejected;
  EXPECT_TRUE(filterGrasps({g}, ik, world, q_now, SelectionParams{}, &rejected).empty());
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(rejected[0].reason, "collision at the grasp: " + nearest->a + " / " + nearest->b);
  // The test means something only if a farther branch fails for another reason.
  bool another = false;
  for (std::size_t b = 1; b < branches.size(); ++b)
    if (const auto hit = world.collision(branches[b])) another = another || hit->a != nearest->a;
  EXPECT_TRUE(another);
}

TEST(MotionParams, TheParameterFileLoadsAndBadValuesNameTheField) {
  const MotionParams p = loadMotionParams(wire::projectRoot() / "params" / "stack.yaml");
  EXPECT_DOUBLE_EQ(p.selection.width_window_m, 0.015);
  EXPECT_DOUBLE_EQ(p.selection.laser_threshold_m, 0.05);
  EXPECT_EQ(p.planner.check_budget, 50000);
  EXPECT_TRUE(p.planner.basket_rim_V.isApprox(Eigen::Vector3d(0, 0.52, 0.88)));
  using testing::AllOf;
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  const std::string bad = testing::TempDir() + "/bad_motion.yaml";
  std::ofstream(bad) << "motion:\n  selection:\n    width_window_m: -1\n";
  EXPECT_THAT([&] { loadMotionParams(bad); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("bad_motion.yaml"), HasSubstr("width_window_m"))));
  std::ofstream(bad) << "motion:\n  planner:\n    no_such_key: 1\n";
  EXPECT_THAT([&] { loadMotionParams(bad); },
              ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr(":3"), HasSubstr("motion.planner.no_such_key"))));
  std::ofstream(bad) << "motion:\n  collision:\n    held_padding_m: -0.01\n";
  EXPECT_THAT([&] { loadMotionParams(bad); },
              ThrowsMessage<std::runtime_error>(AllOf(
                  HasSubstr("bad_motion.yaml"), HasSubstr("motion.collision.held_padding_m"))));
  std::ofstream(bad) << "motion:\n  planner:\n    basket_rim_V: [1, 2]\n";
  EXPECT_THAT([&] { loadMotionParams(bad); },
              ThrowsMessage<std::runtime_error>(HasSubstr("basket_rim_V")));
}

}  // namespace
}  // namespace scooter::motion
