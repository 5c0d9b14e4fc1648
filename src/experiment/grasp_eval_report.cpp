// The grasp evaluator's reports (grasp_eval.hpp): the table, the chart by score decile and the
// score's calibration, from the cases' tries.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>

#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/chart.hpp"
#include "scooter/experiment/grasp_eval.hpp"
#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {
namespace {

std::string decileLabel(int d) {
  char label[16];
  std::snprintf(label, sizeof label, "%.1f-%.1f", d / 10.0, (d + 1) / 10.0);
  return label;
}

int decile(double score) { return std::clamp(static_cast<int>(score * 10), 0, 9); }

/// The grasps tried and held, by the decile of their score.
std::array<Rate, 10> byDecile(const std::vector<GraspEvalCase>& cases) {
  std::array<Rate, 10> out{};
  for (const auto& c : cases)
    for (const auto& t : c.tries) {
      Rate& r = out[decile(t.score)];
      ++r.trials;
      r.successes += t.success();
    }
  return out;
}

}  // namespace

std::vector<CalibrationStep> calibrate(const std::vector<GraspEvalCase>& cases) {
  std::vector<std::pair<double, bool>> tries;
  for (const auto& c : cases)
    for (const auto& t : c.tries) tries.emplace_back(t.score, t.success());
  std::sort(tries.begin(), tries.end());
  std::vector<CalibrationStep> steps;
  for (std::size_t i = 0; i < tries.size();) {
    CalibrationStep step{tries[i].first, tries[i].first, 0, 0};
    for (; i < tries.size() && tries[i].first == step.lo; ++i)
      ++step.tries, step.held += tries[i].second;
    steps.push_back(step);
    // Pool while the last step's rate is below the one before it (a violator).
    while (steps.size() >= 2 && steps.back().held * steps[steps.size() - 2].tries <
                                    steps[steps.size() - 2].held * steps.back().tries) {
      const CalibrationStep last = steps.back();
      steps.pop_back();
      steps.back().hi = last.hi;
      steps.back().tries += last.tries;
      steps.back().held += last.held;
    }
  }
  // Neighbours the pooling left with the same rate (no violator between them) are one step.
  std::vector<CalibrationStep> merged;
  for (const auto& step : steps) {
    if (!merged.empty() && step.held * merged.back().tries == merged.back().held * step.tries) {
      merged.back().hi = step.hi;
      merged.back().tries += step.tries;
      merged.back().held += step.held;
    } else {
      merged.push_back(step);
    }
  }
  return merged;
}

std::optional<double> minScoreFrom(const std::vector<CalibrationStep>& steps, double least) {
  for (const auto& step : steps)
    if (step.rate() >= least) return step.lo;
  return std::nullopt;
}

