#include "scooter/experiment/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace scooter::experiment {

namespace {
constexpr double kZ = 1.959963984540054;  // the normal quantile of a two-sided 95% interval
}  // namespace

double Rate::low() const {
  if (!trials) return 0;
  const double n = trials, p = value(), z2 = kZ * kZ;
  // Exactly 0 for no successes (rounding would leave a -0.0).
  return std::max(
      0.0, (p + z2 / (2 * n) - kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n));
}

double Rate::high() const {
  if (!trials) return 1;
  const double n = trials, p = value(), z2 = kZ * kZ;
  return (p + z2 / (2 * n) + kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n);
}

std::string percent(const Rate& r) {
  char b[96];
  std::snprintf(b, sizeof b, "%.1f%% (%d/%d) [%.1f, %.1f]", 100 * r.value(), r.successes, r.trials,
                100 * r.low(), 100 * r.high());
  return b;
}

void tally(Rates& r, const AttemptLine& a) {
  r.detect.trials++;
  r.detect.successes += a.detection_success;
  if (a.detection_success) {
    r.grasp.trials++;
    r.grasp.successes += a.grasp_success;
  }
}

Rates rates(const std::vector<AttemptLine>& attempts, const std::string& mode) {
  Rates r;
  for (const auto& a : attempts)
    if (mode.empty() || a.mode() == mode) tally(r, a);
  return r;
}

Rate failureRate(const std::vector<AttemptLine>& attempts, const std::string& mode,
                 const std::string& failure) {
  Rate r;
  for (const auto& a : attempts)
    if (a.mode() == mode) {
      r.trials++;
      r.successes += a.failure == failure;
    }
  return r;
}

std::vector<std::vector<const AttemptLine*>> tasks(const std::vector<AttemptLine>& attempts) {
  std::map<std::pair<int, int>, std::vector<const AttemptLine*>> by;
  for (const auto& a : attempts) by[{a.trial, a.task ? a.task->task : 0}].push_back(&a);
  std::vector<std::vector<const AttemptLine*>> out;
  for (auto& [key, list] : by) out.push_back(list);
  return out;
}

Rate taskRate(const std::vector<AttemptLine>& attempts) {
  Rate r;
  for (const auto& task : tasks(attempts)) {
    r.trials++;
    bool ok = false, marked = false;
    for (const AttemptLine* a : task)
      if (a->taskDone()) marked = true, ok = ok || *a->task->task_success;
    if (!marked)
      for (const AttemptLine* a : task) ok = ok || a->grasp_success;
    r.successes += ok;
  }
  return r;
}

std::pair<Clusters, Clusters> perTask(const std::vector<AttemptLine>& attempts) {
  Clusters detect, grasp;
  for (const auto& task : tasks(attempts)) {
    Rates r;
    for (const AttemptLine* a : task) tally(r, *a);
    detect.push_back(r.detect), grasp.push_back(r.grasp);
  }
  return {detect, grasp};
}

double clusteredVariance(const Clusters& clusters) {
  double y = 0, n = 0;
  int k = 0;
  for (const Rate& c : clusters)
    if (c.trials) y += c.successes, n += c.trials, ++k;
  if (k < 2) return 0;
  const double p = y / n;
  double ss = 0;
  for (const Rate& c : clusters) ss += (c.successes - p * c.trials) * (c.successes - p * c.trials);
  return k / (k - 1.0) * ss / (n * n);
}

}  // namespace scooter::experiment
