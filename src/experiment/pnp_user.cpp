#include "pnp_user.hpp"

namespace scooter::experiment {

std::vector<Change> changesFor(workflow::Failure f) {
  using workflow::Failure;
  switch (f) {
    case Failure::kDetectLaser:
      return {Change::kAim, Change::kPark};
    case Failure::kDetectGrasp:
    case Failure::kWrongObject:
    case Failure::kExecute:
      return {Change::kNeighbour, Change::kAim, Change::kPark};
    case Failure::kIkOrPlanning:
      return {Change::kNeighbour, Change::kPark, Change::kAim};
    default:
      return {};
  }
}

Change lessTried(const std::vector<Change>& changes, int aims, int parks) {
  const auto uses = [&](Change c) { return c == Change::kAim ? aims : parks; };
  Change change = Change::kNothing;
  for (Change c : changes)
    if (c != Change::kNeighbour && (change == Change::kNothing || uses(c) < uses(change)))
      change = c;
  return change;
}

Eigen::Vector3d parkingShift(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> along(0.10, 0.25);
  std::bernoulli_distribution left(0.5);
  std::uniform_int_distribution<int> depth(-1, 1);
  const double x = (left(rng) ? -1 : 1) * along(rng);
  return Eigen::Vector3d(x, 0.10 * depth(rng), 0.0);
}

}  // namespace scooter::experiment
