#include "scooter/experiment/protocol.hpp"

#include <algorithm>
#include <memory>
#include <mutex>
#include <stdexcept>

#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/perception/perception.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/wire/paths.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

enum class Protocol { kIsolation, kSelection, kInsitu, kPnp };

Protocol protocolOf(const std::string& name) {
  if (name == "isolation") return Protocol::kIsolation;
  if (name == "selection") return Protocol::kSelection;
  if (name == "insitu") return Protocol::kInsitu;
  if (name == "pnp") return Protocol::kPnp;
  throw std::invalid_argument("unknown protocol '" + name +
                              "' (this build runs: " + protocolNames() + ")");
}

/// The protocol's trial function.
using TrialFunction = void (*)(int, const RunContext&, Worker&, AttemptSink&);
TrialFunction trialOf(Protocol protocol) {
  switch (protocol) {
    case Protocol::kIsolation:
      return isolationTrial;
    case Protocol::kSelection:
      return selectionTrial;
    case Protocol::kInsitu:
      return insituTrial;
    case Protocol::kPnp:
      return pnpTrial;
  }
  return isolationTrial;
}

/// --grasp-detector and --grasp-command: null for ours.
std::shared_ptr<const grasping::GraspDetector> graspDetector(const ProtocolOptions& o) {
  if (o.grasp_detector == "external") {
    if (o.grasp_command.empty())
      throw std::invalid_argument(
          "--grasp-detector external needs --grasp-command 'CMD {full} {segment} {out}'");
    return std::make_shared<grasping::ExternalGraspDetector>(o.grasp_command);  // checks {out}
  }
  if (o.grasp_detector != "ours")
    throw std::invalid_argument("--grasp-detector must be ours or external (got '" +
                                o.grasp_detector + "')");
  if (!o.grasp_command.empty())
    throw std::invalid_argument("--grasp-command is for --grasp-detector external");
  return nullptr;
}

/// The stack's parameters from the parameter file (each loader names the file, the line and the
/// rule on error).
workflow::WorkflowParams stackParams(const ProtocolOptions& o) {
  const std::filesystem::path file =
      o.params.empty() ? wire::projectRoot() / "params" / "stack.yaml" : o.params;
  workflow::WorkflowParams stack;
  stack.perception = perception::loadPerceptionParams(file);
  stack.detector = grasping::loadDetectorParams(file);
  stack.motion = motion::loadMotionParams(file);
  return stack;
}

/// Roughly how many attempts and tasks the pending trials take (for the time to go).
std::pair<int, int> expectedWork(const ProtocolOptions& o, Protocol protocol, int trials) {
  const bool insitu = protocol == Protocol::kInsitu, pnp = protocol == Protocol::kPnp;
  const int tasks = o.tasks_per_trial > 0 ? o.tasks_per_trial : insitu ? 10 : 28;
  const int per_trial = protocol == Protocol::kIsolation ? o.objects_per_trial * 6 / 5
                        : insitu                         ? tasks * 13 / 10
                        : pnp                            ? tasks * 5 / 2
                                                         : 2;
  return {trials * std::max(1, per_trial), insitu || pnp ? trials * tasks : 0};
}

}  // namespace

const char* protocolNames() { return "isolation (8.1), insitu (8.2), pnp (8.3), selection (8.4)"; }

ProtocolOptions validated(ProtocolOptions o) {
  const Protocol protocol = protocolOf(o.protocol);
  if (o.trials == 0) {
    o.trials = protocol == Protocol::kIsolation ? 15
               : protocol == Protocol::kInsitu  ? 5
               : protocol == Protocol::kPnp     ? 3
                                                : 50;
  }
  if (o.attempts_per_task < 1) throw std::invalid_argument("--retries must be >= 1");
  if (o.tasks_per_trial < 0) throw std::invalid_argument("--tasks must be >= 0 (0: all)");
  if (o.trials < 1)
    throw std::invalid_argument("--trials must be >= 1 (got " + std::to_string(o.trials) + ")");
  if (o.jobs < 1 || o.jobs > 64)
    throw std::invalid_argument("--jobs must be in 1 .. 64 (got " + std::to_string(o.jobs) + ")");
  if (o.objects_per_trial < 1 || o.objects_per_trial > 30)
    throw std::invalid_argument("objects per trial must be in 1 .. 30");
  if (o.attempts_per_object < 1) throw std::invalid_argument("attempts per object must be >= 1");
  if (o.out.empty()) o.out = std::filesystem::path("results") / o.protocol;
  if (o.scene.empty()) {
    const char* scene = protocol == Protocol::kInsitu ? "kitchen_insitu.xml"
                        : protocol == Protocol::kPnp  ? "kitchen_pnp.xml"
                                                      : "isolation.xml";
    o.scene = wire::projectRoot() / "scenes" / scene;
  }
  if (!std::filesystem::is_regular_file(o.scene))
    throw std::invalid_argument("--scene " + o.scene.string() +
                                ": no such file (an MJCF scene, e.g. scenes/isolation.xml)");
  return o;
}

ProtocolSummary runProtocol(const ProtocolOptions& options,
                            const std::function<void(const std::string&)>& progress) {
  // 1. The options, the detector and the results file checked before anything is loaded.
  const ProtocolOptions o = validated(options);
  const Protocol protocol = protocolOf(o.protocol);
  std::shared_ptr<const grasping::GraspDetector> detector = graspDetector(o);
  const ResultsFile results(o.out / "attempts.jsonl", o.protocol, o.seed, o.resume);

  // 2. What every trial reads: the catalogue, the scene, the robot's kinematics, the stack's
  // parameters.
  auto catalogue = twin::ObjectCatalogue::loadDefault();
  auto scene = twin::SceneModel::load(o.scene, catalogue.objects());  // names the file on error
  const RunContext run{o,
                       std::move(catalogue),
                       std::move(scene),
                       motion::Kinematics::loadDefault(),
                       std::move(detector),
                       stackParams(o)};

  // 3. The trials not finished yet, on --jobs workers, each attempt's line written as it ends.
  results.start();
  std::vector<int> pending;
  for (int t = 0; t < o.trials; ++t)
    if (!results.finished(t)) pending.push_back(t);
  const auto [attempts, tasks] = expectedWork(o, protocol, static_cast<int>(pending.size()));
  ProtocolSummary summary;
  {
    AttemptSink sink(results.path(), progress, attempts, tasks);
    std::mutex mujoco_mutex;
    std::vector<std::unique_ptr<Worker>> workers(o.jobs);
    const TrialFunction trial = trialOf(protocol);
    runTrials(pending, o.jobs, [&](int t, int thread) {
      if (!workers[thread]) workers[thread] = std::make_unique<Worker>(run, mujoco_mutex);
      trial(t, run, *workers[thread], sink);
    });
    summary = sink.summary();
  }

  // 4. The file in (trial, attempt) order, as a --jobs 1 run writes it.
  results.sortByTrialAndAttempt();
  summary.trials_kept = results.finishedCount();
  summary.trials_run = static_cast<int>(pending.size());
  return summary;
}

}  // namespace scooter::experiment
