#include "scooter/experiment/report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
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

/// One attempt into Detect SR (over all attempts) and Grasp SR (over the detected ones).
void tally(Rates& r, const json& a) {
  const bool d = a["detection_success"].get<bool>(), g = a["grasp_success"].get<bool>();
  r.detect.trials++;
  r.detect.successes += d;
  if (d) {
    r.grasp.trials++;
    r.grasp.successes += g;
  }
}

Rates rates(const std::vector<json>& attempts, const std::string& mode = "") {
  Rates r;
  for (const auto& a : attempts)
    if (mode.empty() || a.value("mode", "") == mode) tally(r, a);
  return r;
}

/// The protocol all lines are from (isolation when they do not say).
std::string protocolOf(const std::vector<json>& attempts, const std::filesystem::path& dir) {
  const std::string p = attempts.front().value("protocol", "isolation");
  for (const auto& a : attempts)
    if (a.value("protocol", "isolation") != p)
      throw std::runtime_error(dir.string() + ": mixes protocols " + p + " and " + a.value("protocol", "isolation"));
  if (p != "isolation" && p != "selection" && p != "insitu" && p != "pnp") throw std::runtime_error(dir.string() + ": unknown protocol '" + p + "'");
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
  // Exactly 0 for no successes (rounding would leave a -0.0).
  return std::max(0.0, (p + z2 / (2 * n) - kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n));
}

double Rate::high() const {
  if (!trials) return 1;
  const double n = trials, p = value(), z2 = kZ * kZ;
  return (p + z2 / (2 * n) + kZ * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n))) / (1 + z2 / n);
}

namespace {

/// The paper's timing table: mean seconds per stage over the attempts where that stage succeeded
/// (the paper's rule), compute (wall clock of the stack) and twin (simulated physical time), and
/// the mean successful attempt. `paper`: acquire, laser, grasp detection, filter, planning,
/// execution, attempt.
struct Timing {
  std::string md, csv;
};
Timing timingTable(const std::vector<json>& attempts, const std::array<double, 7>& paper) {
  struct Row {
    const char* label;
    std::vector<const char*> stages;
  };
  const std::vector<Row> rows = {{"acquire", {"acquire"}},
                                 {"laser detection", {"detect_laser"}},
                                 {"grasp detection", {"segment", "detect_grasps"}},
                                 {"grasp filter", {"filter_grasps"}},
                                 {"planning", {"select_grasp", "plan"}},
                                 {"execution", {"execute"}}};
  Timing out;
  out.md = "| stage | twin compute | twin physical | paper |\n|---|---|---|---|\n";
  out.csv = "stage,compute_s,twin_s,n,paper_s\n";
  char b[256];
  for (std::size_t k = 0; k < rows.size(); ++k) {
    double compute = 0, twin = 0;
    int n = 0;
    for (const auto& a : attempts) {
      bool all = true;
      double c = 0, t = 0;
      for (const char* s : rows[k].stages) {
        if (!a["stages"].contains(s) || !a["stages"][s].value("ok", false)) { all = false; break; }
        c += a["stages"][s].value("compute_s", 0.0);
        t += a["stages"][s].value("twin_s", 0.0);
      }
      if (!all) continue;
      compute += c, twin += t, ++n;
    }
    if (n) compute /= n, twin /= n;
    if (paper[k] < 0) {
      if (!n) continue;  // a stage this kind of attempt does not have
      std::snprintf(b, sizeof b, "| %s | %.2f | %.1f | n.a. |\n", rows[k].label, compute, twin);
    } else {
      std::snprintf(b, sizeof b, "| %s | %.2f | %.1f | %.1f |\n", rows[k].label, compute, twin, paper[k]);
    }
    out.md += b;
    std::snprintf(b, sizeof b, "%s,%.4f,%.4f,%d,%.1f\n", rows[k].label, compute, twin, n, paper[k]);
    out.csv += b;
  }
  double compute = 0, twin = 0;
  int n = 0;
  for (const auto& a : attempts)
    if (a["grasp_success"].get<bool>()) compute += a.value("compute_s", 0.0), twin += a.value("twin_s", 0.0), ++n;
  if (n) compute /= n, twin /= n;
  std::snprintf(b, sizeof b, "| attempt (successful) | %.2f | %.1f | %.1f |\n", compute, twin, paper[6]);
  out.md += b;
  std::snprintf(b, sizeof b, "attempt,%.4f,%.4f,%d,%.1f\n", compute, twin, n, paper[6]);
  out.csv += b;
  return out;
}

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

