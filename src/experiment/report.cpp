#include "scooter/experiment/report.hpp"
#include "scooter/experiment/causes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "report_tables.hpp"
#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/chart.hpp"
#include "scooter/experiment/paper_results.hpp"
#include "scooter/experiment/protocols.hpp"
#include "scooter/experiment/statistics.hpp"
#include "scooter/experiment/wall_time.hpp"

namespace scooter::experiment {

std::vector<AttemptLine> readRun(const std::filesystem::path& dir) {
  const std::filesystem::path file =
      std::filesystem::is_directory(dir) ? dir / "attempts.jsonl" : dir;
  if (!std::filesystem::exists(file))
    throw std::runtime_error(file.string() +
                             ": cannot read (expected a results directory with attempts.jsonl)");
  std::vector<AttemptLine> attempts = readAttempts(file);
  if (attempts.empty()) throw std::runtime_error(file.string() + ": no attempts");
  const std::string& p = attempts.front().protocol;
  for (const auto& a : attempts)
    if (a.protocol != p)
      throw std::runtime_error(file.string() + ": mixes protocols " + p + " and " + a.protocol);
  if (!findProtocol(p))
    throw std::runtime_error(file.string() + ": unknown protocol '" + p + "' (" + protocolList() +
                             ")");
  return attempts;
}

double drivingSeconds(const AttemptLine& a) { return a.task ? a.task->driving_twin_s : 0.0; }

Timing timingTable(const std::vector<AttemptLine>& attempts, const paper::StageSeconds& paper) {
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
        const auto it = a.stages.find(s);
        if (it == a.stages.end() || !it->second.ok) {
          all = false;
          break;
        }
        c += it->second.compute_s;
        t += it->second.twin_s;
      }
      if (!all) continue;
      compute += c, twin += t, ++n;
    }
    if (n) compute /= n, twin /= n;
    if (paper[k] < 0) {
      if (!n) continue;  // a stage this kind of attempt does not have
      std::snprintf(b, sizeof b, "| %s | %.2f | %.1f | n.a. |\n", rows[k].label, compute, twin);
    } else {
      std::snprintf(b, sizeof b, "| %s | %.2f | %.1f | %.1f |\n", rows[k].label, compute, twin,
                    paper[k]);
    }
    out.md += b;
    std::snprintf(b, sizeof b, "%s,%.4f,%.4f,%d,%.1f\n", rows[k].label, compute, twin, n, paper[k]);
    out.csv += b;
  }
  double compute = 0, twin = 0;
  int n = 0;
  for (const auto& a : attempts)
    if (a.grasp_success) compute += a.compute_s, twin += a.twin_s, ++n;
  if (n) compute /= n, twin /= n;
  std::snprintf(b, sizeof b, "| attempt (successful) | %.2f | %.1f | %.1f |\n", compute, twin,
                paper[6]);
  out.md += b;
  std::snprintf(b, sizeof b, "attempt,%.4f,%.4f,%d,%.1f\n", compute, twin, n, paper[6]);
  out.csv += b;
  return out;
}

RateTable rateTable(const std::vector<RateRow>& rows) {
  RateTable t;
  t.csv = "rate,count,trials,value,ci_low,ci_high,paper\n";
  char b[256];
  for (const auto& r : rows) {
    t.md += std::string("| ") + r.label + " | " + percent(r.twin) + " | " +
            (r.paper ? r.paper->text() : "n.a.") + " |\n";
    std::snprintf(b, sizeof b, "%s,%d,%d,%.4f,%.4f,%.4f,", r.key, r.twin.successes, r.twin.trials,
                  r.twin.value(), r.twin.low(), r.twin.high());
    t.csv += b;
    if (r.paper) std::snprintf(b, sizeof b, "%.3f", r.paper->value()), t.csv += b;
    t.csv += "\n";
    if (*r.chart)
      t.bars.push_back(
          {r.chart, r.twin, r.paper ? std::optional<double>(r.paper->value()) : std::nullopt});
  }
  return t;
}

