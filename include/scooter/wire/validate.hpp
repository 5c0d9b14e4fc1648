#pragma once
// Parameter rules shared by the stack's steps: a broken rule throws std::invalid_argument naming
// the field, its value and the rule ("perception.segment.ball_radius_m = -0.1; must be > 0").

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace scooter::wire {

/// A number as a user wrote it: 1e-09, 0.001, 10 (std::to_string would print 0.000000).
inline std::string formatValue(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

inline void requirePositive(double value, const std::string& field) {
  if (!(value > 0) || !std::isfinite(value))
    throw std::invalid_argument(field + " = " + formatValue(value) + "; must be > 0");
}

inline void requireInRange(double value, double lo, double hi, const std::string& field) {
  if (!(value >= lo && value <= hi))
    throw std::invalid_argument(field + " = " + formatValue(value) + "; must be in [" +
                                formatValue(lo) + ", " + formatValue(hi) + "]");
}

}  // namespace scooter::wire
