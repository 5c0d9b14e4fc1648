#pragma once
// What the four protocols' trials share (private to src/experiment): the run's read-only context,
// a worker's simulator, the robot, user and stack of a trial wired together, one judged
// pick-and-drop attempt, its line, and the attempt's artifacts (--dump-images, --video).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "oracles.hpp"
#include "scooter/experiment/attempt_line.hpp"
#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/scoring.hpp"
#include "scooter/experiment/trial_runner.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/kinematics.hpp"
#include "scooter/twin/driver.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/renderer.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/workflow/pick_workflow.hpp"
#include "trace.hpp"

namespace scooter::experiment {

/// What every worker reads and nothing writes.
struct RunContext {
  const ProtocolOptions& options;
  const twin::ObjectCatalogue catalogue;
  /// The scene with the whole catalogue: the room's surfaces, tags and start points, and the
  /// objects' sizes for placing them. Trials run on a scene compiled with their own objects.
  std::shared_ptr<const twin::SceneModel> scene;
  const motion::Kinematics kinematics;
  std::shared_ptr<const grasping::GraspDetector> detector;  // null: ours
  const workflow::WorkflowParams stack;                     // from the parameter file
  const OracleSet oracles;                                  // --oracle
};

/// One worker's simulator for the trial it runs: the scene compiled with only that trial's
/// objects (an object in the model costs every step, even asleep: its six dofs in the dynamics
/// and the solver), a World on it and a Renderer with its own GL context.
class Worker {
 public:
  /// `scene`: how the trials' scenes are compiled (grasp-eval's free hand).
  Worker(const RunContext& run, std::mutex& mujoco_mutex, twin::SceneOptions scene = {})
      : run_(run), mutex_(mujoco_mutex), scene_options_(scene) {}
  /// A fresh world (all objects stowed, the robot at the scene's default start) holding exactly
  /// `objects` (catalogue names), in catalogue order whatever the order given.
  twin::World& load(const std::vector<std::string>& objects);
  twin::World& world() { return *world_; }
  twin::Renderer& renderer() { return *renderer_; }

 private:
  const RunContext& run_;
  std::mutex& mutex_;
  twin::SceneOptions scene_options_;
  std::unique_ptr<twin::World> world_;
  std::unique_ptr<twin::Renderer> renderer_;
};

/// The robot behind the wire, the simulated user at its keys and the stack's workflow on it, as
/// every protocol's trial sets them up: sensor noise from the trial's seed, the user's own
/// stream from it, the stack's parameters with this robot's calibration.
struct TrialRig {
  /// `sunlight`: the IR images' daylight (nullopt: the sensor rig's default, night).
  TrialRig(const RunContext& run, Worker& worker, std::uint64_t trial_seed,
           std::optional<bool> sunlight = {});
  TrialRig(const TrialRig&) = delete;
  TrialRig& operator=(const TrialRig&) = delete;

  TwinRobot robot;
  twin::ExpertUser user;
  workflow::PickWorkflow flow;

  /// Before each attempt (pick or place) at `target`: the trace and the oracles follow it.
  void beginAttempt(const std::string& target);
  /// After it, once judged: its trace (--trace), else nothing.
  std::optional<std::string> endAttempt(const workflow::AttemptRecord& record);

