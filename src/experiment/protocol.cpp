#include "scooter/experiment/protocol.hpp"

#include "scooter/common/durable_file.hpp"
#include "scooter/common/folder_lock.hpp"
#include "scooter/experiment/protocols.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/experiment/wall_ledger.hpp"

#include <algorithm>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "oracles.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/perception/perception.hpp"
#include "scooter/twin/scene_check.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/params.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

/// The protocol's trial function.
using TrialFunction = void (*)(int, const RunContext&, Worker&, AttemptSink&);
TrialFunction trialOf(ProtocolId protocol) {
  switch (protocol) {
    case ProtocolId::kIsolation:
      return isolationTrial;
    case ProtocolId::kSelection:
      return selectionTrial;
    case ProtocolId::kInsitu:
      return insituTrial;
    case ProtocolId::kPnp:
      return pnpTrial;
  }
  return isolationTrial;
}

/// Before the first trial: the protocol's surfaces can hold the objects it may put there.
void checkSurfacesOf(ProtocolId protocol, const RunContext& run) {
  switch (protocol) {
    case ProtocolId::kIsolation:
      return checkIsolationSurfaces(run);
    case ProtocolId::kSelection:
      return checkSelectionSurfaces(run);
    case ProtocolId::kInsitu:
      return checkInsituSurfaces(run);
    case ProtocolId::kPnp:
      return;  // on the scene's tags, none at random
  }
}

/// --grasp-detector and --grasp-command: null for ours.
std::shared_ptr<const grasping::GraspDetector> graspDetector(const ProtocolOptions& options) {
  if (options.grasp_detector == "external") {
    if (options.grasp_command.empty())
      throw std::invalid_argument(
          "--grasp-detector external needs --grasp-command 'CMD {full} {segment} {out}'");
    return std::make_shared<grasping::ExternalGraspDetector>(
        options.grasp_command);  // checks {out}
  }
  if (options.grasp_detector != "ours")
    throw std::invalid_argument("--grasp-detector must be ours or external (got '" +
                                options.grasp_detector + "')");
  if (!options.grasp_command.empty())
    throw std::invalid_argument("--grasp-command is for --grasp-detector external");
  return nullptr;
}

/// Roughly how many attempts and tasks the pending trials take (for the time to go).
std::pair<int, int> expectedWork(const ProtocolOptions& options, ProtocolId protocol, int trials) {
  const bool insitu = protocol == ProtocolId::kInsitu, pnp = protocol == ProtocolId::kPnp;
  const int tasks = options.tasks_per_trial > 0 ? options.tasks_per_trial : insitu ? 10 : 28;
  const int per_trial = protocol == ProtocolId::kIsolation ? options.objects_per_trial * 6 / 5
                        : insitu                           ? tasks * 13 / 10
                        : pnp                              ? tasks * 5 / 2
                                                           : 2;
  return {trials * std::max(1, per_trial), insitu || pnp ? trials * tasks : 0};
}

/// What the run is (run.json), checked against what its folder holds: the trials kept must be
/// this run's, and a resumed run must be the same run; shards are merged by it. A run resumed by
/// another build keeps going (a fix mid-sweep), and says so: its build is both builds' hashes,
/// which no shard of one build matches at the merge.
RunManifest checkedManifest(const ProtocolOptions& options, const ResultsFile& results,
                            const std::filesystem::path& manifest_file) {
  RunManifest manifest = manifestOf(options);
  results.checkTrialsAreOfRun(options.trials, options.shard, options.shards);
  if (options.resume && results.finishedCount() > 0 && !std::filesystem::exists(manifest_file))
    throw std::runtime_error(manifest_file.string() +
                             ": missing, so --resume cannot tell whether the kept trials are this "
                             "run's (parameters, scene, build); run again into another --out");
  if (options.resume && std::filesystem::exists(manifest_file)) {
    const RunManifest before = readManifest(manifest_file);
    RunManifest same_build = manifest;
    same_build.build = before.build;
    if (const std::string d = difference(before, same_build); !d.empty())
      throw std::runtime_error(manifest_file.string() + ": --resume continues only the same run (" +
                               d + ")");
    if (before.build.find(manifest.build) == std::string::npos)
      manifest.build = before.build + "+" + manifest.build;
  }
  return manifest;
}

/// What every trial reads: the catalogue, the scene (checked for what every protocol needs of
/// one, before the results file is touched), the robot's kinematics, the stack's parameters.
RunContext loadRunContext(const ProtocolOptions& options,
                          std::shared_ptr<const grasping::GraspDetector> detector) {
  auto catalogue = options.catalogue.empty()
                       ? twin::ObjectCatalogue::loadDefault()
                       : twin::ObjectCatalogue::load(options.catalogue);  // names file and line
  auto scene =
      twin::SceneModel::load(options.scene, catalogue.objects());  // names the file on error
  twin::checkScene(scene, options.scene);
  return RunContext{options,
                    std::move(catalogue),
                    std::move(scene),
                    motion::Kinematics::loadDefault(),
                    std::move(detector),
                    loadStackParams(options),
                    OracleSet::parse(options.oracle)};
}

