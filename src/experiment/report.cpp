#include "scooter/experiment/report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <tuple>

#include "scooter/experiment/chart.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;

constexpr double kZ = 1.959963984540054;  // 95%

std::vector<json> readAttempts(const std::filesystem::path& dir) {
  const std::filesystem::path file = std::filesystem::is_directory(dir) ? dir / "attempts.jsonl" : dir;
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read (expected a results directory with attempts.jsonl)");
  std::vector<json> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    try {
      out.push_back(json::parse(line));
      for (const char* key : {"detection_success", "grasp_success", "stages"})
        if (!out.back().contains(key)) throw std::runtime_error(std::string("no field '") + key + "'");
    } catch (const std::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(n) + ": not an attempt line (" + e.what() + ")");
    }
  }
  if (out.empty()) throw std::runtime_error(file.string() + ": no attempts");
  return out;
}

struct Rates {
  Rate detect, grasp;
};

Rates rates(const std::vector<json>& attempts, const std::string& mode = "") {
  Rates r;
  for (const auto& a : attempts) {
    if (!mode.empty() && a.value("mode", "") != mode) continue;
    const bool d = a["detection_success"].get<bool>(), g = a["grasp_success"].get<bool>();
    r.detect.trials++;
    r.detect.successes += d;
    if (d) {
      r.grasp.trials++;
      r.grasp.successes += g;
    }
  }
  return r;
}

/// The protocol all lines are from (isolation when they do not say).
std::string protocolOf(const std::vector<json>& attempts, const std::filesystem::path& dir) {
  const std::string p = attempts.front().value("protocol", "isolation");
  for (const auto& a : attempts)
    if (a.value("protocol", "isolation") != p)
      throw std::runtime_error(dir.string() + ": mixes protocols " + p + " and " + a.value("protocol", "isolation"));
  if (p != "isolation" && p != "selection") throw std::runtime_error(dir.string() + ": unknown protocol '" + p + "'");
  return p;
}

/// Attempts of `mode` whose failure is `failure`, over that mode's attempts.
Rate failureRate(const std::vector<json>& attempts, const std::string& mode, const std::string& failure) {
  Rate r;
  for (const auto& a : attempts)
    if (a.value("mode", "") == mode) {
      r.trials++;
      r.successes += a.value("failure", "") == failure;
    }
  return r;
}

std::string percent(const Rate& r) {
  char b[96];
  std::snprintf(b, sizeof b, "%.1f%% (%d/%d) [%.1f, %.1f]", 100 * r.value(), r.successes, r.trials,
                100 * r.low(), 100 * r.high());
  return b;
}

}  // namespace

double Rate::low() const {
  if (!trials) return 0;
  const double n = trials, p = value(), z2 = kZ * kZ;
  return (p + z2 / (2 * n) - kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n);
}

double Rate::high() const {
  if (!trials) return 1;
  const double n = trials, p = value(), z2 = kZ * kZ;
  return (p + z2 / (2 * n) + kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n);
}

