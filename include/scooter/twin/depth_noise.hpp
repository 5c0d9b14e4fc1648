#pragma once
// The structured-light depth model of the Structure sensor (DESIGN.md §2): range limits, lateral
// jitter, axial noise growing with the square of the distance, disparity quantisation, and
// dropouts at depth edges and grazing angles.

#include <random>

#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/image.hpp"

namespace scooter::twin {

struct DepthNoiseParams {
  double min_range_m = 0.4;
  double max_range_m = 3.5;
  /// Axial sigma(z) = sigma0_m + sigma2_per_m2 * (z - z0_m)^2 (Nguyen et al. 2012). This is the
  /// total spread, quantisation included: the Gaussian part is reduced so that with the
  /// quantisation step q the spread stays sqrt(sigma_g^2 + q^2 / 12) = sigma(z).
  double sigma0_m = 0.0012;
  double sigma2_per_m2 = 0.0019;
  double z0_m = 0.4;
  double lateral_sigma_px = 0.8;
  double baseline_m = 0.065;         // IR projector to IR camera
  double disparity_step_px = 0.125;  // 1/8 sub-pixel disparity
  double edge_jump_m = 0.04;         // a neighbour this much nearer/farther marks an edge
  double edge_dropout_probability = 0.5;
  double grazing_limit_deg = 80;  // no data beyond this angle between ray and surface normal
};

/// Expected axial standard deviation at depth z (metres).
double axialSigma(const DepthNoiseParams& p, double z_m);

/// Applies the model to a clean depth image. Deterministic for a given generator state.
wire::DepthImage applyDepthNoise(const wire::DepthImage& clean, const wire::Intrinsics& k,
                                 const DepthNoiseParams& p, std::mt19937_64& rng);

/// Only the range limits (the "noise off" mode: exact depth inside the sensor's range).
wire::DepthImage applyRangeLimits(const wire::DepthImage& clean, const DepthNoiseParams& p);

}  // namespace scooter::twin