  const Timing timing = timingTable(attempts, {8.0, 5.8, 7.4, 1.6, 2.4, 24.2, 51.7});
  md += "\n## Table 2: timing per stage (s), mean over successful stages\n\n" + timing.md;
  const std::string csv2 = timing.csv;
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

/// One row of a rate table: Markdown label, CSV key, the twin's rate, the paper's (as printed,
/// and its value; none: n.a.), and its chart label (empty: not charted).
struct RateRow {
  const char* label;
  const char* key;
  Rate twin;
  const char* paper_text;
  std::optional<double> paper;
  const char* chart;
};

/// A rate table's Markdown rows, its CSV (rate,count,trials,value,ci_low,ci_high,paper) and its
/// chart bars.
struct RateTable {
  std::string md, csv;
  std::vector<ChartBar> bars;
};
RateTable rateTable(const std::vector<RateRow>& rows) {
  RateTable t;
  t.csv = "rate,count,trials,value,ci_low,ci_high,paper\n";
  char b[256];
  for (const auto& r : rows) {
    t.md += std::string("| ") + r.label + " | " + percent(r.twin) + " | " + r.paper_text + " |\n";
    std::snprintf(b, sizeof b, "%s,%d,%d,%.4f,%.4f,%.4f,", r.key, r.twin.successes, r.twin.trials, r.twin.value(),
                  r.twin.low(), r.twin.high());
    t.csv += b;
    if (r.paper) std::snprintf(b, sizeof b, "%.3f", *r.paper), t.csv += b;
    t.csv += "\n";
    if (*r.chart) t.bars.push_back({r.chart, r.twin, r.paper});
  }
  return t;
}

/// Tasks (one object each) of an in-situ run: their attempts, in order.
std::vector<std::vector<const json*>> tasks(const std::vector<json>& attempts) {
  std::map<std::pair<int, int>, std::vector<const json*>> by;
  for (const auto& a : attempts) by[{a.value("trial", 0), a.value("task", 0)}].push_back(&a);
  std::vector<std::vector<const json*>> out;
  for (auto& [key, list] : by) out.push_back(list);
  return out;
}

Rate taskRate(const std::vector<json>& attempts) {
  Rate r;
  for (const auto& task : tasks(attempts)) {
    r.trials++;
    // The task's own verdict where a line carries it (8.3: a pick that held is not yet a task
    // done); else (older 8.2 lines) any attempt that put the object in the basket.
    bool ok = false, marked = false;
    for (const json* a : task)
      if (a->contains("task_success")) marked = true, ok = ok || a->value("task_success", false);
    if (!marked)
      for (const json* a : task) ok = ok || a->value("grasp_success", false);
    r.successes += ok;
  }
  return r;
}

std::string insituReport(const std::vector<json>& attempts, const std::filesystem::path& out) {
  // Table 3: the task success rate and each failure type over the attempts that could meet it
  // (the paper's denominators: laser and wrong object over all attempts, planning over those
  // with grasps, execution over those executed on the target).
  const Rate task = taskRate(attempts);
  Rate laser, grasp, plan, wrong, execute;
  for (const auto& a : attempts) {
    const std::string f = a.value("failure", "");
    const json& st = a["stages"];
    laser.trials++, laser.successes += f == "detect_laser";
    wrong.trials++, wrong.successes += f == "wrong_object";
    if (st.contains("segment")) grasp.trials++, grasp.successes += f == "detect_grasp";
    if (st.contains("filter_grasps")) plan.trials++, plan.successes += f == "ik_planning";
    if (st.contains("execute") && f != "wrong_object") execute.trials++, execute.successes += f == "execute";
  }
  const RateTable table3 = rateTable({
      {"Task SR", "task_sr", task, "96.0% (48/50)", 0.96, "Task SR"},
      {"Detect laser failure", "detect_laser", laser, "10.3% (7/68)", 0.103, "laser"},
      {"Detect grasp failure", "detect_grasp", grasp, "n.a.", std::nullopt, ""},
      {"Plan grasp failure", "plan_grasp", plan, "10.3% (6/58)", 0.103, "plan"},
      {"Wrong object failure", "wrong_object", wrong, "4.4% (3/68)", 0.044, "wrong obj."},
      {"Execute grasp failure", "execute_grasp", execute, "4.0% (2/50)", 0.04, "execute"}});
  std::string md = "## Table 3: grasping in situ (8.2), with 95% Wilson intervals\n\n"
                   "| | twin | paper (real robot) |\n|---|---|---|\n" + table3.md;
  const std::string csv3 = table3.csv;
  char b[256];

  // Table 4: timing, with driving and the task totals.
  const Timing timing = timingTable(attempts, {8.6, 6.0, 4.7, 1.6, 2.9, 24.3, 50.7});
  double driving = 0, system_total = 0;
  int driven = 0, done = 0;
  for (const auto& t : tasks(attempts)) {
    double d = 0, sum = 0;
    bool ok = false;
    for (const json* a : t) d += a->value("driving_twin_s", 0.0), sum += a->value("twin_s", 0.0), ok = ok || a->value("grasp_success", false);
    driving += d, ++driven;
    if (ok) system_total += sum + d, ++done;
  }
  if (driven) driving /= driven;
  if (done) system_total /= done;
  md += "\n## Table 4: timing in situ (s), mean over successful stages\n\n" + timing.md;
  std::snprintf(b, sizeof b, "| driving (per task) | | %.1f | 11.4 |\n| task total (successful: attempts + driving) | | %.1f | 57.7 |\n",
                driving, system_total);
  md += b;
  std::string csv4 = timing.csv;
  std::snprintf(b, sizeof b, "driving,,%.4f,%d,11.4\ntask_total,,%.4f,%d,57.7\n", driving, driven, system_total, done);
  csv4 += b;
  md += "\nThe paper's task total of 57.7 s is its system task total (69.0 s with the user's own time); "
        "the twin's user takes no time. Driving: from Start Point 1 to the parking spot, in physics.\n";
  std::ofstream(out / "table3.csv") << csv3;
  std::ofstream(out / "table4.csv") << csv4;
  writeRateChart(out / "rates.png", "In situ (8.2): task success and failure rates, twin and paper", table3.bars);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return md;
}


/// A CSV's rows (its header dropped), each prefixed with a first column.
std::string prefixRows(const std::string& first, const std::string& csv) {
  std::string rows;
  for (std::size_t p = csv.find('\n') + 1; p < csv.size();) {
    const std::size_t e = csv.find('\n', p);
    rows += first + "," + csv.substr(p, e - p) + "\n";
    p = e + 1;
  }
  return rows;
}

std::vector<json> phase(const std::vector<json>& attempts, const char* name) {
  std::vector<json> out;
  for (const auto& a : attempts)
    if (a.value("phase", "") == name) out.push_back(a);
  return out;
}

std::string pnpReport(const std::vector<json>& attempts, const std::filesystem::path& out) {
  // Table 5: the paper's denominators (its counts: laser and grasp detection over every grasping
  // attempt, IK/planning and wrong object over those that got grasps, execute over those executed
  // on the target; placing: laser over every place attempt, IK/planning over those with a spot,
  // execute over those executed).
  const Rate task = taskRate(attempts);
  const std::vector<json> picks = phase(attempts, "pick"), places = phase(attempts, "place");
  Rate g_laser, g_grasp, g_plan, g_wrong, g_execute, p_laser, p_plan, p_execute;
  for (const auto& a : picks) {
    const std::string f = a.value("failure", "");
    const json& st = a["stages"];
    g_laser.trials++, g_laser.successes += f == "detect_laser";
    g_grasp.trials++, g_grasp.successes += f == "detect_grasp";
    if (st.contains("filter_grasps")) {
      g_plan.trials++, g_plan.successes += f == "ik_planning";
      g_wrong.trials++, g_wrong.successes += f == "wrong_object";
    }
    if (st.contains("execute") && f != "wrong_object") g_execute.trials++, g_execute.successes += f == "execute";
  }
  for (const auto& a : places) {
    const std::string f = a.value("failure", "");
    if (f == "cancelled") continue;  // no free spot to point at: not the system's attempt
    p_laser.trials++, p_laser.successes += f == "detect_laser";
    if (a.value("laser_detected", false)) p_plan.trials++, p_plan.successes += f == "ik_planning";
    if (a["stages"].contains("execute")) p_execute.trials++, p_execute.successes += f == "execute";
  }
  int moved_tasks = 0;
  for (const auto& t : tasks(attempts)) {
    bool moved = false;
    for (const json* a : t) moved = moved || a->value("phase", "") == "move_pick";
    moved_tasks += moved;
  }
  const RateTable table5 = rateTable({
      {"Task SR", "task_sr", task, "96.4% (81/84)", 0.964, "Task SR"},
      {"grasping: detect laser failure", "grasp_detect_laser", g_laser, "2.0% (3/150)", 0.02, "g: laser"},
      {"grasping: detect grasp failure", "grasp_detect_grasp", g_grasp, "8.0% (12/150)", 0.08, "g: grasp"},
      {"grasping: IK/planning failure", "grasp_ik_planning", g_plan, "20.0% (27/135)", 0.2, "g: plan"},
      {"grasping: wrong object failure", "grasp_wrong_object", g_wrong, "0.0% (0/135)", 0.0, ""},
      {"grasping: execute failure", "grasp_execute", g_execute, "12.0% (13/108)", 0.12, "g: execute"},
      {"placing: detect laser failure", "place_detect_laser", p_laser, "1.0% (1/104)", 0.01, "p: laser"},
      {"placing: IK/planning failure", "place_ik_planning", p_plan, "7.8% (8/103)", 0.078, "p: plan"},
      {"placing: execute failure", "place_execute", p_execute, "3.2% (3/95)", 0.032, "p: execute"}});
  std::string md = "## Table 5: pick-and-place in situ (8.3), with 95% Wilson intervals\n\n"
                   "| | twin | paper (real robot) |\n|---|---|---|\n" + table5.md;
  char b[256];
  std::snprintf(b, sizeof b, "\nTasks where the user first moved a neighbour aside: %d of %d (paper: 13 of 81 successful).\n",
                moved_tasks, task.trials);
  md += b;
  const std::string csv5 = table5.csv;

  // Table 6: timing, grasping and placing apart; the task total over successful tasks, every
  // attempt of the task counted (neighbour moves included), driving not.
  const Timing grasping = timingTable(picks, {8.3, 6.0, 3.7, 4.9, 10.0, 17.1, 53.3});
  const Timing placing = timingTable(places, {9.5, 4.7, -1, -1, 1.1, 15.6, 35.1});
  double task_total = 0, driving = 0;
  int done = 0, driven = 0;
  for (const auto& t : tasks(attempts)) {
    double sum = 0, d = 0;
    bool ok = false;
    for (const json* a : t) sum += a->value("twin_s", 0.0), d += a->value("driving_twin_s", 0.0), ok = ok || a->value("task_success", false);
    driving += d, ++driven;
    if (ok) task_total += sum, ++done;
  }
  if (done) task_total /= done;
  if (driven) driving /= driven;
  md += "\n## Table 6: timing of pick-and-place in situ (s), mean over successful stages\n\n### grasping\n\n" + grasping.md;
  md += "\n(paper: selection 2.5 s + planning 7.5 s in the planning row)\n\n### placing\n\n" + placing.md;
  std::snprintf(b, sizeof b, "\n| task total (successful, driving excluded) | %.1f s | paper 129.9 s |\n| driving per task (to the object and to the target) | %.1f s | |\n",
                task_total, driving);
  md += b;
  std::ofstream(out / "table5.csv") << csv5;
  std::ofstream(out / "table6.csv") << "phase," << grasping.csv.substr(0, grasping.csv.find('\n') + 1)
                                    << prefixRows("grasping", grasping.csv) << prefixRows("placing", placing.csv);
  writeRateChart(out / "rates.png", "Pick-and-place in situ (8.3): task success and failure rates, twin and paper",
                 table5.bars);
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
  const std::string md = protocol == "selection" ? selectionReport(attempts, out)
                         : protocol == "insitu"  ? insituReport(attempts, out)
                         : protocol == "pnp"     ? pnpReport(attempts, out)
                                                 : isolationReport(attempts, out);
  std::ofstream(out / "tables.md") << md;
  return md;
}

namespace {

/// Per task (8.2, 8.3): its attempts' successes and trials of one rate.
using Clusters = std::vector<Rate>;

/// The variance of a rate's estimate sum(y) / sum(n) over clusters of attempts: the
/// cluster-robust (sandwich) form k / (k - 1) * sum (y_i - p n_i)^2 / N^2. Attempts of one task
/// are chained (a retry follows a failure on the same object, in the same place; a neighbour's
/// move changes the scene), so they are not independent draws; one attempt per cluster gives
/// the binomial p (1 - p) / N back, up to k / (k - 1).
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

/// One-sided test for a drop from `base` to `now`: the two-proportion z-test, or with clusters
/// (both given) the z of the difference over the two clustered variances.
RegressionRow compare(const std::string& rate, const Rate& base, const Rate& now, const Clusters* base_tasks = nullptr,
                      const Clusters* now_tasks = nullptr) {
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
      const double pooled = static_cast<double>(base.successes + now.successes) / (base.trials + now.trials);
      se = std::sqrt(pooled * (1 - pooled) * (1.0 / base.trials + 1.0 / now.trials));
    }
    const double z = se > 0 ? (base.value() - now.value()) / se : 0;  // > 0: a drop
    row.p_value = se > 0 ? 0.5 * std::erfc(z / std::sqrt(2.0)) : (now.value() < base.value() ? 0.0 : 0.5);
    row.dropped = row.p_value < 0.05 && now.value() < base.value();
  }
  return row;
}

