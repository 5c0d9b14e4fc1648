#include "scooter/perception/segmenter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/octree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <cmath>
#include <fstream>
#include <random>

#include "scooter/perception/perception.hpp"

namespace scooter::perception {
namespace {

/// A 1 m x 1 m table top at z = 0.46 sampled every 5 mm (40,000 points), with noise.
void addTable(PointCloud& c, std::mt19937_64& rng) {
  std::normal_distribution<float> noise(0, 0.002f);
  for (int i = 0; i < 200; ++i)
    for (int j = 0; j < 200; ++j)
      c.points_V.emplace_back(-0.5f + 0.005f * i, 0.6f + 0.005f * j, 0.46f + noise(rng));
}

/// The surface of an axis-aligned box standing on the table, sampled every `step` metres.
std::vector<int> addBox(PointCloud& c, const Eigen::Vector3f& min, const Eigen::Vector3f& max,
                        float step) {
  std::vector<int> added;
  for (float x = min.x(); x <= max.x() + 1e-6f; x += step)
    for (float y = min.y(); y <= max.y() + 1e-6f; y += step)
      for (float z = min.z(); z <= max.z() + 1e-6f; z += step) {
        const bool surface = std::abs(x - min.x()) < 1e-4f || std::abs(x - max.x()) < step * 0.5f ||
                             std::abs(y - min.y()) < 1e-4f || std::abs(y - max.y()) < step * 0.5f ||
                             std::abs(z - max.z()) < step * 0.5f;
        if (!surface) continue;
        added.push_back(static_cast<int>(c.size()));
        c.points_V.emplace_back(x, y, z);
      }
  return added;
}

TEST(Segmenter, RemovesTheTableAndKeepsTheObjectUnderTheLaser) {
  std::mt19937_64 rng(3);
  PointCloud cloud;
  addTable(cloud, rng);
  const auto near = addBox(cloud, {0.0f, 0.9f, 0.46f}, {0.06f, 0.96f, 0.60f}, 0.003f);
  const auto far = addBox(cloud, {-0.3f, 0.7f, 0.46f}, {-0.24f, 0.76f, 0.60f}, 0.003f);
  SegmenterParams paper;  // the band stays removed (the regrow has its own test)
  paper.regrow_in_band = false;
  const Segment s = Segmenter(paper).compute(cloud, Eigen::Vector3d(0.03, 0.9, 0.55));
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_NEAR(-s.planes[0].d, 0.46, 0.005);
  EXPECT_FALSE(s.ball_fallback);
  // Everything of the near box above the plane band, nothing of the far one.
  size_t from_near = 0;
  for (int i : s.indices) {
    EXPECT_EQ(std::count(far.begin(), far.end(), i), 0);
    from_near += std::count(near.begin(), near.end(), i);
  }
  EXPECT_EQ(from_near, s.indices.size());
  EXPECT_GT(s.indices.size(), 0.8 * near.size());
}

// The scooter's own flat parts (a basket's floor, the arm's mount plate) are as large as a table
// to RANSAC: unmasked, they make a plane at their height whose band cuts the top off an object
// that reaches it. The robot's points masked (its self filter), the plane is not found and the
// object keeps its top.
TEST(Segmenter, TheRobotsOwnPointsMakeNoPlaneThatCutsAnObject) {
  std::mt19937_64 rng(7);
  PointCloud cloud;
  addTable(cloud, rng);
  // A basket's floor 0.33 x 0.21 m at z = 0.708 beside the table's edge, every 2 mm (17,000
  // points): the whole cloud's pass finds it (the crop's pass draws only below the laser point).
  std::normal_distribution<float> noise(0, 0.002f);
  const std::size_t basket_begin = cloud.size();
  for (int i = 0; i < 165; ++i)
    for (int j = 0; j < 105; ++j)
      cloud.points_V.emplace_back(-0.25f + 0.002f * i, 0.62f + 0.002f * j, 0.708f + noise(rng));
  const std::size_t basket_end = cloud.size();
  // A bottle 25 cm tall standing on the table: its top reaches the basket's height.
  const auto bottle = addBox(cloud, {0.0f, 0.9f, 0.46f}, {0.05f, 0.95f, 0.71f}, 0.003f);
  const Eigen::Vector3d laser(0.025, 0.9, 0.6);
  SegmenterParams params;
  params.plane_min_inliers = 13000;
  const auto highest = [&](const Segment& s) {
    float top = -1;
    for (int i : s.indices) top = std::max(top, cloud.points_V[i].z());
    return top;
  };
  const Segment unmasked = Segmenter(params).compute(cloud, laser);
  ASSERT_EQ(unmasked.planes.size(), 2u);  // the table and the basket's floor
  EXPECT_LT(highest(unmasked), 0.71f - 0.01f);

  std::vector<bool> robot(cloud.size(), false);
  for (std::size_t i = basket_begin; i < basket_end; ++i) robot[i] = true;
  const Segment masked = Segmenter(params).compute(cloud, laser, robot);
  ASSERT_EQ(masked.planes.size(), 1u);
  EXPECT_NEAR(-masked.planes[0].d, 0.46, 0.005);
  EXPECT_NEAR(highest(masked), 0.71f, 0.002f);
  for (int i : masked.indices) EXPECT_FALSE(robot[i]);
  EXPECT_GT(masked.indices.size(), 0.8 * bottle.size());
  EXPECT_THROW(Segmenter(params).compute(cloud, laser, std::vector<bool>(3, false)),
               std::invalid_argument);
}

TEST(Segmenter, TheSurfaceAnObjectStandsOnIsItsRemovedPlaneNotItsSegmentsBottom) {
  std::mt19937_64 rng(5);
  PointCloud cloud;
  addTable(cloud, rng);
  addBox(cloud, {0.0f, 0.9f, 0.46f}, {0.06f, 0.96f, 0.60f}, 0.003f);
  SegmenterParams paper;
  paper.regrow_in_band = false;
  const Segment s = Segmenter(paper).compute(cloud, Eigen::Vector3d(0.03, 0.9, 0.55));
  const PointCloud segment = select(cloud, s.indices);
  ASSERT_FALSE(segment.empty());
  float lowest = 1e9f;
  for (const auto& p : segment.points_V) lowest = std::min(lowest, p.z());
  EXPECT_GT(lowest, 0.46f + 0.01f);  // the plane's inlier band is gone with the plane
  const Eigen::Vector3d bottom(0.03, 0.93, lowest);
  EXPECT_NEAR(supportHeightBelow(s.planes, bottom, 0.04), 0.46, 0.003);
  // Nothing under an object floating 10 cm above the table, nor under one below it.
  EXPECT_TRUE(std::isnan(supportHeightBelow(s.planes, Eigen::Vector3d(0.03, 0.93, 0.56), 0.04)));
  EXPECT_TRUE(std::isnan(supportHeightBelow(s.planes, Eigen::Vector3d(0.03, 0.93, 0.40), 0.04)));
  EXPECT_TRUE(std::isnan(supportHeightBelow({}, bottom, 0.04)));
}

TEST(Segmenter, AFlatObjectGrowsBackDownIntoThePlaneBandToItsSurfaceNoise) {
  // A remote 22 mm tall: the paper's 15 mm band leaves its top 7 mm. The table's noise (2 mm) is
  // measured on the plane; the segment takes back the box's walls down to three sigmas above it,
  // and nothing of the table but its noise tail beside the walls; a neighbour 8 mm away (its own
  // cluster above the band) stays out.
  std::mt19937_64 rng(7);
  PointCloud cloud;
  addTable(cloud, rng);
  const auto remote = addBox(cloud, {0.0f, 0.9f, 0.46f}, {0.18f, 0.95f, 0.482f}, 0.002f);
  const auto neighbour = addBox(cloud, {0.0f, 0.958f, 0.46f}, {0.05f, 1.0f, 0.50f}, 0.002f);
  const Eigen::Vector3d laser(0.09, 0.92, 0.482);
  SegmenterParams paper;
  paper.regrow_in_band = false;
  const Segment before = Segmenter(paper).compute(cloud, laser);
  const Segment after = Segmenter().compute(cloud, laser);
  ASSERT_EQ(after.planes.size(), 1u);
  EXPECT_NEAR(after.planes[0].noise_m, 0.002, 0.0005);
  EXPECT_NEAR(after.planes[0].surface_m, 3 * after.planes[0].noise_m, 1e-12);
  // Through the median of its inliers: the walls in the band (sampled at 2 mm, the table at 5)
  // are a share of them, and lift it 1 mm here.
  EXPECT_NEAR(-after.planes[0].d, 0.46, 0.002);
  const auto lowest = [&](const Segment& s) {
    float z = 1e9f;
    for (int i : s.indices) z = std::min(z, cloud.points_V[i].z());
    return z;
  };
  EXPECT_GT(lowest(before), 0.46f + 0.015f - 0.0005f);
  EXPECT_LT(lowest(after), 0.46f + 0.0085f);  // 3 sigmas, then the next 2 mm sample
  EXPECT_GT(after.regrown_points, 0u);
  EXPECT_EQ(after.indices.size(), before.indices.size() + after.regrown_points);
  size_t from_remote = 0, from_neighbour = 0;
  for (int i : after.indices) {
    from_remote += std::count(remote.begin(), remote.end(), i);
    from_neighbour += std::count(neighbour.begin(), neighbour.end(), i);
  }
  EXPECT_EQ(from_neighbour, 0u);
  EXPECT_GE(from_remote, after.indices.size() - 10);  // the table's tail: a handful at most
  EXPECT_GT(from_remote, before.indices.size() + 0.5 * after.regrown_points);
}

TEST(Segmenter, ASmallClusterFallsBackToTheBall) {
  std::mt19937_64 rng(4);
  PointCloud cloud;
  addTable(cloud, rng);
  // A 2 cm cube sampled coarsely: well under 500 points.
  const auto tiny = addBox(cloud, {0.0f, 0.9f, 0.46f}, {0.02f, 0.92f, 0.50f}, 0.004f);
  ASSERT_LT(tiny.size(), 500u);
  // And a point 8 cm away from it, inside the ball: returned only by the fallback.
  cloud.points_V.emplace_back(0.09f, 0.9f, 0.52f);
  const Segment s = Segmenter().compute(cloud, Eigen::Vector3d(0.01, 0.9, 0.49));
  EXPECT_TRUE(s.ball_fallback);
  EXPECT_EQ(s.cluster_points, tiny.size() - 0 - std::count_if(tiny.begin(), tiny.end(), [&](int i) {
                                return std::abs(cloud.points_V[i].z() - 0.46f) <= 0.015f;
                              }));
  EXPECT_NE(std::find(s.indices.begin(), s.indices.end(), static_cast<int>(cloud.size() - 1)),
            s.indices.end());
}

// The segmenter grows the laser's cluster alone; PCL's Euclidean extraction, run here on the same
// voxels of the same crop, grows them all: the chosen one must be the same, point for point. The
// cloud is clutter made to touch and nearly touch: random blobs, chains of them, and stray points.
TEST(Segmenter, TheGrownClusterIsPclsEuclideanClusterOfTheLaserVoxel) {
  const SegmenterParams p;
  const Segmenter segmenter(p);
  int grown = 0;  // seeds whose cluster was large enough to be the segment
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> at(-0.25f, 0.25f), radius(0.005f, 0.03f);
    std::normal_distribution<float> spread(0, 1);
    PointCloud cloud;
    for (int blob = 0; blob < 20; ++blob) {
      const Eigen::Vector3f c(at(rng), 0.8f + at(rng), 0.6f + at(rng));
      const float r = radius(rng);
      for (int k = 0; k < 1500; ++k)
        cloud.points_V.push_back(c + r * Eigen::Vector3f(spread(rng), spread(rng), spread(rng)));
    }
    for (int k = 0; k < 3000; ++k)
      cloud.points_V.emplace_back(at(rng), 0.8f + at(rng), 0.6f + at(rng));
    const Eigen::Vector3d laser =
        cloud.points_V[static_cast<size_t>(1500 * (seed % 20) + 7)].cast<double>();
    const Segment s = segmenter.compute(cloud, laser);
    ASSERT_TRUE(s.planes.empty());

    // The reference: the crop, its voxels, every Euclidean cluster, the nearest point's.
    const float h = static_cast<float>(p.crop_half_extent_m);
    pcl::PointCloud<pcl::PointXYZ>::Ptr crop(new pcl::PointCloud<pcl::PointXYZ>);
    std::vector<int> crop_index;
    int nearest = -1;
    float nearest_d2 = 1e30f;
    for (size_t i = 0; i < cloud.size(); ++i) {
      const Eigen::Vector3f d = cloud.points_V[i] - laser.cast<float>();
      if (std::abs(d.x()) > h || std::abs(d.y()) > h || std::abs(d.z()) > h) continue;
      if (d.squaredNorm() < nearest_d2)
        nearest_d2 = d.squaredNorm(), nearest = static_cast<int>(crop->size());
      crop->push_back({cloud.points_V[i].x(), cloud.points_V[i].y(), cloud.points_V[i].z()});
      crop_index.push_back(static_cast<int>(i));
    }
    pcl::PointCloud<pcl::PointXYZ>::Ptr voxels(new pcl::PointCloud<pcl::PointXYZ>);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    const float leaf = static_cast<float>(p.cluster_tolerance_m / 2);
    grid.setInputCloud(crop);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setSaveLeafLayout(true);
    grid.filter(*voxels);
    pcl::search::Octree<pcl::PointXYZ>::Ptr tree(
        new pcl::search::Octree<pcl::PointXYZ>(2 * p.cluster_tolerance_m));
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
    extraction.setClusterTolerance(p.cluster_tolerance_m);
    extraction.setSearchMethod(tree);
    extraction.setInputCloud(voxels);
    std::vector<pcl::PointIndices> clusters;
    extraction.extract(clusters);
    std::vector<int> cluster_of(voxels->size(), -1);
    for (size_t k = 0; k < clusters.size(); ++k)
      for (int v : clusters[k].indices) cluster_of[v] = static_cast<int>(k);
    auto voxelOf = [&](int j) {
      const auto& q = (*crop)[j];
      return grid.getCentroidIndexAt(grid.getGridCoordinates(q.x, q.y, q.z));
    };
    const int chosen = cluster_of[voxelOf(nearest)];
    std::vector<int> expected;
    for (size_t j = 0; j < crop->size(); ++j)
      if (cluster_of[voxelOf(static_cast<int>(j))] == chosen) expected.push_back(crop_index[j]);
    EXPECT_GT(clusters.size(), 3u) << "seed " << seed;  // clutter: other clusters in the crop
    EXPECT_EQ(s.cluster_points, expected.size()) << "seed " << seed;
    if (!s.ball_fallback) {
      EXPECT_EQ(s.indices, expected) << "seed " << seed;
      ++grown;
    }
  }
  EXPECT_GE(grown, 3);
}

/// A vertical panel x in [x0, x1] at y (or, with along_y, y in [x0, x1] at x = y), z in [z0, z1],
/// sampled every `step` metres with 2 mm of noise across it.
void addPanel(PointCloud& c, std::mt19937_64& rng, bool along_y, float at, float a0, float a1,
              float z0, float z1, float step) {
  std::normal_distribution<float> noise(0, 0.002f);
  for (float a = a0; a <= a1 + 1e-6f; a += step)
    for (float z = z0; z <= z1 + 1e-6f; z += step)
      c.points_V.push_back(along_y ? Eigen::Vector3f(at + noise(rng), a, z)
                                   : Eigen::Vector3f(a, at + noise(rng), z));
}

// A shelf's board in a room: the walls and the floor outnumber it twenty-five to one, so RANSAC's
// draws over the whole cloud seldom land three points on it, and an object on an unremoved board
// is one cluster with it. The draws from the crop below the laser point find it.
TEST(Segmenter, AShelfsBoardInARoomIsRemovedThoughTheWallsOutnumberIt) {
  std::mt19937_64 rng(11);
  PointCloud cloud;
  addPanel(cloud, rng, false, 3.0f, -2.0f, 2.0f, 0.0f, 2.5f, 0.007f);  // back wall, 200k points
  addPanel(cloud, rng, true, -2.0f, 0.0f, 3.0f, 0.0f, 2.5f, 0.007f);   // side walls
  addPanel(cloud, rng, true, 2.0f, 0.0f, 3.0f, 0.0f, 2.5f, 0.007f);
  std::normal_distribution<float> noise(0, 0.002f);
  for (int i = 0; i < 400; ++i)  // the floor, 160k points
    for (int j = 0; j < 300; ++j)
      cloud.points_V.emplace_back(-2.0f + 0.01f * i, 0.01f * j, noise(rng));
  for (int i = 0; i < 267; ++i)  // the board, 0.8 x 0.3 m at 0.69 m, 27k points
    for (int j = 0; j < 100; ++j)
      cloud.points_V.emplace_back(-0.4f + 0.003f * i, 1.2f + 0.003f * j, 0.69f + noise(rng));
  addPanel(cloud, rng, false, 1.5f, -0.4f, 0.4f, 0.69f, 0.98f, 0.003f);  // the shelf's back
  const auto object = addBox(cloud, {0.0f, 1.3f, 0.69f}, {0.06f, 1.36f, 0.79f}, 0.003f);
  const auto board = [](const std::vector<Plane>& planes) {
    int n = 0;  // planes at the board's height under the object
    for (const Plane& p : planes) n += std::abs(p.heightAt(0.03, 1.33) - 0.69) < 0.005;
    return n;
  };
  std::vector<Plane> whole_cloud;  // the draws over the whole cloud alone: the floor, no board
  Segmenter().removePlanes(cloud, &whole_cloud);
  EXPECT_EQ(board(whole_cloud), 0);
  SegmenterParams paper;
  paper.regrow_in_band = false;
  const Eigen::Vector3d laser(0.03, 1.3, 0.75);
  const Segment s = Segmenter(paper).compute(cloud, laser);
  EXPECT_EQ(board(s.planes), 1);
  size_t from_object = 0;
  for (int i : s.indices) from_object += std::count(object.begin(), object.end(), i);
  EXPECT_EQ(from_object, s.indices.size());  // nothing of the board, the shelf's back or the walls
  EXPECT_GT(s.indices.size(), 0.8 * object.size());
}

// RANSAC's near-horizontal planes also run through a corner's two panels and an object's sides,
// every height holding more than 13k of their points in a dense cloud: such a slice fills the
// inlier band evenly, a surface's points crowd about it. No slice is removed, and the object in
// the corner keeps its top.
TEST(Segmenter, ASliceThroughACornersPanelsIsNoPlane) {
  std::mt19937_64 rng(13);
  PointCloud cloud;
  addPanel(cloud, rng, false, 1.5f, -0.3f, 0.3f, 0.4f, 1.0f, 0.001f);  // 360k points each
  addPanel(cloud, rng, true, 0.3f, 0.9f, 1.5f, 0.4f, 1.0f, 0.001f);
  const auto object = addBox(cloud, {0.1f, 1.3f, 0.55f}, {0.16f, 1.36f, 0.75f}, 0.003f);
  std::vector<Plane> planes;
  const Eigen::Vector3d laser(0.13, 1.3, 0.7);
  // Draws enough that RANSAC finds a slice (two panels alone give it few near-horizontal
  // three-point planes; a kitchen's shelf, its objects' sides and rims give it many).
  SegmenterParams params;
  params.ransac_iterations = 5000;
  SegmenterParams any_spread = params;  // the slice is there: without the rule it is removed
  any_spread.max_band_spread = 10;
  Segmenter(any_spread).removePlanes(cloud, &planes, {}, &laser);
  ASSERT_FALSE(planes.empty());
  EXPECT_GT(planes.front().noise_m, 0.009);  // an even 15 mm band: 11 mm
  planes.clear();
  Segmenter(params).removePlanes(cloud, &planes, {}, &laser);
  EXPECT_TRUE(planes.empty()) << planes.size() << " planes, the first at "
                              << planes.front().heightAt(0, 0) << " m, spread "
                              << planes.front().noise_m << " m";
  const Segment s = Segmenter(params).compute(cloud, laser);
  float top = 0;
  for (int i : s.indices) top = std::max(top, cloud.points_V[i].z());
  EXPECT_NEAR(top, 0.75f, 0.004f);
}

TEST(Segmenter, SmallPlanesStayAndBadInputGivesAnEmptySegment) {
  PointCloud cloud;
  for (int i = 0; i < 50; ++i)
    for (int j = 0; j < 50; ++j) cloud.points_V.emplace_back(0.01f * i, 0.01f * j, 0.3f);
  std::vector<Plane> planes;
  const auto keep = Segmenter().removePlanes(cloud, &planes);
  EXPECT_TRUE(planes.empty());  // 2,500 inliers < 13,000
  EXPECT_EQ(std::count(keep.begin(), keep.end(), true), 2500);
  EXPECT_TRUE(Segmenter().compute(PointCloud{}, Eigen::Vector3d::Zero()).indices.empty());
  EXPECT_TRUE(Segmenter().compute(cloud, Eigen::Vector3d::Constant(std::nan(""))).indices.empty());
  cloud.points_V[0] = Eigen::Vector3f::Constant(std::nanf(""));
  EXPECT_NO_THROW(Segmenter().compute(cloud, Eigen::Vector3d(0.2, 0.2, 0.3)));
}

TEST(PerceptionParams, TheProjectFileLoadsWithThePapersValues) {
  const auto p =
      loadPerceptionParams(std::filesystem::path(SCOOTER_SOURCE_DIR) / "params" / "stack.yaml");
  EXPECT_DOUBLE_EQ(p.segment.plane_distance_m, 0.015);
  EXPECT_DOUBLE_EQ(p.segment.plane_max_angle_deg, 5);
  EXPECT_EQ(p.segment.plane_min_inliers, 13000);
  EXPECT_DOUBLE_EQ(p.segment.max_removed_fraction, 0.7);
  EXPECT_DOUBLE_EQ(p.segment.cluster_tolerance_m, 0.005);
  EXPECT_EQ(p.segment.min_cluster_points, 500);
  EXPECT_DOUBLE_EQ(p.segment.ball_radius_m, 0.1);
}

TEST(PerceptionParams, BadKeysTypesAndValuesAreClearErrors) {
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  const auto write = [](const std::string& name, const std::string& text) {
    const auto path = std::filesystem::path(testing::TempDir()) / name;
    std::ofstream(path) << text;
    return path;
  };
  EXPECT_THAT(
      [&] {
        loadPerceptionParams(
            write("typo.yaml", "perception:\n  segment:\n    plane_distance: 0.01\n"));
      },
      ThrowsMessage<std::runtime_error>(testing::AllOf(
          HasSubstr("typo.yaml:3"), HasSubstr("unknown key perception.segment.plane_distance"))));
  EXPECT_THAT(
      [&] {
        loadPerceptionParams(write("type.yaml", "perception:\n  laser:\n    min_sensors: two\n"));
      },
      ThrowsMessage<std::runtime_error>(
          HasSubstr("perception.laser.min_sensors has the wrong type")));
  EXPECT_THAT(
      [&] {
        loadPerceptionParams(
            write("rule.yaml", "perception:\n  segment:\n    ball_radius_m: -0.1\n"));
      },
      ThrowsMessage<std::runtime_error>(
          testing::AllOf(HasSubstr("rule.yaml"), HasSubstr("ball_radius_m = -0.1"))));
  EXPECT_THAT([&] { loadPerceptionParams(write("section.yaml", "perceptoin: {}\n")); },
              ThrowsMessage<std::runtime_error>(HasSubstr("unknown section 'perceptoin'")));
  // A section no loader reads is no silent default.
  EXPECT_THAT(
      [&] { loadPerceptionParams(write("unread.yaml", "interface:\n  dsar_close_px: 5\n")); },
      ThrowsMessage<std::runtime_error>(
          HasSubstr("unread.yaml:1: section 'interface': the "
                    "interface has no parameters, no loader reads it")));
}

}  // namespace
}  // namespace scooter::perception
