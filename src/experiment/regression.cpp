#include "scooter/experiment/regression.hpp"
#include "scooter/experiment/protocols.hpp"

#include <boost/math/distributions/hypergeometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <tuple>

#include "scooter/experiment/html.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/experiment/sweep_report.hpp"

namespace scooter::experiment {
namespace {

/// One-sided test for a drop from `base` to `now`: the two-proportion z-test, or with clusters
/// (both given) the z of the difference over the two clustered variances. Where a cell's
/// expected count is under 5 (Cochran's rule: a base at 86 of 86 expects 0.2 failures among 18
/// new attempts), the z-test's normal approximation fails and Fisher's exact test is used: the
/// chance of `now` having so few successes or fewer, the totals fixed (hypergeometric).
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
      const double least = std::min(base.trials, now.trials) * std::min(pooled, 1 - pooled);
      if (least < 5) {
        const unsigned successes = static_cast<unsigned>(base.successes + now.successes);
        const unsigned total = static_cast<unsigned>(base.trials + now.trials);
        const boost::math::hypergeometric_distribution<double> x(
            successes, static_cast<unsigned>(now.trials), total);
        row.p_value = boost::math::cdf(x, static_cast<unsigned>(now.successes));
        row.exact = true;
        row.dropped = row.p_value < 0.05 && now.value() < base.value();
        return row;
      }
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

namespace {

/// Each trial of each seed of a sweep group: its Detect SR, Grasp SR and Task SR counts.
struct Pooled {
  Rates total;
  Rate task;
  Clusters detect, grasp, tasks;
  bool has_tasks = false;
};
Pooled pool(const std::vector<std::filesystem::path>& runs) {
  Pooled p;
  for (const auto& run : runs) {
    std::map<int, std::vector<AttemptLine>> by_trial;
    for (auto& a : readRun(run)) by_trial[a.trial].push_back(std::move(a));
    for (const auto& [t, lines] : by_trial) {
      const Rates r = rates(lines);
      p.detect.push_back(r.detect);
      p.grasp.push_back(r.grasp);
      p.has_tasks = lines.front().task.has_value();
      if (p.has_tasks) p.tasks.push_back(taskRate(lines));
    }
  }
  auto sum = [](const Clusters& c) {
    Rate r;
    for (const auto& x : c) r.successes += x.successes, r.trials += x.trials;
    return r;
  };
  p.total.detect = sum(p.detect);
  p.total.grasp = sum(p.grasp);
  p.task = sum(p.tasks);
  return p;
}

/// Two sweeps' groups in common, each pooled over its seeds, trials as clusters.
std::vector<RegressionRow> regressSweeps(const std::filesystem::path& base,
                                         const std::filesystem::path& now) {
  const auto base_runs = sweepRuns(base), now_runs = sweepRuns(now);
  std::vector<RegressionRow> rows;
  for (const auto& [group, runs] : base_runs) {
    const auto it = now_runs.find(group);
    if (it == now_runs.end()) continue;
    const Pooled a = pool(runs), b = pool(it->second);
    if (a.has_tasks)
      rows.push_back(compare(group + " Task SR", a.task, b.task, &a.tasks, &b.tasks));
    rows.push_back(
        compare(group + " Detect SR", a.total.detect, b.total.detect, &a.detect, &b.detect));
    rows.push_back(compare(group + " Grasp SR", a.total.grasp, b.total.grasp, &a.grasp, &b.grasp));
  }
  if (rows.empty())
    throw std::runtime_error(now.string() + ": no protocol and variant in common with " +
                             base.string());
  return rows;
}

}  // namespace

std::vector<RegressionRow> regress(const std::filesystem::path& base,
                                   const std::filesystem::path& now) {
  if (isSweep(base) || isSweep(now)) {
    if (!isSweep(base) || !isSweep(now))
      throw std::runtime_error((isSweep(base) ? now : base).string() +
                               ": not a sweep's folder, but the other is: regress compares two "
                               "runs or two sweeps");
    return regressSweeps(base, now);
  }
  const auto base_attempts = readRun(base), now_attempts = readRun(now);
  const std::string& protocol = base_attempts.front().protocol;
  if (now_attempts.front().protocol != protocol)
    throw std::runtime_error(now.string() + ": a " + now_attempts.front().protocol + " run, but " +
                             base.string() + " is a " + protocol +
                             " run: regress compares runs of one protocol");
  // One run, one set of stage oracles: a file whose later lines carry another (two runs' lines
  // joined) is no run to compare.
  for (const auto& [dir, attempts] : {std::pair{&base, &base_attempts}, {&now, &now_attempts}})
    for (const auto& a : *attempts)
      if (a.oracle.value_or("") != attempts->front().oracle.value_or(""))
        throw std::runtime_error(dir->string() + ": trial " + std::to_string(a.trial) +
                                 ", attempt " + std::to_string(a.attempt) + " has --oracle '" +
                                 a.oracle.value_or("") + "', the first line '" +
                                 attempts->front().oracle.value_or("") +
                                 "': one run's lines have one set of stage oracles");
  const std::string base_oracle = base_attempts.front().oracle.value_or(""),
                    now_oracle = now_attempts.front().oracle.value_or("");
  if (base_oracle != now_oracle)
    throw std::runtime_error(now.string() + ": a run with " +
                             (now_oracle.empty() ? "no --oracle" : "--oracle " + now_oracle) +
                             ", but " + base.string() + " has " +
                             (base_oracle.empty() ? "none" : "--oracle " + base_oracle) +
                             ": regress compares runs with the same stage oracles");
  std::vector<RegressionRow> rows;
  const ProtocolInfo& info = protocolNamed(protocol);
  if (info.tasks) {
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
  if (info.paired_modes) groups = {{"auto", " (auto)"}, {"manual", " (manual)"}};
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
    if (r.exact) {
      s += "\nFisher's exact test where a count expected under no change is below 5 (a rate near "
           "0 or 100%, or few attempts); ";
      s += "the z-test's normal approximation does not hold there.\n";
      break;
    }
  for (const auto& r : rows)
    if (r.clustered) {
      s += "\nCluster-robust z-test where the attempts come in chained groups (8.2's and 8.3's "
           "Detect SR and Grasp SR over their tasks; a sweep's rates over its trials of every "
           "seed); the two-proportion z-test elsewhere.\n";
      break;
    }
  return s;
}

std::string regressionHtml(const std::vector<RegressionRow>& rows,
                           const std::filesystem::path& base, const std::filesystem::path& now) {
  std::vector<SvgGroup> groups;
  for (const auto& r : rows) {
    char note[64];
    std::snprintf(note, sizeof note, "p (drop) %.3f%s", r.p_value, r.dropped ? " DROP" : "");
    groups.push_back({r.rate,
                      note,
                      {{"base", r.base, std::nullopt, std::nullopt},
                       {"new", r.now, std::nullopt, std::nullopt}}});
  }
  std::string body = "<p>Base <code>" + escapeHtml(base.string()) + "</code>, new <code>" +
                     escapeHtml(now.string()) +
                     "</code>. A drop significant at p &lt; 0.05 (one-sided) fails the gate.</p>\n";
  body += svgBarChart("Base and new, 95% Wilson intervals; under each rate the p-value of a drop",
                      {"base", "new"}, groups);
  body += markdownToHtml(formatRegression(rows));
  return htmlPage("ScooterTwin regress", body);
}

}  // namespace scooter::experiment
