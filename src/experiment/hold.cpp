// The hold test (hold.hpp): each object and pose a case, run on --jobs workers as the protocols'
// trials are, the case's measure read from its attempt's trace.
#include "scooter/experiment/hold.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "scooter/common/durable_file.hpp"
#include "scooter/common/folder_lock.hpp"
#include "scooter/experiment/placement.hpp"
#include "scooter/wire/seed.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;

json toJson(const HoldResult& r) {
  json j = {{"object", r.object},       {"pose", r.lying ? "lying" : "upright"},
            {"outcome", r.outcome},     {"passed", r.passed()},
            {"in_basket", r.in_basket}, {"score", r.score}};
  if (r.outcome == "held")
    j["slip"] = {{"m", r.slip_m}, {"deg", r.slip_deg}, {"gave_way", r.gave_way}};
  if (!r.lost_during.empty()) j["lost_during"] = r.lost_during;
  if (!r.failure.empty()) j["failure"] = r.failure;
  if (!r.detail.empty()) j["detail"] = r.detail;
  return j;
}

/// One case: the object alone at the table's middle, the stack's pick-and-drop, its trace read.
HoldResult holdCase(const RunContext& run, Worker& worker, const AloneCase& c) {
  const std::string& object = c.object;
  const bool lying = c.lying;
  std::uint64_t seed = 0;
  twin::World& world = placeAlone(run, worker, c, &seed);
  TrialRig rig(run, worker, seed);
  const JudgedAttempt attempt =
      pickAndDrop(world, rig, object, wire::deriveSeed(seed, 100), workflow::Selection::kAutomatic);
  HoldResult r;
  r.object = object;
  r.lying = lying;
  r.in_basket = attempt.judgement.grasped;
  if (attempt.record.selected) r.score = std::round(1e4 * attempt.record.selected->score) / 1e4;
  json trace = json::parse(attempt.trace.value());
  trace["object"] = object;  // keyed as trace.jsonl's lines are
  trace["pose"] = lying ? "lying" : "upright";
  r.trace = trace.dump();
  if (trace.contains("hold") && !trace["hold"].is_null()) {
    r.outcome = "held";
    r.slip_m = trace["hold"]["slip_m"].get<double>();
    r.slip_deg = trace["hold"]["slip_deg"].get<double>();
    r.gave_way = trace["hold"].value("gave_way", 0);
  } else if (!trace["left_hand"].is_null()) {
    r.outcome = "lost";
    r.lost_during = trace["left_hand"]["step"].get<std::string>();
  } else {
    // Closed on it (a pad touched it after the close) but no release came: the execution stopped
    // with it in the hand.
    bool closed_on_it = false;
    for (const auto& step : trace["steps"])
      if (step["step"] == "close")
        closed_on_it = step["pads"][0].get<int>() + step["pads"][1].get<int>() > 0;
    r.outcome = closed_on_it ? "stopped" : "not picked";
  }
  if (attempt.judgement.failure != workflow::Failure::kNone) {
    r.failure = workflow::name(attempt.judgement.failure);
    r.detail = attempt.record.detail;
  }
  return r;
}

}  // namespace

