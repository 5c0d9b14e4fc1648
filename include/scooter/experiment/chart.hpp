#pragma once
// A PNG chart of rates with their 95% intervals, the twin's beside the paper's (DESIGN §5:
// "figures where a picture reads better").

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {

struct ChartBar {
  std::string label;
  Rate twin;                    // a bar with its Wilson interval
  std::optional<double> paper;  // a marker at the paper's value
  /// Another interval than the bar's Wilson one (a pooled rate's cluster-robust interval).
  std::optional<std::pair<double, double>> interval = std::nullopt;
};

/// Writes a bar chart (0..100%) of `bars`. Throws std::runtime_error naming the file on failure.
void writeRateChart(const std::filesystem::path& png, const std::string& title,
                    const std::vector<ChartBar>& bars);

}  // namespace scooter::experiment
