#include "scooter/experiment/protocol.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

#include "scooter/experiment/placement.hpp"
#include "scooter/grasping/grasp_io.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/experiment/scoring.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/twin/driver.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/wire/seed.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;

/// The finished trials' lines of an existing results file, by trial (the rest is dropped).
std::map<int, std::vector<std::string>> finishedTrials(const std::filesystem::path& file, const ProtocolOptions& o) {
  std::map<int, std::vector<std::string>> lines;
  std::set<int> done;
  std::ifstream in(file);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception&) {
      if (in.peek() == EOF) break;  // a line cut by the kill: the attempt is run again
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": not a JSON line");
    }
    if (j.value("protocol", "") != o.protocol || j.value("seed", std::uint64_t(0)) != o.seed)
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": a " +
                               j.value("protocol", "?") + " run with seed " +
                               std::to_string(j.value("seed", std::uint64_t(0))) +
                               "; --resume continues only the same protocol and --seed");
    if (!j.contains("trial") || !j["trial"].is_number_integer())
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": no integer \"trial\" field");
    const int trial = j["trial"].get<int>();
    lines[trial].push_back(line);
    if (j.value("trial_done", false)) done.insert(trial);
  }
  for (auto it = lines.begin(); it != lines.end();) it = done.count(it->first) ? std::next(it) : lines.erase(it);
  return lines;
}

/// Rewrites the file in (trial, attempt) order, atomically.
void sortLines(const std::filesystem::path& file) {
  std::vector<std::pair<std::pair<int, int>, std::string>> lines;
  {
    std::ifstream in(file);
    for (std::string l; std::getline(in, l);) {
      if (l.empty()) continue;
      const json j = json::parse(l);
      lines.push_back({{j.at("trial").get<int>(), j.at("attempt").get<int>()}, l});
    }
  }
  std::stable_sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const std::filesystem::path tmp = file.string() + ".sorting";
  {
    std::ofstream out(tmp, std::ios::trunc);
    for (const auto& l : lines) out << l.second << '\n';
  }
  std::filesystem::rename(tmp, file);
}

/// What every worker reads and nothing writes.
struct Shared {
  const ProtocolOptions& o;
  const twin::ObjectCatalogue catalogue;
  /// The scene with the whole catalogue: the room's surfaces, tags and start points, and the
  /// objects' sizes for placing them. Trials run on a scene compiled with their own objects.
  std::shared_ptr<const twin::SceneModel> scene;
  const motion::Kinematics kinematics;
  std::shared_ptr<const grasping::GraspDetector> detector;  // null: ours
  const workflow::WorkflowParams stack;                       // from the parameter file
};

/// One worker's simulator for the trial it runs: the scene compiled with only that trial's
/// objects (an object in the model costs every step, even asleep: its six dofs in the dynamics
/// and the solver; 30 stowed objects made an idle step 2.8 times dearer), a World on it and a
/// Renderer with its own GL context.
class Worker {
 public:
  Worker(const Shared& s, std::mutex& mujoco_mutex) : s_(s), mutex_(mujoco_mutex) {}

  /// A fresh world (all objects stowed, the robot at the scene's default start) holding exactly
  /// `objects` (catalogue names), in catalogue order whatever the order given.
  twin::World& load(const std::vector<std::string>& objects) {
    std::vector<twin::ObjectSpec> specs;
    for (const auto& spec : s_.catalogue.objects())
      if (std::find(objects.begin(), objects.end(), spec.name) != objects.end()) specs.push_back(spec);
    renderer_.reset();  // one GL context per worker at a time
    world_.reset();
    std::lock_guard<std::mutex> lock(mutex_);  // MuJoCo's XML loader and GL loader: one at a time
    auto scene = twin::SceneModel::load(s_.o.scene, specs);
    world_ = std::make_unique<twin::World>(scene);
    world_->setSleeping(s_.o.sleeping);
    renderer_ = std::make_unique<twin::Renderer>(scene->model());
    return *world_;
  }
  twin::World& world() { return *world_; }
  twin::Renderer& renderer() { return *renderer_; }

 private:
  const Shared& s_;
  std::mutex& mutex_;
  std::unique_ptr<twin::World> world_;
  std::unique_ptr<twin::Renderer> renderer_;
};

/// Where finished attempts go: the results file (a line each, flushed) and the progress lines.
class Sink {
 public:
  Sink(const std::filesystem::path& file, const std::function<void(const std::string&)>& progress,
       int expected_attempts, int expected_tasks = 0)
      : out_(file, std::ios::app), progress_(progress), expected_(expected_attempts), expected_tasks_(expected_tasks),
        started_(std::chrono::steady_clock::now()) {}

  void write(const json& line, const PickJudgement& judged, const std::string& what,
             const char* success = "in basket") {
    std::lock_guard<std::mutex> lock(mutex_);
    out_ << line.dump() << '\n';
    out_.flush();
    ++summary.attempts;
    summary.detected += judged.detected;
    summary.grasped += judged.grasped;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    // By tasks where the lines mark them (retries and moved neighbours make a task's attempts
    // vary), else by attempts.
    tasks_done_ += line.value("task_done", false);
    const double to_go = expected_tasks_ > 0 && tasks_done_ > 0
                             ? elapsed / tasks_done_ * std::max(0, expected_tasks_ - tasks_done_)
                             : elapsed / summary.attempts * std::max(0, expected_ - summary.attempts);
    char text[320];
    std::snprintf(text, sizeof text, "%-44s %-13s grasp SR %d/%d  %.0f s elapsed, ~%.0f s to go", what.c_str(),
                  judged.grasped ? success : workflow::name(judged.failure), summary.grasped,
                  summary.attempts, elapsed, to_go);
    progress_(text);
  }
  ProtocolSummary summary;

 private:
  std::mutex mutex_;
  std::ofstream out_;
  const std::function<void(const std::string&)>& progress_;
  int expected_, expected_tasks_, tasks_done_ = 0;
  std::chrono::steady_clock::time_point started_;
};