 private:
  void installOracles(const RunContext& run, Worker& worker);
  std::string target_;
  bool oracle_execution_ = false;
  std::unique_ptr<AttemptTracer> tracer_;  // --trace
  std::unique_ptr<twin::World> scratch_;   // --oracle grasps: the checks' copy of the world
  std::unique_ptr<motion::Ur5Ik> ik_;      //   and their lift's IK
};

/// The stack's parameters from the run's parameter file (--params, else params/stack.yaml); each
/// loader names the file, the line and the rule on error.
workflow::WorkflowParams loadStackParams(const ProtocolOptions& options);

/// The trial's seed, from the run's seed and the trial's index.
std::uint64_t trialSeed(const ProtocolOptions& options, int trial);

/// Settles freshly placed objects; a diverging settle is the scene's fault, named.
void settle(twin::World& world, int trial);

/// One object alone at the middle of 8.1's table, upright or lying (the hold test's and the
/// grasp evaluator's case). Its seed is its place in the whole catalogue (upright 2k, lying
/// 2k + 1), so that a case run alone (--objects, --poses) is the same case.
struct AloneCase {
  std::string object;
  bool lying = false;
  int seed_index = 0;
};
/// The cases of `objects` (catalogue names; empty: all) in the poses asked, in catalogue order
/// of the list given. Throws std::invalid_argument naming an object not in the catalogue.
std::vector<AloneCase> aloneCases(const twin::ObjectCatalogue& catalogue,
                                  std::vector<std::string> objects, bool upright, bool lying);
/// Loads the case's world: the object at the table's middle at a yaw from the case's seed, laid
/// on its side if lying, settled. Returns the world; the case's seed in *seed.
twin::World& placeAlone(const RunContext& run, Worker& worker, const AloneCase& c,
                        std::uint64_t* seed);

/// The catalogue's object names, in its order.
std::vector<std::string> catalogueNames(const twin::ObjectCatalogue& catalogue);
/// The catalogue's names, shuffled.
std::vector<std::string> shuffledNames(const twin::ObjectCatalogue& catalogue,
                                       std::mt19937_64& rng);

/// Where the user parks to reach p_W on `surface` (twin::reachParking), with the person's
/// parking error drawn from the trial's generator, where they can also point at what they want
/// (`object`, or the spot p_W; twin::reachParkingInSight). `carried`: the object in the hand.
/// `shift`: where the user chose to park instead (along the edge, further back, m; heading, rad),
/// added to the parking error.
twin::Pose2d parkingGoal(twin::World& world, const twin::Surface& surface,
                         const Eigen::Vector3d& p_W, const ProtocolOptions& options,
                         std::mt19937_64& rng, const std::string& carried = "",
                         const std::string& object = "",
                         const Eigen::Vector3d& shift = Eigen::Vector3d::Zero());

struct JudgedAttempt;
/// A manual selection the expert cancelled because no cluster shown was on the target
/// (twin::ExpertUser::cancelledOffTarget) is what the paper counts it as: a grasp-detection
/// failure, or a planning failure when the on-target grasps had been chosen and found no plan.
void countOffTargetCancel(const twin::ExpertUser& user, JudgedAttempt* attempt);

/// The experimenter between two triggers at `object` (every protocol): an object that no longer
/// rests on `surface` (it fell to the floor, onto the scooter or another surface, or came to rest
/// in or on the hand) is taken and put back upright where it stood (X_W_stood), or on the nearest
/// free spot of the surface (2 cm rings, 1 cm from every other object), and left to settle (the
/// arm stays where it is). As in the paper, where the 90 objects of 8.1 were all
/// retrieved from the table in 104 attempts. Returns whether it was put back (the next line's
/// `reset_by_experimenter`).
bool putBackIfFallen(twin::World& world, const std::string& object, const twin::Surface& surface,
                     const Eigen::Isometry3d& X_W_stood);

/// Times and lengths as the lines carry them: to the microsecond, to the 0.1 mm.
double roundedDriveTime_s(double duration_s);
double roundedLength_m(double path_m);

/// One pick-and-drop attempt at `target` (the user points at it, the stack picks, whatever was
/// dropped comes to rest), judged.
struct JudgedAttempt {
  workflow::AttemptRecord record;
  PickJudgement judgement;
  std::optional<std::string> trace;  // --trace
};
JudgedAttempt pickAndDrop(twin::World& world, TrialRig& rig, const std::string& target,
                          std::uint64_t seed, workflow::Selection selection);

/// 8.1's and 8.2's attempt number `n` at `object`: automatic selection, the planner seeded from
/// the trial's seed and n, recorded with --video, its artifacts dumped with --dump-images; its
/// line has the fields every protocol writes and `retry`.
struct NumberedAttempt {
  JudgedAttempt judged;
  AttemptLine line;
};
NumberedAttempt automaticAttempt(const RunContext& run, Worker& worker, TrialRig& rig, int t, int n,
                                 std::uint64_t trial_seed, const std::string& object, int retry);

/// The line's fields every protocol writes: outcome, judge, stages with both clocks.
AttemptLine attemptLine(const ProtocolOptions& options, int trial, int attempt,
                        const std::string& target, const workflow::AttemptRecord& record,
                        const PickJudgement& judged);

/// --video: records the attempt it lives through (and what follows in its scope) to
/// OUT/videos/t<trial>_a<attempt>_<what>.mp4 from the overview camera.
class VideoOfAttempt {
 public:
  VideoOfAttempt(const ProtocolOptions& options, TwinRobot& robot, int trial, int attempt,
                 const std::string& what);
  ~VideoOfAttempt();
  VideoOfAttempt(const VideoOfAttempt&) = delete;
  VideoOfAttempt& operator=(const VideoOfAttempt&) = delete;

 private:
  TwinRobot& robot_;
  bool on_;
};

/// --dump-images: what the sensors, the stack and the user saw in one attempt, in
/// OUT/images/t<trial>_a<attempt>_<what>/; the robot's recording is cleared for the next.
void dumpAttempt(const ProtocolOptions& options, int trial, int attempt, const std::string& what,
                 TwinRobot& robot, twin::Renderer& renderer, const twin::World& world,
                 const workflow::AttemptRecord& record);

// The protocols' trials, one file each. Each runs trial `t` on the worker's simulator and writes
// its attempts to the sink as they finish.
void isolationTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink);  // 8.1
void insituTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink);     // 8.2
void pnpTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink);        // 8.3
void selectionTrial(int t, const RunContext& run, Worker& worker, AttemptSink& sink);  // 8.4

// Before the first trial: the surfaces a protocol places objects on at random can hold each of
// the objects it may draw for them (8.4: any two side by side), so that no trial's setup meets
// an object that fits nowhere; a trial whose surface has no room for all of them holds fewer and
// says so. Throw std::runtime_error naming the scene file, the surface site and the object's
// footprint against the surface's size. 8.3 puts its objects on the scene's tags, none at random.
void checkIsolationSurfaces(const RunContext& run);  // 8.1
void checkInsituSurfaces(const RunContext& run);     // 8.2
void checkSelectionSurfaces(const RunContext& run);  // 8.4

}  // namespace scooter::experiment
