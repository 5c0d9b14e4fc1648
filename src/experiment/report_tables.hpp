#pragma once
// What the protocols' report tables share (private to the results library): the timing table
// (the paper's rule: means over the attempts whose stage succeeded) and the rate tables with
// their CSV and chart bars. report.cpp writes 8.1's, 8.2's and 8.4's tables and dispatches;
// report_pnp.cpp writes 8.3's.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"
#include "scooter/experiment/chart.hpp"
#include "scooter/experiment/paper_results.hpp"
#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {

/// The drive before an attempt (8.2, 8.3; 0 elsewhere).
double drivingSeconds(const AttemptLine& a);

/// The paper's timing table: mean seconds per stage over the attempts where that stage succeeded
/// (the paper's rule), compute (wall clock of the stack) and twin (simulated physical time), and
/// the mean successful attempt. `paper`: acquire, laser, grasp detection, filter, planning,
/// execution, attempt.
struct Timing {
  std::string md, csv;
};
Timing timingTable(const std::vector<AttemptLine>& attempts, const paper::StageSeconds& paper);

/// One row of a rate table: Markdown label, CSV key, the twin's rate, the paper's (as printed,
/// and its value; none: n.a.), and its chart label (empty: not charted).
struct RateRow {
  const char* label;
  const char* key;
  Rate twin;
  std::optional<paper::Count> paper;
  const char* chart;
};

/// A rate table's Markdown rows, its CSV (rate,count,trials,value,ci_low,ci_high,paper) and its
/// chart bars.
struct RateTable {
  std::string md, csv;
  std::vector<ChartBar> bars;
};
RateTable rateTable(const std::vector<RateRow>& rows);

/// 8.3's Tables 5 and 6 (table5.csv, table6.csv, rates.png in `out`); returns the Markdown.
std::string pnpReport(const std::vector<AttemptLine>& attempts, const std::filesystem::path& out);

}  // namespace scooter::experiment
