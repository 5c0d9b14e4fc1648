#include "scooter/experiment/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <stdexcept>

#include "oracles.hpp"
#include "scooter/common/durable_file.hpp"
#include "scooter/common/yaml_errors.hpp"
#include "scooter/experiment/chart.hpp"
#include "scooter/experiment/protocols.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/experiment/statistics.hpp"
#include "scooter/wire/paths.hpp"

extern char** environ;

namespace scooter::experiment {
namespace {

namespace fs = std::filesystem;

template <typename T>
T scalar(const fs::path& file, const YAML::Node& node, const std::string& what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    yaml::failAt(file, node, what);
  }
}

/// A non-empty list, no value written twice (a repeated seed would run twice into one folder).
std::vector<YAML::Node> list(const fs::path& file, const YAML::Node& node,
                             const std::string& what) {
  if (!node.IsSequence() || node.size() == 0) yaml::failAt(file, node, what + ": expected a list");
  std::vector<YAML::Node> items(node.begin(), node.end());
  std::set<std::string> seen;
  for (const auto& item : items)
    if (item.IsScalar() && !seen.insert(item.Scalar()).second)
      yaml::failAt(file, item, what + ": '" + item.Scalar() + "' written twice");
  return items;
}

/// Every key of a mapping once: YAML keeps the first of a key written twice and drops the rest
/// without a word.
void keysOnce(const fs::path& file, const YAML::Node& node, const std::string& where) {
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node)
    if (kv.first.IsScalar() && !seen.insert(kv.first.Scalar()).second)
      yaml::failAt(file, kv.first,
                   where + "key '" + kv.first.Scalar() +
                       "' written twice (the first would be "
                       "taken, the rest dropped)");
}

/// A mapping of names to files (relative paths: to the sweep file's folder), each file checked.
std::vector<std::pair<std::string, fs::path>> namedFiles(const fs::path& file,
                                                         const YAML::Node& node,
                                                         const std::string& key,
                                                         const std::string& what) {
  if (!node.IsMap() || node.size() == 0)
    yaml::failAt(file, node, key + ": expected a mapping of names to " + what);
  keysOnce(file, node, key + ": ");
  std::vector<std::pair<std::string, fs::path>> out;
  for (const auto& kv : node) {
    const auto name = kv.first.as<std::string>();
    if (!std::regex_match(name, std::regex("[A-Za-z0-9_.]+")))
      yaml::failAt(file, kv.first,
                   key + ": a name is letters, digits, '_' and '.', got '" + name + "'");
    const fs::path p(scalar<std::string>(file, kv.second, key + "." + name + ": expected a file"));
    const fs::path resolved = p.is_absolute() ? p : file.parent_path() / p;
    if (!fs::is_regular_file(resolved))
      yaml::failAt(file, kv.second, key + "." + name + ": no such file " + resolved.string());
    const fs::path canonical = fs::weakly_canonical(resolved);
    for (const auto& [other, path] : out)
      if (path == canonical)
        yaml::failAt(file, kv.second,
                     key + "." + name + ": " + canonical.string() + " is also " + key + "." +
                         other + " (one file, one run: name it once)");
    out.push_back({name, canonical});
  }
  return out;
}

/// The sweep file's top level: a mapping, each key once and known, the required ones there.
void checkSweepKeys(const fs::path& file, const YAML::Node& root) {
  if (!root.IsMap())
    yaml::failAt(file, root, "expected a mapping (out, protocols, seeds, params, ...)");
  keysOnce(file, root, "");
  const std::set<std::string> known = {"out",   "protocols", "seeds", "params", "trials_per_shard",
                                       "night", "oracle",    "scenes"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key))
      yaml::failAt(
          file, kv.first,
          "unknown key '" + key +
              "' (known: out, protocols, seeds, params, trials_per_shard, night, oracle, scenes)");
  }
  for (const char* key : {"out", "protocols", "seeds", "params"})
    if (!root[key]) yaml::failAt(file, root, std::string("missing key '") + key + "'");
}

/// What every protocol of a sweep runs with: each combination of these, one run each.
struct SweepAxes {
  int per_shard = 5;  // trials_per_shard
  std::vector<std::uint64_t> seeds;
  std::vector<std::pair<std::string, fs::path>> params;
  std::vector<bool> nights = {false};
  std::vector<std::string> oracles = {""};
  std::vector<std::pair<std::string, fs::path>> scenes = {{"", fs::path()}};
};