std::vector<HoldResult> runHoldTest(const HoldOptions& options,
                                    const std::function<void(const std::string&)>& progress) {
  if (options.out.empty()) throw std::invalid_argument("hold: --out is required");
  if (!options.upright && !options.lying)
    throw std::invalid_argument("--poses names no pose (upright, lying)");
  ProtocolOptions protocol;
  protocol.seed = options.seed;
  protocol.jobs = options.jobs;
  protocol.params = options.params;
  protocol.out = options.out;
  protocol.trace = true;
  protocol = validated(protocol);  // the jobs' range, 8.1's scene
  auto catalogue = twin::ObjectCatalogue::loadDefault();
  const std::vector<AloneCase> cases =
      aloneCases(catalogue, options.objects, options.upright, options.lying);
  auto scene = twin::SceneModel::load(protocol.scene, catalogue.objects());
  const RunContext run{
      protocol, std::move(catalogue),      std::move(scene), motion::Kinematics::loadDefault(),
      nullptr,  loadStackParams(protocol), OracleSet{}};

  const durable::FolderLock folder_lock(options.out);  // one writer per results folder
  const std::filesystem::path lines = options.out / "hold.jsonl";
  durable::replaceFile(lines, "");
  durable::AppendFile file(lines);
  std::vector<HoldResult> results(cases.size());
  std::vector<int> pending(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) pending[i] = static_cast<int>(i);
  std::mutex mujoco_mutex, write_mutex;
  std::vector<std::unique_ptr<Worker>> workers(protocol.jobs);
  int done = 0;
  runTrials(pending, protocol.jobs, [&](int i, int thread) {
    if (!workers[thread]) workers[thread] = std::make_unique<Worker>(run, mujoco_mutex);
    HoldResult r = holdCase(run, *workers[thread], cases[i]);
    std::lock_guard<std::mutex> lock(write_mutex);
    file.append(toJson(r).dump() + "\n");
    char line[160];
    std::snprintf(line, sizeof line, "[%d/%zu] %s %s: %s", ++done, cases.size(), r.object.c_str(),
                  r.lying ? "lying" : "upright", r.outcome.c_str());
    std::string what = line;
    if (r.outcome == "held") {
      std::snprintf(line, sizeof line, " %.1f mm %.1f deg%s", 1e3 * r.slip_m, r.slip_deg,
                    r.passed() ? "" : " (over the limit)");
      what += line;
    }
    if (!r.lost_during.empty()) what += " during the " + r.lost_during;
    if (!r.failure.empty()) what += " (" + r.failure + ")";
    progress(what);
    results[i] = std::move(r);
  });
  std::string sorted, traces;
  for (const auto& r : results) {
    sorted += toJson(r).dump() + "\n";
    traces += r.trace + "\n";
  }
  durable::replaceFile(lines, sorted);
  durable::replaceFile(options.out / "trace.jsonl", traces);
  durable::replaceFile(options.out / "hold.md", holdTable(results, options));
  return results;
}

std::string holdTable(const std::vector<HoldResult>& results, const HoldOptions& options) {
  std::ostringstream md;
  md << "# Hold test\n\n"
     << "`scooter-twin hold --seed " << options.seed << "`: each object alone at the middle of "
     << "the 46 cm table, picked by the stack and carried over the basket; slip is the object's "
     << "displacement in the hand from the close to the release (pass: at most "
     << 1e3 * kHoldSlipLimit_m << " mm and " << kHoldSlipLimit_deg << " deg).\n\n"
     << "| object | pose | outcome | slip, mm | slip, deg | friction gave way | score | in the "
        "basket |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  int held = 0, passed = 0, lost = 0, picked = 0;
  char cell[64];
  for (const auto& r : results) {
    md << "| " << r.object << " | " << (r.lying ? "lying" : "upright") << " | ";
    if (r.outcome == "held") {
      ++held, ++picked;
      passed += r.passed();
      md << (r.passed() ? "held" : "held, slipped");
      std::snprintf(cell, sizeof cell, " | %.1f | %.1f | %d", 1e3 * r.slip_m, r.slip_deg,
                    r.gave_way);
      md << cell;
    } else if (r.outcome == "lost") {
      ++lost, ++picked;
      md << "lost during the " << r.lost_during << " | - | - | -";
    } else if (r.outcome == "stopped") {
      ++picked;
      md << "stopped in the hand (" << r.failure << ") | - | - | -";
    } else {
      md << "not picked (" << r.failure << ") | - | - | -";
    }
    std::snprintf(cell, sizeof cell, " | %.2f | %s |\n", r.score, r.in_basket ? "yes" : "no");
    md << cell;
  }
  md << "\nOf " << results.size() << " cases, " << picked << " closed on the object: " << held
     << " still in the hand at the release (" << passed << " within the limits), " << lost
     << " lost before it, " << picked - held - lost << " stopped with it in the hand.\n";
  return md.str();
}

}  // namespace scooter::experiment