namespace {

std::string isolationReport(const std::vector<json>& attempts, const std::filesystem::path& out) {
  const Rates r = rates(attempts);
  std::string md = "## Table 1: isolation (8.1), success rates with 95% Wilson intervals\n\n"
                   "| rate | twin | paper (real robot) |\n|---|---|---|\n";
  md += "| Detect SR | " + percent(r.detect) + " | 92.3% (96/104) |\n";
  md += "| Grasp SR | " + percent(r.grasp) + " | 93.8% (90/96) |\n";
  std::string csv1 = "rate,successes,trials,value,ci_low,ci_high,paper\n";
  char b[256];
  std::snprintf(b, sizeof b, "detect_sr,%d,%d,%.4f,%.4f,%.4f,0.923\ngrasp_sr,%d,%d,%.4f,%.4f,%.4f,0.938\n",
                r.detect.successes, r.detect.trials, r.detect.value(), r.detect.low(), r.detect.high(),
                r.grasp.successes, r.grasp.trials, r.grasp.value(), r.grasp.low(), r.grasp.high());
  csv1 += b;

  // Table 2: mean seconds per stage over the attempts where that stage succeeded (the paper's
  // rule), compute (wall clock of the stack) and twin (simulated physical time).
  struct Row {
    const char* label;
    std::vector<const char*> stages;
    double paper;
  };
  const std::vector<Row> rows = {{"acquire", {"acquire"}, 8.0},
                                 {"laser detection", {"detect_laser"}, 5.8},
                                 {"grasp detection", {"segment", "detect_grasps"}, 7.4},
                                 {"grasp filter", {"filter_grasps"}, 1.6},
                                 {"planning", {"select_grasp", "plan"}, 2.4},
                                 {"execution", {"execute"}, 24.2}};
  md += "\n## Table 2: timing per stage (s), mean over successful stages\n\n"
        "| stage | twin compute | twin physical | paper |\n|---|---|---|---|\n";
  std::string csv2 = "stage,compute_s,twin_s,n,paper_s\n";
  double attempt_compute = 0, attempt_twin = 0;
  int attempt_n = 0;
  for (const auto& a : attempts)
    if (a["grasp_success"].get<bool>()) {
      attempt_compute += a.value("compute_s", 0.0);
      attempt_twin += a.value("twin_s", 0.0);
      ++attempt_n;
    }
  for (const auto& row : rows) {
    double compute = 0, twin = 0;
    int n = 0;
    for (const auto& a : attempts) {
      bool all = true;
      double c = 0, t = 0;
      for (const char* s : row.stages) {
        if (!a["stages"].contains(s) || !a["stages"][s].value("ok", false)) { all = false; break; }
        c += a["stages"][s].value("compute_s", 0.0);
        t += a["stages"][s].value("twin_s", 0.0);
      }
      if (!all) continue;
      compute += c, twin += t, ++n;
    }
    if (n) compute /= n, twin /= n;
    std::snprintf(b, sizeof b, "| %s | %.2f | %.1f | %.1f |\n", row.label, compute, twin, row.paper);
    md += b;
    std::snprintf(b, sizeof b, "%s,%.4f,%.4f,%d,%.1f\n", row.label, compute, twin, n, row.paper);
    csv2 += b;
  }
  if (attempt_n) attempt_compute /= attempt_n, attempt_twin /= attempt_n;
  std::snprintf(b, sizeof b, "| attempt (successful) | %.2f | %.1f | 51.7 |\n", attempt_compute, attempt_twin);
  md += b;
  std::snprintf(b, sizeof b, "attempt,%.4f,%.4f,%d,51.7\n", attempt_compute, attempt_twin, attempt_n);
  csv2 += b;
  md += "\nThe twin's user takes no time for the aim and the key presses (the paper excludes the "
        "user's time too). Twin physical time: sensor switching (0.3 s per sensor, two captures), "
        "arm and gripper motion.\n";

  std::ofstream(out / "table1.csv") << csv1;
  std::ofstream(out / "table2.csv") << csv2;
  writeRateChart(out / "rates.png", "Isolation (8.1): success rates, twin and paper",
                 {{"Detect SR", r.detect, 0.923}, {"Grasp SR", r.grasp, 0.938}});
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return md;
}

std::string selectionReport(const std::vector<json>& attempts, const std::filesystem::path& out) {
  // Table 7: failure rates per mode over that mode's attempts (one per trial).
  struct Row {
    const char* label;
    const char* failure;
    const char* paper_auto;
    const char* paper_manual;
    double auto_value, manual_value;
  };
  const std::vector<Row> rows = {{"Wrong object failure", "wrong_object", "26.0% (13/50)", "6.0% (3/50)", 0.26, 0.06},
                                 {"Grasp execution failure", "execute", "8.0% (4/50)", "14.0% (7/50)", 0.08, 0.14}};
  std::string md = "## Table 7: automatic vs manual grasp selection (8.4), failure rates with 95% Wilson intervals\n\n"
                   "| failure | automatic (twin) | automatic (paper) | manual (twin) | manual (paper) |\n"
                   "|---|---|---|---|---|\n";
  std::string csv = "failure,mode,count,attempts,value,ci_low,ci_high,paper\n";
  char b[256];
  std::vector<ChartBar> bars;
  for (const auto& row : rows) {
    const Rate a = failureRate(attempts, "auto", row.failure), m = failureRate(attempts, "manual", row.failure);
    md += std::string("| ") + row.label + " | " + percent(a) + " | " + row.paper_auto + " | " + percent(m) + " | " +
          row.paper_manual + " |\n";
    for (const auto& [mode, r, paper] : {std::tuple{"auto", a, row.auto_value}, std::tuple{"manual", m, row.manual_value}}) {
      std::snprintf(b, sizeof b, "%s,%s,%d,%d,%.4f,%.4f,%.4f,%.2f\n", row.failure, mode, r.successes, r.trials,
                    r.value(), r.low(), r.high(), paper);
      csv += b;
    }
    const std::string shortname = std::string(row.failure) == "execute" ? "execute" : "wrong obj.";
    bars.push_back({shortname + " auto", a, row.auto_value});
    bars.push_back({shortname + " manual", m, row.manual_value});
  }
  // What else happened, twin only (the paper reports the two rows above).
  md += "\nEvery outcome in the twin (the paper reports only the two failures above):\n\n"
        "| outcome | automatic | manual |\n|---|---|---|\n";
  for (const char* f : {"none", "detect_laser", "detect_grasp", "ik_planning", "wrong_object", "execute",
                        "simulation", "cancelled"}) {
    const Rate a = failureRate(attempts, "auto", f), m = failureRate(attempts, "manual", f);
    if (!a.successes && !m.successes) continue;
    md += std::string("| ") + (std::string(f) == "none" ? "in the basket" : f) + " | " + percent(a) + " | " +
          percent(m) + " |\n";
  }
  const Rates ra = rates(attempts, "auto"), rm = rates(attempts, "manual");
  md += "| Detect SR | " + percent(ra.detect) + " | " + percent(rm.detect) + " |\n";
  md += "| Grasp SR | " + percent(ra.grasp) + " | " + percent(rm.grasp) + " |\n";
  std::ofstream(out / "table7.csv") << csv;
  writeRateChart(out / "rates.png", "Auto vs manual selection (8.4): failure rates, twin and paper", bars);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return md;
}

}  // namespace

