#include "scooter/experiment/wall_time.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>

namespace scooter::experiment {
namespace {

/// Seconds of a stage on a line (0 where it did not run).
double stageSeconds(const AttemptLine& line, const char* stage) {
  const auto it = line.stages.find(stage);
  return it == line.stages.end() ? 0.0 : it->second.compute_s;
}

/// A part's seconds on one line.
struct WallTimePart {
  const char* name;
  std::function<double(const AttemptLine&)> seconds;
};

/// The parts, in the table's order. The sensors' rendering runs inside the acquire stage, so
/// acquire counts only what is left of it; "other" is what the rest leave of the span.
const std::vector<WallTimePart>& wallTimeParts() {
  auto stage = [](const char* s) {
    return [s](const AttemptLine& a) { return stageSeconds(a, s); };
  };
  auto timing = [](double TimingPart::*field) {
    return [field](const AttemptLine& a) { return (*a.timing).*field; };
  };
  static const std::vector<WallTimePart> kParts = {
      {"capture (sensor rendering)", timing(&TimingPart::capture_compute_s)},
      {"acquire, besides rendering",
       [](const AttemptLine& a) {
         return stageSeconds(a, "acquire") - a.timing->capture_compute_s;
       }},
      {"detect_laser (with fusion)", stage("detect_laser")},
      {"segment", stage("segment")},
      {"detect_grasps", stage("detect_grasps")},
      {"filter_grasps", stage("filter_grasps")},
      {"select_grasp", stage("select_grasp")},
      {"plan", stage("plan")},
      {"execute (arm physics)", stage("execute")},
      {"drive (parking, physics)", timing(&TimingPart::drive_compute_s)},
      {"scene compilation", timing(&TimingPart::scene_compute_s)},
      {"settle (experimenter)", timing(&TimingPart::settle_compute_s)},
      {"judge", timing(&TimingPart::judge_compute_s)},
      {"user", timing(&TimingPart::user_compute_s)},
      {"home (arm sent home)", timing(&TimingPart::home_compute_s)},
      {"I/O (lines, trace, images)", timing(&TimingPart::io_compute_s)},
  };
  return kParts;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::optional<WallTimeSplit> wallTimeSplit(const std::vector<AttemptLine>& lines) {
  std::map<int, std::vector<const AttemptLine*>> by_trial;
  for (const auto& line : lines) by_trial[line.trial].push_back(&line);
  const auto& parts = wallTimeParts();
  // Per trial: each part's seconds, then "other", then the span.
  std::vector<std::vector<double>> per_trial;
  for (const auto& [trial, its] : by_trial) {
    if (!std::all_of(its.begin(), its.end(), [](const AttemptLine* a) { return a->timing; }))
      continue;
    std::vector<double> seconds(parts.size() + 2, 0.0);
    for (const AttemptLine* a : its) {
      for (std::size_t k = 0; k < parts.size(); ++k) seconds[k] += parts[k].seconds(*a);
      seconds.back() += a->timing->span_compute_s;
    }
    double named = 0;
    for (std::size_t k = 0; k < parts.size(); ++k) named += seconds[k];
    seconds[parts.size()] = seconds.back() - named;
    per_trial.push_back(std::move(seconds));
  }
  if (per_trial.empty()) return std::nullopt;
  WallTimeSplit split;
  split.protocol = lines.front().protocol;
  split.trials = static_cast<int>(per_trial.size());
  auto column = [&](std::size_t k) {
    std::vector<double> v;
    for (const auto& s : per_trial) v.push_back(s[k]);
    return v;
  };
  const std::size_t span = parts.size() + 1;
  for (const double s : column(span)) split.total_s += s;
  split.median_trial_s = median(column(span));
  for (std::size_t k = 0; k < span; ++k) {
    double sum = 0;
    for (const double s : column(k)) sum += s;
    split.rows.push_back({k < parts.size() ? parts[k].name : "other (no clock names it)",
                          median(column(k)), split.total_s > 0 ? sum / split.total_s : 0.0});
  }
  return split;
}

std::string wallTimeTable(const WallTimeSplit& split) {
  std::string md = "| part | s per trial (median) | share of the wall time |\n|---|---|---|\n";
  char b[160];
  for (const auto& row : split.rows) {
    std::snprintf(b, sizeof b, "| %s | %.2f | %.1f%% |\n", row.part.c_str(), row.median_s,
                  100 * row.share);
    md += b;
  }
  std::snprintf(b, sizeof b, "| trial (%d %s, %.0f s in all) | %.2f | 100%% |\n", split.trials,
                split.trials == 1 ? "trial" : "trials", split.total_s, split.median_trial_s);
  return md + b;
}

}  // namespace scooter::experiment
