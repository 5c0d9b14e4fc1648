#pragma once
// Step 2 of perception (paper §5.2, DESIGN §3 "Laser pointer"): find the dual laser pointer's
// spots in the sensors' IR images, place them in 3D with each sensor's own depth, and keep the
// positions that agree across sensors.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "scooter/wire/types.hpp"

namespace scooter::perception {

struct LaserDetectorParams {
  double blur_sigma_px = 1.0;        // smoothing matched to a spot (a spot is 2-5 px across)
  double background_sigma_px = 8.0;  // the local background the spot must stand out from
  /// A spot must stand above its local background b (after smoothing) by at least
  /// max(min_contrast, min_contrast_fraction * (255 - b)): a fraction of the headroom left
  /// before saturation, so the test adapts to the raised background of daylight. At night
  /// (b ~ 40) spots measured 0.6-0.8 of the headroom, edges and dot clusters under 0.58.
  double min_contrast = 40;
  double min_contrast_fraction = 0.6;
  /// Where the local background leaves less headroom than this to saturation (a pale floor
  /// close to a sensor, lit by its own dot pattern), a few saturated dots merge into a bright
  /// area: there a candidate needs washed_out_min_area_px (a close spot is large).
  double min_headroom = 80;
  int washed_out_min_area_px = 15;
  int min_peak = 250;                   // a 5 mW spot saturates the IR camera: the area must
                                        //   hold a pixel this bright (edges and dots do not)
  int min_area_px = 6;                  // smaller: a dot of the IR pattern, not a laser spot
  int max_area_px = 200;                // larger: a sunlit patch
  int depth_window_px = 3;              // median depth over (2w+1)^2 pixels around a spot
  double agree_m = 0.02;                // spots closer than this in 3D are the same spot
  int min_sensors = 2;                  // a position must be seen by this many sensors, except
  bool accept_single_if_unique = true;  // a spot only one sensor sees, when it is the only
                                        //   candidate in every image (nothing to confuse it),
                                        //   or the two beams' spots both in that sensor's image
                                        //   the only pair at the beams' spacing in any image
  double pair_min_m = 0.01;             // the two beams' spots: 3 cm apart on a surface facing
  double pair_max_m = 0.10;
  double robot_padding_m = 0.03;  // a bright area this close to the robot's shapes is the robot //
                                  // the user, farther apart on slanted surfaces
};

/// A bright area in one IR image.
struct SpotCandidate {
  int sensor = 0;
  Eigen::Vector2d px = Eigen::Vector2d::Zero();  // intensity-weighted centre (pixel centres +0.5)
  double contrast = 0;
  int peak = 0;  // brightest raw grey level in the area
  int area_px = 0;
  bool has_depth = false;
  Eigen::Vector3d p_V = Eigen::Vector3d::Zero();
  bool on_robot = false;  // its sensor ray or its position meets the robot: dropped
  bool kept = false;      // part of a spot the detection returned
};

struct LaserDetection {
  enum class State { kNotDetected, kAiming, kConfirming };
  State state = State::kNotDetected;
  /// The detected spots, vehicle frame, most supported first; each is the mean of the agreeing
  /// sensors' positions. Confirming: the pair at the beams' spacing; aiming: every supported spot
  /// (one, unless a second beam or a glint lies apart from it).
  std::vector<Eigen::Vector3d> spots_V;
  std::vector<int> support;               // sensors agreeing on each spot
  std::vector<SpotCandidate> candidates;  // every bright area found, for drawing
  std::string reason;                     // why nothing was detected

  bool detected() const { return state != State::kNotDetected; }
  /// The point the user means: the spot nearest previous_V (the aiming spot seen before the
  /// second beam came on), or without it the first (most supported) spot.
  Eigen::Vector3d pointOfInterest(const Eigen::Vector3d* previous_V = nullptr) const;
};

class LaserDetector {
 public:
  explicit LaserDetector(LaserDetectorParams params = {});
  /// Never throws on bad data: missing depth, NaNs, empty or malformed frames give fewer
  /// candidates and, in the end, kNotDetected with a reason.
  /// Whether a point in the vehicle frame lies within padding_m of the robot itself.
  using OnRobot = std::function<bool(const Eigen::Vector3d& p_V, double padding_m)>;
  /// on_robot, if given, tells the robot's own shapes (its arm, the scooter): a bright area
  /// whose sensor ray meets the robot before the area's depth, or that lies within
  /// robot_padding_m of it, is the robot's own pale surface close to the sensor, never the target;
  /// such candidates are dropped before the sensors are compared.
  LaserDetection compute(const std::vector<wire::SensorFrame>& frames,
                         const OnRobot& on_robot = {}) const;
  /// The bright areas of one frame (step 1, exposed for tests and images).
  std::vector<SpotCandidate> candidates(const wire::SensorFrame& frame, int sensor) const;
  const LaserDetectorParams& params() const { return params_; }

 private:
  LaserDetectorParams params_;
};

const char* name(LaserDetection::State state);

}  // namespace scooter::perception