/// The attempt's line: outcome, judge, stages with both clocks.
json attemptLine(const ProtocolOptions& o, int trial, int attempt, const std::string& target,
                 const workflow::AttemptRecord& rec, const PickJudgement& judged) {
  json j;
  j["protocol"] = o.protocol;
  j["seed"] = o.seed;
  j["trial"] = trial;
  j["attempt"] = attempt;
  j["target"] = target;
  j["laser_detected"] = rec.laser_V.has_value();
  j["detection_success"] = judged.detected;
  j["grasp_success"] = judged.grasped;
  j["failure"] = workflow::name(judged.failure);
  j["detail"] = rec.detail;
  j["grasps"] = rec.grasps;
  j["reachable"] = rec.reachable;
  json stages = json::object();
  double twin_total = 0, compute_total = 0;
  for (const auto& s : rec.stages) {
    json& st = stages[workflow::name(s.stage)];
    st["ok"] = s.ok;
    st["twin_s"] = std::round(1e6 * (st.value("twin_s", 0.0) + s.robot_s)) / 1e6;
    st["compute_s"] = st.value("compute_s", 0.0) + s.compute_s;
    twin_total += s.robot_s;
    compute_total += s.compute_s;
  }
  j["stages"] = stages;
  j["twin_s"] = std::round(1e6 * twin_total) / 1e6;  // simulated seconds, to the microsecond
  j["compute_s"] = compute_total;
  return j;
}

/// Settles freshly placed objects; a diverging settle is the scene's fault, named.
void settle(twin::World& world, int trial) {
  if (!world.stepFor(1.0))
    throw std::runtime_error("physics diverged while trial " + std::to_string(trial) + "'s objects settled");
}

std::vector<std::string> shuffledNames(const twin::ObjectCatalogue& catalogue, std::mt19937_64& rng) {
  std::vector<std::string> names;
  for (const auto& s : catalogue.objects()) names.push_back(s.name);
  std::shuffle(names.begin(), names.end(), rng);
  return names;
}

/// One pick-and-drop attempt at `target`, judged; the user's key presses come from `user`.
struct Judged {
  workflow::AttemptRecord record;
  PickJudgement judgement;
};
Judged attempt(twin::World& world, ExpertUser& user, workflow::PickWorkflow& flow,
               const std::string& target, std::uint64_t seed, workflow::Selection selection) {
  user.pointAt(target);
  const Eigen::Isometry3d X_VO = world.X_WV().inverse() * world.objectPose(target);
  Judged r;
  r.record = flow.pickAndDrop(seed, selection);
  world.setLaserBeams(0);
  world.stepFor(1.0);  // whatever was dropped comes to rest
  r.judgement = judgePick(world, r.record, target, X_VO);
  return r;
}

/// --video: records the attempt it lives through (and what follows in its scope) to
/// OUT/videos/t<trial>_a<attempt>_<what>.mp4 from the overview camera.
class VideoOfAttempt {
 public:
  VideoOfAttempt(const ProtocolOptions& o, TwinRobot& robot, int trial, int attempt, const std::string& what)
      : robot_(robot), on_(o.video) {
    if (!on_) return;
    char name[160];
    std::snprintf(name, sizeof name, "t%02d_a%03d_%s.mp4", trial, attempt, what.c_str());
    std::filesystem::create_directories(o.out / "videos");
    robot_.startVideo(o.out / "videos" / name);
  }
  ~VideoOfAttempt() {
    if (on_) robot_.stopVideo();
  }
  VideoOfAttempt(const VideoOfAttempt&) = delete;
  VideoOfAttempt& operator=(const VideoOfAttempt&) = delete;

 private:
  TwinRobot& robot_;
  bool on_;
};

/// The stack's parameters for a protocol run: the parameter file's, this robot's calibration,
/// and what --dump-images needs the stack to keep.
workflow::WorkflowParams stackParams(const twin::World& world, const Shared& s) {
  workflow::WorkflowParams p = calibratedParams(world, s.stack);
  p.draw_monitor = p.keep_artifacts = s.o.dump_images;
  return p;
}

/// --dump-images: what the sensors, the stack and the user saw in one attempt, in
/// OUT/images/t<trial>_a<attempt>_<what>/; the robot's recording is cleared for the next.
void dumpAttempt(const ProtocolOptions& o, int trial, int attempt, const std::string& what, TwinRobot& robot,
                 twin::Renderer& renderer, const twin::World& world, const workflow::AttemptRecord& rec) {
  char name[160];
  std::snprintf(name, sizeof name, "t%02d_a%03d_%s", trial, attempt, what.c_str());
  const std::filesystem::path dir = o.out / "images" / name;
  std::filesystem::create_directories(dir);
  const Recording& r = robot.recording();
  // The IR images with the laser candidates of the last capture marked (green: part of a spot
  // the stack found, red: rejected).
  for (std::size_t s = 0; s < r.frames.size(); ++s) {
    const auto& f = r.frames[s];
    interface::writePng(dir / ("depth_" + f.sensor_name + ".png"), interface::colorizeDepth(f.depth));
    std::vector<Eigen::Vector2d> kept, rejected;
    for (const auto& c : rec.laser.candidates)
      if (c.sensor == static_cast<int>(s)) (c.kept ? kept : rejected).push_back(c.px);
    interface::writePng(dir / ("ir_" + f.sensor_name + ".png"), interface::markSpots(f.ir, kept, rejected));
  }
  // The last capture's laser candidates, for a failed detection's post-mortem.
  json laser = {{"state", rec.laser.detected() ? "detected" : "not detected"}, {"reason", rec.laser.reason},
                {"candidates", json::array()}};
  for (const auto& c : rec.laser.candidates)
    laser["candidates"].push_back({{"sensor", c.sensor < static_cast<int>(r.frames.size()) ? r.frames[c.sensor].sensor_name : "?"},
                                   {"px", {c.px.x(), c.px.y()}}, {"peak", c.peak}, {"contrast", c.contrast},
                                   {"area_px", c.area_px}, {"has_depth", c.has_depth},
                                   {"p_V", {c.p_V.x(), c.p_V.y(), c.p_V.z()}}, {"on_robot", c.on_robot},
                                   {"kept", c.kept}});
  std::ofstream(dir / "laser.json") << laser.dump(2) << "\n";
  if (rec.segment_cloud && !rec.segment_cloud->empty()) perception::savePcd(dir / "segment.pcd", *rec.segment_cloud);
  if (!rec.candidates.empty()) grasping::writeJson(dir / "grasps.json", rec.candidates);
  if (!r.dsar.data.empty()) interface::writePng(dir / "dsar.png", r.dsar);
  if (!r.lit_scene.data.empty()) interface::writePng(dir / "lit_scene.png", r.lit_scene);
  if (!r.monitor_choice.image.data.empty()) interface::writePng(dir / "monitor_choice.png", r.monitor_choice.image);
  if (!r.monitor_last.image.data.empty()) interface::writePng(dir / "monitor.png", r.monitor_last.image);
  interface::writePng(dir / "overview_after.png",
                      renderer.renderFree(world, twin::Renderer::overviewCamera(world), 960, 540).rgb);
  robot.clearRecording();
}

