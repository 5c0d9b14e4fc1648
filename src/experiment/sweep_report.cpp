#include "scooter/experiment/sweep_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/chart.hpp"
#include "scooter/experiment/html.hpp"
#include "scooter/experiment/protocols.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {

namespace fs = std::filesystem;

namespace {

/// A pooled rate's 95% interval over clusters, cluster-robust (statistics.hpp), clipped to [0, 1].
std::pair<double, double> clusteredInterval(const Clusters& clusters) {
  Rate sum;
  for (const auto& c : clusters) sum.successes += c.successes, sum.trials += c.trials;
  const double half = 1.96 * std::sqrt(clusteredVariance(clusters));
  return {std::max(0.0, sum.value() - half), std::min(1.0, sum.value() + half)};
}

std::string pooledText(const Clusters& clusters) {
  Rate sum;
  for (const auto& c : clusters) sum.successes += c.successes, sum.trials += c.trials;
  if (sum.trials == 0) return "—";
  const auto [lo, hi] = clusteredInterval(clusters);
  char text[96];
  std::snprintf(text, sizeof text, "%.1f%% (%d/%d) [%.1f, %.1f]", 100 * sum.value(), sum.successes,
                sum.trials, 100 * lo, 100 * hi);
  return text;
}

/// The rates a clustered list sums to, with its cluster-robust interval: a pooled chart bar.
ChartBar pooledBar(const Clusters& clusters) {
  Rate sum;
  for (const auto& c : clusters) sum.successes += c.successes, sum.trials += c.trials;
  return {"pooled", sum, std::nullopt, clusteredInterval(clusters)};
}

/// One group's rates for sweep.html's charts: per seed folder, and pooled.
struct GroupBars {
  std::string label;
  std::map<std::string, ChartBar> detect, grasp, task;  // by seed folder, and "pooled"
};

/// sweep.html: the Markdown's tables, and per rate a chart of each group's seeds and pool.
std::string sweepHtml(const std::string& md, const std::vector<GroupBars>& groups) {
  std::set<std::string> seeds;
  bool any_task = false;
  for (const auto& g : groups) {
    for (const auto& [seed, bar] : g.detect)
      if (seed != "pooled") seeds.insert(seed);
    any_task = any_task || !g.task.empty();
  }
  std::vector<std::string> series(seeds.begin(), seeds.end());
  series.push_back("pooled");
  std::string body;
  using Member = std::map<std::string, ChartBar> GroupBars::*;
  for (const auto& [name, member] :
       {std::pair<const char*, Member>{"Detect SR", &GroupBars::detect},
        std::pair<const char*, Member>{"Grasp SR", &GroupBars::grasp},
        std::pair<const char*, Member>{"Task SR", &GroupBars::task}}) {
    if (member == &GroupBars::task && !any_task) continue;
    std::vector<SvgGroup> chart;
    for (const auto& g : groups) {
      SvgGroup group{g.label, "", {}};
      for (const auto& s : series) {
        const auto it = (g.*member).find(s);
        group.bars.push_back(
            it == (g.*member).end() ? ChartBar{s, Rate{}, std::nullopt, std::nullopt} : it->second);
      }
      chart.push_back(group);
    }
    body += svgBarChart(
        std::string(name) + " per seed (Wilson 95%) and pooled over seeds (cluster-robust 95%)",
        series, chart);
  }
  return htmlPage("ScooterTwin sweep report", body + markdownToHtml(md));
}

}  // namespace

std::map<std::string, std::vector<fs::path>> sweepRuns(const fs::path& dir) {
  // The merged runs under DIR, by their group (protocol and variant: the seed folder's parent).
  std::map<std::string, std::vector<fs::path>> groups;
  if (!fs::is_directory(dir)) return groups;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().filename() != "run.json") continue;
    const fs::path run = entry.path().parent_path();
    if (readManifest(entry.path()).shards != 1 || !fs::exists(run / "attempts.jsonl")) continue;
    groups[fs::relative(run.parent_path(), dir).generic_string()].push_back(run);
  }
  for (auto& [group, runs] : groups) std::sort(runs.begin(), runs.end());
  return groups;
}