/// A list's value `value` (read from `item`, written `text` in the file) not one already read
/// in another spelling (`5` and `05`, `true` and `yes`, `laser,segment` and `segment,laser`):
/// two runs of one value would share their folders.
template <typename T>
void onceByValue(const fs::path& file, const YAML::Node& item, const std::string& what,
                 const T& value, const std::string& text, std::map<T, std::string>* seen) {
  if (const auto [it, fresh] = seen->insert({value, text}); !fresh)
    yaml::failAt(file, item,
                 what + ": '" + text + "' is '" + it->second +
                     "' again (each value once: one run, one folder)");
}

/// `seeds:` whole numbers in 0 .. 10^19, each once.
std::vector<std::uint64_t> sweepSeeds(const fs::path& file, const YAML::Node& node) {
  std::vector<std::uint64_t> seeds;
  std::map<std::uint64_t, std::string> seen;
  for (const auto& item : list(file, node, "seeds")) {
    const auto text = scalar<std::string>(file, item, "seeds: expected whole numbers");
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
        text.size() > 19)
      yaml::failAt(file, item, "seeds: expected a whole number in 0 .. 10^19, got '" + text + "'");
    seeds.push_back(std::stoull(text));
    onceByValue(file, item, "seeds", seeds.back(), text, &seen);
  }
  return seeds;
}

/// `oracle:` comma lists of stage oracles, each once, in OracleSet's own spelling.
std::vector<std::string> sweepOracles(const fs::path& file, const YAML::Node& node) {
  std::vector<std::string> oracles;
  std::map<std::string, std::string> seen;
  for (const auto& item : list(file, node, "oracle")) {
    const auto text = scalar<std::string>(file, item, "oracle: expected a comma list");
    try {
      oracles.push_back(OracleSet::parse(text).str());
    } catch (const std::invalid_argument& e) {
      yaml::failAt(file, item, e.what());
    }
    onceByValue(file, item, "oracle", oracles.back(), text, &seen);
  }
  return oracles;
}

/// The axes, read in the file's order of checks: trials_per_shard, seeds, params, night, oracle,
/// scenes (the last three optional).
SweepAxes sweepAxes(const fs::path& file, const YAML::Node& root) {
  SweepAxes axes;
  axes.per_shard = root["trials_per_shard"] ? scalar<int>(file, root["trials_per_shard"],
                                                          "trials_per_shard: expected a number")
                                            : 5;
  if (axes.per_shard < 1)
    yaml::failAt(file, root["trials_per_shard"], "trials_per_shard: must be >= 1");
  axes.seeds = sweepSeeds(file, root["seeds"]);
  axes.params = namedFiles(file, root["params"], "params", "parameter files");
  if (root["night"]) {
    axes.nights.clear();
    std::map<bool, std::string> seen;
    for (const auto& node : list(file, root["night"], "night")) {
      axes.nights.push_back(scalar<bool>(file, node, "night: expected true or false"));
      onceByValue(file, node, "night", static_cast<bool>(axes.nights.back()), node.Scalar(), &seen);
    }
  }
  if (root["oracle"]) axes.oracles = sweepOracles(file, root["oracle"]);
  if (root["scenes"]) axes.scenes = namedFiles(file, root["scenes"], "scenes", "MJCF scenes");
  return axes;
}

/// A protocol's trials and tasks in a sweep.
struct SweepProtocolSize {
  int trials = 0;
  int tasks = 0;
};

/// A protocol's entry under `protocols:`: empty (its default trials), or {trials, tasks}.
SweepProtocolSize sweepProtocolSize(const fs::path& file, const std::string& protocol,
                                    const ProtocolInfo& info, const YAML::Node& entry) {
  SweepProtocolSize size{info.default_trials, 0};
  if (!entry || entry.IsNull()) return size;
  if (!entry.IsMap()) yaml::failAt(file, entry, protocol + ": expected {trials, tasks}");
  keysOnce(file, entry, protocol + ": ");
  for (const auto& field : entry) {
    const auto key = field.first.as<std::string>();
    if (key == "trials")
      size.trials = scalar<int>(file, field.second, protocol + ".trials: expected a number");
    else if (key == "tasks")
      size.tasks = scalar<int>(file, field.second, protocol + ".tasks: expected a number");
    else
      yaml::failAt(file, field.first,
                   "unknown key " + protocol + "." + key + " (known: trials, tasks)");
  }
  if (size.trials < 1) yaml::failAt(file, entry["trials"], protocol + ".trials: must be >= 1");
  if (size.tasks < 0) yaml::failAt(file, entry["tasks"], protocol + ".tasks: must be >= 1");
  return size;
}

