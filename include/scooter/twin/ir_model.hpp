#pragma once
// The Structure sensor's IR image: the scene's IR reflectance lit by the sensor's own dot
// projector (dots shift with disparity), falling off with distance; the laser pointer's spots;
// and, in sunlight, a raised background and bright false spots.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/image.hpp"

namespace scooter::twin {

struct IrParams {
  double ambient = 10;         // grey levels without any light
  double dot_gain = 300;       // a dot on a white surface at 1 m
  double between_dots = 0.12;  // fraction of the dot light that reaches between dots
  double dot_density = 0.10;   // fraction of pattern cells that hold a dot
  double read_noise = 1.5;     // grey levels, Gaussian
  double baseline_m = 0.065;
  // The laser spot gathers, like a dot, light falling off with the square of the distance (the
  // camera's aperture seen from the spot), times the surface's reflectance at 650 nm (the red
  // channel), spread over the spot's image; its core saturates. In grey levels x pixels^2 on a
  // white surface at 1 m: about 130 projector dots' worth, a 5 mW beam behind the IR camera's
  // band-pass filter.
  double laser_energy = 40000;
  double laser_radius_m = 0.002;          // beam radius at the surface
  double laser_bloom_px = 1.3;            // optical blur and blooming
  double laser_depth_tolerance_m = 0.02;  // visible if the sensor's own depth is this close
  // Sunlight (the paper's day condition).
  double sun_gain = 80;     // added on a white surface
  int sun_false_spots = 8;  // bright glints per image
  double sun_spot_peak = 240;
  double sun_spot_radius_px = 1.8;
  int sun_glare_patches = 2;  // larger saturated patches (sunlit, shiny areas)
};

/// A laser hit point to draw, in the sensor's optical frame.
struct LaserSpot {
  Eigen::Vector3d p_S = Eigen::Vector3d::Zero();
};

/// The IR projector's fixed dot pattern for one sensor (a property of its hardware).
class DotPattern {
 public:
  DotPattern(int width_px, int height_px, double density, std::uint64_t hardware_seed);
  float at(int u, int v) const;

 private:
  int width_px_ = 0, height_px_ = 0;
  std::vector<float> cells_;
};

/// Synthesises the IR image from the rendered colour (its luminance stands in for the IR
/// reflectance) and the clean depth. If drawn_px is given, it receives the pixel centre of each
/// laser spot the sensor could see and that was drawn (ground truth, for the twin's own use).
wire::IrImage synthesiseIr(const wire::RgbImage& rgb, const wire::DepthImage& clean_depth,
                           const wire::Intrinsics& k, const DotPattern& pattern,
                           const std::vector<LaserSpot>& spots, bool sunlight, const IrParams& p,
                           std::mt19937_64& rng, std::vector<Eigen::Vector2d>* drawn_px = nullptr);

}  // namespace scooter::twin