void isolationTrial(int t, const Shared& s, Worker& w, Sink& sink) {
  const ProtocolOptions& o = s.o;
  const std::uint64_t trial_seed = wire::deriveSeed(o.seed, static_cast<std::uint64_t>(t));
  std::mt19937_64 rng(trial_seed);
  std::vector<std::string> names = shuffledNames(s.catalogue, rng);
  names.resize(o.objects_per_trial);
  twin::World& world = w.load(names);
  const twin::Surface& table = nearestSurface(world);
  for (const auto& p : randomPlacements(*s.scene, table, names, 0.02, rng))
    world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
  settle(world, t);

  twin::SensorRigOptions rig;
  rig.seed = trial_seed;
  TwinRobot robot(world, w.renderer(), rig, {0.3, o.dump_images});
  ExpertUser user(world, wire::deriveSeed(trial_seed, 1));
  robot.setUser([&] { return user.press(robot.monitor()); });
  workflow::PickWorkflow flow(robot, s.kinematics, stackParams(world, s), s.detector);
  const std::vector<std::string> order = ExpertUser::order(world, names);
  int n = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const std::string& object = order[i];
    for (int k = 0; k < o.attempts_per_object; ++k) {
      VideoOfAttempt video(o, robot, t, n, object);
      const Judged r = attempt(world, user, flow, object, wire::deriveSeed(trial_seed, 100 + n),
                               workflow::Selection::kAutomatic);
      if (o.dump_images) dumpAttempt(o, t, n, object, robot, w.renderer(), world, r.record);
      json j = attemptLine(o, t, n++, object, r.record, r.judgement);
      j["retry"] = k;
      const bool grasped = r.judgement.grasped;
      // The trial's last line is marked when it is known.
      if ((grasped || k + 1 == o.attempts_per_object) && i + 1 == order.size()) j["trial_done"] = true;
      char what[96];
      std::snprintf(what, sizeof what, "trial %d/%d  %s%s", t + 1, o.trials, object.c_str(), k ? " (again)" : "");
      sink.write(j, r.judgement, what);
      if (grasped) {
        world.stowObject(object);  // the user empties the basket
        break;
      }
    }
  }
}

void selectionTrial(int t, const Shared& s, Worker& w, Sink& sink) {
  const ProtocolOptions& o = s.o;
  const std::uint64_t trial_seed = wire::deriveSeed(o.seed, static_cast<std::uint64_t>(t));
  std::mt19937_64 rng(trial_seed);
  std::vector<std::string> names = shuffledNames(s.catalogue, rng);
  names.resize(2);
  twin::World& world = w.load(names);
  const std::string target = names[std::uniform_int_distribution<int>(0, 1)(rng)];
  world.reset();
  const twin::Surface& table = nearestSurface(world);
  const std::vector<Placement> pair = sideBySidePlacements(*s.scene, table, names[0], names[1], 0.0, 0.02, rng);

  const workflow::Selection modes[] = {workflow::Selection::kAutomatic, workflow::Selection::kManual};
  for (int m = 0; m < 2; ++m) {
    // Each mode from the same scene, with the same sensor noise, aim and planner seed.
    world.reset();
    for (const auto& p : pair) world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
    settle(world, t);
    twin::SensorRigOptions rig;
    rig.seed = trial_seed;
    TwinRobot robot(world, w.renderer(), rig, {0.3, o.dump_images});
    ExpertUser user(world, wire::deriveSeed(trial_seed, 1));
    robot.setUser([&] { return user.press(robot.monitor()); });
    workflow::PickWorkflow flow(robot, s.kinematics, stackParams(world, s), s.detector);
    VideoOfAttempt video(o, robot, t, m, target + "_" + workflow::name(modes[m]));
    const Judged r = attempt(world, user, flow, target, wire::deriveSeed(trial_seed, 100), modes[m]);
    if (o.dump_images) dumpAttempt(o, t, m, target, robot, w.renderer(), world, r.record);
    json j = attemptLine(o, t, m, target, r.record, r.judgement);
    j["mode"] = workflow::name(modes[m]);
    j["neighbour"] = names[0] == target ? names[1] : names[0];
    j["clusters"] = r.record.clusters;
    j["key_presses"] = r.record.key_presses;
    if (m == 1) j["trial_done"] = true;
    char what[96];
    std::snprintf(what, sizeof what, "trial %d/%d  %s %s", t + 1, o.trials, target.c_str(), workflow::name(modes[m]));
    sink.write(j, r.judgement, what);
  }
}

