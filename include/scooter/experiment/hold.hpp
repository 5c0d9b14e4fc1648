#pragma once
// The hold test: does a closed 2F-85 keep what it took? Each catalogue object,
// upright and lying, alone at the middle of 8.1's 46 cm table (a seeded yaw), is picked by the
// stack (the user points, automatic selection, the grasp the stack chooses) and carried through
// the drop motion over the basket at the planner's speeds. The measure is the object's
// displacement in the hand from the moment the fingers closed to the release's command (the
// twin's ground truth, as the trace records it): a hold passes at most 5 mm and 5 degrees.
//
// Output: OUT/hold.jsonl (a line per object and pose, written as each finishes, then put in
// catalogue order), OUT/trace.jsonl (each case's attempt traced, as run --trace writes it) and
// OUT/hold.md (the table).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace scooter::experiment {

struct HoldOptions {
  std::vector<std::string> objects;  // catalogue names; empty: all 30
  bool upright = true, lying = true;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::filesystem::path params;  // the stack's parameters (empty: params/stack.yaml)
  std::filesystem::path out;     // required
};

/// The pass limits of a hold.
constexpr double kHoldSlipLimit_m = 0.005, kHoldSlipLimit_deg = 5.0;

struct HoldResult {
  std::string object;
  bool lying = false;
  /// "held": in the hand at the release (slip measured); "lost": it left the closed hand during
  /// `lost_during`; "stopped": closed on it, but the execution stopped before the release
  /// (`failure`, `detail`); "not picked": the hand never closed on it (the stack stopped before,
  /// or closed on nothing).
  std::string outcome;
  std::string failure, detail, lost_during;
  double slip_m = 0, slip_deg = 0;  // when held
  int gave_way = 0;                 // when held: how often the pads' static friction gave way
  double score = 0;                 // the selected grasp's score (0: none selected)
  bool in_basket = false;           // the judge's grasp success
  std::string trace;                // the attempt's trace (trace.hpp) with object and pose
  bool passed() const {
    return outcome == "held" && slip_m <= kHoldSlipLimit_m && slip_deg <= kHoldSlipLimit_deg;
  }
};

/// Runs the test; `progress` gets a line per case. Throws std::invalid_argument for an unknown
/// object or bad options (naming them), durable::WriteError for an output that cannot be
/// written.
std::vector<HoldResult> runHoldTest(const HoldOptions& options,
                                    const std::function<void(const std::string&)>& progress);

/// The table of a test's results (Markdown): object x pose -> outcome, slip mm and degrees.
std::string holdTable(const std::vector<HoldResult>& results, const HoldOptions& options);

}  // namespace scooter::experiment
