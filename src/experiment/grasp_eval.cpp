// The grasp evaluator (grasp_eval.hpp): the stack looks, a free-floating 2F-85 tries its grasps.
#include "scooter/experiment/grasp_eval.hpp"
#include "scooter/experiment/run_manifest.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <numeric>
#include <stdexcept>

#include "scooter/common/durable_file.hpp"
#include "scooter/common/folder_lock.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/motion/grasp_selection.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;

// The free hand moves as the arm's hand does in 8.1 (results/isolation/trace.jsonl of the
// reference of 59d4d74, medians of its 90 executions, each step's time to its end and settle): the
// approach's 0.10 m in 0.755 s, the lift's 0.20 m in 1.057 s, each with a triangular speed
// profile. The shake's turns run at the planner's joint limits (params: max_velocity_radps,
// max_acceleration_radps2), as the wrist would turn them.
constexpr double kApproach_s = 0.755;
constexpr double kLift_s = 1.057;
constexpr double kLift_m = 0.20;
constexpr double kShake_rad = M_PI / 4;
constexpr double kSettle_s = 0.2;   // the target held still after the approach, the lift, the shake
constexpr double kPushed_m = 0.01;  // the approach moved the object this far: `pushed`

/// s(t) in [0, 1] of a symmetric trapezoid over T seconds, accelerating for ta (<= T / 2).
double trapezoid(double t, double T, double ta) {
  if (t <= 0) return 0;
  if (t >= T) return 1;
  const double v = 1 / (T - ta);  // the cruise speed, in s per second
  if (t < ta) return 0.5 * v / ta * t * t;
  if (t > T - ta) return 1 - 0.5 * v / ta * (T - t) * (T - t);
  return v * (t - 0.5 * ta);
}

/// Drives the free hand's target from `from` to `to` (translation straight, rotation about the
/// tcp) over T seconds accelerating for ta, then holds it still for settle_s. False if the
/// world diverged.
bool driveHand(twin::World& w, const Eigen::Isometry3d& from, const Eigen::Isometry3d& to, double T,
               double ta, double settle_s) {
  const Eigen::Quaterniond q0(from.linear()), q1(to.linear());
  const double t0 = w.time_s();
  while (w.time_s() - t0 < T + settle_s) {
    const double s = trapezoid(w.time_s() - t0, T, ta);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q0.slerp(s, q1).toRotationMatrix();
    X.translation() = (1 - s) * from.translation() + s * to.translation();
    w.driveFreeHand(X);
    if (!w.step()) return false;
  }
  return true;
}

/// A turn of `angle` at the joint limits: trapezoidal, or triangular when too short to cruise.
void turnTiming(double angle, const motion::PlannerParams& p, double* T, double* ta) {
  const double v = p.max_velocity_radps, a = p.max_acceleration_radps2;
  if (angle >= v * v / a) {
    *ta = v / a;
    *T = angle / v + *ta;
  } else {
    *ta = std::sqrt(angle / a);
    *T = 2 * *ta;
  }
}

/// Whether the object touches a geom of each finger (pad, plate or knuckle), as last computed.
bool betweenFingers(const twin::World& w, const std::string& object) {
  bool left = false, right = false;
  for (const auto& g : w.objectContacts(object)) {
    if (!twin::isHandGeom(g)) continue;
    left = left || g.find("left") != std::string::npos;
    right = right || g.find("right") != std::string::npos;
  }
  return left && right;
}

double angleDeg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180 / M_PI; }

}  // namespace