/// Where the user parks to reach p_W on `surface` (twin::reachParking), with the person's
/// parking error drawn from the trial's generator, where they can also point at what they want
/// (`object`, or the spot p_W; twin::reachParkingInSight).
twin::Pose2d parkingGoal(twin::World& world, const twin::Surface& surface, const Eigen::Vector3d& p_W,
                         const ProtocolOptions& o, std::mt19937_64& rng, const std::string& carried = "",
                         const std::string& object = "") {
  std::normal_distribution<double> parking(0.0, 1.0);
  Eigen::Vector3d error;
  error.x() = o.parking_sigma_m * parking(rng);
  error.y() = o.parking_sigma_m * parking(rng);
  error.z() = o.parking_sigma_rad * parking(rng);
  return twin::reachParkingInSight(world, surface, p_W, error, carried,
                                   [&](twin::World& w) { return twin::canPoint(w, p_W, object); });
}

/// 8.2: where the objects go on a surface, from its front edge: within the arm's reach of a
/// scooter parked at that edge (the user drives "up to the object"; the back of a 60 cm deep
/// table is beyond a UR5 on a scooter, whoever parks it).
constexpr double kInsituFrontBand_m = 0.35;

/// 8.2: ten objects on the kitchen's four surfaces; for each, in random order, the user drives
/// from Start Point 1 up to it and triggers until it is retrieved or the retry limit is reached.
void insituTrial(int t, const Shared& s, Worker& w, Sink& sink) {
  const ProtocolOptions& o = s.o;
  const std::uint64_t trial_seed = wire::deriveSeed(o.seed, static_cast<std::uint64_t>(t));
  std::mt19937_64 rng(trial_seed);
  // Two objects that can be taken from the side go on the middle shelf (the arm does not fit
  // above them there), then three, three and two on the others.
  std::vector<std::string> pool = shuffledNames(s.catalogue, rng);
  const std::vector<std::pair<std::string, int>> layout = {
      {"shelf_middle", 2}, {"table73", 3}, {"table31", 3}, {"shelf_top", 2}};
  std::map<std::string, std::string> surface_of;
  std::vector<std::string> objects;
  std::vector<std::vector<std::string>> on_surface;
  for (const auto& [surface, count] : layout) {
    std::vector<std::string>& here = on_surface.emplace_back();
    for (auto it = pool.begin(); it != pool.end() && static_cast<int>(here.size()) < count;) {
      if (surface == "shelf_middle" && s.catalogue.get(*it).top_down_only) {
        ++it;
        continue;
      }
      here.push_back(*it);
      it = pool.erase(it);
    }
    for (const auto& name : here) surface_of[name] = surface, objects.push_back(name);
  }
  twin::World& world = w.load(objects);
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const twin::Surface& top = s.scene->surface(layout[k].first);
    for (const auto& p : randomPlacements(*s.scene, top, on_surface[k], 0.02, rng, kInsituFrontBand_m))
      world.placeOnSurface(p.object, top, p.x_m, p.y_m, p.yaw_rad);
  }
  settle(world, t);
  std::shuffle(objects.begin(), objects.end(), rng);
  if (o.tasks_per_trial > 0 && static_cast<std::size_t>(o.tasks_per_trial) < objects.size())
    objects.resize(o.tasks_per_trial);

  twin::SensorRigOptions rig;
  rig.seed = trial_seed;
  rig.sunlight = o.sunlight;
  TwinRobot robot(world, w.renderer(), rig, {0.3, o.dump_images});
  ExpertUser user(world, wire::deriveSeed(trial_seed, 1));
  robot.setUser([&] { return user.press(robot.monitor()); });
  workflow::PickWorkflow flow(robot, s.kinematics, stackParams(world, s), s.detector);
  const twin::Pose2d start = s.scene->startPoint("start_point_1").value_or(s.scene->defaultStart());
  int n = 0;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const std::string& object = objects[i];
    // Back at Start Point 1 (that drive is not timed, as in the paper), then up to the object:
    // the person parks with it in front of the arm, within their own parking error.
    world.setBasePose(start);
    world.stepFor(0.2);
    const twin::Surface& surface = s.scene->surface(surface_of[object]);
    const twin::Pose2d goal = parkingGoal(world, surface, world.objectPose(object).translation(), o, rng, "", object);
    const twin::DriveResult drive = twin::driveTo(world, goal);
    for (int k = 0; k < o.attempts_per_task; ++k) {
      VideoOfAttempt video(o, robot, t, n, object);
      const Judged r = attempt(world, user, flow, object, wire::deriveSeed(trial_seed, 100 + n),
                               workflow::Selection::kAutomatic);
      if (o.dump_images) dumpAttempt(o, t, n, object, robot, w.renderer(), world, r.record);
      json j = attemptLine(o, t, n++, object, r.record, r.judgement);
      j["task"] = static_cast<int>(i);
      j["retry"] = k;
      j["surface"] = surface_of[object];
      j["driving_twin_s"] = k == 0 ? std::round(1e6 * drive.duration_s) / 1e6 : 0.0;
      j["driving_m"] = k == 0 ? std::round(1e4 * drive.path_m) / 1e4 : 0.0;
      if (k == 0 && !drive.arrived) j["driving_detail"] = drive.detail;
      const bool grasped = r.judgement.grasped;
      const bool last = grasped || k + 1 == o.attempts_per_task;
      if (last) j["task_done"] = true, j["task_success"] = grasped;
      if (last && i + 1 == objects.size()) j["trial_done"] = true;
      char what[96];
      std::snprintf(what, sizeof what, "trial %d/%d  %s on %s%s", t + 1, o.trials, object.c_str(),
                    surface_of[object].c_str(), k ? " (again)" : "");
      sink.write(j, r.judgement, what);
      if (grasped) {
        world.stowObject(object);  // the user empties the basket
        break;
      }
    }
  }
}


/// 8.3: an object on a tag, upright or on its side: its pose on the surface with the narrower
/// side along the tags' line (as a person lines things up), and its footprint there.
struct OnTag {
  std::string object, tag, surface;
  bool upright = true;
  Eigen::Matrix3d R_SO = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_S = Eigen::Vector3d::Zero();  // the posed box's half extents, surface axes
  double x_S = 0, y_S = 0;
};

