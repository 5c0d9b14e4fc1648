// A stack source that reaches for the simulator. tests/CMakeLists.txt compiles it as part of each
// stack module (wire, perception, grasping, motion, interface, workflow), where it must fail for
// want of the header, and as part of `experiment`, where it must compile (so the failures are
// the wall's, not a broken probe's).
#include "scooter/twin/world.hpp"

namespace scooter::wall_probe {
double simulatedTime(const twin::World& world) { return world.time_s(); }
}  // namespace scooter::wall_probe
