#include "scooter/wire/camera_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

namespace scooter::wire {
namespace {

CameraModel camera() {
  CameraModel c;
  c.intrinsics = {640, 480, 579.4, 579.4, 320, 240};
  c.X_VS = Eigen::Translation3d(0.3, 0.4, 1.1) *
           Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  return c;
}

TEST(CameraModel, ProjectInvertsBackProject) {
  const CameraModel c = camera();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 640), v(0, 480), z(0.4, 3.5);
  for (int i = 0; i < 200; ++i) {
    const double pu = u(rng), pv = v(rng), pz = z(rng);
    const Eigen::Vector3d p_V = c.X_VS * c.backProject(pu, pv, pz);
    const auto px = c.projectFromVehicle(p_V);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), pu, 1e-9);
    EXPECT_NEAR(px->y(), pv, 1e-9);
  }
}

TEST(CameraModel, PointsBehindHaveNoPixel) {
  EXPECT_FALSE(camera().project(Eigen::Vector3d(0, 0, -1)));
  EXPECT_FALSE(camera().project(Eigen::Vector3d(0, 0, 0)));
}

TEST(CameraModel, ValidateNamesTheField) {
  Intrinsics k{640, 480, -1, 579.4, 320, 240};
  EXPECT_THAT([&] { validate(k, "cam"); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("fx_px")));
  k.fx_px = 1;
  k.height_px = 0;
  EXPECT_THAT([&] { validate(k, "cam"); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("height_px")));
}

}  // namespace
}  // namespace scooter::wire
