#pragma once
// Private to src/grasping: the detector's float infinity (an empty minimum, an unbounded search).

#include <limits>

namespace scooter::grasping {
inline constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace scooter::grasping
