#include "scooter/twin/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace scooter::twin {

double axialSigma(const DepthNoiseParams& p, double z) {
  const double dz = z - p.z0_m;
  return p.sigma0_m + p.sigma2_per_m2 * dz * dz;
}

wire::DepthImage applyRangeLimits(const wire::DepthImage& clean, const DepthNoiseParams& p) {
  wire::DepthImage out = clean;
  for (float& z : out.data)
    if (z < p.min_range_m || z > p.max_range_m) z = 0;
  return out;
}

namespace {

/// The distribution of lround(sigma n) for n ~ N(0, 1), drawn by one uniform against its
/// cumulative probabilities (a normal draw costs a logarithm; this is the same distribution,
/// its tails past 8 sigma, 1e-15 of the mass, folded onto the last offsets).
class RoundedNormal {
 public:
  explicit RoundedNormal(double sigma) {
    const int reach = sigma > 0 ? static_cast<int>(std::ceil(8 * sigma)) : 0;
    first_ = -reach;
    for (int k = -reach; k < reach; ++k)
      cdf_.push_back(0.5 * std::erfc(-(k + 0.5) / (sigma * M_SQRT2)));
    cdf_.push_back(1.0);
  }
  int draw(double u) const {
    return first_ +
           static_cast<int>(std::upper_bound(cdf_.begin(), cdf_.end() - 1, u) - cdf_.begin());
  }

 private:
  int first_ = 0;
  std::vector<double> cdf_;
};

}  // namespace

wire::DepthImage applyDepthNoise(const wire::DepthImage& clean, const wire::Intrinsics& k,
                                 const DepthNoiseParams& p, std::mt19937_64& rng) {
  const int w = clean.width_px, h = clean.height_px;
  wire::DepthImage out(w, h, 0.0f);
  // The per-pixel draws come from OpenCV's generator (multiply-with-carry, and a ziggurat for the
  // normal: no logarithm per pixel), seeded from the caller's: a third of a capture's time went
  // to mt19937_64 and std::normal_distribution before.
  cv::RNG draws(rng());
  constexpr double kUnit = 1.0 / 4294967296.0;  // a 32-bit draw to [0, 1)
  const RoundedNormal lateral(p.lateral_sigma_px);
  const double fb = k.fx_px * p.baseline_m;  // disparity (px) = fb / z
  const double cos_limit = std::cos(p.grazing_limit_deg * M_PI / 180.0);
  const double cos2_limit = cos_limit * cos_limit;
  const double inv_fx = 1.0 / k.fx_px, inv_fy = 1.0 / k.fy_px;

  auto depthAt = [&](int u, int v) -> double {
    return clean.contains(u, v) ? clean.at(u, v) : 0.0;
  };
  // The nearest and farthest depth with data among each pixel and its 8 neighbours (the edge
  // test below), by a 3 x 3 erosion and dilation; no data (0) counts for neither.
  const cv::Mat depth(h, w, CV_32F, const_cast<float*>(clean.data.data()));
  cv::Mat near_input = depth.clone();
  near_input.setTo(std::numeric_limits<float>::max(), depth <= 0);
  cv::Mat nearest, farthest;
  const cv::Mat box = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::erode(near_input, nearest, box, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            std::numeric_limits<float>::max());
  cv::dilate(depth, farthest, box, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, 0.0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      // 1. Lateral jitter: the pattern match lands on a neighbouring pixel.
      const int su = u + lateral.draw(kUnit * static_cast<unsigned>(draws));
      const int sv = v + lateral.draw(kUnit * static_cast<unsigned>(draws));
      const double z = depthAt(su, sv);
      if (!(z >= p.min_range_m && z <= p.max_range_m)) continue;

      // 2. Edges: a depth jump next to the pixel loses the pattern half the time.
      const double zmin = nearest.at<float>(sv, su), zmax = farthest.at<float>(sv, su);
      if (zmax - zmin > p.edge_jump_m &&
          kUnit * static_cast<unsigned>(draws) < p.edge_dropout_probability)
        continue;

      // 3. Grazing angles: the normal from the depth gradient against the viewing ray (squared
      // cosines: no square roots).
      const double zr = depthAt(su + 1, sv), zd = depthAt(su, sv + 1);
      if (zr > 0 && zd > 0 && std::abs(zr - z) < p.edge_jump_m &&
          std::abs(zd - z) < p.edge_jump_m) {
        const double x0 = (su + 0.5 - k.cx_px) * z * inv_fx, y0 = (sv + 0.5 - k.cy_px) * z * inv_fy;
        const double x1 = (su + 1.5 - k.cx_px) * zr * inv_fx,
                     y1 = (sv + 0.5 - k.cy_px) * zr * inv_fy;
        const double x2 = (su + 0.5 - k.cx_px) * zd * inv_fx,
                     y2 = (sv + 1.5 - k.cy_px) * zd * inv_fy;
        const double ax = x1 - x0, ay = y1 - y0, az = zr - z;
        const double bx = x2 - x0, by = y2 - y0, bz = zd - z;
        const double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
        const double nn2 = nx * nx + ny * ny + nz * nz, rn2 = x0 * x0 + y0 * y0 + z * z;
        const double dot = nx * x0 + ny * y0 + nz * z;
        if (nn2 > 0 && dot * dot < cos2_limit * nn2 * rn2) continue;
      }

      // 4. Axial noise, then quantisation in disparity.
      const double q = z * z / fb * p.disparity_step_px;
      const double sigma = axialSigma(p, z);
      const double sigma_g = std::sqrt(std::max(0.0, sigma * sigma - q * q / 12.0));
      const double zn = z + sigma_g * draws.gaussian(1.0);
      const double disparity = fb / zn;
      const double quantised = std::round(disparity / p.disparity_step_px) * p.disparity_step_px;
      const double zq = fb / quantised;
      if (zq >= p.min_range_m && zq <= p.max_range_m) out.at(u, v) = static_cast<float>(zq);
    }
  }
  return out;
}

}  // namespace scooter::twin