/// Detect SR's and Grasp SR's counts per task.
std::pair<Clusters, Clusters> perTask(const std::vector<json>& attempts) {
  Clusters detect, grasp;
  for (const auto& task : tasks(attempts)) {
    Rates r;
    for (const json* a : task) tally(r, *a);
    detect.push_back(r.detect), grasp.push_back(r.grasp);
  }
  return {detect, grasp};
}

}  // namespace

std::vector<RegressionRow> regress(const std::filesystem::path& base, const std::filesystem::path& now) {
  const auto base_attempts = readAttempts(base), now_attempts = readAttempts(now);
  const std::string protocol = protocolOf(base_attempts, base);
  if (protocolOf(now_attempts, now) != protocol)
    throw std::runtime_error(now.string() + ": a " + protocolOf(now_attempts, now) + " run, but " + base.string() +
                             " is a " + protocol + " run: regress compares runs of one protocol");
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
    for (const auto& [name, ra, rb] : {std::tuple{"Detect SR", a.detect, b.detect}, std::tuple{"Grasp SR", a.grasp, b.grasp}})
      rows.push_back(compare(name + suffix, ra, rb));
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
  for (const auto& r : rows)
    if (r.clustered) {
      s += "\nDetect SR and Grasp SR: the variance over tasks (a task's attempts are chained, not "
           "independent; cluster-robust z-test); Task SR: the two-proportion z-test.\n";
      break;
    }
  return s;
}

}  // namespace scooter::experiment
