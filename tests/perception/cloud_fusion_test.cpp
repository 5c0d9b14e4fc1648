#include "scooter/perception/cloud_fusion.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <cmath>
#include <cstring>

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

// A millimetre leaf over a cloud tens of metres wide is more cells than PCL's 32-bit
// indices hold (PCL would warn and return the cloud unfiltered): it is filtered in slabs, and
// thins as a coarse grid would.
TEST(CloudFusion, AMillimetreLeafOverARoomIsFilteredInSlabs) {
  wire::SensorFrame f = downward();
  f.camera.intrinsics.fx_px = f.camera.intrinsics.fy_px = 1.0;  // 0.5 mm between pixels ...
  std::fill(f.depth.data.begin(), f.depth.data.end(), 0.0005f);
  f.depth.data.front() = 3.0f;  // ... and one 3 m away, tens of metres aside
  CloudFusionParams params;
  params.voxel_leaf_m = 0.001;
  const auto full = CloudFusion().compute({f});
  const auto thin = CloudFusion(params).compute({f});
  ASSERT_EQ(full.size(), 64u * 48u);
  EXPECT_LT(thin.size(), full.size() / 3);  // about four pixels per millimetre cell
  EXPECT_GT(thin.size(), full.size() / 8);
  params.voxel_leaf_m = 1e-9;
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

// Malformed PCDs are errors naming the file, the line and what was expected, never a
// crash, an allocation failure or garbage read as points.
TEST(PointCloudIo, MalformedFilesAreErrorsNamingTheLine) {
  const std::string header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string h = header;
    h.replace(h.find(from), from.size(), to);
    return h;
  };
  const std::string data = "1 2 3\n4 5 6\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with("TYPE F F F", "TYPE F F Q") + data, "bad.pcd:4: TYPE 'Q' of field z must be I, U or F"},
      {with("SIZE 4 4 4", "SIZE 4 4 3") + data, "bad.pcd:3: SIZE 3 of field z"},
      {with("SIZE 4 4 4", "SIZE 4 4") + data, "bad.pcd:3: SIZE has 2 values for 3 fields"},
      {header + "1 2 abc\n4 5 6\n", "bad.pcd:11: 'abc' is not a number"},
      {header + "1 2\n4 5 6\n", "bad.pcd:11: 2 values; the header's fields need 3"},
      {header + "1 2 3 4\n4 5 6\n", "bad.pcd:11: 4 values"},
      {header + "1 2 3\n", "1 data lines; POINTS says 2"},
      {header + data + "7 8 9\n", "bad.pcd:13: more data lines than POINTS (2)"},
      {with("DATA ascii", "DATA weird") + data, "bad.pcd:10: DATA 'weird' must be ascii"},
      {with("WIDTH 2", "WIDTH -2") + data, "bad.pcd:6: WIDTH '-2' must be a whole number"},
      {with("POINTS 2", "POINTS 99999999999999") + data, "bad.pcd:9: POINTS '99999999999999'"},
      {with("WIDTH 2", "WIDTH 4") + data, "POINTS 2 is not WIDTH x HEIGHT (4 x 1)"},
      {with("COUNT 1 1 1", "COUNT 1 1 99999999") + data, "bad.pcd:5: COUNT '99999999'"},
      {with("DATA ascii", "DATA binary") + "0123",
       "binary data of 4 bytes; POINTS x the fields' "
       "sizes is 24"},
      {with("FIELDS x y z", "FIELDS x y w") + data, "PCD has no x, y, z fields"},
      {"hello world\n", "bad.pcd:1: not a PCD header line ('hello')"},
  };
  const auto path = std::filesystem::path(testing::TempDir()) / "bad.pcd";
  for (const auto& [text, message] : cases) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    EXPECT_THAT([&] { loadPcd(path); },
                testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(message)))
        << text;
  }
  std::ofstream(path, std::ios::trunc) << header << data;
  EXPECT_EQ(loadPcd(path).size(), 2u);
  // Binary data that holds the bytes of header lines: read as data (PCL 1.13's reader segfaults
  // on it; found by scripts/fuzz pcd). Each 16-byte record: x y z as floats, then the label.
  const std::string record = std::string("\nFIELDS x\nTYPE ", 12) + std::string(4, '\0');
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << "VERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 3\n"
         "HEIGHT 1\nVIEWPOINT 0 0 1 1 0 0 0\nPOINTS 3\nDATA binary\n"
      << record << record << record;
  const PointCloud odd = loadPcd(path);
  ASSERT_EQ(odd.size(), 3u);
  float x;
  std::memcpy(&x, record.data(), 4);
  EXPECT_EQ(odd.points_V[0].x(), x);
  EXPECT_FLOAT_EQ(odd.viewpoints_V[0].z(), 1.0f);
}

}  // namespace
}  // namespace scooter::perception
