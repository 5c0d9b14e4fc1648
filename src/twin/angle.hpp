#pragma once
// Private to src/twin: an angle wrapped to [-pi, pi] (driving and route planning).

#include <cmath>

namespace scooter::twin {
inline double wrapAngle(double a_rad) { return std::remainder(a_rad, 2 * M_PI); }
}  // namespace scooter::twin