bool isSweep(const fs::path& dir) {
  return !fs::exists(dir / "attempts.jsonl") && !sweepRuns(dir).empty();
}

std::string sweepReport(const fs::path& dir) {
  const auto groups = sweepRuns(dir);
  if (groups.empty())
    throw std::runtime_error(dir.string() + ": no merged run (run `sweep run` or `sweep merge`)");
  std::string md =
      "# Sweep: " + dir.string() +
      "\n\nPer seed: Wilson 95% intervals. Pooled over seeds: the rate over all attempts with a "
      "cluster-robust 95% interval, each trial of each seed a cluster (a trial's attempts are "
      "chained; the seeds' spread is their trials' spread).\n\n"
      "| Protocol | Variant | Seed | Attempts | Detect SR | Grasp SR | Task SR |\n"
      "|---|---|---|---:|---|---|---|\n";
  std::vector<ChartBar> bars;
  std::vector<GroupBars> html_bars;
  for (const auto& [group, runs] : groups) {
    GroupBars& gb = html_bars.emplace_back();
    gb.label = group;
    const std::string variant = fs::path(group).filename().string();
    std::string protocol;
    Clusters detect, grasp, task;
    int attempts_total = 0;
    for (const auto& run : runs) {
      const std::vector<AttemptLine> attempts = readRun(run);
      protocol = attempts.front().protocol;
      const bool tasks = protocolNamed(protocol).tasks;
      std::map<int, std::vector<AttemptLine>> by_trial;
      for (const auto& a : attempts) by_trial[a.trial].push_back(a);
      for (const auto& [t, lines] : by_trial) {
        const Rates r = rates(lines);
        detect.push_back(r.detect);
        grasp.push_back(r.grasp);
        if (tasks) task.push_back(taskRate(lines));
      }
      const Rates r = rates(attempts);
      const std::string seed = run.filename().string();
      gb.detect[seed] = {seed, r.detect, std::nullopt, std::nullopt};
      gb.grasp[seed] = {seed, r.grasp, std::nullopt, std::nullopt};
      if (tasks) gb.task[seed] = {seed, taskRate(attempts), std::nullopt, std::nullopt};
      attempts_total += static_cast<int>(attempts.size());
      md += "| " + protocol + " | " + variant + " | " + run.filename().string() + " | " +
            std::to_string(attempts.size()) + " | " + percent(r.detect) + " | " + percent(r.grasp) +
            " | " + (tasks ? percent(taskRate(attempts)) : "—") + " |\n";
    }
    md += "| " + protocol + " | " + variant + " | **pooled** | " + std::to_string(attempts_total) +
          " | " + pooledText(detect) + " | " + pooledText(grasp) + " | " +
          (task.empty() ? "—" : pooledText(task)) + " |\n";
    gb.detect["pooled"] = pooledBar(detect);
    gb.grasp["pooled"] = pooledBar(grasp);
    if (!task.empty()) gb.task["pooled"] = pooledBar(task);
    Rate g;
    for (const auto& c : grasp) g.successes += c.successes, g.trials += c.trials;
    bars.push_back({variant, g, std::nullopt, clusteredInterval(grasp)});
  }
  durable::replaceFile(dir / "sweep.md", md);
  std::set<std::string> protocols;
  for (const auto& [group, runs] : groups) protocols.insert(group.substr(0, group.find('/')));
  std::string names;
  for (const auto& p : protocols) names += (names.empty() ? "" : ", ") + p;
  writeRateChart(dir / "sweep.png", "Grasp SR pooled over seeds: " + names, bars);
  durable::replaceFile(dir / "sweep.html", sweepHtml(md, html_bars));
  md += "\nChart: sweep.png; the tables and charts per seed and pooled: sweep.html.\n";
  return md;
}

}  // namespace scooter::experiment
