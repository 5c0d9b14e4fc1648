#include "scooter/experiment/ladder.hpp"
#include "scooter/experiment/protocols.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "scooter/experiment/causes.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/experiment/statistics.hpp"

namespace scooter::experiment {
namespace {

std::vector<std::string> words(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string w; std::getline(in, w, ',');)
    if (!w.empty()) out.push_back(w);
  return out;
}

bool contains(const std::vector<std::string>& all, const std::vector<std::string>& some) {
  for (const auto& w : some)
    if (std::find(all.begin(), all.end(), w) == all.end()) return false;
  return true;
}

/// The failure counts by (failure, cause), one per rung.
using LadderCauses = std::map<std::pair<std::string, std::string>, std::vector<int>>;

/// The one --oracle of a rung's lines ("" for none); throws when they differ.
std::string ladderRungOracle(const std::filesystem::path& run,
                             const std::vector<AttemptLine>& attempts) {
  const std::string oracle = attempts.front().oracle.value_or("");
  for (const auto& a : attempts)
    if (a.oracle.value_or("") != oracle)
      throw std::runtime_error(run.string() + ": lines with different --oracle");
  return oracle;
}

/// A rung after the first follows it: the same protocol and seed, and its oracles include the
/// rung before's. Throws naming the run otherwise.
void checkLadderRungFollows(const std::filesystem::path& run, const AttemptLine& first,
                            const std::string& oracle, const std::string& protocol,
                            std::uint64_t seed, const std::string& previous_oracle) {
  if (first.protocol != protocol || first.seed != seed) {
    throw std::runtime_error(run.string() + ": a " + first.protocol + " run with seed " +
                             std::to_string(first.seed) + "; the ladder's first rung is " +
                             protocol + " with seed " + std::to_string(seed));
  } else if (!contains(words(oracle), words(previous_oracle))) {
    throw std::runtime_error(
        run.string() + ": " + (oracle.empty() ? "no --oracle" : "--oracle " + oracle) +
        "; a rung's oracles must include the rung before's (" + previous_oracle +
        "): the stack's run first, then one stage more per rung");
  }
}

/// The table's head: the end rate is the task's for a protocol of tasks, else the basket's.
std::string ladderHeader(bool tasks) {
  return "| Rung | Oracles | Attempts | Detect SR | Grasp SR | " +
         std::string(tasks ? "Task SR | Task SR gain (points) |\n|---|---|---:|---|---|---|---:|\n"
                           : "In the basket | gain (points) |\n|---|---|---:|---|---|---|---:|\n");
}

/// One rung's figures: its picks, their rates, and the rate at its end (tasks done, or objects
/// in the basket; the auto mode's only where the protocol pairs modes).
struct LadderRung {
  std::size_t picks = 0;
  Rates rate;
  Rate end;
};

LadderRung ladderRung(const std::vector<AttemptLine>& attempts, const ProtocolInfo& info) {
  std::vector<AttemptLine> picks;
  for (const auto& a : attempts)
    if (a.phase().empty() || a.phase() == "pick") picks.push_back(a);
  LadderRung rung;
  rung.picks = picks.size();
  rung.rate = rates(picks, info.paired_modes ? "auto" : "");
  if (info.tasks) {
    rung.end = taskRate(attempts);
  } else {
    for (const auto& a : picks)
      if (!info.paired_modes || a.mode() == "auto")
        ++rung.end.trials, rung.end.successes += a.grasp_success;
  }
  return rung;
}

/// Rung r's row; its gain over the rung before's end rate (none for the first, previous_end < 0).
std::string ladderRow(std::size_t r, const std::string& oracle, const LadderRung& rung,
                      double previous_end) {
  char gain[32] = "";
  if (previous_end >= 0)
    std::snprintf(gain, sizeof gain, "%+.1f", 100 * (rung.end.value() - previous_end));
  return "| " + std::to_string(r) + " | " + (oracle.empty() ? "none (the stack)" : oracle) + " | " +
         std::to_string(rung.picks) + " | " + percent(rung.rate.detect) + " | " +
         percent(rung.rate.grasp) + " | " + percent(rung.end) + " | " + gain + " |\n";
}

/// The failures by cause at each of `rungs` rungs (from the rungs' traces), most frequent overall
/// first.
std::string ladderCausesTable(const LadderCauses& causes, std::size_t rungs) {
  std::vector<std::pair<int, std::pair<std::string, std::string>>> order;
  for (const auto& [key, counts] : causes) {
    int total = 0;
    for (int n : counts) total += n;
    order.push_back({-total, key});
  }
  std::sort(order.begin(), order.end());
  std::string md =
      "\nFailures by cause at each rung (from the rungs' trace.jsonl):\n\n| Failure | Cause |";
  for (std::size_t r = 0; r < rungs; ++r) md += " " + std::to_string(r) + " |";
  md += "\n|---|---|";
  for (std::size_t r = 0; r < rungs; ++r) md += "---:|";
  md += "\n";
  for (const auto& [total, key] : order) {
    md += "| " + key.first + " | " + key.second + " |";
    for (int n : causes.at(key)) md += " " + std::to_string(n) + " |";
    md += "\n";
  }
  return md;
}

}  // namespace

std::string ladderTable(const std::vector<std::filesystem::path>& runs) {
  if (runs.empty()) throw std::runtime_error("ladder: no runs given");
  std::string protocol, previous_oracle;
  std::uint64_t seed = 0;
  double previous_end = -1;
  std::string md;
  LadderCauses causes;  // per rung
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::vector<AttemptLine> attempts = readRun(runs[r]);
    const AttemptLine& first = attempts.front();
    const std::string oracle = ladderRungOracle(runs[r], attempts);
    if (r == 0) {
      protocol = first.protocol;
      seed = first.seed;
      md = ladderHeader(protocolNamed(protocol).tasks);
    } else {
      checkLadderRungFollows(runs[r], first, oracle, protocol, seed, previous_oracle);
    }
    const LadderRung rung = ladderRung(attempts, protocolNamed(protocol));
    md += ladderRow(r, oracle, rung, previous_end);
    previous_end = rung.end.value();
    previous_oracle = oracle;
    if (std::filesystem::exists(runs[r] / "trace.jsonl")) {
      for (const auto& row : failureCauses(attempts, runs[r] / "trace.jsonl")) {
        auto& counts = causes[{row.failure, row.cause}];
        counts.resize(runs.size(), 0);
        counts[r] = row.count;
      }
    }
  }
  if (causes.empty()) return md;
  return md + ladderCausesTable(causes, runs.size());
}

}  // namespace scooter::experiment