/// A protocol's runs, one for each parameter file, scene, night (a night only for the protocol
/// run by day), oracle and seed, in that order, appended to the sweep.
void appendSweepRuns(const SweepAxes& axes, const std::string& protocol, const ProtocolInfo& info,
                     const SweepProtocolSize& size, Sweep* sweep) {
  for (const auto& [name, path] : axes.params)
    for (const auto& [scene_name, scene] : axes.scenes)
      for (bool night : axes.nights) {
        if (night && !info.by_day) continue;  // --night turns daylight off: 8.2's only
        for (const auto& oracle : axes.oracles)
          for (std::uint64_t seed : axes.seeds) {
            SweepRun run;
            run.protocol = protocol;
            run.params_name = name;
            run.params = path;
            run.scene_name = scene_name;
            run.scene = scene;
            run.night = night;
            run.oracle = oracle;
            run.seed = seed;
            run.trials = size.trials;
            run.tasks = size.tasks;
            run.shards = (size.trials + axes.per_shard - 1) / axes.per_shard;
            run.dir = sweep->out / protocol / run.variant() / ("seed-" + std::to_string(seed));
            sweep->runs.push_back(std::move(run));
          }
      }
}

/// A job's shard finished: its run.json and a trial_done line for each of its trials.
bool shardFinished(const SweepRun& run, int k) {
  const fs::path dir = run.shardDir(k);
  if (!fs::exists(dir / "run.json")) return false;
  std::set<int> done;
  std::ifstream in(dir / "attempts.jsonl");
  for (std::string text; std::getline(in, text);)
    if (text.find("\"trial_done\":true") != std::string::npos) {
      const auto at = text.find("\"trial\":");
      if (at != std::string::npos) done.insert(std::atoi(text.c_str() + at + 8));
    }
  for (int t = k; t < run.trials; t += run.shards)
    if (!done.count(t)) return false;
  return true;
}

}  // namespace

std::string SweepRun::variant() const {
  return params_name + (scene_name.empty() ? "" : "-" + scene_name) + (night ? "-night" : "") +
         (oracle.empty() ? "" : "-oracle-" + std::regex_replace(oracle, std::regex(","), "+"));
}

fs::path SweepRun::shardDir(int k) const {
  return dir / ("shard-" + std::to_string(k) + "-of-" + std::to_string(shards));
}

std::vector<std::string> SweepRun::shardArguments(int k) const {
  std::vector<std::string> args = {"run",      protocol,
                                   "--trials", std::to_string(trials),
                                   "--seed",   std::to_string(seed),
                                   "--params", params.string(),
                                   "--shard",  std::to_string(k) + "/" + std::to_string(shards),
                                   "--out",    shardDir(k).string()};
  if (!scene.empty()) args.insert(args.end(), {"--scene", scene.string()});
  if (night) args.push_back("--night");
  if (tasks > 0) args.insert(args.end(), {"--tasks", std::to_string(tasks)});
  if (!oracle.empty()) args.insert(args.end(), {"--oracle", oracle});
  return args;
}

ProtocolOptions SweepRun::shardOptions(int k) const {
  ProtocolOptions o;
  o.protocol = protocol;
  o.trials = trials;
  o.seed = seed;
  o.params = params;
  o.shard = k;
  o.shards = shards;
  o.out = shardDir(k);
  o.sunlight = !night;
  o.tasks_per_trial = tasks;
  o.oracle = oracle;
  o.scene = scene;
  o.resume = fs::exists(o.out / "attempts.jsonl");
  return o;
}

Sweep Sweep::load(const fs::path& file) {
  const YAML::Node root = yaml::load(file, "the sweep file");
  checkSweepKeys(file, root);
  Sweep sweep;
  sweep.file = file;
  const fs::path out(scalar<std::string>(file, root["out"], "out: expected a folder"));
  sweep.out = out.is_absolute() ? out : wire::projectRoot() / out;
  const SweepAxes axes = sweepAxes(file, root);
  if (!root["protocols"].IsMap() || root["protocols"].size() == 0)
    yaml::failAt(file, root["protocols"], "protocols: expected a mapping of protocols");
  keysOnce(file, root["protocols"], "protocols: ");
  for (const auto& kv : root["protocols"]) {
    const auto protocol = kv.first.as<std::string>();
    const ProtocolInfo* info = findProtocol(protocol);
    if (!info)
      yaml::failAt(file, kv.first, "unknown protocol '" + protocol + "' (" + protocolList() + ")");
    const SweepProtocolSize size = sweepProtocolSize(file, protocol, *info, kv.second);
    appendSweepRuns(axes, protocol, *info, size, &sweep);
  }
  if (sweep.runs.empty())
    yaml::failAt(file, root["night"],
                 "the sweep has no runs: night: [true] runs only insitu (8.2 is the protocol run "
                 "by day), and no protocol listed is insitu");
  return sweep;
}