GraspTry tryGrasp(twin::World& w, const grasping::Grasp& g, const std::string& object,
                  const motion::MotionParams& motion, const GraspSnapshot& snapshot) {
  const Eigen::Isometry3d X_WV = w.X_WV(), X_WO = w.objectPose(object);
  const auto phase = [&](const char* name) {
    if (snapshot) snapshot(name, w);
  };
  GraspTry t;
  t.score = g.score;
  t.width_m = g.width_m;
  const Eigen::Isometry3d grasp_W = X_WV * motion::tcpPose(g);
  const Eigen::Isometry3d X_OTcp = X_WO.inverse() * grasp_W;
  t.p_O = X_OTcp.translation();
  t.approach_O = X_OTcp.linear().col(2);
  t.closing_O = X_OTcp.linear().col(1);
  const Eigen::Isometry3d pre_W =
      X_WV * motion::preGraspPose(g, motion.selection.pregrasp_distance_m);
  const auto diverged = [&] {
    t.outcome = "diverged";
    return t;
  };
  w.setGripperWidth(wire::kGripperStroke_m);
  w.placeFreeHand(pre_W);
  if (!driveHand(w, pre_W, grasp_W, kApproach_s, kApproach_s / 2, kSettle_s)) return diverged();
  t.pushed = (w.objectPose(object).translation() - X_WO.translation()).norm() >= kPushed_m;
  phase("approached");
  const wire::MotionResult closed =
      w.runGripper(wire::GripperCommand{0.0, 0.05, motion.planner.grasp_force_n});
  if (closed.status == wire::MotionStatus::kDiverged) return diverged();
  phase("closed");
  if (!betweenFingers(w, object)) {
    t.outcome = "missed";
    return t;
  }
  const Eigen::Isometry3d X_TcpO_closed = w.X_WTcp().inverse() * w.objectPoseAtKinematics(object);
  // Lifted from where the hand was told to grasp (the target stays continuous even where the
  // table held the hand above it).
  Eigen::Isometry3d up = grasp_W;
  up.translation().z() += kLift_m;
  if (!driveHand(w, grasp_W, up, kLift_s, kLift_s / 2, kSettle_s)) return diverged();
  phase("lifted");
  if (!betweenFingers(w, object)) {
    t.outcome = "lost in the lift";
    return t;
  }
  Eigen::Isometry3d at = up;
  for (const Eigen::Vector3d axis : {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}) {
    double angle = 0;
    for (const double next : {kShake_rad, -kShake_rad, 0.0}) {
      Eigen::Isometry3d to = up;
      to.linear() = Eigen::AngleAxisd(next, axis).toRotationMatrix() * up.linear();
      double T = 0, ta = 0;
      turnTiming(std::abs(next - angle), motion.planner, &T, &ta);
      if (!driveHand(w, at, to, T, ta, 0)) return diverged();
      at = to, angle = next;
    }
  }
  if (!w.stepFor(kSettle_s)) return diverged();
  phase("shaken");
  if (!betweenFingers(w, object)) {
    t.outcome = "lost in the shake";
    return t;
  }
  t.outcome = "held";
  const Eigen::Isometry3d X_TcpO = w.X_WTcp().inverse() * w.objectPoseAtKinematics(object);
  t.slip_m = (X_TcpO.translation() - X_TcpO_closed.translation()).norm();
  t.slip_deg = angleDeg(X_TcpO_closed.linear().transpose() * X_TcpO.linear());
  return t;
}

