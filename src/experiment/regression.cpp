#include "scooter/experiment/regression.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "scooter/experiment/report.hpp"

namespace scooter::experiment {
namespace {

/// One-sided test for a drop from `base` to `now`: the two-proportion z-test, or with clusters
/// (both given) the z of the difference over the two clustered variances.
RegressionRow compare(const std::string& rate, const Rate& base, const Rate& now,
                      const Clusters* base_tasks = nullptr, const Clusters* now_tasks = nullptr) {
  RegressionRow row;
  row.rate = rate;
  row.base = base;
  row.now = now;
  if (base.trials && now.trials) {
    double se = 0;
    if (base_tasks && now_tasks) {
      se = std::sqrt(clusteredVariance(*base_tasks) + clusteredVariance(*now_tasks));
      row.clustered = true;
    } else {
      const double pooled =
          static_cast<double>(base.successes + now.successes) / (base.trials + now.trials);
      se = std::sqrt(pooled * (1 - pooled) * (1.0 / base.trials + 1.0 / now.trials));
    }
    const double z = se > 0 ? (base.value() - now.value()) / se : 0;  // > 0: a drop
    row.p_value =
        se > 0 ? 0.5 * std::erfc(z / std::sqrt(2.0)) : (now.value() < base.value() ? 0.0 : 0.5);
    row.dropped = row.p_value < 0.05 && now.value() < base.value();
  }
  return row;
}

}  // namespace

std::vector<RegressionRow> regress(const std::filesystem::path& base,
                                   const std::filesystem::path& now) {
  const auto base_attempts = readRun(base), now_attempts = readRun(now);
  const std::string& protocol = base_attempts.front().protocol;
  if (now_attempts.front().protocol != protocol)
    throw std::runtime_error(now.string() + ": a " + now_attempts.front().protocol + " run, but " +
                             base.string() + " is a " + protocol +
                             " run: regress compares runs of one protocol");
  const std::string base_oracle = base_attempts.front().oracle.value_or(""),
                    now_oracle = now_attempts.front().oracle.value_or("");
  if (base_oracle != now_oracle)
    throw std::runtime_error(now.string() + ": a run with " +
                             (now_oracle.empty() ? "no --oracle" : "--oracle " + now_oracle) +
                             ", but " + base.string() + " has " +
                             (base_oracle.empty() ? "none" : "--oracle " + base_oracle) +
                             ": regress compares runs with the same stage oracles");
  std::vector<RegressionRow> rows;
  if (protocol == "insitu" || protocol == "pnp") {
    // Tasks are the independent units: Task SR is one per task; the attempt rates' variance is
    // taken over tasks.
    const Rates a = rates(base_attempts), b = rates(now_attempts);
    const auto [base_detect, base_grasp] = perTask(base_attempts);
    const auto [now_detect, now_grasp] = perTask(now_attempts);
    rows.push_back(compare("Task SR", taskRate(base_attempts), taskRate(now_attempts)));
    rows.push_back(compare("Detect SR", a.detect, b.detect, &base_detect, &now_detect));
    rows.push_back(compare("Grasp SR", a.grasp, b.grasp, &base_grasp, &now_grasp));
    return rows;
  }
  std::vector<std::pair<std::string, std::string>> groups = {{"", ""}};
  if (protocol == "selection") groups = {{"auto", " (auto)"}, {"manual", " (manual)"}};
  for (const auto& [mode, suffix] : groups) {
    const Rates a = rates(base_attempts, mode), b = rates(now_attempts, mode);
    for (const auto& [name, ra, rb] :
         {std::tuple{"Detect SR", a.detect, b.detect}, std::tuple{"Grasp SR", a.grasp, b.grasp}})
      rows.push_back(compare(name + suffix, ra, rb));
  }
  return rows;
}

std::string formatRegression(const std::vector<RegressionRow>& rows) {
  std::string s =
      "| rate | base | new | difference | p (drop) | verdict |\n|---|---|---|---|---|---|\n";
  char b[320];
  for (const auto& r : rows) {
    std::snprintf(b, sizeof b, "| %s | %s | %s | %+.1f pts | %.3f | %s |\n", r.rate.c_str(),
                  percent(r.base).c_str(), percent(r.now).c_str(),
                  100 * (r.now.value() - r.base.value()), r.p_value,
                  r.dropped ? "SIGNIFICANT DROP" : "ok");
    s += b;
  }
  for (const auto& r : rows)
    if (r.clustered) {
      s += "\nDetect SR and Grasp SR: the variance over tasks (a task's attempts are chained, not "
           "independent; cluster-robust z-test); Task SR: the two-proportion z-test.\n";
      break;
    }
  return s;
}

}  // namespace scooter::experiment