int Sweep::jobCount() const {
  int n = 0;
  for (const auto& r : runs) n += r.shards;
  return n;
}

std::pair<const SweepRun*, int> job(const Sweep& sweep, std::int64_t index) {
  if (index < 0 || index >= sweep.jobCount())
    throw std::out_of_range("job " + std::to_string(index) + ": " + sweep.file.string() +
                            " plans " + std::to_string(sweep.jobCount()) +
                            " jobs; the index must be in 0 .. " +
                            std::to_string(sweep.jobCount() - 1) + " (`sweep plan` lists them)");
  auto k = index;
  for (const auto& run : sweep.runs) {
    if (k < run.shards) return {&run, static_cast<int>(k)};
    k -= run.shards;
  }
  throw std::logic_error("job " + std::to_string(index) + ": past the runs' shards");
}

std::string planText(const Sweep& sweep) {
  std::string text;
  int trials = 0;
  for (int i = 0; i < sweep.jobCount(); ++i) {
    const auto [run, k] = job(sweep, i);
    std::string command = "scooter-twin";
    for (const auto& a : run->shardArguments(k)) command += " " + a;
    char line[64];
    std::snprintf(line, sizeof line, "%4d  ", i);
    text += line + command + (shardFinished(*run, k) ? "   (finished)" : "") + "\n";
    trials += (run->trials - k + run->shards - 1) / run->shards;
  }
  text += std::to_string(sweep.jobCount()) + " jobs, " + std::to_string(sweep.runs.size()) +
          " runs, " + std::to_string(trials) + " trials; out " + sweep.out.string() + "\n";
  return text;
}

int runSweep(const Sweep& sweep, const fs::path& exe, int jobs,
             const std::function<void(const std::string&)>& progress) {
  if (jobs < 1) throw std::invalid_argument("--jobs must be >= 1");
  std::map<pid_t, int> running;  // pid -> job index
  int next = 0, failed = 0;
  auto reap = [&] {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid <= 0) return;
    const int i = running.at(pid);
    running.erase(pid);
    const auto [run, k] = job(sweep, i);
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    failed += !ok;
    progress("job " + std::to_string(i) + (ok ? " done: " : " FAILED: ") +
             run->shardDir(k).string() + (ok ? "" : " (see its run.log)"));
  };
  while (next < sweep.jobCount() || !running.empty()) {
    if (next < sweep.jobCount() && static_cast<int>(running.size()) < jobs) {
      const int i = next++;
      const auto [run, k] = job(sweep, i);
      if (shardFinished(*run, k)) continue;
      fs::create_directories(run->shardDir(k));
      std::vector<std::string> args = run->shardArguments(k);
      if (fs::exists(run->shardDir(k) / "attempts.jsonl")) args.push_back("--resume");
      std::vector<char*> argv = {const_cast<char*>(exe.c_str())};
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      const std::string log = (run->shardDir(k) / "run.log").string();
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                       0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      pid_t pid = 0;
      const int err = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      if (err != 0) {
        ++failed;
        progress("job " + std::to_string(i) + " FAILED to start " + exe.string());
        continue;
      }
      running[pid] = i;
      progress("job " + std::to_string(i) + " started: " + run->shardDir(k).string());
    } else {
      reap();
    }
  }
  mergeSweep(sweep, progress);
  return failed;
}

int mergeSweep(const Sweep& sweep, const std::function<void(const std::string&)>& progress) {
  int merged = 0;
  for (const auto& run : sweep.runs) {
    if (fs::exists(run.dir / "attempts.jsonl")) {
      ++merged;
      continue;
    }
    std::vector<fs::path> dirs;
    for (int k = 0; k < run.shards; ++k) dirs.push_back(run.shardDir(k));
    try {
      mergeShards(run.dir, dirs);
      ++merged;
      progress("merged " + run.dir.string());
    } catch (const std::exception& e) {
      progress("not merged: " + std::string(e.what()));
    }
  }
  return merged;
}

}  // namespace scooter::experiment
