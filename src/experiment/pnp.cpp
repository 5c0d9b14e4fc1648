// Protocol 8.3, pick-and-place in situ (DESIGN §4): 28 objects on the 28 tags (seven surfaces,
// four each), upright or lying by a coin flip, each with a random other surface as its target; in
// random order, for each the user drives from Start Point 2 to it and triggers a pick with manual
// selection (re-triggering up to the retry limit; after a pick that failed in grasp detection,
// planning, on the wrong object or in execution with a neighbour closer than 3 cm, the user first
// moves that neighbour aside with a separate pick and place, counted), drives to the target
// surface and points at a free spot there; the stack places the object (re-pointing up to the
// retry limit). At night (the paper ran 8.3 at night).
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "scooter/experiment/pnp_layout.hpp"
#include "scooter/motion/reach.hpp"
#include "scooter/twin/driver.hpp"
#include "scooter/wire/seed.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

/// A neighbour closer than this to the target is in the way of a pick.
constexpr double kBlockingGap_m = 0.03;

/// The trial's objects on their tags, where each goes, and the order of the tasks.
struct PnpLayout {
  std::vector<std::string> names;      // the objects, in the tags' order
  std::vector<OnTag> items;            // each on its tag
  std::vector<std::string> target_of;  // each one's target surface
  std::vector<std::size_t> order;      // the tasks (indices into items), the first --tasks
};

/// 1. Draws the objects, poses each on its tag, draws its target surface, spreads the rows and
/// places them; the world loaded with them.
PnpLayout layOut(int t, const RunContext& run, Worker& worker, std::mt19937_64& rng) {
  const std::vector<twin::Tag>& tags = run.scene->tags();
  PnpLayout layout;
  layout.names = shuffledNames(run.catalogue, rng);
  layout.names.resize(std::min(layout.names.size(), tags.size()));
  twin::World& world = worker.load(layout.names);
  std::vector<std::string> surfaces;
  for (const auto& tag : tags)
    if (std::find(surfaces.begin(), surfaces.end(), tag.surface) == surfaces.end())
      surfaces.push_back(tag.surface);
  std::bernoulli_distribution coin(0.5);
  for (std::size_t k = 0; k < layout.names.size(); ++k) {
    layout.items.push_back(poseOnTag(*run.scene, tags[k], layout.names[k], coin(rng)));
    std::vector<std::string> elsewhere;
    for (const auto& surface : surfaces)
      if (surface != tags[k].surface) elsewhere.push_back(surface);
    layout.target_of.push_back(
        elsewhere[std::uniform_int_distribution<std::size_t>(0, elsewhere.size() - 1)(rng)]);
  }
  for (const auto& surface : surfaces) {
    std::vector<OnTag*> row;
    for (auto& item : layout.items)
      if (item.surface == surface) row.push_back(&item);
    spreadAlongLine(row, run.scene->surface(surface));
  }
  for (const auto& item : layout.items) {
    const twin::Surface& surface = run.scene->surface(item.surface);
    Eigen::Isometry3d X_SO = Eigen::Isometry3d::Identity();
    X_SO.linear() = item.R_SO;
    X_SO.translation() = Eigen::Vector3d(item.x_S, item.y_S, item.half_S.z() + 0.002);
    world.placeObject(item.object, surface.X_WS * X_SO);
  }
  settle(world, t);
  layout.order.resize(layout.items.size());
  for (std::size_t k = 0; k < layout.order.size(); ++k) layout.order[k] = k;
  std::shuffle(layout.order.begin(), layout.order.end(), rng);
  const int tasks = run.options.tasks_per_trial;
  if (tasks > 0 && static_cast<std::size_t>(tasks) < layout.order.size())
    layout.order.resize(tasks);
  return layout;
}

