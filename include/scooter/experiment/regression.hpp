#pragma once
// The regression gate (DESIGN §5): has a success rate dropped between two runs of a protocol?

#include <filesystem>
#include <string>
#include <vector>

#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {

struct RegressionRow {
  std::string rate;
  Rate base, now;
  double p_value = 1;    // one-sided test for a drop
  bool dropped = false;  // significant at p < 0.05
  bool clustered =
      false;           // the variance over tasks (8.2, 8.3's Detect SR and Grasp SR), not attempts
  bool exact = false;  // Fisher's exact test (an expected count under 5), not the z-test
};

/// Compares each success rate of NEW against BASE (Detect SR and Grasp SR; for 8.4 per mode; for
/// 8.2 and 8.3 Task SR too, and Detect SR's and Grasp SR's variance over tasks, not attempts:
/// a task's attempts are chained). Throws std::runtime_error when the two are runs of different
/// protocols.
std::vector<RegressionRow> regress(const std::filesystem::path& base,
                                   const std::filesystem::path& now);
std::string formatRegression(const std::vector<RegressionRow>& rows);
/// The comparison as a self-contained HTML page (`regress --html FILE`): formatRegression's table,
/// and each rate's base and new values as paired bars with their 95% Wilson intervals and the
/// p-value of a drop under them. `base` and `now` name the two runs in its heading.
std::string regressionHtml(const std::vector<RegressionRow>& rows,
                           const std::filesystem::path& base, const std::filesystem::path& now);

}  // namespace scooter::experiment
