#include "scooter/twin/ir_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>

namespace scooter::twin {
namespace {
constexpr int kPatternMargin_px = 160;  // room for the disparity shift at the nearest range
}

DotPattern::DotPattern(int width_px, int height_px, double density, std::uint64_t seed)
    : width_px_(width_px + kPatternMargin_px),
      height_px_(height_px),
      cells_(static_cast<size_t>(width_px_) * height_px_, 0.0f) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (float& c : cells_) c = uniform(rng) < density ? 1.0f : 0.0f;
}

float DotPattern::at(int u, int v) const {
  u = std::clamp(u, 0, width_px_ - 1);
  v = std::clamp(v, 0, height_px_ - 1);
  return cells_[static_cast<size_t>(v) * width_px_ + u];
}

namespace {

void addSpot(std::vector<double>* image, int w, int h, double cu, double cv, double sigma_px,
             double peak) {
  const int r = static_cast<int>(std::ceil(3 * sigma_px));
  for (int v = static_cast<int>(cv) - r; v <= static_cast<int>(cv) + r; ++v)
    for (int u = static_cast<int>(cu) - r; u <= static_cast<int>(cu) + r; ++u) {
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      const double du = u + 0.5 - cu, dv = v + 0.5 - cv;
      (*image)[static_cast<size_t>(v) * w + u] +=
          peak * std::exp(-(du * du + dv * dv) / (2 * sigma_px * sigma_px));
    }
}

}  // namespace

wire::IrImage synthesiseIr(const wire::RgbImage& rgb, const wire::DepthImage& depth,
                           const wire::Intrinsics& k, const DotPattern& pattern,
                           const std::vector<LaserSpot>& spots, bool sunlight, const IrParams& p,
                           std::mt19937_64& rng, std::vector<Eigen::Vector2d>* drawn_px) {
  if (drawn_px) drawn_px->clear();
  const int w = depth.width_px, h = depth.height_px;
  std::vector<double> image(static_cast<size_t>(w) * h, p.ambient);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double fb = k.fx_px * p.baseline_m;

  // 1. Reflected dot light (and sunlight): reflectance from the colour's luminance.
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const size_t i = static_cast<size_t>(v) * w + u;
      const double z = depth.data[i];
      if (z <= 0) continue;
      const unsigned char* c = rgb.data.data() + 3 * i;
      const double albedo = (0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]) / 255.0;
      const int pu = u + cvRound(fb / z);
      const double dot = pattern.at(pu, v);
      const double light = p.dot_gain / (z * z) * (p.between_dots + (1 - p.between_dots) * dot);
      image[i] += albedo * light + (sunlight ? p.sun_gain * albedo : 0.0);
    }

  // 2. Sunlight: glints and glare patches on surfaces.
  if (sunlight) {
    for (int s = 0; s < p.sun_false_spots; ++s) {
      const double cu = uniform(rng) * w, cv = uniform(rng) * h;
      addSpot(&image, w, h, cu, cv, p.sun_spot_radius_px * (0.7 + 0.6 * uniform(rng)),
              p.sun_spot_peak * (0.8 + 0.2 * uniform(rng)));
    }
    for (int s = 0; s < p.sun_glare_patches; ++s) {
      const double cu = uniform(rng) * w, cv = uniform(rng) * h;
      addSpot(&image, w, h, cu, cv, 6 + 8 * uniform(rng), 200);
    }
  }

  // 3. Laser spots the sensor can see (its own depth agrees with the hit point's distance).
  for (const auto& spot : spots) {
    if (spot.p_S.z() <= 0) continue;
    const double cu = k.fx_px * spot.p_S.x() / spot.p_S.z() + k.cx_px;
    const double cv = k.fy_px * spot.p_S.y() / spot.p_S.z() + k.cy_px;
    const int iu = static_cast<int>(std::floor(cu)), iv = static_cast<int>(std::floor(cv));
    if (!depth.contains(iu, iv)) continue;
    const double z_seen = depth.at(iu, iv);
    if (z_seen <= 0 || std::abs(z_seen - spot.p_S.z()) > p.laser_depth_tolerance_m) continue;
    const double sigma = std::hypot(p.laser_radius_m * k.fx_px / spot.p_S.z(), p.laser_bloom_px);
    const double red = rgb.data[3 * (static_cast<size_t>(iv) * w + iu)] / 255.0;
    const double energy = p.laser_energy * red / (spot.p_S.z() * spot.p_S.z());
    addSpot(&image, w, h, cu, cv, sigma, energy / (2 * M_PI * sigma * sigma));
    if (drawn_px) drawn_px->emplace_back(cu, cv);
  }

  // 4. Read noise and 8-bit quantisation (the per-pixel normal from OpenCV's ziggurat, seeded
  // from the caller's generator).
  cv::RNG noise(rng());
  wire::IrImage out(w, h);
  for (size_t i = 0; i < image.size(); ++i)
    out.data[i] = static_cast<std::uint8_t>(
        std::clamp(cvRound(image[i] + p.read_noise * noise.gaussian(1.0)), 0, 255));
  return out;
}

}  // namespace scooter::twin
