#include "scooter/experiment/report.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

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

Rates rates(const std::vector<json>& attempts) {
  Rates r;
  for (const auto& a : attempts) {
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

std::string writeReport(const std::filesystem::path& dir) {
  const auto attempts = readAttempts(dir);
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

  const std::filesystem::path out = std::filesystem::is_directory(dir) ? dir : dir.parent_path();
  std::ofstream(out / "tables.md") << md;
  std::ofstream(out / "table1.csv") << csv1;
  std::ofstream(out / "table2.csv") << csv2;
  return md;
}

std::vector<RegressionRow> regress(const std::filesystem::path& base, const std::filesystem::path& now) {
  const Rates a = rates(readAttempts(base)), b = rates(readAttempts(now));
  std::vector<RegressionRow> rows;
  for (const auto& [name, ra, rb] : {std::tuple{"Detect SR", a.detect, b.detect}, std::tuple{"Grasp SR", a.grasp, b.grasp}}) {
    RegressionRow row;
    row.rate = name;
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