OnTag poseOnTag(const twin::SceneModel& scene, const twin::Tag& tag, const std::string& object, bool upright) {
  OnTag p{object, tag.name, tag.surface, upright};
  const twin::Surface& surface = scene.surface(tag.surface);
  const Eigen::Vector3d size = scene.object(object).spec.size_m;
  const Eigen::Matrix3d lie = upright ? Eigen::Matrix3d::Identity()
                                      : Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (double yaw : {0.0, M_PI / 2}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * lie;
    const Eigen::Vector3d half = 0.5 * (R.cwiseAbs() * size);
    if (yaw == 0.0 || half.x() < p.half_S.x()) p.R_SO = R, p.half_S = half;
  }
  const Eigen::Vector3d t_S = surface.X_WS.inverse() * tag.p_W;
  p.x_S = t_S.x();
  // On the tag, but not hanging over the front or back edge.
  p.y_S = std::clamp(t_S.y(), -surface.half_extent_m.y() + p.half_S.y() + 0.01,
                     surface.half_extent_m.y() - p.half_S.y() - 0.01);
  return p;
}

/// Spreads a surface's objects along its tags' line where wide ones would overlap (at least 5 mm
/// apart), keeping their order, and inside the surface.
void spreadAlongLine(std::vector<OnTag*>& row, const twin::Surface& surface) {
  std::sort(row.begin(), row.end(), [](const OnTag* a, const OnTag* b) { return a->x_S < b->x_S; });
  for (int pass = 0; pass < 200; ++pass) {
    bool moved = false;
    for (std::size_t i = 0; i + 1 < row.size(); ++i) {
      const double need = row[i]->half_S.x() + row[i + 1]->half_S.x() + 0.005;
      const double gap = row[i + 1]->x_S - row[i]->x_S;
      if (gap < need - 1e-9) {
        row[i]->x_S -= 0.5 * (need - gap);
        row[i + 1]->x_S += 0.5 * (need - gap);
        moved = true;
      }
    }
    if (!row.empty()) {  // the row inside the surface
      const double lo = -surface.half_extent_m.x() + 0.01, hi = surface.half_extent_m.x() - 0.01;
      const double under = lo - (row.front()->x_S - row.front()->half_S.x());
      const double over = (row.back()->x_S + row.back()->half_S.x()) - hi;
      const double shift = under > 0 ? under : over > 0 ? -over : 0.0;
      for (OnTag* p : row) p->x_S += shift;
    }
    if (!moved) break;
  }
}

/// A spot on `surface` a person would point at to put `object` down: in the front 25 cm, its
/// footprint's circle at least 3 cm from every other object's there (and, if `seen` is given,
/// one it accepts). Nothing if none is free.
std::optional<Eigen::Vector3d> freeSpot(const twin::World& world, const twin::Surface& surface,
                                        const std::string& object, const std::vector<std::string>& others,
                                        std::mt19937_64& rng,
                                        const std::function<bool(const Eigen::Vector3d&)>& seen = {}) {
  const auto& scene = world.scene();
  const double radius = 0.5 * scene.object(object).spec.size_m.head<2>().norm();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double hx = surface.half_extent_m.x() - radius - 0.02, hy = surface.half_extent_m.y() - radius - 0.02;
  if (hx <= 0 || hy <= 0) return std::nullopt;
  const double y_hi = std::min(hy, -surface.half_extent_m.y() + 0.25);
  for (int k = 0; k < 400; ++k) {
    const Eigen::Vector3d p_S((2 * unit(rng) - 1) * hx, -hy + unit(rng) * (y_hi + hy), 0);
    const Eigen::Vector3d p_W = surface.X_WS * p_S;
    bool free = true;
    for (const auto& other : others) {
      if (other == object) continue;
      // Objects standing on this surface (not on the shelf above or below it), by footprint.
      const Eigen::Isometry3d X_WQ = world.objectPose(other);
      const Eigen::Vector3d q = X_WQ.translation();
      const double dz = q.z() - p_W.z();
      if (dz < -0.05 || dz > 0.25) continue;
      const Eigen::Vector3d extent = X_WQ.linear().cwiseAbs() * scene.object(other).spec.size_m;
      if ((q - p_W).head<2>().norm() < radius + 0.5 * extent.head<2>().norm() + 0.03) free = false;
    }
    if (free && (!seen || seen(p_W))) return p_W;
  }
  return std::nullopt;
}

/// The nearest other object on the same surface closer than `gap_m` to `target` (their boxes'
/// centres' horizontal distance less the two half diagonals), or "".
std::string blockingNeighbour(const twin::World& world, const std::string& target, const std::vector<std::string>& objects,
                              double gap_m) {
  const auto& scene = world.scene();
  const Eigen::Vector3d p = world.objectPose(target).translation();
  const double r = 0.5 * scene.object(target).spec.size_m.head<2>().norm();
  std::string best;
  double best_gap = gap_m;
  for (const auto& other : objects) {
    if (other == target) continue;
    const Eigen::Vector3d q = world.objectPose(other).translation();
    if (std::abs(q.z() - p.z()) > 0.15) continue;  // not on the same surface
    const double gap = (q - p).head<2>().norm() - r - 0.5 * scene.object(other).spec.size_m.head<2>().norm();
    if (gap < best_gap) best_gap = gap, best = other;
  }
  return best;
}

