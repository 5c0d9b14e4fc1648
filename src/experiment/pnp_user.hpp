#pragma once
// What the 8.3 user decides, as a person would (private to src/experiment): which neighbour is in
// the way, what to change after a failed pick, where to park instead. pnp.cpp carries it out.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "scooter/workflow/stage.hpp"

namespace scooter::experiment {

/// A neighbour closer than this to the target may be what made a pick fail.
inline constexpr double kBlockingGap_m = 0.03;
/// The 2F-85's finger, 20 mm thick along the closing direction (the URDF's pads).
inline constexpr double kFingerWidth_m = 0.020;

/// What the user changes after a failed pick, as a person would from what the monitor shows:
/// a neighbour that stands where the hand must go is moved aside (once each), else the aim goes
/// to another part of the object or the scooter to another place along the edge, whichever was
/// tried less often, in the order the failure suggests (no spot seen: the aim first; no plan:
/// the parking first). A diverged simulation or a cancel changes nothing.
enum class Change { kNothing, kNeighbour, kAim, kPark };
std::vector<Change> changesFor(workflow::Failure f);
/// Of the aim and the parking among `changes`, the one tried less often (`aims`, `parks` times
/// so far), ties to the earlier in `changes`; kNothing when neither is offered.
Change lessTried(const std::vector<Change>& changes, int aims, int parks);

/// Where a person whose robot failed parks instead: 10 to 25 cm along the edge either way, and
/// 10 cm nearer, as near or 10 cm farther (0.4 to 0.6 m ahead of the arm's base, where the
/// reach table's hand at 45 degrees reaches every surface up to 1.08 m, models/README.md);
/// drawn from `rng`.
Eigen::Vector3d parkingShift(std::mt19937_64& rng);

}  // namespace scooter::experiment
