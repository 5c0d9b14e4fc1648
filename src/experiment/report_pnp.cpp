#include <algorithm>
#include <cstdio>
#include <map>

#include "report_tables.hpp"
#include "scooter/common/durable_file.hpp"

// Protocol 8.3's tables (DESIGN §4): Table 5, its retry curve, the twin's own failures and the
// neighbours moved, and Table 6.

namespace scooter::experiment {
namespace {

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

std::vector<AttemptLine> phase(const std::vector<AttemptLine>& attempts, const char* name) {
  std::vector<AttemptLine> out;
  for (const auto& a : attempts)
    if (a.phase() == name) out.push_back(a);
  return out;
}

/// The twin's own failures (a drive that did not arrive, no free spot): never the stack's.
bool twinFailure(const std::string& failure) {
  return failure == "driving" || failure == "no_free_spot";
}

/// Table 5's rates over the paper's denominators (its counts: laser and grasp detection over
/// every grasping attempt, IK/planning and wrong object over those that got grasps, execute over
/// those executed on the target; placing: laser over every place attempt, IK/planning over those
/// with a spot, execute over those executed).
RateTable pnpFailureTable(const std::vector<AttemptLine>& attempts,
                          const std::vector<AttemptLine>& picks,
                          const std::vector<AttemptLine>& places) {
  const Rate task = taskRate(attempts);
  Rate g_laser, g_grasp, g_plan, g_wrong, g_execute, p_laser, p_plan, p_execute;
  for (const auto& a : picks) {
    const std::string& f = a.failure;
    if (twinFailure(f)) continue;  // the robot was not given its chance
    g_laser.trials++, g_laser.successes += f == "detect_laser";
    g_grasp.trials++, g_grasp.successes += f == "detect_grasp";
    if (a.stages.count("filter_grasps")) {
      g_plan.trials++, g_plan.successes += f == "ik_planning";
      g_wrong.trials++, g_wrong.successes += f == "wrong_object";
    }
    if (a.stages.count("execute") && f != "wrong_object")
      g_execute.trials++, g_execute.successes += f == "execute";
  }
  for (const auto& a : places) {
    const std::string& f = a.failure;
    if (f == "cancelled" || twinFailure(f)) continue;  // not the system's attempt
    p_laser.trials++, p_laser.successes += f == "detect_laser";
    if (a.laser_detected) p_plan.trials++, p_plan.successes += f == "ik_planning";
    if (a.stages.count("execute")) p_execute.trials++, p_execute.successes += f == "execute";
  }
  // How near the spot the placed objects came to rest (the paper's success is on the surface).
  Rate near_spot;
  for (const auto& a : places)
    if (a.pnp && a.pnp->place_success.value_or(false))
      near_spot.trials++,
          near_spot.successes += a.pnp->place_error_m.value_or(1e9) <= kPlaceSpotRadius_m;
  return rateTable({{"Task SR", "task_sr", task, paper::kPnpTask, "Task SR"},
                    {"placed within 5 cm of the spot (of the placed)", "place_near_spot", near_spot,
                     std::nullopt, ""},
                    {"grasping: detect laser failure", "grasp_detect_laser", g_laser,
                     paper::kPnpGraspLaser, "g: laser"},
                    {"grasping: detect grasp failure", "grasp_detect_grasp", g_grasp,
                     paper::kPnpGraspDetect, "g: grasp"},
                    {"grasping: IK/planning failure", "grasp_ik_planning", g_plan,
                     paper::kPnpGraspPlan, "g: plan"},
                    {"grasping: wrong object failure", "grasp_wrong_object", g_wrong,
                     paper::kPnpGraspWrongObject, ""},
                    {"grasping: execute failure", "grasp_execute", g_execute,
                     paper::kPnpGraspExecute, "g: execute"},
                    {"placing: detect laser failure", "place_detect_laser", p_laser,
                     paper::kPnpPlaceLaser, "p: laser"},
                    {"placing: IK/planning failure", "place_ik_planning", p_plan,
                     paper::kPnpPlacePlan, "p: plan"},
                    {"placing: execute failure", "place_execute", p_execute,
                     paper::kPnpPlaceExecute, "p: execute"}});
}

/// Whether a task succeeded (its last line says so).
bool taskSucceeded(const std::vector<const AttemptLine*>& task) {
  for (const AttemptLine* a : task)
    if (a->taskDone() && *a->task->task_success) return true;
  return false;
}

/// The neighbours moved aside: tasks with a move before the first trigger (the user's rule),
/// with one after a failed trigger, with either, and the successful tasks with either (the
/// paper's count: 13 of its 81 successes).
struct MovedTasks {
  int before = 0, after = 0, any = 0, successful = 0;
};
MovedTasks movedTasks(const std::vector<AttemptLine>& attempts) {
  MovedTasks m;
  for (const auto& t : tasks(attempts)) {
    bool before = false, after = false, picked = false;
    for (const AttemptLine* a : t) {
      picked = picked || a->phase() == "pick";
      if (a->phase() == "move_pick") (picked ? after : before) = true;
    }
    m.before += before, m.after += after, m.any += before || after;
    m.successful += (before || after) && taskSucceeded(t);
  }
  return m;
}

/// Table 5's retry curve: the Task SR had the user stopped after n triggers of each half (n
/// picks of the task's object, n places), n = 1 .. the most any task took; and the tasks the
/// twin ended (driving, no free spot), counted failed above. Markdown.
std::string retryCurve(const std::vector<AttemptLine>& attempts) {
  const auto all = tasks(attempts);
  int most = 1;
  std::map<std::string, int> twin_ended;
  std::vector<int> needed;  // per successful task: the triggers of its busier half
  for (const auto& t : all) {
    int picks = 0, places = 0;
    for (const AttemptLine* a : t) {
      picks += a->phase() == "pick", places += a->phase() == "place";
      if (twinFailure(a->failure)) twin_ended[a->failure]++;
    }
    most = std::max({most, picks, places});
    if (taskSucceeded(t)) needed.push_back(std::max(picks, places));
  }
  std::string md =
      "\nTask SR after n triggers (the user stopping after n picks and n places of the task's "
      "object; the retries' share of the Task SR):\n\n| triggers |";
  std::string rule = "|---|", row = "| Task SR |";
  for (int n = 1; n <= most; ++n) {
    Rate r;
    r.trials = static_cast<int>(all.size());
    r.successes = static_cast<int>(
        std::count_if(needed.begin(), needed.end(), [&](int k) { return k <= n; }));
    md += " " + std::to_string(n) + " |", rule += "---|", row += " " + percent(r) + " |";
  }
  md += "\n" + rule + "\n" + row + "\n";
  md +=
      "\nTasks the twin ended (not the robot's failures; counted failed in the Task SR, left out "
      "of the failure rates): drives that did not arrive " +
      std::to_string(twin_ended["driving"]) + ", target surfaces with no free spot " +
      std::to_string(twin_ended["no_free_spot"]) + ".\n";
  return md;
}

/// Table 6: timing, grasping and placing apart; the task total over successful tasks, every
/// attempt of the task counted (neighbour moves included), driving not. Writes table6.csv and
/// returns the Markdown.
std::string pnpTimingTable(const std::vector<AttemptLine>& attempts,
                           const std::vector<AttemptLine>& picks,
                           const std::vector<AttemptLine>& places,
                           const std::filesystem::path& out) {
  const Timing grasping = timingTable(picks, paper::kPnpGraspTiming);
  const Timing placing = timingTable(places, paper::kPnpPlaceTiming);
  double task_total = 0, driving = 0;
  int done = 0, driven = 0;
  for (const auto& t : tasks(attempts)) {
    double sum = 0, d = 0;
    for (const AttemptLine* a : t) sum += a->twin_s, d += drivingSeconds(*a);
    driving += d, ++driven;
    if (taskSucceeded(t)) task_total += sum, ++done;
  }
  if (done) task_total /= done;
  if (driven) driving /= driven;
  std::string md;
  char b[256];
  md +=
      "\n## Table 6: timing of pick-and-place in situ (s), mean over successful stages\n\n### "
      "grasping\n\n" +
      grasping.md;
  md += "\n(paper: selection 2.5 s + planning 7.5 s in the planning row)\n\n### placing\n\n" +
        placing.md;
  std::snprintf(b, sizeof b,
                "\n| task total (successful, driving excluded) | %.1f s | paper %.1f s |\n| "
                "driving per task (to the object and to the target) | %.1f s | |\n",
                task_total, paper::kPnpTaskTotal_s, driving);
  md += b;
  durable::replaceFile(out / "table6.csv", "phase," +
                                               grasping.csv.substr(0, grasping.csv.find('\n') + 1) +
                                               prefixRows("grasping", grasping.csv) +
                                               prefixRows("placing", placing.csv));
  return md;
}

}  // namespace

ProtocolTables pnpReport(const std::vector<AttemptLine>& attempts,
                         const std::filesystem::path& out) {
  const std::vector<AttemptLine> picks = phase(attempts, "pick"), places = phase(attempts, "place");
  const Rate task = taskRate(attempts);
  const RateTable table5 = pnpFailureTable(attempts, picks, places);
  std::string md =
      "## Table 5: pick-and-place in situ (8.3), with 95% Wilson intervals\n\n"
      "| | twin | paper (real robot) |\n|---|---|---|\n" +
      table5.md;
  md += retryCurve(attempts);
  const MovedTasks moved = movedTasks(attempts);
  char b[512];
  std::snprintf(b, sizeof b,
                "\nTasks where the user moved a neighbour aside: %d of %d (before the first "
                "trigger, the neighbour in the hand's way: %d; after a failed trigger: %d); of "
                "the %d successful tasks, %d (paper: %d of %d successful).\n",
                moved.any, task.trials, moved.before, moved.after, task.successes, moved.successful,
                paper::kPnpMovedNeighbour.successes, paper::kPnpMovedNeighbour.trials);
  md += b;
  md += pnpTimingTable(attempts, picks, places, out);
  durable::replaceFile(out / "table5.csv", table5.csv);
  md += "\nChart: rates.png (bars: the twin with 95% intervals; lines: the paper).\n";
  return {md, "Pick-and-place in situ (8.3): task success and failure rates, twin and paper",
          table5.bars};
}

}  // namespace scooter::experiment
