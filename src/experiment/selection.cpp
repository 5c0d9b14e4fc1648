// Protocol 8.4, automatic vs manual grasp selection (DESIGN §4): per trial two random objects
// stand side by side on the table, touching (0-5 mm apart), one of them (a coin flip) the
// target; one pick-and-drop attempt with automatic selection and one with manual selection, each
// from the same scene (reset and placed again), with the same sensor noise, aim and planner
// seeds: the two modes are paired.
#include <cstdio>

#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/wall_ledger.hpp"
#include "scooter/wire/seed.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

/// The pair's footprints' boxes are 0 to this far apart (§8.4's "next to each other").
constexpr double kPairMaxGap_m = 0.005;

}  // namespace

void checkSelectionSurfaces(const RunContext& run) {
  const twin::Pose2d start = run.scene->defaultStart();
  checkSurfaceHoldsPair(*run.scene, run.options.scene,
                        nearestSurface(*run.scene, Eigen::Vector2d(start.x_m, start.y_m)),
                        catalogueNames(run.catalogue), kPairMaxGap_m,
                        "8.4 sets any two of the catalogue's objects side by side on the surface "
                        "nearest the start");
}

void selectionTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink) {
  const ProtocolOptions& options = run.options;
  const std::uint64_t trial_seed = trialSeed(options, t);
  std::mt19937_64 rng(trial_seed);
  // 1. Two random objects side by side, a coin flip for the target.
  std::vector<std::string> names = shuffledNames(run.catalogue, rng);
  names.resize(2);
  twin::World& world = worker.load(names);
  const std::string target = names[std::uniform_int_distribution<int>(0, 1)(rng)];
  const std::string& neighbour = names[0] == target ? names[1] : names[0];
  world.reset();
  const twin::Surface& table = nearestSurface(world);
  // "Placed next to each other" (§8.4) read as touching: their footprints' boxes 0-5 mm apart,
  // uniform (a person sets them side by side; the boxes of round objects touch at a point). The
  // paper's 26% wrong-object rate, grasps on the neighbour scoring higher, needs the pair to come
  // out as one segment, which the segmenter's 5 mm cluster tolerance gives only below 5 mm (with
  // the 0-20 mm gap before c9980b9 most pairs were two segments: wrong object 1 of 50).
  const std::vector<Placement> pair =
      sideBySidePlacements(*run.scene, table, names[0], names[1], 0.0, kPairMaxGap_m, rng);

  // 2. Each mode from the same scene, with the same sensor noise, aim and planner seed.
  const workflow::Selection modes[] = {workflow::Selection::kAutomatic,
                                       workflow::Selection::kManual};
  for (int m = 0; m < 2; ++m) {
    world.reset();
    for (const auto& p : pair) world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
    settle(world, t);
    TrialRig rig(run, worker, trial_seed);
    VideoOfAttempt video(options, rig.robot, t, m, target + "_" + workflow::name(modes[m]));
    JudgedAttempt judged =
        pickAndDrop(world, rig, target, wire::deriveSeed(trial_seed, 100), modes[m]);
    // §8.4 counts manual selection that "only provided grasps on the wrong object" as a wrong
    // object: the expert saw clusters, none on the target, and cancelled (8.3 counts the same
    // as a grasp-detection failure, countOffTargetCancel).
    if (modes[m] == workflow::Selection::kManual && rig.user.cancelledOffTarget() &&
        judged.judgement.failure == workflow::Failure::kDetectGrasp)
      judged.judgement.failure = workflow::Failure::kWrongObject;
    if (options.dump_images) {
      const ScopedWallPart dumping(WallPart::kIo);
      dumpAttempt(options, t, m, target, rig.robot, worker.renderer(), world, judged.record);
    }
    AttemptLine line = attemptLine(options, t, m, target, judged.record, judged.judgement);
    line.trace = judged.trace;
    line.pair = PairPart{workflow::name(modes[m]), neighbour};
    line.manual = ManualPart{static_cast<int>(judged.record.clusters), judged.record.key_presses};
    line.trial_done = m == 1;
    char what[96];
    std::snprintf(what, sizeof what, "trial %d/%d  %s %s", t + 1, options.trials, target.c_str(),
                  workflow::name(modes[m]));
    sink.write(line, what);
  }
}

}  // namespace scooter::experiment