/// 8.3: 28 objects on the 28 tags (seven surfaces, four each), upright or lying by a coin flip,
/// each with a random other surface as its target; in random order, for each the user drives from
/// Start Point 2 to it, triggers a pick with manual selection (re-triggering up to the retry
/// limit; after a pick that failed in grasp detection, planning, on the wrong object or in
/// execution with a neighbour closer than 3 cm, the user first moves that neighbour aside with
/// a separate pick/place, counted), drives to the target surface and points
/// at a free spot there; the stack places the object (re-pointing up to the retry limit).
void pnpTrial(int t, const Shared& s, Worker& w, Sink& sink) {
  const ProtocolOptions& o = s.o;
  const std::uint64_t trial_seed = wire::deriveSeed(o.seed, static_cast<std::uint64_t>(t));
  std::mt19937_64 rng(trial_seed);
  const std::vector<twin::Tag>& tags = s.scene->tags();
  std::vector<std::string> names = shuffledNames(s.catalogue, rng);
  names.resize(std::min(names.size(), tags.size()));
  twin::World& world = w.load(names);
  std::vector<std::string> surfaces;
  for (const auto& tag : tags)
    if (std::find(surfaces.begin(), surfaces.end(), tag.surface) == surfaces.end()) surfaces.push_back(tag.surface);
  std::bernoulli_distribution coin(0.5);
  std::vector<OnTag> items;
  std::vector<std::string> target_of;
  for (std::size_t k = 0; k < names.size(); ++k) {
    items.push_back(poseOnTag(*s.scene, tags[k], names[k], coin(rng)));
    std::vector<std::string> elsewhere;
    for (const auto& surface : surfaces)
      if (surface != tags[k].surface) elsewhere.push_back(surface);
    target_of.push_back(elsewhere[std::uniform_int_distribution<std::size_t>(0, elsewhere.size() - 1)(rng)]);
  }
  for (const auto& surface : surfaces) {
    std::vector<OnTag*> row;
    for (auto& item : items)
      if (item.surface == surface) row.push_back(&item);
    spreadAlongLine(row, s.scene->surface(surface));
  }
  for (const auto& item : items) {
    const twin::Surface& surface = s.scene->surface(item.surface);
    Eigen::Isometry3d X_SO = Eigen::Isometry3d::Identity();
    X_SO.linear() = item.R_SO;
    X_SO.translation() = Eigen::Vector3d(item.x_S, item.y_S, item.half_S.z() + 0.002);
    world.placeObject(item.object, surface.X_WS * X_SO);
  }
  settle(world, t);
  std::vector<std::size_t> order(items.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), rng);
  if (o.tasks_per_trial > 0 && static_cast<std::size_t>(o.tasks_per_trial) < order.size()) order.resize(o.tasks_per_trial);

  twin::SensorRigOptions rig;
  rig.seed = trial_seed;
  rig.sunlight = false;  // the paper ran 8.3 at night
  TwinRobot robot(world, w.renderer(), rig, {0.3, o.dump_images});
  ExpertUser user(world, wire::deriveSeed(trial_seed, 1));
  robot.setUser([&] { return user.press(robot.monitor()); });
  workflow::PickWorkflow flow(robot, s.kinematics, stackParams(world, s), s.detector);
  const twin::Pose2d start = s.scene->startPoint("start_point_2").value_or(s.scene->defaultStart());
  constexpr double kBlockingGap_m = 0.03;

  // Lines go out one behind, so the task's last can be marked when it is known.
  int n = 0;
  std::optional<std::pair<json, PickJudgement>> held_back;
  std::string held_back_what;
  const char* held_back_word = "";
  auto emit = [&](json j, const PickJudgement& judged, const std::string& what, const char* word) {
    if (held_back) sink.write(held_back->first, held_back->second, held_back_what, held_back_word);
    held_back = {{std::move(j), judged}};
    held_back_what = what;
    held_back_word = word;
  };
  auto drive = [&](const twin::Surface& surface, const Eigen::Vector3d& p_W, const std::string& carried,
                   const std::string& seen = "") {
    return twin::driveTo(world, parkingGoal(world, surface, p_W, o, rng, carried, seen), {}, carried);
  };

  for (std::size_t i = 0; i < order.size(); ++i) {
    const OnTag& item = items[order[i]];
    const std::string& object = item.object;
    const twin::Surface& from = s.scene->surface(item.surface);
    const twin::Surface& to = s.scene->surface(target_of[order[i]]);
    char what[128];
    std::string home_detail;  // why the arm could not go home before a pick, if it could not
    auto line = [&](const std::string& phase, int retry, const workflow::AttemptRecord& rec, const PickJudgement& pj,
                    const twin::DriveResult* driven) {
      if (o.dump_images) dumpAttempt(o, t, n, object + "_" + phase, robot, w.renderer(), world, rec);
      json j = attemptLine(o, t, n++, object, rec, pj);
      j["task"] = static_cast<int>(i);
      j["phase"] = phase;
      j["retry"] = retry;
      j["surface"] = item.surface;
      j["target_surface"] = to.name;
      j["tag"] = item.tag;
      j["upright"] = item.upright;
      j["clusters"] = rec.clusters;
      j["key_presses"] = rec.key_presses;
      j["driving_twin_s"] = driven ? std::round(1e6 * driven->duration_s) / 1e6 : 0.0;
      j["driving_m"] = driven ? std::round(1e4 * driven->path_m) / 1e4 : 0.0;
      if (driven && !driven->arrived) j["driving_detail"] = driven->detail;
      if (driven && driven->route.found && !driven->route.straight_line) j["driving_waypoints"] = driven->route.waypoints.size();
      if (!home_detail.empty()) j["home_detail"] = home_detail, home_detail.clear();
      if (rec.failure == workflow::Failure::kDetectLaser && !user.lastAim().on_target) {
        const twin::Aim& a = user.lastAim();
        char aim[200];
        std::snprintf(aim, sizeof aim, "%d tries; the beam last landed on %s, %.2f m from the point meant", a.tries,
                      a.hit_geom.empty() ? "nothing" : a.hit_geom.c_str(), (a.hit_W - a.aimed_W).norm());
        j["aim_detail"] = aim;
      }
      if (driven && driven->parked_beside_m > 0) j["parked_beside_m"] = std::round(1e4 * driven->parked_beside_m) / 1e4;
      return j;
    };

    // To the object, from Start Point 2.
    world.setBasePose(start);
    world.stepFor(0.2);
    twin::DriveResult to_object = drive(from, world.objectPose(object).translation(), "", object);
    // One pick-and-hold of `thing` (manual selection), judged; a hand that holds the wrong thing
    // is emptied.
    auto holdAttempt = [&](const std::string& thing) {
      // An arm left out (a pick that lost its object, a place given up) stands in the user's
      // line of sight: the user presses "home" first.
      home_detail.clear();
      flow.goHome(wire::deriveSeed(trial_seed, 50000 + n), &home_detail);
      user.pointAt(thing);
      const Eigen::Isometry3d X_VO = world.X_WV().inverse() * world.objectPose(thing);
      std::pair<workflow::AttemptRecord, PickJudgement> r;
      r.first = flow.pickAndHold(wire::deriveSeed(trial_seed, 100 + n), workflow::Selection::kManual);
      world.setLaserBeams(0);
      world.stepFor(0.5);
      r.second = judgeHold(world, r.first, thing, X_VO);
      if (r.second.grasped && !flow.holding()) {
        // In the hand, but the stack reported a failure (an arm stopped on the way to the
        // stow, say): it cannot place what it does not know it holds. The user opens the hand.
        r.second.grasped = false;
        r.second.failure = r.first.failure == workflow::Failure::kNone ? workflow::Failure::kExecute : r.first.failure;
        flow.release(), world.stepFor(0.5);
      }
      if (!r.second.grasped && flow.holding()) flow.release(), world.stepFor(0.5);
      return r;
    };
    // One place of the held `thing` at `spot` on `surface`, judged (cancelled: no free spot).
    auto placeAttempt = [&](const std::string& thing, const twin::Surface& surface,
                            const std::optional<Eigen::Vector3d>& spot) {
      std::pair<workflow::AttemptRecord, PlaceJudgement> r;
      if (spot) {
        user.pointAtSpot(*spot);
        r.first = flow.place(wire::deriveSeed(trial_seed, 100 + n));
        world.setLaserBeams(0);
        world.stepFor(1.0);
        r.second = judgePlace(world, r.first, thing, surface, *spot);
      } else {
        r.first.failure = r.second.failure = workflow::Failure::kCancelled;
        r.first.detail = "no free spot on " + surface.name;
      }
      return r;
    };
    auto placeLine = [&](const char* phase, int retry, const workflow::AttemptRecord& rec, const PlaceJudgement& place,
                         const twin::DriveResult* driven) {
      const PickJudgement as_pick{place.placed, place.placed, place.failure};
      json j = line(phase, retry, rec, as_pick, driven);
      j["place_success"] = place.placed;
      j["place_error_m"] = std::round(1e4 * place.error_m) / 1e4;
      if (!place.detail.empty()) j["place_detail"] = place.detail;
      return std::pair{j, as_pick};
    };

    bool held = false, moved = false;
    for (int k = 0; k < o.attempts_per_task && !held; ++k) {
      VideoOfAttempt video(o, robot, t, n, object + "_pick");
      const auto [rec, pj] = holdAttempt(object);
      held = pj.grasped;
      std::snprintf(what, sizeof what, "trial %d/%d  %s from %s%s", t + 1, o.trials, object.c_str(), item.surface.c_str(),
                    k ? " (again)" : "");
      emit(line("pick", k, rec, pj, k == 0 ? &to_object : nullptr), pj, what, "held");
      if (held || moved || k + 1 == o.attempts_per_task) continue;
      // The user sees what is in the way and clears it: a separate pick and place of the
      // neighbour onto a free spot of the same surface, from where the scooter stands. Only
      // after a failure a neighbour can cause (not a laser the sensors missed).
      const workflow::Failure f = pj.failure;
      if (f != workflow::Failure::kDetectGrasp && f != workflow::Failure::kIkOrPlanning &&
          f != workflow::Failure::kWrongObject && f != workflow::Failure::kExecute)
        continue;
      const std::string neighbour = blockingNeighbour(world, object, names, kBlockingGap_m);
      if (neighbour.empty()) continue;
      moved = true;
      const auto [mrec, mj] = holdAttempt(neighbour);
      json mline = line("move_pick", k, mrec, mj, nullptr);
      mline["target"] = neighbour;
      mline["moving_for"] = object;
      std::snprintf(what, sizeof what, "trial %d/%d  %s moved aside for %s", t + 1, o.trials, neighbour.c_str(), object.c_str());
      emit(mline, mj, what, "held");
      if (!mj.grasped) continue;
      const auto [prec, place] = placeAttempt(neighbour, from, freeSpot(world, from, neighbour, names, rng));
      if (flow.holding()) flow.release(), world.stepFor(0.5);
      auto [pline, as_pick] = placeLine("move_place", k, prec, place, nullptr);
      pline["target"] = neighbour;
      pline["moving_for"] = object;
      emit(pline, as_pick, what, "placed");
    }

    bool placed = false;
    if (held) {
      auto spot = freeSpot(world, to, object, names, rng);
      twin::DriveResult to_place = drive(to, spot ? *spot : to.X_WS.translation(), object);
      for (int k = 0; k < o.attempts_per_task && flow.holding(); ++k) {
        VideoOfAttempt video(o, robot, t, n, object + "_place");
        const auto [prec, place] = placeAttempt(object, to, spot);
        if (!spot) flow.release();
        placed = place.placed;
        // The beam could not be made to land on the spot from where the scooter stands (an
        // object in the way): the user points at another free spot there, one the beam reaches.
        if (!placed && spot && prec.failure == workflow::Failure::kDetectLaser && !user.lastAim().on_target)
          if (auto other = freeSpot(world, to, object, names, rng, [&](const Eigen::Vector3d& p) { return twin::canPoint(world, p); }))
            spot = other;
        std::snprintf(what, sizeof what, "trial %d/%d  %s onto %s%s", t + 1, o.trials, object.c_str(), to.name.c_str(),
                      k ? " (again)" : "");
        const auto [pline, as_pick] = placeLine("place", k, prec, place, k == 0 ? &to_place : nullptr);
        emit(pline, as_pick, what, "placed");
        if (placed) break;
      }
      if (flow.holding()) {  // the user gives up and takes it out of the hand
        flow.release();
        world.stowObject(object);
      }
    }
    held_back->first["task_done"] = true;
    held_back->first["task_success"] = placed;
    if (i + 1 == order.size()) held_back->first["trial_done"] = true;
  }
  if (held_back) sink.write(held_back->first, held_back->second, held_back_what, held_back_word);
}

}  // namespace