namespace {

/// x to `per` parts of a unit (1e4: to the 0.1 mm, the trace's rounding).
double rounded(double x, double per) { return std::round(x * per) / per; }

json vector3Json(const Eigen::Vector3d& v) {
  return {rounded(v.x(), 1e4), rounded(v.y(), 1e4), rounded(v.z(), 1e4)};
}

Eigen::Vector3d vector3Json(const json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

/// A case's lines: one per grasp tried, or one (rank -1) when the stack found none.
std::string caseLines(const GraspEvalCase& c) {
  std::string out;
  if (c.tries.empty()) {
    json j = {{"object", c.object},
              {"pose", poseName(c.lying)},
              {"rank", -1},
              {"candidates", c.candidates},
              {"outcome", "no grasp"}};
    if (!c.failure.empty()) j["failure"] = c.failure;
    if (!c.detail.empty()) j["detail"] = c.detail;
    return j.dump() + "\n";
  }
  for (const auto& t : c.tries) {
    json j = {{"object", c.object},
              {"pose", poseName(c.lying)},
              {"rank", t.rank},
              {"candidates", c.candidates},
              {"score", rounded(t.score, 1e4)},
              {"width_m", rounded(t.width_m, 1e4)},
              {"p_O", vector3Json(t.p_O)},
              {"approach_O", vector3Json(t.approach_O)},
              {"closing_O", vector3Json(t.closing_O)},
              {"outcome", t.outcome},
              {"pushed", t.pushed}};
    if (t.success()) j["slip"] = {{"m", rounded(t.slip_m, 1e4)}, {"deg", rounded(t.slip_deg, 10)}};
    out += j.dump() + "\n";
  }
  return out;
}

/// Cases by object and pose (lying or not).
using GraspEvalCasesByKey = std::map<std::pair<std::string, bool>, GraspEvalCase>;

/// The cases a previous run's lines hold (--resume), keyed by object and pose: those whose lines
/// are all there (ranks 0 .. min(top, candidates) - 1, or the one line of a case without grasps).
/// A last line cut short (the run stopped while writing it) is dropped with its case, and said
/// in *note; a bad line elsewhere is an error naming it.
GraspEvalCasesByKey readCases(const std::filesystem::path& file, int top, std::string* note) {
  GraspEvalCasesByKey cases;
  std::vector<std::string> text;
  {
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) text.push_back(line);
  }
  while (!text.empty() && text.back().empty()) text.pop_back();
  if (!text.empty() && !json::accept(text.back())) {
    *note = file.string() + ":" + std::to_string(text.size()) +
            ": a line cut short, dropped with its case";
    text.pop_back();
  }
  for (std::size_t k = 0; k < text.size(); ++k) {
    const std::string& line = text[k];
    const int n = static_cast<int>(k) + 1;
    if (line.empty()) continue;
    try {
      const json j = json::parse(line);
      const bool lying = j.at("pose").get<std::string>() == "lying";
      GraspEvalCase& c = cases[{j.at("object").get<std::string>(), lying}];
      c.object = j.at("object").get<std::string>();
      c.lying = lying;
      c.candidates = j.at("candidates").get<int>();
      if (j.at("rank").get<int>() < 0) {
        c.failure = j.value("failure", "");
        c.detail = j.value("detail", "");
        continue;
      }
      GraspTry t;
      t.rank = j.at("rank").get<int>();
      t.score = j.at("score").get<double>();
      t.width_m = j.at("width_m").get<double>();
      t.p_O = vector3Json(j.at("p_O"));
      t.approach_O = vector3Json(j.at("approach_O"));
      t.closing_O = vector3Json(j.at("closing_O"));
      t.outcome = j.at("outcome").get<std::string>();
      t.pushed = j.at("pushed").get<bool>();
      if (j.contains("slip")) {
        t.slip_m = j["slip"].at("m").get<double>();
        t.slip_deg = j["slip"].at("deg").get<double>();
      }
      c.tries.push_back(t);
    } catch (const json::exception& e) {
      throw std::runtime_error(file.string() + ":" + std::to_string(n) +
                               ": not a grasp-eval line (" + e.what() + ")");
    }
  }
  for (auto it = cases.begin(); it != cases.end();) {
    const GraspEvalCase& c = it->second;
    bool whole = static_cast<int>(c.tries.size()) == std::min(top, c.candidates) ||
                 (c.tries.empty() && c.candidates == 0);
    for (std::size_t r = 0; whole && r < c.tries.size(); ++r)
      whole = c.tries[r].rank == static_cast<int>(r);
    it = whole ? std::next(it) : cases.erase(it);
  }
  return cases;
}

/// One case: the object alone at the table's middle (placed as the hold test places it), the
/// stack's look, the free hand's tries.
GraspEvalCase evalCase(const RunContext& run, Worker& worker, const AloneCase& alone,
                       const GraspEvalOptions& options) {
  const std::string& object = alone.object;
  const bool lying = alone.lying;
  std::uint64_t seed = 0;
  twin::World& world = placeAlone(run, worker, alone, &seed);
  TrialRig rig(run, worker, seed);
  rig.user.pointAt(object);
  const workflow::AttemptRecord record = rig.flow.detect();
  world.laser().setBeams(0);
  GraspEvalCase c;
  c.object = object;
  c.lying = lying;
  c.candidates = static_cast<int>(record.candidates.size());
  if (record.candidates.empty()) {
    c.failure = workflow::name(record.failure);
    c.detail = record.detail;
    return c;
  }
  std::vector<std::size_t> order(record.candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return record.candidates[a].score > record.candidates[b].score;
  });
  const Eigen::Isometry3d X_WO = world.objectPose(object);
  twin::World trial(world.scenePtr());
  for (int k = 0; k < std::min<int>(options.top, static_cast<int>(order.size())); ++k) {
    trial.copyStateFrom(world);
    // --dump-images: each phase seen from 0.9 m, from the table's side, looking 12 cm above
    // where the object stood (the lift rises through the frame).
    const std::filesystem::path dir = options.out / "images";
    const GraspSnapshot snapshot = [&](const char* phase, const twin::World& w) {
      if (!options.dump_images) return;
      twin::FreeCamera camera;
      camera.lookat_W = X_WO.translation() + Eigen::Vector3d(0, 0, 0.12);
      camera.distance_m = 0.9;
      camera.azimuth_deg = 0;
      camera.elevation_deg = -20;
      std::filesystem::create_directories(dir);
      interface::writePng(
          dir / (object + "_" + poseName(lying) + "_r" + std::to_string(k) + "_" + phase + ".png"),
          worker.renderer().renderFree(w, camera, 480, 360).rgb);
    };
    GraspTry t = tryGrasp(trial, record.candidates[order[k]], object, run.stack.motion, snapshot);
    t.rank = k;
    c.tries.push_back(t);
  }
  return c;
}