std::string writeReport(const std::filesystem::path& dir) {
  const auto attempts = readAttempts(dir);
  const std::filesystem::path out = std::filesystem::is_directory(dir) ? dir : dir.parent_path();
  const std::string protocol = protocolOf(attempts, dir);
  const std::string md = protocol == "selection" ? selectionReport(attempts, out) : isolationReport(attempts, out);
  std::ofstream(out / "tables.md") << md;
  return md;
}

std::vector<RegressionRow> regress(const std::filesystem::path& base, const std::filesystem::path& now) {
  const auto base_attempts = readAttempts(base), now_attempts = readAttempts(now);
  const std::string protocol = protocolOf(base_attempts, base);
  if (protocolOf(now_attempts, now) != protocol)
    throw std::runtime_error(now.string() + ": a " + protocolOf(now_attempts, now) + " run, but " + base.string() +
                             " is a " + protocol + " run: regress compares runs of one protocol");
  std::vector<std::pair<std::string, std::string>> groups = {{"", ""}};
  if (protocol == "selection") groups = {{"auto", " (auto)"}, {"manual", " (manual)"}};
  std::vector<RegressionRow> rows;
  for (const auto& [mode, suffix] : groups) {
    const Rates a = rates(base_attempts, mode), b = rates(now_attempts, mode);
    for (const auto& [name, ra, rb] : {std::tuple{"Detect SR", a.detect, b.detect}, std::tuple{"Grasp SR", a.grasp, b.grasp}}) {
      RegressionRow row;
      row.rate = name + suffix;
      row.base = ra;
      row.now = rb;
      if (ra.trials && rb.trials) {
        const double pooled = static_cast<double>(ra.successes + rb.successes) / (ra.trials + rb.trials);
        const double se = std::sqrt(pooled * (1 - pooled) * (1.0 / ra.trials + 1.0 / rb.trials));
        const double z = se > 0 ? (ra.value() - rb.value()) / se : 0;  // > 0: a drop
        row.p_value = 0.5 * std::erfc(z / std::sqrt(2.0));
        row.dropped = row.p_value < 0.05 && rb.value() < ra.value();
      }
      rows.push_back(row);
    }
  }
  return rows;
}

std::string formatRegression(const std::vector<RegressionRow>& rows) {
  std::string s = "| rate | base | new | difference | p (drop) | verdict |\n|---|---|---|---|---|---|\n";
  char b[320];
  for (const auto& r : rows) {
    std::snprintf(b, sizeof b, "| %s | %s | %s | %+.1f pts | %.3f | %s |\n", r.rate.c_str(), percent(r.base).c_str(),
                  percent(r.now).c_str(), 100 * (r.now.value() - r.base.value()), r.p_value,
                  r.dropped ? "SIGNIFICANT DROP" : "ok");
    s += b;
  }
  return s;
}

}  // namespace scooter::experiment
