#include "scooter/experiment/causes.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <stdexcept>

namespace scooter::experiment {
namespace {

using nlohmann::json;

/// A rejection reason's kind: the words before its colon ("collision at the grasp").
std::string kind(const std::string& reason) { return reason.substr(0, reason.find(':')); }

/// The most frequent kind of reason in a {reason: count} object, or "".
std::string mostFrequentKind(const json& reasons) {
  std::map<std::string, int> count;
  for (const auto& [reason, n] : reasons.items()) count[kind(reason)] += n.get<int>();
  std::string best;
  int most = 0;
  for (const auto& [k, n] : count)
    if (n > most) most = n, best = k;
  return best;
}

bool isPickLine(const AttemptLine& a) {
  const std::string& phase = a.phase();
  return phase.empty() || phase == "pick" || phase == "move_pick";
}

/// The cause of an execute failure of a pick, from its steps.
std::string executeCause(const json& t, const AttemptLine& a) {
  const json& steps = t.at("steps");
  int close = -1;
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (steps[i].at("step") == "close") {
      close = static_cast<int>(i);
      break;
    }
  const int before = close < 0 ? static_cast<int>(steps.size()) : close;
  for (int i = 0; i < before; ++i) {
    const json& s = steps[i];
    if (s.at("tilted_deg").get<double>() > 20)
      return "pushed over during the " + s.at("step").get<std::string>();
    if (s.at("moved_m").get<double>() > 0.02)
      return "pushed during the " + s.at("step").get<std::string>();
  }
  if (close < 0)
    return steps.empty() ? "no step ran"
                         : "stopped short in the " + steps.back().at("step").get<std::string>();
  const json& pads = steps[close].at("pads");
  if (pads[0].get<int>() + pads[1].get<int>() == 0) return "closed on nothing";
  if (pads[0].get<int>() == 0 || pads[1].get<int>() == 0) return "closed on one finger only";
  if (!t.at("left_hand").is_null())
    return "lost during the " + t["left_hand"].at("step").get<std::string>();
  if (a.detail.find(':') != std::string::npos && !a.detail.empty())
    return "stopped short in the " + a.detail.substr(0, a.detail.find(':'));
  const std::string end = t.value("end_on", "");
  return "held to the release, came to rest on " + (end.empty() ? "nothing" : end);
}

std::string causeOf(const AttemptLine& a, const json* t, const json* first) {
  const std::string& f = a.failure;
  if (f == "simulation") return "the physics diverged";
  if (f == "cancelled") return "the user gave up (" + a.detail + ")";
  if (f == "driving") return "the twin's drive did not arrive";
  if (f == "no_free_spot") return "the twin's target surface had no free spot";
  if (!t) return "no trace";
  if (first && isPickLine(a) && t->value("start_on", "") != first->value("start_on", ""))
    return "retry at an object no longer on its surface (on " + t->value("start_on", "?") + ")";
  if (a.pnp && !isPickLine(a)) {
    // The place's reason without its numbers: "on table31 but 0.0507 m from the spot" is "on
    // table31 but off the spot"; a planner's reason up to its parenthesis.
    std::string why = a.pnp->place_detail.value_or(a.detail.empty() ? f : a.detail);
    if (const auto but = why.find(" but ");
        but != std::string::npos && why.find("from the spot") != std::string::npos)
      why = why.substr(0, but) + " but off the spot";
    if (const auto paren = why.find(" ("); paren != std::string::npos) why = why.substr(0, paren);
    return "place: " + why;
  }
  if (f == "detect_laser") return "no laser spot found";
  if (f == "detect_grasp") {
    if (t->at("points").at("segment").get<int>() == 0) return "empty segment";
    if (t->at("grasps").at("candidates").get<int>() == 0)
      return "no grasp candidate on the segment";
    return "the grasp detector failed";
  }
  if (f == "ik_planning") {
    if (t->at("grasps").at("reachable").get<int>() == 0)
      return "no reachable grasp (mostly " + mostFrequentKind(t->at("filter_rejections")) + ")";
    const std::string plan = mostFrequentKind(t->at("plan_rejections"));
    return "no plan for the reachable grasps" + (plan.empty() ? "" : " (mostly " + plan + ")");
  }
  if (f == "wrong_object") return "the grasp was not on the target";
  if (f == "execute") return executeCause(*t, a);
  return f;
}

}  // namespace

std::map<std::pair<int, int>, json> readTrace(const std::filesystem::path& trace_file) {
  std::map<std::pair<int, int>, json> traces;
  std::ifstream in(trace_file);
  int number = 0;
  for (std::string text; std::getline(in, text);) {
    ++number;
    if (text.empty()) continue;
    json j = json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("trial") || !j.contains("attempt"))
      throw std::runtime_error(trace_file.string() + ":" + std::to_string(number) +
                               ": not a trace line (a JSON object with trial and attempt)");
    if (!j["trial"].is_number_integer() || !j["attempt"].is_number_integer())
      throw std::runtime_error(trace_file.string() + ":" + std::to_string(number) +
                               ": trial and attempt must be integers");
    const std::pair<int, int> key{j["trial"].get<int>(), j["attempt"].get<int>()};
    traces[key] = std::move(j);
  }
  return traces;
}

std::vector<CauseRow> failureCauses(const std::vector<AttemptLine>& attempts,
                                    const std::filesystem::path& trace_file) {
  const std::map<std::pair<int, int>, json> traces = readTrace(trace_file);
  // The first pick attempt at each target of a trial: where the object stood to begin with.
  std::map<std::pair<int, std::string>, const json*> first;
  for (const auto& a : attempts) {
    const auto it = traces.find({a.trial, a.attempt});
    if (it != traces.end() && isPickLine(a)) first.insert({{a.trial, a.target}, &it->second});
  }
  std::map<std::pair<std::string, std::string>, CauseRow> rows;
  for (const auto& a : attempts) {
    if (a.grasp_success || a.failure == "none") continue;
    const auto it = traces.find({a.trial, a.attempt});
    const json* t = it == traces.end() ? nullptr : &it->second;
    const auto f = first.find({a.trial, a.target});
    const json* start = f == first.end() || f->second == t ? nullptr : f->second;
    const std::string cause = causeOf(a, t, start);
    CauseRow& row = rows[{a.failure, cause}];
    if (row.count++ == 0) {
      row.failure = a.failure;
      row.cause = cause;
      row.example_trial = a.trial;
      row.example_attempt = a.attempt;
    }
    if (static_cast<int>(row.examples.size()) < kCauseExamples)
      row.examples.push_back({a.trial, a.attempt});
  }
  std::vector<CauseRow> out;
  for (auto& [key, row] : rows) out.push_back(std::move(row));
  std::stable_sort(out.begin(), out.end(), [](const CauseRow& x, const CauseRow& y) {
    return x.failure != y.failure ? x.failure < y.failure : x.count > y.count;
  });
  return out;
}

std::string causeTable(const std::vector<CauseRow>& rows) {
  std::string md = "| Failure | Cause (from the trace) | Attempts | Example (trial, attempt) |\n";
  md += "|---|---|---:|---|\n";
  for (const auto& r : rows)
    md += "| " + r.failure + " | " + r.cause + " | " + std::to_string(r.count) + " | " +
          std::to_string(r.example_trial) + ", " + std::to_string(r.example_attempt) + " |\n";
  return md;
}

}  // namespace scooter::experiment