const char* protocolNames() { return "isolation (8.1), insitu (8.2), pnp (8.3), selection (8.4)"; }

ProtocolSummary runProtocol(const ProtocolOptions& options, const std::function<void(const std::string&)>& progress) {
  ProtocolOptions o = options;
  const bool isolation = o.protocol == "isolation", selection = o.protocol == "selection",
             insitu = o.protocol == "insitu", pnp = o.protocol == "pnp";
  if (!isolation && !selection && !insitu && !pnp)
    throw std::invalid_argument("unknown protocol '" + o.protocol + "' (this build runs: " + protocolNames() + ")");
  if (o.trials == 0) o.trials = isolation ? 15 : insitu ? 5 : pnp ? 3 : 50;
  if (o.attempts_per_task < 1) throw std::invalid_argument("--retries must be >= 1");
  if (o.tasks_per_trial < 0) throw std::invalid_argument("--tasks must be >= 0 (0: all)");
  if (o.trials < 1) throw std::invalid_argument("--trials must be >= 1 (got " + std::to_string(o.trials) + ")");
  if (o.jobs < 1 || o.jobs > 64) throw std::invalid_argument("--jobs must be in 1 .. 64 (got " + std::to_string(o.jobs) + ")");
  if (o.objects_per_trial < 1 || o.objects_per_trial > 30)
    throw std::invalid_argument("objects per trial must be in 1 .. 30");
  if (o.attempts_per_object < 1) throw std::invalid_argument("attempts per object must be >= 1");
  if (o.out.empty()) o.out = std::filesystem::path("results") / o.protocol;
  if (o.scene.empty()) o.scene = wire::projectRoot() / "scenes" / (insitu ? "kitchen_insitu.xml" : pnp ? "kitchen_pnp.xml" : "isolation.xml");
  if (!std::filesystem::is_regular_file(o.scene))
    throw std::invalid_argument("--scene " + o.scene.string() + ": no such file (an MJCF scene, e.g. scenes/isolation.xml)");
  std::shared_ptr<const grasping::GraspDetector> detector;
  if (o.grasp_detector == "external") {
    if (o.grasp_command.empty())
      throw std::invalid_argument("--grasp-detector external needs --grasp-command 'CMD {full} {segment} {out}'");
    detector = std::make_shared<grasping::ExternalGraspDetector>(o.grasp_command);  // checks {out}
  } else if (o.grasp_detector != "ours") {
    throw std::invalid_argument("--grasp-detector must be ours or external (got '" + o.grasp_detector + "')");
  } else if (!o.grasp_command.empty()) {
    throw std::invalid_argument("--grasp-command is for --grasp-detector external");
  }

  const std::filesystem::path file = o.out / "attempts.jsonl";
  std::map<int, std::vector<std::string>> kept;
  if (o.resume && std::filesystem::exists(file)) kept = finishedTrials(file, o);
  else if (!o.resume && std::filesystem::exists(file) && std::filesystem::file_size(file) > 0)
    throw std::invalid_argument(file.string() + " exists: pass --resume to continue it, or another --out");

  auto catalogue = twin::ObjectCatalogue::loadDefault();
  auto scene = twin::SceneModel::load(o.scene, catalogue.objects());  // names the file on error
  const std::filesystem::path params = o.params.empty() ? wire::projectRoot() / "params" / "stack.yaml" : o.params;
  workflow::WorkflowParams stack;  // each loader names the file, the line and the rule on error
  stack.perception = perception::loadPerceptionParams(params);
  stack.detector = grasping::loadDetectorParams(params);
  stack.motion = motion::loadMotionParams(params);
  Shared shared{o, std::move(catalogue), std::move(scene), motion::Kinematics::loadDefault(), detector, std::move(stack)};

  std::filesystem::create_directories(o.out);
  {
    std::ofstream rewrite(file, std::ios::trunc);
    for (const auto& [trial, lines] : kept)
      for (const auto& l : lines) rewrite << l << '\n';
  }
  std::vector<int> pending;
  for (int t = 0; t < o.trials; ++t)
    if (!kept.count(t)) pending.push_back(t);
  // Attempts a trial takes, roughly (for the time-to-go estimate).
  const int tasks = o.tasks_per_trial > 0 ? o.tasks_per_trial : insitu ? 10 : 28;
  const int per_trial = isolation ? o.objects_per_trial * 6 / 5 : insitu ? tasks * 13 / 10 : pnp ? tasks * 5 / 2 : 2;
  const int expected = static_cast<int>(pending.size()) * std::max(1, per_trial);
  auto sink = std::make_unique<Sink>(file, progress, expected,
                                     insitu || pnp ? static_cast<int>(pending.size()) * tasks : 0);

  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex, mujoco_mutex;
  std::exception_ptr error;
  auto work = [&] {
    try {
      auto worker = std::make_unique<Worker>(shared, mujoco_mutex);
      for (std::size_t i; !stop && (i = next++) < pending.size();) {
        if (isolation) isolationTrial(pending[i], shared, *worker, *sink);
        else if (insitu) insituTrial(pending[i], shared, *worker, *sink);
        else if (pnp) pnpTrial(pending[i], shared, *worker, *sink);
        else selectionTrial(pending[i], shared, *worker, *sink);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const int threads = std::min<int>(o.jobs, std::max<std::size_t>(1, pending.size()));
  if (threads == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) pool.emplace_back(work);
    for (auto& th : pool) th.join();
  }
  ProtocolSummary summary = sink->summary;
  sink.reset();  // closes the file
  if (error) std::rethrow_exception(error);
  sortLines(file);
  summary.trials_kept = static_cast<int>(kept.size());
  summary.trials_run = static_cast<int>(pending.size());
  return summary;
}

}  // namespace scooter::experiment
