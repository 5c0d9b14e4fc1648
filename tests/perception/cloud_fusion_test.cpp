#include "scooter/perception/cloud_fusion.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace scooter::perception {
namespace {

/// A sensor 1.2 m above the floor looking straight down, seeing the floor (z = 0 in V).
wire::SensorFrame downward(int width = 64, int height = 48) {
  wire::SensorFrame f;
  f.camera.intrinsics = {width, height, 60.0, 60.0, width / 2.0, height / 2.0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // S z points down
  X.translation() = Eigen::Vector3d(0.2, 0.5, 1.2);
  f.camera.X_VS = X;
  f.depth = wire::DepthImage(width, height, 1.2f);
  return f;
}

TEST(CloudFusion, BackProjectsIntoTheVehicleFrame) {
  const auto cloud = CloudFusion().compute({downward(), downward()});
  ASSERT_EQ(cloud.size(), 2u * 64 * 48);
  for (const auto& p : cloud.points_V) EXPECT_NEAR(p.z(), 0.0, 1e-5);
  EXPECT_EQ(cloud.sensor.back(), 1);
  ASSERT_EQ(cloud.viewpoints_V.size(), 2u);
  EXPECT_NEAR(cloud.viewpoints_V[0].z(), 1.2, 1e-6);
  // The pixel at the principal point maps under the camera.
  const auto centre = CloudFusion().compute({downward(2, 2)});
  double mx = 0;
  for (const auto& p : centre.points_V) mx += p.x();
  EXPECT_NEAR(mx / centre.size(), 0.2, 1e-6);
}

TEST(CloudFusion, MissingAndBadDataGiveNoPoints) {
  auto empty = downward();
  std::fill(empty.depth.data.begin(), empty.depth.data.end(), 0.0f);
  auto nan = downward();
  std::fill(nan.depth.data.begin(), nan.depth.data.end(), std::nanf(""));
  auto malformed = downward();
  malformed.depth.data.resize(10);
  const auto cloud = CloudFusion().compute({empty, nan, malformed});
  EXPECT_TRUE(cloud.empty());
  EXPECT_EQ(cloud.viewpoints_V.size(), 3u);
}

TEST(CloudFusion, VoxelFilterThinsOverlappingViews) {
  const auto full = CloudFusion().compute({downward(), downward()});
  CloudFusionParams params;
  params.voxel_leaf_m = 0.05;
  const auto thin = CloudFusion(params).compute({downward(), downward()});
  EXPECT_LT(thin.size(), full.size() / 4);
  EXPECT_GT(thin.size(), 0u);
  params.voxel_leaf_m = -1;
  EXPECT_THROW(CloudFusion{params}, std::invalid_argument);
}

TEST(PointCloudIo, SavesAndLoadsPcd) {
  const auto cloud = CloudFusion().compute({downward()});
  const auto path = std::filesystem::path(testing::TempDir()) / "fused.pcd";
  savePcd(path, cloud);
  const auto back = loadPcd(path);
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_TRUE(back.points_V[5].isApprox(cloud.points_V[5]));
  EXPECT_THROW(loadPcd("/no/such.pcd"), std::runtime_error);
  const auto empty_path = std::filesystem::path(testing::TempDir()) / "empty.pcd";
  savePcd(empty_path, PointCloud{});
  EXPECT_TRUE(loadPcd(empty_path).empty());
}

}  // namespace
}  // namespace scooter::perception
