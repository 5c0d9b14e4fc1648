// The projector: the paper's wall calibration recovers the twin projector's intrinsics,
// bad measurements are clear errors, and the DSAR image lights exactly where the points land.
// Label: quick.

#include "scooter/interface/projector.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/projector.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::interface {
namespace {

TEST(Projector, TheFormulaOfThePaper) {
  // A 1920 x 1080 image 2 m away, 1.6 m x 0.9 m on the wall, its principal point 0.8 m from the
  // left and 0.72 m from the top (a projector throwing upwards, as an EPSON does).
  wire::WallMeasurement m;
  m.distance_m = 2.0;
  m.width_m = 1.6;
  m.height_m = 0.9;
  m.principal_x_m = 0.8;
  m.principal_y_m = 0.72;
  const wire::Intrinsics k = calibrateProjector(m);
  EXPECT_DOUBLE_EQ(k.fx_px, 1920 * 2.0 / 1.6);
  EXPECT_DOUBLE_EQ(k.fy_px, 1080 * 2.0 / 0.9);
  EXPECT_DOUBLE_EQ(k.cx_px, 960);
  EXPECT_DOUBLE_EQ(k.cy_px, 1080 * 0.72 / 0.9);
  EXPECT_EQ(k.width_px, 1920);
}

TEST(Projector, BadMeasurementsNameTheField) {
  wire::WallMeasurement m;
  m.distance_m = 2.0, m.width_m = 1.6, m.height_m = 0.9, m.principal_x_m = 0.8,
  m.principal_y_m = 0.45;
  wire::WallMeasurement zero = m;
  zero.width_m = 0;
  EXPECT_THROW(
      try { calibrateProjector(zero); } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("width_m (W)"), std::string::npos) << e.what();
        throw;
      },
      std::invalid_argument);
  wire::WallMeasurement outside = m;
  outside.principal_y_m = 1.2;
  EXPECT_THROW(calibrateProjector(outside), std::invalid_argument);
  wire::WallMeasurement no_distance = m;
  no_distance.distance_m = -1;
  EXPECT_THROW(calibrateProjector(no_distance), std::invalid_argument);
}

TEST(Projector, WallCalibrationRecoversTheTwinProjector) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml",
                                            {catalogue.get("mug")});
  twin::World world(scene);
  const wire::Intrinsics truth = twin::projectorModel(world).intrinsics;
  for (double z : {1.0, 2.0, 3.5}) {
    SCOPED_TRACE("wall at " + std::to_string(z) + " m");
    const wire::Intrinsics k = calibrateProjector(twin::measureOnWall(world, z));
    EXPECT_NEAR(k.fx_px, truth.fx_px, 0.01 * truth.fx_px);
    EXPECT_NEAR(k.fy_px, truth.fy_px, 0.01 * truth.fy_px);
    EXPECT_NEAR(k.cx_px, truth.cx_px, 0.01 * truth.cx_px);
    EXPECT_NEAR(k.cy_px, truth.cy_px, 0.01 * truth.cy_px);
  }
}

/// A flat disc of points 1.5 m in front of a 1920 x 1080 projector looking along its z.
TEST(Projector, TheDsarImageLightsTheSegmentAndNothingElse) {
  wire::CameraModel projector;
  projector.intrinsics = {1920, 1080, 1800, 1800, 960, 540};
  // The optical frame S (x right, y down, z forward) as the vehicle's frame, 1.5 m back.
  perception::PointCloud disc;
  const double radius = 0.10, z = 1.5;
  for (int i = 0; i <= 25; ++i)
    for (double a = 0, r = radius * i / 25; a < 2 * M_PI; a += 0.02)
      disc.points_V.emplace_back(static_cast<float>(r * std::cos(a)),
                                 static_cast<float>(r * std::sin(a)), static_cast<float>(z));
  const wire::ProjectorImage image = dsarImage(projector, disc);
  int lit = 0, outside = 0;
  const double r_px = 1800 * radius / z;
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      if (!image.at(u, v)) continue;
      ++lit;
      if (std::hypot(u + 0.5 - 960, v + 0.5 - 540) > r_px + 2) ++outside;
    }
  // The disc's projection, filled: area pi r^2 within 5%, nothing beyond its rim.
  EXPECT_NEAR(lit, M_PI * r_px * r_px, 0.05 * M_PI * r_px * r_px);
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(image.at(960, 540), 255);  // the centre is lit (holes filled)
  EXPECT_EQ(image.at(100, 100), 0);

  // A place spot: a disc of 4 cm on a horizontal surface, lit around the spot's pixel.
  wire::CameraModel above = projector;
  above.X_VS.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // looking down from z = 1.2
  above.X_VS.translation() = Eigen::Vector3d(0, 0, 1.2);
  const wire::ProjectorImage spot = dsarSpot(above, Eigen::Vector3d(0.1, 0.05, 0.0), 0.04);
  const auto centre = above.projectFromVehicle(Eigen::Vector3d(0.1, 0.05, 0.0));
  ASSERT_TRUE(centre);
  EXPECT_EQ(spot.at(static_cast<int>(centre->x()), static_cast<int>(centre->y())), 255);
  int spot_lit = 0;
  for (auto p : spot.data) spot_lit += p > 0;
  const double spot_r_px = 1800 * 0.04 / 1.2;
  EXPECT_NEAR(spot_lit, M_PI * spot_r_px * spot_r_px, 0.1 * M_PI * spot_r_px * spot_r_px);
}

}  // namespace
}  // namespace scooter::interface