namespace {

ProtocolTables isolationReport(const std::vector<AttemptLine>& attempts,
                               const std::filesystem::path& out) {
  const Rates r = rates(attempts);
  std::string md =
      "## Table 1: isolation (8.1), success rates with 95% Wilson intervals\n\n"
      "| rate | twin | paper (real robot) |\n|---|---|---|\n";
  md += "| Detect SR | " + percent(r.detect) + " | " + paper::kIsolationDetect.text() + " |\n";
  md += "| Grasp SR | " + percent(r.grasp) + " | " + paper::kIsolationGrasp.text() + " |\n";
  std::string csv1 = "rate,successes,trials,value,ci_low,ci_high,paper\n";
  char b[256];
  std::snprintf(b, sizeof b,
                "detect_sr,%d,%d,%.4f,%.4f,%.4f,%.3f\ngrasp_sr,%d,%d,%.4f,%.4f,%.4f,%.3f\n",
                r.detect.successes, r.detect.trials, r.detect.value(), r.detect.low(),
                r.detect.high(), paper::kIsolationDetect.value(), r.grasp.successes, r.grasp.trials,
                r.grasp.value(), r.grasp.low(), r.grasp.high(), paper::kIsolationGrasp.value());
  csv1 += b;

  const Timing timing = timingTable(attempts, paper::kIsolationTiming);
  md += "\n## Table 2: timing per stage (s), mean over successful stages\n\n" + timing.md;
  const std::string csv2 = timing.csv;
  md +=
      "\nThe twin's user takes no time for the aim and the key presses (the paper excludes the "
      "user's time too). Twin physical time: sensor switching (0.3 s per sensor, two captures), "
      "arm and gripper motion.\n";

  durable::replaceFile(out / "table1.csv", csv1);
  durable::replaceFile(out / "table2.csv", csv2);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return {md,
          "Isolation (8.1): success rates, twin and paper",
          {{"Detect SR", r.detect, paper::kIsolationDetect.value()},
           {"Grasp SR", r.grasp, paper::kIsolationGrasp.value()}}};
}

ProtocolTables insituReport(const std::vector<AttemptLine>& attempts,
                            const std::filesystem::path& out) {
  // Table 3: the task success rate and each failure type over the attempts that could meet it
  // (the paper's denominators: laser and wrong object over all attempts, planning over those
  // with grasps, execution over those executed on the target).
  const Rate task = taskRate(attempts);
  Rate laser, grasp, plan, wrong, execute;
  for (const auto& a : attempts) {
    const std::string& f = a.failure;
    laser.trials++, laser.successes += f == "detect_laser";
    wrong.trials++, wrong.successes += f == "wrong_object";
    if (a.stages.count("segment")) {
      grasp.trials++, grasp.successes += f == "detect_grasp";
      // §8.2: "failed to plan a grasp ... due to a failure in grasp detection, IK solving, or
      // motion planning": the paper's row holds both, over the attempts that saw the laser.
      plan.trials++, plan.successes += f == "detect_grasp" || f == "ik_planning";
    }
    if (a.stages.count("execute") && f != "wrong_object")
      execute.trials++, execute.successes += f == "execute";
  }
  const RateTable table3 = rateTable(
      {{"Task SR", "task_sr", task, paper::kInsituTask, "Task SR"},
       {"Detect laser failure", "detect_laser", laser, paper::kInsituLaser, "laser"},
       {"Plan grasp failure (grasp detection, IK or planning)", "plan_grasp", plan,
        paper::kInsituPlan, "plan"},
       {"of which grasp detection", "detect_grasp", grasp, std::nullopt, ""},
       {"Wrong object failure", "wrong_object", wrong, paper::kInsituWrongObject, "wrong obj."},
       {"Execute grasp failure", "execute_grasp", execute, paper::kInsituExecute, "execute"}});
  std::string md =
      "## Table 3: grasping in situ (8.2), with 95% Wilson intervals\n\n"
      "| | twin | paper (real robot) |\n|---|---|---|\n" +
      table3.md;
  const std::string csv3 = table3.csv;
  char b[256];

  // Table 4: timing, with driving and the task totals.
  const Timing timing = timingTable(attempts, paper::kInsituTiming);
  double driving = 0, system_total = 0;
  int driven = 0, done = 0;
  for (const auto& t : tasks(attempts)) {
    double d = 0, sum = 0;
    bool ok = false;
    for (const AttemptLine* a : t)
      d += drivingSeconds(*a), sum += a->twin_s, ok = ok || a->grasp_success;
    driving += d, ++driven;
    if (ok) system_total += sum + d, ++done;
  }
  if (driven) driving /= driven;
  if (done) system_total /= done;
  md += "\n## Table 4: timing in situ (s), mean over successful stages\n\n" + timing.md;
  std::snprintf(b, sizeof b,
                "| driving (per task) | | %.1f | %.1f |\n| task total (successful: attempts + "
                "driving) | | %.1f | %.1f |\n",
                driving, paper::kInsituDriving_s, system_total, paper::kInsituTaskTotal_s);
  md += b;
  std::string csv4 = timing.csv;
  std::snprintf(b, sizeof b, "driving,,%.4f,%d,%.1f\ntask_total,,%.4f,%d,%.1f\n", driving, driven,
                paper::kInsituDriving_s, system_total, done, paper::kInsituTaskTotal_s);
  csv4 += b;
  std::snprintf(b, sizeof b,
                "\nThe paper's task total of %.1f s is its system task total (69.0 s with the "
                "user's own time); "
                "the twin's user takes no time. Driving: from Start Point 1 to the parking spot, "
                "in physics.\n",
                paper::kInsituTaskTotal_s);
  md += b;
  durable::replaceFile(out / "table3.csv", csv3);
  durable::replaceFile(out / "table4.csv", csv4);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return {md, "In situ (8.2): task success and failure rates, twin and paper", table3.bars};
}

ProtocolTables selectionReport(const std::vector<AttemptLine>& attempts,
                               const std::filesystem::path& out) {
  // Table 7: failure rates per mode over that mode's attempts (one per trial).
  struct Row {
    const char* label;
    const char* failure;
    paper::Count paper_auto, paper_manual;
  };
  const std::vector<Row> rows = {
      {"Wrong object failure", "wrong_object", paper::kSelectionWrongObjectAuto,
       paper::kSelectionWrongObjectManual},
      {"Grasp execution failure", "execute", paper::kSelectionExecuteAuto,
       paper::kSelectionExecuteManual}};
  std::string md =
      "## Table 7: automatic vs manual grasp selection (8.4), failure rates with 95% Wilson "
      "intervals\n\n"
      "| failure | automatic (twin) | automatic (paper) | manual (twin) | manual (paper) |\n"
      "|---|---|---|---|---|\n";
  std::string csv = "failure,mode,count,attempts,value,ci_low,ci_high,paper\n";
  char b[256];
  std::vector<ChartBar> bars;
  for (const auto& row : rows) {
    const Rate a = failureRate(attempts, "auto", row.failure),
               m = failureRate(attempts, "manual", row.failure);
    md += std::string("| ") + row.label + " | " + percent(a) + " | " + row.paper_auto.text() +
          " | " + percent(m) + " | " + row.paper_manual.text() + " |\n";
    for (const auto& [mode, r, published] : {std::tuple{"auto", a, row.paper_auto.value()},
                                             std::tuple{"manual", m, row.paper_manual.value()}}) {
      std::snprintf(b, sizeof b, "%s,%s,%d,%d,%.4f,%.4f,%.4f,%.2f\n", row.failure, mode,
                    r.successes, r.trials, r.value(), r.low(), r.high(), published);
      csv += b;
    }
    const std::string shortname = std::string(row.failure) == "execute" ? "execute" : "wrong obj.";
    bars.push_back({shortname + " auto", a, row.paper_auto.value()});
    bars.push_back({shortname + " manual", m, row.paper_manual.value()});
  }
  // What else happened, twin only (the paper reports the two rows above).
  md +=
      "\nEvery outcome in the twin (the paper reports only the two failures above):\n\n"
      "| outcome | automatic | manual |\n|---|---|---|\n";
  for (const char* f : {"none", "detect_laser", "detect_grasp", "ik_planning", "wrong_object",
                        "execute", "simulation", "cancelled", "driving", "no_free_spot"}) {
    const Rate a = failureRate(attempts, "auto", f), m = failureRate(attempts, "manual", f);
    if (!a.successes && !m.successes) continue;
    md += std::string("| ") + (std::string(f) == "none" ? "in the basket" : f) + " | " +
          percent(a) + " | " + percent(m) + " |\n";
  }
  const Rates ra = rates(attempts, "auto"), rm = rates(attempts, "manual");
  md += "| Detect SR | " + percent(ra.detect) + " | " + percent(rm.detect) + " |\n";
  md += "| Grasp SR | " + percent(ra.grasp) + " | " + percent(rm.grasp) + " |\n";
  durable::replaceFile(out / "table7.csv", csv);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return {md, "Auto vs manual selection (8.4): failure rates, twin and paper", bars};
}

}  // namespace

