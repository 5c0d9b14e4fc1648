#include "scooter/twin/seated_user.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace scooter::twin {
namespace {

// The seated user (models/README.md, "The seated user"), in the scooter's frame: a men's
// 50th-percentile body (Pheasant, Bodyspace, British adults 19-65) on the seat's top (0.64 m).
// Sitting shoulder height (seat to acromion) 0.595 m, biacromial breadth 0.40 m, sitting eye
// height 0.79 m; the eyes 6 cm ahead of the head's centre over the seat, the shoulders 8 cm
// behind them. Shoulder-grip length (acromion to a gripped object's centre, the elbow straight)
// 0.665 m. Not from a source but chosen: pointing with the elbow a little bent, 0.60 m; leaning
// forward 30 degrees at the hips (the shoulders and the eyes, 0.60 m above the hips, 0.30 m
// forward and 0.08 m down), taken to lie within the reach beyond arm's length that the functional
// reach test measures in healthy adults (Duncan et al. 1990, J Gerontol 45:M192-7; its figures
// not checked here); bending 15 degrees to a side as well, 0.155 m to that side and 0.10 m down.
constexpr double kSeatTop_m = 0.64;
const Eigen::Vector3d kEye_V(0.0, -0.26, kSeatTop_m + 0.79);
const Eigen::Vector3d kLeftShoulder_V(-0.20, -0.34, kSeatTop_m + 0.595);
constexpr double kPointingReach_m = 0.60;

// A person who cannot see the point from where they sit leans (forward, then forward and to
// either side) and holds the hand where the line is clear: first on the line from the (leaning)
// eyes, then anywhere on the pointing arm's sphere about the shoulder, on a grid of directions
// (from straight ahead to out to the left, and across the body to the right; level, below,
// above).
constexpr std::array<std::array<double, 3>, 4> kLeans{
    {{0.0, 0.0, 0.0}, {0.0, 0.30, -0.08}, {-0.155, 0.30, -0.10}, {0.155, 0.30, -0.10}}};
constexpr std::array<double, 5> kAzimuthsLeft_deg{0, 30, 60, 90, -30};
constexpr std::array<double, 3> kElevations_deg{0, -30, 30};
constexpr int kPerLean = 1 + static_cast<int>(kAzimuthsLeft_deg.size() * kElevations_deg.size());
static_assert(kPerLean * static_cast<int>(kLeans.size()) == SeatedUser::kHandPostures);

}  // namespace

Eigen::Vector3d SeatedUser::eye_W() const { return X_WV_ * kEye_V; }

Eigen::Vector3d SeatedUser::shoulder_W() const { return X_WV_ * kLeftShoulder_V; }

Eigen::Vector3d SeatedUser::handFor_W(const Eigen::Vector3d& target_W, int posture) const {
  posture = ((posture % kHandPostures) + kHandPostures) % kHandPostures;
  const auto& lean = kLeans.at(static_cast<std::size_t>(posture / kPerLean));
  const Eigen::Vector3d lean_V(lean[0], lean[1], lean[2]);
  const Eigen::Vector3d e = X_WV_ * (kEye_V + lean_V), s = X_WV_ * (kLeftShoulder_V + lean_V);
  const int k = posture % kPerLean;
  if (k > 0) {  // on the arm's sphere
    const std::size_t i = static_cast<std::size_t>(k - 1), n = kAzimuthsLeft_deg.size();
    const double az = kAzimuthsLeft_deg.at(i % n) * M_PI / 180;
    const double el = kElevations_deg.at(i / n) * M_PI / 180;
    const Eigen::Vector3d d_V(-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                              std::sin(el));
    return s + kPointingReach_m * (X_WV_.linear() * d_V);
  }
  // On the eye's line, the pointing reach from the shoulder: |e + t u - s| = r, the far root (the
  // eyes are 0.26 m from the shoulder, inside the reach: there is always one).
  const Eigen::Vector3d u = (target_W - e).normalized();
  const double b = u.dot(e - s), c = (e - s).squaredNorm() - kPointingReach_m * kPointingReach_m;
  return e + (-b + std::sqrt(std::max(0.0, b * b - c))) * u;
}

Eigen::Vector3d SeatedUser::handAtRest_W() const {
  return handFor_W(X_WV_ * Eigen::Vector3d(0.0, 1.5, 0.0));
}

}  // namespace scooter::twin