namespace {

/// The table of cases (one row each: its grasps, the top-1's outcome and score, how many of the
/// top K held, their median slip) and the paragraph that sums it up.
void writeGraspEvalCases(std::ostream& md, const std::vector<GraspEvalCase>& cases,
                         const GraspEvalOptions& options) {
  md << "# Grasp evaluator\n\n"
     << "`scooter-twin grasp-eval --seed " << options.seed << " --top " << options.top
     << "`: each object alone at the middle of the 46 cm table, seen by the five sensors; the "
        "stack's detector's best "
     << options.top
     << " grasps each tried by a free-floating 2F-85 (approach, close at the planner's force, "
        "lift 20 cm, shake +-45 deg about two axes). Held: touching both fingers after the "
        "shake.\n\n"
     << "| object | pose | grasps | top-1 | top-1 score | held of the top " << options.top
     << " | slip of the held, median mm |\n"
     << "|---|---|---|---|---|---|---|\n";
  int with_grasps = 0, top1_held = 0, any_held = 0, tried = 0, held = 0;
  std::map<std::string, int> outcomes;
  char cell[96];
  for (const auto& c : cases) {
    md << "| " << c.object << " | " << poseName(c.lying) << " | " << c.candidates << " | ";
    if (c.tries.empty()) {
      md << "no grasp (" << c.failure << ") | - | - | - |\n";
      continue;
    }
    ++with_grasps;
    int n_held = 0;
    std::vector<double> slips;
    for (const auto& t : c.tries) {
      ++outcomes[t.outcome];
      ++tried;
      if (t.success()) ++n_held, slips.push_back(1e3 * t.slip_m);
    }
    held += n_held;
    any_held += n_held > 0;
    top1_held += c.tries.front().success();
    std::sort(slips.begin(), slips.end());
    std::snprintf(cell, sizeof cell, "%s | %.2f | %d of %zu | ", c.tries.front().outcome.c_str(),
                  c.tries.front().score, n_held, c.tries.size());
    md << cell;
    if (slips.empty()) {
      md << "- |\n";
    } else {
      std::snprintf(cell, sizeof cell, "%.1f |\n", slips[slips.size() / 2]);
      md << cell;
    }
  }
  const Rate top1{top1_held, static_cast<int>(cases.size())};
  const Rate all{held, tried};
  md << "\nOf " << cases.size() << " cases the stack found grasps in " << with_grasps
     << "; the top-1 grasp held in " << top1_held << " (" << percent(top1)
     << " of all cases), at least one of the top " << options.top << " in " << any_held
     << "; of the " << tried << " grasps tried " << held << " held (" << percent(all) << ").";
  md << " Outcomes:";
  for (const auto& [o, n] : outcomes) md << " " << o << " " << n << ";";
}

/// Success by the decile of the detector's score (what reliability.png draws).
void writeGraspEvalDeciles(std::ostream& md, const std::vector<GraspEvalCase>& cases) {
  md << "\n\n## Success by the detector's score (reliability.png)\n\n"
     << "| score | grasps | held | rate | 95% interval |\n|---|---|---|---|---|\n";
  const std::array<Rate, 10> by_decile = byDecile(cases);
  char cell[96];
  for (int d = 0; d < 10; ++d) {
    const Rate& r = by_decile[d];
    if (!r.trials) {
      md << "| " << decileLabel(d) << " | 0 | - | - | - |\n";
      continue;
    }
    std::snprintf(cell, sizeof cell, "| %s | %d | %d | %.0f%% | %.0f-%.0f%% |\n",
                  decileLabel(d).c_str(), r.trials, r.successes, 100 * r.value(), 100 * r.low(),
                  100 * r.high());
    md << cell;
  }
}

/// The calibration's steps (what calibration.json holds).
void writeGraspEvalCalibration(std::ostream& md, const std::vector<CalibrationStep>& steps) {
  md << "\n## The score calibrated (calibration.json)\n\n"
     << "Success as a non-decreasing function of the score (isotonic regression over the "
        "tries):\n\n| score | tries | held | fitted success |\n|---|---|---|---|\n";
  char cell[96];
  for (const auto& step : steps) {
    std::snprintf(cell, sizeof cell, "| %.3f-%.3f | %d | %d | %.0f%% |\n", step.lo, step.hi,
                  step.tries, step.held, 100 * step.rate());
    md << cell;
  }
}

/// A run that tried every score: the calibration, as the stack's parameter file takes it.
void writeGraspEvalParams(std::ostream& md, const std::vector<CalibrationStep>& steps,
                          const std::optional<double>& min_score) {
  md << "\n\nAs the `grasping:` section of params/stack.yaml takes it (the detector's "
        "min_score, and each grasp's chance of holding for the selection's Cg):\n\n```yaml\n";
  char cell[96];
  if (min_score) {
    std::snprintf(cell, sizeof cell, "  min_score: %.3f\n", *min_score);
    md << cell;
  }
  md << "  score_calibration: [";
  double printed = -1;  // each step's score to 3 decimals, or more where 3 would not rise
  for (std::size_t i = 0; i < steps.size(); ++i) {
    char score[32];
    for (int digits = 3; digits <= 6; ++digits) {
      std::snprintf(score, sizeof score, "%.*f", digits, steps[i].lo);
      if (std::strtod(score, nullptr) > printed) break;
    }
    printed = std::strtod(score, nullptr);
    std::snprintf(cell, sizeof cell, "%s[%s, %.3f]", i ? ", " : "", score, steps[i].rate());
    md << cell;
  }
  md << "]\n```\n";
}

}  // namespace

std::string graspEvalTable(const std::vector<GraspEvalCase>& cases, const GraspEvalOptions& options,
                           double run_min_score) {
  std::ostringstream md;
  writeGraspEvalCases(md, cases, options);
  writeGraspEvalDeciles(md, cases);
  const std::vector<CalibrationStep> steps = calibrate(cases);
  writeGraspEvalCalibration(md, steps);
  const std::optional<double> min_score = minScoreFrom(steps);
  char cell[96];
  md << "\nThe lowest score from which the fitted success is at least 50%: ";
  if (min_score) {
    std::snprintf(cell, sizeof cell, "%.3f", *min_score);
    md << cell;
  } else {
    md << "none";
  }
  std::snprintf(cell, sizeof cell, "%.2f", run_min_score);
  md << " (this run's detector kept only grasps scoring " << cell << " or more";
  if (run_min_score > 0) {
    md << ": run it with `min_score: 0` to set min_score from it).\n";
    return md.str();
  }
  // Every score tried: the calibration, as the stack's parameter file takes it.
  md << ").";
  writeGraspEvalParams(md, steps, min_score);
  return md.str();
}

void writeGraspEvalReports(const std::vector<GraspEvalCase>& cases, const GraspEvalOptions& options,
                           double run_min_score) {
  durable::replaceFile(options.out / "grasp_eval.md",
                       graspEvalTable(cases, options, run_min_score));
  std::vector<ChartBar> bars;
  const std::array<Rate, 10> by_decile = byDecile(cases);
  for (int d = 0; d < 10; ++d) bars.push_back({decileLabel(d), by_decile[d], std::nullopt, {}});
  writeRateChart(options.out / "reliability.png",
                 "Grasps held after the shake, by the detector's score", bars);
  // To the 0.1 mm / 1e-4 of a score, as the lines are.
  const auto rounded = [](double x) { return std::round(x * 1e4) / 1e4; };
  nlohmann::json calibration = {{"steps", nlohmann::json::array()}};
  const std::vector<CalibrationStep> steps = calibrate(cases);
  for (const auto& step : steps)
    calibration["steps"].push_back({{"lo", rounded(step.lo)},
                                    {"hi", rounded(step.hi)},
                                    {"tries", step.tries},
                                    {"held", step.held}});
  const std::optional<double> min_score = minScoreFrom(steps);
  calibration["min_score"] = min_score ? nlohmann::json(rounded(*min_score)) : nlohmann::json();
  calibration["run_min_score"] = run_min_score;
  durable::replaceFile(options.out / "calibration.json", calibration.dump(2) + "\n");
}

}  // namespace scooter::experiment
