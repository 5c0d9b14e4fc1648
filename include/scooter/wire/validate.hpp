#pragma once
// Parameter rules shared by the stack's steps: a broken rule throws std::invalid_argument naming
// the field, its value and the rule ("perception.segment.ball_radius_m = -0.1; must be > 0").

#include <cmath>
#include <stdexcept>
#include <string>

namespace scooter::wire {

inline void requirePositive(double value, const std::string& field) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(field + " = " + std::to_string(value) + "; must be > 0");
}

inline void requireInRange(double value, double lo, double hi, const std::string& field) {
  if (!(value >= lo && value <= hi))
    throw std::invalid_argument(field + " = " + std::to_string(value) + "; must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

}  // namespace scooter::wire
