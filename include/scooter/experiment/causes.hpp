#pragma once
// Failure causes from a run's trace (`run --trace`, DIR/trace.jsonl): below the paper's failure
// types, what went wrong, named from what the twin saw ("lost during the carry", "closed on
// nothing", "pushed over during the reach", "retry at an object no longer on its surface", ...).

#include <nlohmann/json_fwd.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::experiment {

struct CauseRow {
  std::string failure;  // the paper's type (workflow::name(Failure))
  std::string cause;
  int count = 0;
  int example_trial = 0, example_attempt = 0;  // the first attempt with it
  /// The first kCauseExamples attempts with it, (trial, attempt), in the run's order.
  std::vector<std::pair<int, int>> examples;
};

/// How many examples a cause keeps.
constexpr int kCauseExamples = 3;

/// A trace's lines by (trial, attempt). Throws std::runtime_error naming the file and line for a
/// line that is not JSON or lacks its trial and attempt.
std::map<std::pair<int, int>, nlohmann::json> readTrace(const std::filesystem::path& trace_file);

/// The causes of the failed attempts, most frequent first within each failure type, from the
/// attempts and their trace lines (matched by trial and attempt; an attempt without one counts
/// as "no trace"). Throws std::runtime_error naming the file and line for a trace line that is
/// not JSON or lacks its trial and attempt.
std::vector<CauseRow> failureCauses(const std::vector<AttemptLine>& attempts,
                                    const std::filesystem::path& trace_file);

/// The causes as a Markdown table.
std::string causeTable(const std::vector<CauseRow>& rows);

}  // namespace scooter::experiment
