// Protocol 8.1, grasping in isolation (DESIGN §4): per trial six random objects of the 30 stand
// upright on the 46 cm table, at least 2 cm apart; the expert user takes them nearest the arm
// first, aims, confirms; automatic selection, pick-and-drop. An object that was not retrieved is
// re-triggered until it is, at most --retries attempts (default 3, as 8.2); before each trigger
// the experimenter puts it back on the table if it fell (the paper retrieved all 90 objects). A
// table too small for six holds fewer: those left out are named on each of the trial's lines.
#include <cstdio>
#include <map>

#include "scooter/experiment/placement.hpp"
#include "scooter/wire/seed.hpp"
#include "trial.hpp"

namespace scooter::experiment {

void checkIsolationSurfaces(const RunContext& run) {
  const twin::Pose2d start = run.scene->defaultStart();
  checkSurfaceHolds(*run.scene, run.options.scene,
                    nearestSurface(*run.scene, Eigen::Vector2d(start.x_m, start.y_m)),
                    catalogueNames(run.catalogue),
                    "8.1 stands any of the catalogue's objects on the surface nearest the start");
}

void isolationTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink) {
  const ProtocolOptions& options = run.options;
  const std::uint64_t trial_seed = trialSeed(options, t);
  std::mt19937_64 rng(trial_seed);
  // 1. Six random objects, upright, at random places on the table; those it has no room for
  // (a small surface) stay off it, and the trial's lines name them.
  std::vector<std::string> drawn = shuffledNames(run.catalogue, rng);
  drawn.resize(options.objects_per_trial);
  twin::World& world = worker.load(drawn);
  const twin::Surface& table = nearestSurface(world);
  const std::vector<Placement> placed = randomPlacements(*run.scene, table, drawn, 0.02, rng);
  std::vector<std::string> names;
  for (const auto& p : placed) {
    world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
    names.push_back(p.object);
  }
  const std::vector<std::string> not_placed = notPlaced(drawn, placed);
  settle(world, t);
  std::map<std::string, Eigen::Isometry3d> stood;  // where the experimenter put each one
  for (const auto& name : names) stood[name] = world.objectPose(name);

  // 2. The expert takes them nearest the arm first, re-triggering one not retrieved.
  TrialRig rig(run, worker, trial_seed);
  const std::vector<std::string> order = twin::ExpertUser::order(world, names);
  int n = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::string& object = order[i];
    for (int k = 0; k < options.attempts_per_task; ++k) {
      const bool reset = putBackIfFallen(world, object, table, stood[object]);
      NumberedAttempt attempt = automaticAttempt(run, worker, rig, t, n++, trial_seed, object, k);
      AttemptLine& line = attempt.line;
      if (reset) line.reset_by_experimenter = true;
      if (!not_placed.empty()) line.objects_not_placed = not_placed;
      const bool grasped = attempt.judged.judgement.grasped;
      // The trial's last line is marked when it is known.
      line.trial_done = (grasped || k + 1 == options.attempts_per_task) && i + 1 == order.size();
      char what[96];
      std::snprintf(what, sizeof what, "trial %d/%d  %s%s", t + 1, options.trials, object.c_str(),
                    k ? " (again)" : "");
      sink.write(line, what);
      if (grasped) {
        world.stowObject(object);  // the user empties the basket
        break;
      }
    }
  }
}

}  // namespace scooter::experiment
