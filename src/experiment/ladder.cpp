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

}  // namespace

std::string ladderTable(const std::vector<std::filesystem::path>& runs) {
  if (runs.empty()) throw std::runtime_error("ladder: no runs given");
  std::string protocol, previous_oracle;
  std::uint64_t seed = 0;
  double previous_end = -1;
  std::string md;
  std::map<std::pair<std::string, std::string>, std::vector<int>> causes;  // per rung
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const std::vector<AttemptLine> attempts = readRun(runs[r]);
    const AttemptLine& first = attempts.front();
    const std::string oracle = first.oracle.value_or("");
    for (const auto& a : attempts)
      if (a.oracle.value_or("") != oracle)
        throw std::runtime_error(runs[r].string() + ": lines with different --oracle");
    if (r == 0) {
      protocol = first.protocol;
      seed = first.seed;
      const bool tasks = protocolNamed(protocol).tasks;
      md =
          "| Rung | Oracles | Attempts | Detect SR | Grasp SR | " +
          std::string(tasks ? "Task SR | Task SR gain (points) |\n|---|---|---:|---|---|---|---:|\n"
                            : "In the basket | gain (points) |\n|---|---|---:|---|---|---|---:|\n");
    } else if (first.protocol != protocol || first.seed != seed) {
      throw std::runtime_error(runs[r].string() + ": a " + first.protocol + " run with seed " +
                               std::to_string(first.seed) + "; the ladder's first rung is " +
                               protocol + " with seed " + std::to_string(seed));
    } else if (!contains(words(oracle), words(previous_oracle))) {
      throw std::runtime_error(
          runs[r].string() + ": " + (oracle.empty() ? "no --oracle" : "--oracle " + oracle) +
          "; a rung's oracles must include the rung before's (" + previous_oracle +
          "): the stack's run first, then one stage more per rung");
    }
    const ProtocolInfo& info = protocolNamed(protocol);
    const bool tasks = info.tasks;
    std::vector<AttemptLine> picks;
    for (const auto& a : attempts)
      if (a.phase().empty() || a.phase() == "pick") picks.push_back(a);
    const Rates rate = rates(picks, info.paired_modes ? "auto" : "");
    Rate end;
    if (tasks) {
      end = taskRate(attempts);
    } else {
      for (const auto& a : picks)
        if (!info.paired_modes || a.mode() == "auto")
          ++end.trials, end.successes += a.grasp_success;
    }
    char gain[32] = "";
    if (previous_end >= 0)
      std::snprintf(gain, sizeof gain, "%+.1f", 100 * (end.value() - previous_end));
    md += "| " + std::to_string(r) + " | " + (oracle.empty() ? "none (the stack)" : oracle) +
          " | " + std::to_string(picks.size()) + " | " + percent(rate.detect) + " | " +
          percent(rate.grasp) + " | " + percent(end) + " | " + gain + " |\n";
    previous_end = end.value();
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
  // The failures by cause at each rung (from the rungs' traces), most frequent overall first.
  std::vector<std::pair<int, std::pair<std::string, std::string>>> order;
  for (const auto& [key, counts] : causes) {
    int total = 0;
    for (int n : counts) total += n;
    order.push_back({-total, key});
  }
  std::sort(order.begin(), order.end());
  md += "\nFailures by cause at each rung (from the rungs' trace.jsonl):\n\n| Failure | Cause |";
  for (std::size_t r = 0; r < runs.size(); ++r) md += " " + std::to_string(r) + " |";
  md += "\n|---|---|";
  for (std::size_t r = 0; r < runs.size(); ++r) md += "---:|";
  md += "\n";
  for (const auto& [total, key] : order) {
    md += "| " + key.first + " | " + key.second + " |";
    for (int n : causes[key]) md += " " + std::to_string(n) + " |";
    md += "\n";
  }
  return md;
}

}  // namespace scooter::experiment
