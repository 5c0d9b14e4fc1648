#pragma once
// Sweeps: protocols x seeds x parameter files (x --night, --oracle) as one YAML file,
// cut into shards of a few trials each: the jobs a cluster (scripts/slurm-sweep) or this machine
// (`sweep run`) runs, merged per run (`merge`), reported over seeds (`sweep report`).
//
//   out: results/sweeps/isolation_ab   # the sweep's folder (relative paths: to the project root)
//   protocols:                         # each with its trials (default the protocol's) and, for
//     isolation: {trials: 15}          #   insitu and pnp, tasks per trial (default all)
//   seeds: [1, 2]
//   params:                            # a name for each parameter file (relative paths: to the
//     stack: ../params/stack.yaml      #   sweep file's folder)
//     min_score_020: min_score_020.yaml
//   trials_per_shard: 5                # a job runs this many trials (default 5)
//   night: [false]                     # optional: insitu's --night, both: [false, true]
//   oracle: [""]                       # optional: run --oracle lists ("" the stack alone)
//   scenes:                            # optional: a name for each --scene (relative paths: to
//     wide_table: wide_table.xml       #   the sweep file's folder); absent: each protocol's own
//
// Folders: OUT/<protocol>/<params name>[-<scene name>][-night][-oracle-<list>]/seed-<S>/ holds a
// run's merged attempts; its shards run in shard-<K>-of-<N>/ inside it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/sweep_report.hpp"

namespace scooter::experiment {

/// One run of the sweep: a protocol, a parameter file, a seed (and --night, --oracle).
struct SweepRun {
  std::string protocol, params_name, oracle, scene_name;
  std::filesystem::path params, scene;  // scene empty: the protocol's own
  std::uint64_t seed = 1;
  bool night = false;
  int trials = 0, tasks = 0, shards = 1;
  std::filesystem::path dir;    // the merged run's folder
  std::string variant() const;  // "<params name>[-<scene name>][-night][-oracle-<list>]"
  std::filesystem::path shardDir(int k) const;
  /// The `scooter-twin` arguments of shard k.
  std::vector<std::string> shardArguments(int k) const;
  ProtocolOptions shardOptions(int k) const;
};

struct Sweep {
  std::filesystem::path file, out;
  std::vector<SweepRun> runs;
  /// Reads and checks a sweep file; errors name the file, the line and what was expected.
  static Sweep load(const std::filesystem::path& file);
  int jobCount() const;
};

/// `sweep plan`: one line per job (its index, run, shard and command), then the totals.
std::string planText(const Sweep& sweep);
/// The job with this index (in plan order): its run and shard. Throws std::out_of_range, naming
/// the sweep file and the range 0 .. jobCount() - 1, for an index outside it (below 0 too).
std::pair<const SweepRun*, int> job(const Sweep& sweep, std::int64_t index);

/// `sweep run`: the jobs on this machine, `jobs` at a time, each a `scooter-twin run` process
/// (`exe`) with its output in its shard folder's run.log; a shard already finished is skipped, a
/// killed one resumed; then `mergeSweep`. Returns the number of jobs that failed (each named on
/// `progress` with its log).
int runSweep(const Sweep& sweep, const std::filesystem::path& exe, int jobs,
             const std::function<void(const std::string&)>& progress);
/// Merges each run whose shards all finished (and is not merged yet); returns how many runs are
/// merged now, naming on `progress` each that is not.
int mergeSweep(const Sweep& sweep, const std::function<void(const std::string&)>& progress);

}  // namespace scooter::experiment
