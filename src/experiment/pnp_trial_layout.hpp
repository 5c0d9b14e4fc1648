#pragma once
// 8.3's trial layout (private to src/experiment): the trial's objects drawn and put on the tags,
// each one's target surface, and the order of the tasks.

#include <random>
#include <string>
#include <vector>

#include "scooter/experiment/pnp_layout.hpp"
#include "trial.hpp"

namespace scooter::experiment {

/// The trial's objects on their tags, where each goes, and the order of the tasks.
struct PnpLayout {
  std::vector<std::string> names;      // the objects, in the tags' order
  std::vector<OnTag> items;            // each on its tag
  std::vector<std::string> target_of;  // each one's target surface
  std::vector<std::size_t> order;      // the tasks (indices into items), the first --tasks
};

/// 1. Draws the objects, poses each on its tag, draws its target surface, spreads the rows and
/// places them; the world loaded with them.
PnpLayout layOut(int t, const RunContext& run, Worker& worker, std::mt19937_64& rng);

}  // namespace scooter::experiment
