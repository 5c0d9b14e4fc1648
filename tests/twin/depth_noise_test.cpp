#include "scooter/twin/depth_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace scooter::twin {
namespace {

wire::Intrinsics vga() { return {640, 480, 579.4, 579.4, 320, 240}; }

double spread(const DepthNoiseParams& p, double z, int frames) {
  const wire::DepthImage clean(64, 48, static_cast<float>(z));
  wire::Intrinsics k = vga();
  k.width_px = 64;
  k.height_px = 48;
  k.cx_px = 32;
  k.cy_px = 24;
  std::vector<double> sum(64 * 48, 0), sum2(64 * 48, 0);
  std::vector<bool> dropped(64 * 48, false);  // ever lost its data (the jitter left the image)
  std::mt19937_64 rng(1);
  for (int f = 0; f < frames; ++f) {
    const auto noisy = applyDepthNoise(clean, k, p, rng);
    for (size_t i = 0; i < noisy.data.size(); ++i) {
      sum[i] += noisy.data[i];
      sum2[i] += double(noisy.data[i]) * noisy.data[i];
      if (noisy.data[i] == 0) dropped[i] = true;
    }
  }
  double var = 0;
  int n = 0;
  for (int v = 2; v < 46; ++v)
    for (int u = 2; u < 62; ++u) {
      const size_t i = v * 64 + u;
      if (dropped[i]) continue;
      const double mean = sum[i] / frames;
      var += sum2[i] / frames - mean * mean;
      ++n;
    }
  return std::sqrt(var / n * frames / (frames - 1.0));
}

TEST(DepthNoise, SpreadFollowsTheAxialModelIncludingQuantisation) {
  const DepthNoiseParams p;
  for (double z : {0.8, 1.0, 1.5, 2.5}) {
    const double measured = spread(p, z, 200);
    EXPECT_NEAR(measured / axialSigma(p, z), 1.0, 0.2) << "z = " << z;
  }
}

TEST(DepthNoise, RangeLimitsGiveNoData) {
  const DepthNoiseParams p;
  std::mt19937_64 rng(3);
  for (float z : {0.2f, 4.0f}) {
    const wire::DepthImage clean(16, 16, z);
    wire::Intrinsics k{16, 16, 579.4, 579.4, 8, 8};
    for (float d : applyDepthNoise(clean, k, p, rng).data) EXPECT_EQ(d, 0.0f);
    for (float d : applyRangeLimits(clean, p).data) EXPECT_EQ(d, 0.0f);
  }
}

TEST(DepthNoise, SameSeedSameImage) {
  const wire::DepthImage clean(32, 32, 1.2f);
  wire::Intrinsics k{32, 32, 579.4, 579.4, 16, 16};
  std::mt19937_64 a(9), b(9);
  EXPECT_EQ(applyDepthNoise(clean, k, {}, a).data, applyDepthNoise(clean, k, {}, b).data);
}

TEST(DepthNoise, EdgesAndGrazingSurfacesDropOut) {
  // A step from 1.0 m to 2.0 m: about half the pixels along the edge lose their data.
  wire::DepthImage step(64, 64, 1.0f);
  for (int v = 0; v < 64; ++v)
    for (int u = 32; u < 64; ++u) step.at(u, v) = 2.0f;
  wire::Intrinsics k{64, 64, 579.4, 579.4, 32, 32};
  DepthNoiseParams p;
  p.lateral_sigma_px = 0;
  std::mt19937_64 rng(5);
  const auto noisy = applyDepthNoise(step, k, p, rng);
  int dropped = 0;
  for (int v = 0; v < 64; ++v) dropped += (noisy.at(31, v) == 0) + (noisy.at(32, v) == 0);
  EXPECT_GT(dropped, 30);
  EXPECT_LT(dropped, 100);
  EXPECT_GT(noisy.at(10, 10), 0);

  // A plane seen at 85 degrees from its normal: no data.
  wire::DepthImage grazing(64, 64);
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) grazing.at(u, v) = static_cast<float>(1.0 + 0.0197 * (u - 32));
  const auto g = applyDepthNoise(grazing, k, p, rng);
  int kept = 0;
  for (int v = 5; v < 59; ++v) kept += g.at(20, v) > 0;
  EXPECT_LT(kept, 5);
}

}  // namespace
}  // namespace scooter::twin