/// One trial: its layout, the robot and the user, and the lines going out one behind (so that
/// the task's last can be marked when it is known).
class PnpTrial {
 public:
  PnpTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink)
      : t_(t),
        run_(run),
        options_(run.options),
        worker_(worker),
        sink_(sink),
        trial_seed_(trialSeed(options_, t)),
        rng_(trial_seed_),
        layout_(layOut(t, run, worker, rng_)),
        world_(worker.world()),
        rig_(run, worker, trial_seed_, false),
        start_(run.scene->startPoint("start_point_2").value_or(run.scene->defaultStart())),
        top_down_reach_m_(motion::topDownReach_m(run.kinematics, twin::kComfortableReach_m,
                                                 rig_.flow.params().motion.selection)) {
    if (!std::isfinite(top_down_reach_m_))
      throw std::runtime_error(
          "pick-and-place: no top-down hand of the robot's URDF reaches a surface 0.5 m ahead of "
          "the arm's base (motion::topDownReach_m), the expert's rule up high needs one");
    for (const auto& item : layout_.items) stood_[item.object] = world_.objectPose(item.object);
  }

  void run() {
    for (std::size_t i = 0; i < layout_.order.size(); ++i) runTask(i);
    if (held_back_) sink_.write(held_back_->line, held_back_->what, held_back_->word);
  }

 private:
  /// The task at hand: the object, where it stands and where it goes.
  struct Task {
    std::size_t index;  // in the trial's order
    const OnTag& item;
    const twin::Surface& from;
    const twin::Surface& to;
  };
  struct HeldBack {
    AttemptLine line;
    std::string what;
    const char* word;
  };
  struct JudgedPlace {
    workflow::AttemptRecord record;
    PlaceJudgement judgement;
  };

  void runTask(std::size_t i) {
    const std::size_t k = layout_.order[i];
    const Task task{i, layout_.items[k], run_.scene->surface(layout_.items[k].surface),
                    run_.scene->surface(layout_.target_of[k])};
    // 2. To the object, from Start Point 2; the pick, the neighbour moved aside if need be.
    world_.setBasePose(start_);
    world_.stepFor(0.2);
    const twin::DriveResult to_object =
        drive(task.from, world_.objectPose(task.item.object).translation(), "", task.item.object);
    const bool held = pick(task, to_object);
    // 3. To the target surface; the place.
    const bool placed = held && place(task);
    held_back_->line.task->task_success = placed;
    held_back_->line.trial_done = i + 1 == layout_.order.size();
  }

  /// Picks the task's object, re-triggering up to the retry limit; true if it is held.
  bool pick(const Task& task, const twin::DriveResult& to_object) {
    const std::string& object = task.item.object;
    bool held = false, moved = false;
    for (int k = 0; k < options_.attempts_per_task && !held; ++k) {
      // The experimenter first puts it back where it stood if it fell (an earlier task or try).
      const bool reset = putBackIfFallen(world_, object, task.from, stood_.at(object));
      VideoOfAttempt video(options_, rig_.robot, t_, n_, object + "_pick");
      const JudgedAttempt attempt = holdAttempt(object, task.to);
      held = attempt.judgement.grasped;
      AttemptLine picked =
          line(task, "pick", k, attempt.record, attempt.judgement, k == 0 ? &to_object : nullptr);
      if (reset) picked.reset_by_experimenter = true;
      emit(std::move(picked),
           describe("%s from %s%s", object, task.item.surface, k ? " (again)" : ""), "held");
      if (held || moved || k + 1 == options_.attempts_per_task) continue;
      // The user sees what is in the way and clears it: only after a failure a neighbour can
      // cause (not a laser the sensors missed).
      const workflow::Failure f = attempt.judgement.failure;
      if (f != workflow::Failure::kDetectGrasp && f != workflow::Failure::kIkOrPlanning &&
          f != workflow::Failure::kWrongObject && f != workflow::Failure::kExecute)
        continue;
      const std::string neighbour =
          blockingNeighbour(world_, object, layout_.names, kBlockingGap_m);
      if (neighbour.empty()) continue;
      moved = true;
      moveAside(task, neighbour, k);
    }
    return held;
  }

  /// A separate pick and place of the neighbour onto a free spot of the same surface, from where
  /// the scooter stands.
  void moveAside(const Task& task, const std::string& neighbour, int retry) {
    const std::string what = describe("%s moved aside for %s", neighbour, task.item.object, "");
    const JudgedAttempt attempt = holdAttempt(neighbour, task.from);
    AttemptLine picked = line(task, "move_pick", retry, attempt.record, attempt.judgement, nullptr);
    picked.target = neighbour;
    picked.pnp->moving_for = task.item.object;
    emit(std::move(picked), what, "held");
    if (!attempt.judgement.grasped) return;
    const JudgedPlace place_attempt = placeAttempt(
        neighbour, task.from, freeSpot(world_, task.from, neighbour, layout_.names, rng_));
    if (rig_.flow.holding()) rig_.flow.release(), world_.stepFor(0.5);
    AttemptLine placed = placeLine(task, "move_place", retry, place_attempt, nullptr);
    placed.target = neighbour;
    placed.pnp->moving_for = task.item.object;
    if (place_attempt.judgement.placed) stood_[neighbour] = world_.objectPose(neighbour);
    emit(std::move(placed), what, "placed");
  }

  /// Drives to the target surface and places the held object, re-pointing up to the retry limit;
  /// true if it is placed. A hand still holding it at the end is emptied by the user.
  bool place(const Task& task) {
    const std::string& object = task.item.object;
    std::optional<Eigen::Vector3d> spot = freeSpot(world_, task.to, object, layout_.names, rng_);
    const twin::DriveResult to_place =
        drive(task.to, spot ? *spot : task.to.X_WS.translation(), object);
    bool placed = false;
    for (int k = 0; k < options_.attempts_per_task && rig_.flow.holding(); ++k) {
      VideoOfAttempt video(options_, rig_.robot, t_, n_, object + "_place");
      const JudgedPlace place_attempt = placeAttempt(object, task.to, spot);
      if (!spot) rig_.flow.release();
      placed = place_attempt.judgement.placed;
      // The beam could not be made to land on the spot from where the scooter stands (an
      // object in the way): the user points at another free spot there, one the beam reaches.
      if (!placed && spot && place_attempt.record.failure == workflow::Failure::kDetectLaser &&
          !rig_.user.lastAim().on_target)
        if (auto other =
                freeSpot(world_, task.to, object, layout_.names, rng_,
                         [&](const Eigen::Vector3d& p_W) { return twin::canPoint(world_, p_W); }))
          spot = other;
      emit(placeLine(task, "place", k, place_attempt, k == 0 ? &to_place : nullptr),
           describe("%s onto %s%s", object, task.to.name, k ? " (again)" : ""), "placed");
      if (placed) break;
    }
    if (rig_.flow.holding()) {  // the user gives up and takes it out of the hand
      rig_.flow.release();
      world_.stowObject(object);
    }
    return placed;
  }

  /// One pick-and-hold of `thing` (manual selection) that the user will place on `then_on`,
  /// judged; a hand that holds the wrong thing is emptied.
  JudgedAttempt holdAttempt(const std::string& thing, const twin::Surface& then_on) {
    // An arm left out (a pick that lost its object, a place given up) stands in the user's line
    // of sight: the user presses "home" first.
    home_detail_.clear();
    rig_.flow.goHome(wire::deriveSeed(trial_seed_, 50000 + n_), &home_detail_);
    rig_.beginAttempt(thing);
    rig_.user.pointAt(thing);
    // The user chooses a grasp it can put there, having seen how the arm puts things down.
    rig_.user.willPlaceOn(then_on, rig_.flow.params().motion.planner.place_approach_m,
                          top_down_reach_m_);
    const Poses_V poses_V = objectPoses_V(world_);
    JudgedAttempt attempt;
    attempt.record = rig_.flow.pickAndHold(wire::deriveSeed(trial_seed_, 100 + n_),
                                           workflow::Selection::kManual);
    world_.setLaserBeams(0);
    world_.stepFor(0.5);
    attempt.judgement = judgeHold(world_, attempt.record, thing, poses_V);
    countOffTargetCancel(rig_.user, &attempt);
    trace_ = rig_.endAttempt(attempt.record);
    if (attempt.judgement.grasped && !rig_.flow.holding()) {
      // In the hand, but the stack reported a failure (an arm stopped on the way to the stow,
      // say): it cannot place what it does not know it holds. The user opens the hand.
      attempt.judgement.grasped = false;
      attempt.judgement.failure = attempt.record.failure == workflow::Failure::kNone
                                      ? workflow::Failure::kExecute
                                      : attempt.record.failure;
      rig_.flow.release(), world_.stepFor(0.5);
    }
    if (!attempt.judgement.grasped && rig_.flow.holding()) rig_.flow.release(), world_.stepFor(0.5);
    return attempt;
  }

  /// One place of the held `thing` at `spot` on `surface`, judged (cancelled: no free spot).
  JudgedPlace placeAttempt(const std::string& thing, const twin::Surface& surface,
                           const std::optional<Eigen::Vector3d>& spot) {
    JudgedPlace attempt;
    if (spot) {
      rig_.beginAttempt(thing);
      rig_.user.pointAtSpot(*spot);
      attempt.record = rig_.flow.place(wire::deriveSeed(trial_seed_, 100 + n_));
      world_.setLaserBeams(0);
      world_.stepFor(1.0);
      attempt.judgement = judgePlace(world_, attempt.record, thing, surface, *spot);
      trace_ = rig_.endAttempt(attempt.record);
    } else {
      attempt.record.failure = attempt.judgement.failure = workflow::Failure::kCancelled;
      attempt.record.detail = "no free spot on " + surface.name;
    }
    return attempt;
  }

  /// The attempt's line (and its artifacts), numbered; `driven`: the drive just before it.
  AttemptLine line(const Task& task, const std::string& phase, int retry,
                   const workflow::AttemptRecord& record, const PickJudgement& judged,
                   const twin::DriveResult* driven) {
    const std::string& object = task.item.object;
    if (options_.dump_images)
      dumpAttempt(options_, t_, n_, object + "_" + phase, rig_.robot, worker_.renderer(), world_,
                  record);
    AttemptLine out = attemptLine(options_, t_, n_++, object, record, judged);
    out.trace = std::move(trace_);
    trace_.reset();
    out.retry = retry;
    out.manual = ManualPart{static_cast<int>(record.clusters), record.key_presses};
    TaskPart& part = out.task.emplace();
    part.task = static_cast<int>(task.index);
    part.surface = task.item.surface;
    part.driving_twin_s = driven ? roundedDriveTime_s(driven->duration_s) : 0.0;
    part.driving_m = driven ? roundedLength_m(driven->path_m) : 0.0;
    if (driven && !driven->arrived) part.driving_detail = driven->detail;
    if (driven && driven->route.found && !driven->route.straight_line)
      part.driving_waypoints = driven->route.waypoints.size();
    if (driven && driven->parked_beside_m > 0)
      part.parked_beside_m = roundedLength_m(driven->parked_beside_m);
    PnpPart& pnp = out.pnp.emplace();
    pnp.phase = phase;
    pnp.target_surface = task.to.name;
    pnp.tag = task.item.tag;
    pnp.upright = task.item.upright;
    if (!home_detail_.empty()) pnp.home_detail = home_detail_, home_detail_.clear();
    const twin::Aim& aim = rig_.user.lastAim();
    if (record.failure == workflow::Failure::kDetectLaser && !aim.on_target) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "%d tries; the beam last landed on %s, %.2f m from the point meant", aim.tries,
                    aim.hit_geom.empty() ? "nothing" : aim.hit_geom.c_str(),
                    (aim.hit_W - aim.aimed_W).norm());
      pnp.aim_detail = text;
    }
    return out;
  }

  /// A place attempt's line: as a pick's, success meaning placed, with the place's judgement.
  AttemptLine placeLine(const Task& task, const char* phase, int retry,
                        const JudgedPlace& place_attempt, const twin::DriveResult* driven) {
    const PickJudgement as_pick{place_attempt.judgement.placed, place_attempt.judgement.placed,
                                place_attempt.judgement.failure};
    AttemptLine out = line(task, phase, retry, place_attempt.record, as_pick, driven);
    out.pnp->place_success = place_attempt.judgement.placed;
    out.pnp->place_error_m = roundedLength_m(place_attempt.judgement.error_m);
    if (!place_attempt.judgement.detail.empty())
      out.pnp->place_detail = place_attempt.judgement.detail;
    return out;
  }

  /// Sends the line held back and holds this one.
  void emit(AttemptLine line, std::string what, const char* word) {
    if (held_back_) sink_.write(held_back_->line, held_back_->what, held_back_->word);
    held_back_ = HeldBack{std::move(line), std::move(what), word};
  }

  twin::DriveResult drive(const twin::Surface& surface, const Eigen::Vector3d& p_W,
                          const std::string& carried, const std::string& seen = "") {
    return twin::driveTo(world_, parkingGoal(world_, surface, p_W, options_, rng_, carried, seen),
                         {}, carried);
  }

  /// "trial 3/3  <what>" for the progress line.
  std::string describe(const char* format, const std::string& a, const std::string& b,
                       const char* c) const {
    char what[128];
    const int head = std::snprintf(what, sizeof what, "trial %d/%d  ", t_ + 1, options_.trials);
    std::snprintf(what + head, sizeof what - head, format, a.c_str(), b.c_str(), c);
    return what;
  }

  const int t_;
  const RunContext& run_;
  const ProtocolOptions& options_;
  Worker& worker_;
  AttemptSink& sink_;
  const std::uint64_t trial_seed_;
  std::mt19937_64 rng_;
  const PnpLayout layout_;
  twin::World& world_;
  TrialRig rig_;
  const twin::Pose2d start_;
  // How high the expert has seen a hand from above go where the user parks for a place (the
  // tcp, m above the floor; from the stack's URDF, as `scooter-twin reach` tabulates it).
  const double top_down_reach_m_;
  int n_ = 0;                                       // the trial's next attempt number
  std::optional<HeldBack> held_back_;               // the last line, not yet written
  std::string home_detail_;                         // why the arm could not go home before the pick
  std::optional<std::string> trace_;                // --trace: the last attempt's, for its line
  std::map<std::string, Eigen::Isometry3d> stood_;  // where each object was put on its surface
};

}  // namespace

void pnpTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink) {
  PnpTrial(t, run, worker, sink).run();
}

}  // namespace scooter::experiment