std::string writeReport(const std::filesystem::path& dir) {
  const auto attempts = readRun(dir);
  const std::filesystem::path out = std::filesystem::is_directory(dir) ? dir : dir.parent_path();
  const std::string& protocol = attempts.front().protocol;
  for (const auto& a : attempts)
    if (a.oracle)
      throw std::runtime_error(
          dir.string() + ": a run with --oracle " + *a.oracle +
          ": its rates are not the stack's, and report puts them beside the paper's real robot "
          "(scripts/ladder tabulates oracle runs against the stack's)");
  ProtocolTables tables;
  switch (protocolNamed(protocol).id) {
    case ProtocolId::kIsolation:
      tables = isolationReport(attempts, out);
      break;
    case ProtocolId::kSelection:
      tables = selectionReport(attempts, out);
      break;
    case ProtocolId::kInsitu:
      tables = insituReport(attempts, out);
      break;
    case ProtocolId::kPnp:
      tables = pnpReport(attempts, out);
      break;
  }
  writeRateChart(out / "rates.png", tables.chart_title, tables.bars);
  writeReportHtml(out, attempts, tables);
  std::string md = tables.md;
  // Runs whose lines carry timing (TimingPart): where a trial's wall time goes.
  if (const auto split = wallTimeSplit(attempts))
    md +=
        "\n## Where a trial's wall time goes (" + split->protocol + ")\n\n" + wallTimeTable(*split);
  if (std::filesystem::exists(out / "trace.jsonl"))
    md += "\n## Failure causes (from trace.jsonl)\n\n" +
          causeTable(failureCauses(attempts, out / "trace.jsonl"));
  durable::replaceFile(out / "tables.md", md);
  return md;
}

}  // namespace scooter::experiment
