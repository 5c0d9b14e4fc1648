#pragma once
// The paper's protocols run in the twin (DESIGN §4). Isolation (8.1): per trial six random objects
// of the 30 stand upright on the 46 cm table, at least 2 cm apart; the expert user takes them
// nearest the arm first (nothing stands between the arm and it), aims, confirms; automatic
// selection, pick-and-drop. An object that was not retrieved is re-triggered once. The judge
// (ground truth, twin side) decides detection success (the selected grasp closes on the target)
// and grasp success (the target ends in the basket).
//
// Output: <out>/attempts.jsonl, one JSON line per attempt as it finishes. Fields whose names end
// in `compute_s` are wall-clock; every other field is the same for the same seed and build.
// A trial's last line carries "trial_done": true. --resume keeps the finished trials' lines and
// runs the rest from their start (a trial continues from the physical state its earlier attempts
// left, so a partly written trial is run again from its start, its partial lines replaced: the
// file ends the same as an uninterrupted run's).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

namespace scooter::experiment {

struct ProtocolOptions {
  std::string protocol = "isolation";
  int trials = 15;
  std::uint64_t seed = 1;
  std::filesystem::path out = "results/isolation";
  bool resume = false;
  int objects_per_trial = 6;
  int attempts_per_object = 2;  // the first try and one re-trigger
  std::string grasp_detector = "ours";  // or "external": grasp_command runs instead
  std::string grasp_command;            // template with {full}, {segment}, {out} (see README)
};

struct ProtocolSummary {
  int attempts = 0, detected = 0, grasped = 0, trials_run = 0, trials_kept = 0;
};

/// Runs the protocol, writing and flushing each attempt's line; `progress` gets one line per
/// attempt. Throws std::invalid_argument for bad options (naming the flag) and
/// std::runtime_error for an unreadable or foreign results file when resuming.
ProtocolSummary runProtocol(const ProtocolOptions& options,
                            const std::function<void(const std::string&)>& progress);

}  // namespace scooter::experiment
