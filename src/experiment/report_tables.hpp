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

/// A protocol's tables: their Markdown (tables.md's, the failure causes aside) and its rates
/// chart, drawn as rates.png and as report.html's inline SVG.
struct ProtocolTables {
  std::string md;
  std::string chart_title;
  std::vector<ChartBar> bars;
};

/// 8.3's Tables 5 and 6 (table5.csv, table6.csv in `out`).
ProtocolTables pnpReport(const std::vector<AttemptLine>& attempts,
                         const std::filesystem::path& out);

/// DIR/report.html (report_html.cpp): the tables, the chart, success by object, pose and surface,
/// the failure causes with their examples from the trace (their steps and the pictures a
/// --dump-images run left), and run.json. `out` holds the run's files.
void writeReportHtml(const std::filesystem::path& out, const std::vector<AttemptLine>& attempts,
                     const ProtocolTables& tables);

}  // namespace scooter::experiment
