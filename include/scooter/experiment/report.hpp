#pragma once
// The paper's tables from a results directory (DESIGN §5), and the regression gate.

#include <filesystem>
#include <string>
#include <vector>

namespace scooter::experiment {

/// A rate with its 95% Wilson score interval.
struct Rate {
  int successes = 0, trials = 0;
  double value() const { return trials ? static_cast<double>(successes) / trials : 0; }
  double low() const;
  double high() const;
};

/// The paper's tables from DIR/attempts.jsonl, by the protocol its lines name: isolation (8.1)
/// gives Tables 1 and 2 (table1.csv, table2.csv), selection (8.4) Table 7 (table7.csv); each
/// also writes tables.md and rates.png (the rates with their intervals beside the paper's) into
/// DIR and returns the Markdown. Throws std::runtime_error naming the file and line for
/// unreadable results.
std::string writeReport(const std::filesystem::path& dir);

struct RegressionRow {
  std::string rate;
  Rate base, now;
  double p_value = 1;  // one-sided two-proportion z-test for a drop
  bool dropped = false;  // significant at p < 0.05
  bool clustered = false;  // the variance over tasks (8.2, 8.3's Detect SR and Grasp SR), not attempts
};

/// Compares each success rate of NEW against BASE (Detect SR and Grasp SR; for 8.4 per mode; for
/// 8.2 and 8.3 Task SR too, and Detect SR's and Grasp SR's variance over tasks, not attempts).
/// Throws std::runtime_error when the two are runs of different protocols.
std::vector<RegressionRow> regress(const std::filesystem::path& base, const std::filesystem::path& now);
std::string formatRegression(const std::vector<RegressionRow>& rows);

}  // namespace scooter::experiment