/// The options a run needs: an --out, a pose, --top 1 or more.
void checkGraspEvalOptions(const GraspEvalOptions& options) {
  if (options.out.empty()) throw std::invalid_argument("grasp-eval: --out is required");
  if (!options.upright && !options.lying)
    throw std::invalid_argument("--poses names no pose (upright, lying)");
  if (options.top < 1) throw std::invalid_argument("--top must be 1 or more");
}

/// The run's lines begun (`lines`, with the settings they are made with, `settings`, written to
/// `settings_file` by the caller). --resume: a previous run's settings must be these, and the
/// cases its lines finished are kept (returned); else the lines must be new or empty.
GraspEvalCasesByKey graspEvalResumed(const GraspEvalOptions& options, const json& settings,
                                     const std::filesystem::path& lines,
                                     const std::filesystem::path& settings_file,
                                     const std::function<void(const std::string&)>& progress) {
  GraspEvalCasesByKey done_before;
  if (options.resume && std::filesystem::exists(lines)) {
    if (std::filesystem::exists(settings_file) && !std::filesystem::is_regular_file(settings_file))
      throw std::invalid_argument("--resume: " + settings_file.string() +
                                  ": not a file (expected the settings grasp-eval writes)");
    if (std::filesystem::exists(settings_file)) {
      std::ifstream in(settings_file);
      const json before = json::parse(in, nullptr, false);
      for (const char* key : {"seed", "top", "params", "params_hash", "min_score"})
        if (before.is_discarded() || before.value(key, json()) != settings[key])
          throw std::invalid_argument(
              "--resume: " + settings_file.string() + " was made with " + key + " = " +
              (before.is_discarded() ? std::string("?") : before.value(key, json()).dump()) +
              ", this run has " + settings[key].dump() + " (use another --out)");
    }
    std::string note;
    done_before = readCases(lines, options.top, &note);
    // Cases kept without the settings they were made with: nothing says they are this run's.
    if (!done_before.empty() && !std::filesystem::exists(settings_file))
      throw std::invalid_argument(
          "--resume: " + settings_file.string() +
          ": missing, so --resume cannot tell whether the cases kept in " + lines.string() +
          " are this run's (seed, top, the parameter file and its content); run again into "
          "another --out");
    if (!note.empty()) progress(note);
  } else {
    if (std::filesystem::exists(lines) && std::filesystem::file_size(lines) > 0)
      throw std::invalid_argument(lines.string() +
                                  " exists: pass --resume to continue it, or another --out");
    durable::replaceFile(lines, "");
  }
  return done_before;
}

/// A case's progress line, the `done`th of `pending`: its best grasp's outcome and how many held.
std::string graspEvalProgress(int done, std::size_t pending, const GraspEvalCase& c) {
  int held = 0;
  for (const auto& t : c.tries) held += t.success();
  char line[200];
  if (c.tries.empty())
    std::snprintf(line, sizeof line, "[%d/%zu] %s %s: no grasp (%s)", done, pending,
                  c.object.c_str(), poseName(c.lying), c.failure.c_str());
  else
    std::snprintf(line, sizeof line, "[%d/%zu] %s %s: best %s (score %.2f); %d of %zu held", done,
                  pending, c.object.c_str(), poseName(c.lying), c.tries.front().outcome.c_str(),
                  c.tries.front().score, held, c.tries.size());
  return line;
}

