#pragma once
// The ladder (scripts/ladder): runs of one protocol with one seed, the stack alone first and then
// with the stage oracles of `run --oracle` added one at a time. Each rung's rates beside the
// one's before it say how many points of success the stage the rung hands to the twin's ground
// truth costs the stack.

#include <filesystem>
#include <string>
#include <vector>

namespace scooter::experiment {

/// The ladder's Markdown table, rung by rung in the order given: the oracles, the attempts,
/// Detect SR and Grasp SR with 95% intervals (8.2 and 8.3: over their picks, and Task SR), the
/// end-to-end rate (8.1, 8.4: attempts that ended in the basket; 8.2, 8.3: Task SR) and its gain
/// over the rung before in points; where the rungs have traces (run --trace), a second table of
/// the failures by cause at each rung. Throws std::runtime_error naming the directory when the runs
/// are of different protocols or seeds, or when a rung's oracles do not include the one's before.
std::string ladderTable(const std::vector<std::filesystem::path>& runs);

}  // namespace scooter::experiment
