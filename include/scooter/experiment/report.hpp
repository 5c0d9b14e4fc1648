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

/// Tables 1 and 2 of the paper (isolation) from DIR/attempts.jsonl: writes table1.md/.csv and
/// table2.md/.csv into DIR and returns the Markdown. Throws std::runtime_error naming the file
/// and line for unreadable results.
std::string writeReport(const std::filesystem::path& dir);

struct RegressionRow {
  std::string rate;
  Rate base, now;
  double p_value = 1;  // one-sided two-proportion z-test for a drop
  bool dropped = false;  // significant at p < 0.05
};

/// Compares each success rate of NEW against BASE.
std::vector<RegressionRow> regress(const std::filesystem::path& base, const std::filesystem::path& now);
std::string formatRegression(const std::vector<RegressionRow>& rows);

}  // namespace scooter::experiment