/// Runs the pending trials on --jobs workers (one simulator each, made on its first trial),
/// each attempt's line written as it ends; what they did.
ProtocolSummary runPendingTrials(const RunContext& run, ProtocolId protocol,
                                 const std::vector<int>& pending, const ResultsFile& results,
                                 const std::filesystem::path& trace_file,
                                 const std::function<void(const std::string&)>& progress) {
  const ProtocolOptions& options = run.options;
  const auto [attempts, tasks] = expectedWork(options, protocol, static_cast<int>(pending.size()));
  AttemptSink sink(results.path(), progress, attempts, tasks, trace_file, results.keptAttempts(),
                   results.finishedCount());
  std::mutex mujoco_mutex;
  std::vector<std::unique_ptr<Worker>> workers(options.jobs);
  const TrialFunction trial = trialOf(protocol);
  runTrials(pending, options.jobs, [&](int t, int thread) {
    WallLedger::begin();  // each line's timing: where the trial's wall time went
    if (!workers[thread]) workers[thread] = std::make_unique<Worker>(run, mujoco_mutex);
    trial(t, run, *workers[thread], sink);
  });
  return sink.summary();
}

}  // namespace

/// The stack's parameters from --params or params/stack.yaml, as the stack loads them
/// (workflow::loadWorkflowParams names the file, the line and the rule on error).
workflow::WorkflowParams loadStackParams(const ProtocolOptions& options) {
  return workflow::loadWorkflowParams(
      options.params.empty() ? wire::projectRoot() / "params" / "stack.yaml" : options.params);
}

const char* protocolNames() { return protocolList().c_str(); }

ProtocolOptions validated(ProtocolOptions options) {
  const ProtocolInfo& protocol = protocolNamed(options.protocol);
  if (options.trials == 0) options.trials = protocol.default_trials;
  if (options.attempts_per_task == 0) options.attempts_per_task = protocol.default_retries;
  if (options.attempts_per_task < 1) throw std::invalid_argument("--retries must be >= 1");
  if (options.tasks_per_trial < 0) throw std::invalid_argument("--tasks must be >= 0 (0: all)");
  if (options.trials < 1)
    throw std::invalid_argument("--trials must be >= 1 (got " + std::to_string(options.trials) +
                                ")");
  if (options.jobs < 1 || options.jobs > 64)
    throw std::invalid_argument("--jobs must be in 1 .. 64 (got " + std::to_string(options.jobs) +
                                ")");
  if (options.objects_per_trial < 1 || options.objects_per_trial > 30)
    throw std::invalid_argument("objects per trial must be in 1 .. 30");
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
    throw std::invalid_argument("--shard K/N needs 0 <= K < N (got " +
                                std::to_string(options.shard) + "/" +
                                std::to_string(options.shards) + ")");
  if (options.out.empty()) {
    options.out = std::filesystem::path("results") / options.protocol;
    if (options.shards > 1)
      options.out /=
          "shard-" + std::to_string(options.shard) + "-of-" + std::to_string(options.shards);
  }
  if (options.scene.empty()) {
    const char* scene = protocol.scene;
    options.scene = wire::projectRoot() / "scenes" / scene;
  }
  options.oracle = OracleSet::parse(options.oracle).str();  // canonical, or names the bad word
  if (!std::filesystem::is_regular_file(options.scene))
    throw std::invalid_argument("--scene " + options.scene.string() +
                                ": no such file (an MJCF scene, e.g. scenes/isolation.xml)");
  if (!options.catalogue.empty() && !std::filesystem::is_regular_file(options.catalogue))
    throw std::invalid_argument("--catalogue " + options.catalogue.string() +
                                ": no such file (an object catalogue, e.g. "
                                "models/validation/catalogue.yaml)");
  return options;
}

ProtocolSummary runProtocol(const ProtocolOptions& requested,
                            const std::function<void(const std::string&)>& progress) {
  // 1. The options, the detector and the results file checked before anything is loaded.
  const ProtocolOptions options = validated(requested);
  const ProtocolId protocol = protocolNamed(options.protocol).id;
  std::shared_ptr<const grasping::GraspDetector> detector = graspDetector(options);
  const durable::FolderLock folder_lock(options.out);  // one writer per results folder
  const ResultsFile results(options.out / "attempts.jsonl", options.protocol, options.seed,
                            options.resume, options.oracle);
  const std::filesystem::path trace_file =
      options.trace ? options.out / "trace.jsonl" : std::filesystem::path();
  const std::filesystem::path manifest_file = options.out / "run.json";
  const RunManifest manifest = checkedManifest(options, results, manifest_file);

  // 2. What every trial reads: the catalogue, the scene, the robot's kinematics, the stack's
  // parameters.
  const RunContext run = loadRunContext(options, std::move(detector));
  checkSurfacesOf(protocol, run);  // before the results file is touched

  // 3. The trials not finished yet, on --jobs workers, each attempt's line written as it ends.
  results.start();
  writeManifest(manifest_file, manifest);
  if (options.trace) results.startSibling(trace_file);
  std::vector<int> pending;
  for (int t = options.shard; t < options.trials; t += options.shards)
    if (!results.finished(t)) pending.push_back(t);
  ProtocolSummary summary = runPendingTrials(run, protocol, pending, results, trace_file, progress);

  // 4. The file in (trial, attempt) order, as a --jobs 1 run writes it.
  try {
    results.sortByTrialAndAttempt();
    if (options.trace) ResultsFile::sortSibling(trace_file);
  } catch (const durable::WriteError& e) {
    throw durable::WriteError(std::string(e.what()) + "; nothing lost: " +
                              std::to_string(results.keptAttempts() + summary.attempts) +
                              " attempts kept in " + results.path().string() +
                              " in the order they finished (--resume continues it)");
  }
  summary.trials_kept = results.finishedCount();
  summary.trials_run = static_cast<int>(pending.size());
  return summary;
}

}  // namespace scooter::experiment