/// Every case's lines: the selection's (`results`, of `cases`) in catalogue order, then those of
/// an earlier run outside it (kept).
std::string graspEvalSortedLines(const std::vector<GraspEvalCase>& results,
                                 const GraspEvalCasesByKey& done_before,
                                 const std::vector<AloneCase>& cases) {
  std::string sorted;
  for (const auto& c : results) sorted += caseLines(c);
  for (const auto& done : done_before) {
    const auto& key = done.first;  // a lambda may not capture a structured binding (C++17)
    const bool selected = std::any_of(cases.begin(), cases.end(), [&](const AloneCase& k) {
      return k.object == key.first && k.lying == key.second;
    });
    if (!selected) sorted += caseLines(done.second);
  }
  return sorted;
}

}  // namespace

std::vector<GraspEvalCase> runGraspEval(const GraspEvalOptions& options,
                                        const std::function<void(const std::string&)>& progress) {
  // 1. The options, the cases, what every case reads.
  checkGraspEvalOptions(options);
  ProtocolOptions protocol;
  protocol.seed = options.seed;
  protocol.jobs = options.jobs;
  protocol.params = options.params;
  protocol.out = options.out;
  protocol = validated(protocol);  // the jobs' range, 8.1's scene
  auto catalogue = twin::ObjectCatalogue::loadDefault();
  // The hold test's cases, on the same yaw and noise.
  const std::vector<AloneCase> cases =
      aloneCases(catalogue, options.objects, options.upright, options.lying);
  auto scene = twin::SceneModel::load(protocol.scene, catalogue.objects());
  const RunContext run{
      protocol, std::move(catalogue),      std::move(scene), motion::Kinematics::loadDefault(),
      nullptr,  loadStackParams(protocol), OracleSet{}};

  // 2. The lines, new or resumed with the settings they were made with.
  const durable::FolderLock folder_lock(options.out);  // one writer per results folder
  const std::filesystem::path lines = options.out / "grasp_eval.jsonl";
  // The settings the lines were made with: a resumed run must share them.
  // The parameter file by its content too: one edited in place between two runs is another file.
  const json settings = {{"seed", options.seed},
                         {"top", options.top},
                         {"params", protocol.params.string()},
                         {"params_hash", manifestOf(protocol).params_hash},
                         {"min_score", run.stack.detector.min_score}};
  const std::filesystem::path settings_file = options.out / "grasp_eval.run.json";
  const GraspEvalCasesByKey done_before =
      graspEvalResumed(options, settings, lines, settings_file, progress);
  durable::replaceFile(settings_file, settings.dump(2) + "\n");

  // 3. The cases not kept, on --jobs workers with a free hand, each case's lines written as it
  // ends.
  durable::AppendFile file(lines);
  std::vector<GraspEvalCase> results(cases.size());
  std::vector<int> pending;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto it = done_before.find({cases[i].object, cases[i].lying});
    if (it != done_before.end())
      results[i] = it->second;
    else
      pending.push_back(static_cast<int>(i));
  }
  if (pending.size() < cases.size())
    progress(std::to_string(cases.size() - pending.size()) + " of " + std::to_string(cases.size()) +
             " cases kept from " + lines.string());
  std::mutex mujoco_mutex, write_mutex;
  std::vector<std::unique_ptr<Worker>> workers(protocol.jobs);
  int done = 0;
  runTrials(pending, protocol.jobs, [&](int i, int thread) {
    if (!workers[thread])
      workers[thread] =
          std::make_unique<Worker>(run, mujoco_mutex, twin::SceneOptions{/*free_hand=*/true});
    GraspEvalCase c = evalCase(run, *workers[thread], cases[i], options);
    std::lock_guard<std::mutex> lock(write_mutex);
    file.append(caseLines(c));
    progress(graspEvalProgress(++done, pending.size(), c));
    results[i] = std::move(c);
  });

  // 4. The lines in order, and the reports.
  durable::replaceFile(lines, graspEvalSortedLines(results, done_before, cases));
  writeGraspEvalReports(results, options, run.stack.detector.min_score);
  return results;
}

}  // namespace scooter::experiment
