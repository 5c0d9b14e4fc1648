#include "scooter/twin/ir_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "scooter/perception/laser_detector.hpp"

namespace scooter::twin {
namespace {

constexpr int kWidth = 640, kHeight = 480;

/// The Structure sensor as the robot's sensors are modelled: 640 x 480, 45 degrees fovy.
wire::Intrinsics structureIntrinsics() {
  const double f = (kHeight / 2.0) / std::tan(45.0 * M_PI / 360.0);
  return {kWidth, kHeight, f, f, kWidth / 2.0, kHeight / 2.0};
}

/// One sensor's frame of a flat grey wall facing it at z_m, night, the laser spot at (du, dv)
/// pixels from the image centre.
wire::SensorFrame wallFrame(double z_m, double albedo, std::uint64_t seed, double du = 0,
                            double dv = 0) {
  const wire::Intrinsics k = structureIntrinsics();
  wire::RgbImage rgb{
      kWidth, kHeight,
      std::vector<std::uint8_t>(kWidth * kHeight * 3,
                                static_cast<std::uint8_t>(std::lround(255 * albedo)))};
  const wire::DepthImage depth(kWidth, kHeight, static_cast<float>(z_m));
  const IrParams p;
  const DotPattern pattern(kWidth, kHeight, p.dot_density, 7);
  LaserSpot spot;
  spot.p_S = Eigen::Vector3d(du * z_m / k.fx_px, dv * z_m / k.fy_px, z_m);
  std::mt19937_64 rng(seed);
  wire::SensorFrame f;
  f.sensor_name = "wall";
  f.camera.intrinsics = k;
  f.depth = depth;
  f.ir = synthesiseIr(rgb, depth, k, pattern, {spot}, false, p, rng);
  return f;
}

// The laser's spot gathers light like the projector's dots (the square of the distance) times the
// surface's red reflectance; where it saturates the camera the stack finds it. The envelope the
// robot works in: pale and mid-grey surfaces out to 1.4 m (past the arm's reach from the
// sensors), pale ones to 2 m; the projector's dots are never taken for a spot. Beyond, and on
// near-black surfaces past 0.5 m, the spot is too faint: a limit of the sensor, printed.
TEST(IrModel, TheStackFindsTheLaserAndOnlyTheLaserOnWallsWithinReach) {
  const perception::LaserDetector detector;
  int false_spots = 0, cases = 0;
  std::string missed_inside, missed_outside;
  for (double z : {0.5, 0.7, 1.0, 1.4, 2.0, 2.6})
    for (double albedo : {0.08, 0.3, 0.6, 0.95})
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        const double du = 40.0 * seed - 80, dv = 25.0 * seed - 50;
        const wire::SensorFrame f = wallFrame(z, albedo, seed, du, dv);
        const Eigen::Vector2d truth(kWidth / 2.0 + du, kHeight / 2.0 + dv);
        int on_spot = 0;
        for (const auto& c : detector.candidates(f, 0)) {
          if ((c.px - truth).norm() < 1.5)
            ++on_spot;
          else
            ++false_spots;
        }
        ++cases;
        const bool inside = (albedo >= 0.3 && z <= 1.4) || (albedo >= 0.6 && z <= 2.0) || z <= 0.5;
        char what[64];
        std::snprintf(what, sizeof what, "%.1f m, reflectance %.2f; ", z, albedo);
        if (on_spot != 1) (inside ? missed_inside : missed_outside) += what;
      }
  EXPECT_EQ(missed_inside, "") << "spots not found (exactly once) inside the envelope";
  EXPECT_EQ(false_spots, 0);
  std::printf("%d walls; outside the envelope, missed: %s\n", cases, missed_outside.c_str());
}

}  // namespace
}  // namespace scooter::twin
