#include "scooter/wire/seed.hpp"
#include "scooter/experiment/protocol.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;



/// The judge's detection: most of the selected grasp's closing points lie on the target (within
/// its box, grown 5 mm, where it stood when the sensors looked).
bool onTarget(const grasping::Grasp& g, const Eigen::Isometry3d& X_VO, const Eigen::Vector3d& size) {
  if (g.closing_points_V.empty()) return false;
  int inside = 0;
  for (const auto& p : g.closing_points_V) {
    const Eigen::Vector3d q = X_VO.inverse() * p.cast<double>();
    inside += (q.cwiseAbs().array() <= 0.5 * size.array() + 0.005).all();
  }
  return 2 * inside >= static_cast<int>(g.closing_points_V.size());
}

/// The finished trials' lines of an existing results file (the rest is dropped).
std::vector<std::string> finishedTrials(const std::filesystem::path& file, const ProtocolOptions& o,
                                        std::set<int>* done) {
  std::vector<std::string> kept, pending;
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
    pending.push_back(line);
    if (j.value("trial_done", false)) {
      kept.insert(kept.end(), pending.begin(), pending.end());
      pending.clear();
      done->insert(j.at("trial").get<int>());
    }
  }
  return kept;
}

}  // namespace

ProtocolSummary runProtocol(const ProtocolOptions& o, const std::function<void(const std::string&)>& progress) {
  if (o.protocol != "isolation")
    throw std::invalid_argument("unknown protocol '" + o.protocol + "' (this build runs: isolation)");
  if (o.trials < 1) throw std::invalid_argument("--trials must be >= 1 (got " + std::to_string(o.trials) + ")");
  if (o.objects_per_trial < 1 || o.objects_per_trial > 30)
    throw std::invalid_argument("objects per trial must be in 1 .. 30");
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

  std::filesystem::create_directories(o.out);
  const std::filesystem::path file = o.out / "attempts.jsonl";
  std::set<int> done;
  std::vector<std::string> kept;
  if (o.resume && std::filesystem::exists(file)) kept = finishedTrials(file, o, &done);
  else if (!o.resume && std::filesystem::exists(file) && std::filesystem::file_size(file) > 0)
    throw std::invalid_argument(file.string() + " exists: pass --resume to continue it, or another --out");
  {
    std::ofstream rewrite(file, std::ios::trunc);
    for (const auto& l : kept) rewrite << l << '\n';
  }
  std::ofstream out(file, std::ios::app);

  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene = twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml", catalogue.objects());
  twin::World world(scene);
  twin::Renderer renderer(scene->model());
  const motion::Kinematics kinematics = motion::Kinematics::loadDefault();
  ProtocolSummary summary;
  summary.trials_kept = static_cast<int>(done.size());
  const auto started = std::chrono::steady_clock::now();
  int attempts_this_run = 0;

  for (int t = 0; t < o.trials; ++t) {
    if (done.count(t)) continue;
    const std::uint64_t trial_seed = wire::deriveSeed(o.seed, static_cast<std::uint64_t>(t));
    std::mt19937_64 rng(trial_seed);
    world.reset();
    std::vector<std::string> names;
    for (const auto& s : catalogue.objects()) names.push_back(s.name);
    std::shuffle(names.begin(), names.end(), rng);
    names.resize(o.objects_per_trial);
    const twin::Surface& table = nearestSurface(world);
    for (const auto& p : randomPlacements(*scene, table, names, 0.02, rng))
      world.placeOnSurface(p.object, table, p.x_m, p.y_m, p.yaw_rad);
    if (!world.stepFor(1.0)) throw std::runtime_error("physics diverged while trial " + std::to_string(t) + "'s objects settled");

    twin::SensorRigOptions rig;
    rig.seed = trial_seed;
    TwinRobot robot(world, renderer, rig);
    ExpertUser user(world, wire::deriveSeed(trial_seed, 1));
    robot.setUser([&] { return user.press(); });
    workflow::PickWorkflow flow(robot, kinematics, {}, detector);
    const std::vector<std::string> order = ExpertUser::order(world, names);
    int attempt = 0;
    for (const std::string& object : order) {
      for (int k = 0; k < o.attempts_per_object; ++k) {
        user.pointAt(object);
        const Eigen::Isometry3d X_VO = world.X_WV().inverse() * world.objectPose(object);
        const workflow::AttemptRecord rec = flow.pickAndDrop(wire::deriveSeed(trial_seed, 100 + attempt));
        world.setLaserBeams(0);
        world.stepFor(1.0);
        const bool detected = rec.selected && onTarget(*rec.selected, X_VO, catalogue.get(object).size_m);
        const bool grasped = world.inBasket(object);
        workflow::Failure failure = rec.failure;
        if (failure == workflow::Failure::kNone && !detected) failure = workflow::Failure::kWrongObject;
        if (failure == workflow::Failure::kNone && !grasped) failure = workflow::Failure::kExecute;
        if (grasped) failure = workflow::Failure::kNone;  // in the basket is success, whatever was selected
        json j;
        j["protocol"] = o.protocol;
        j["seed"] = o.seed;
        j["trial"] = t;
        j["attempt"] = attempt;
        j["target"] = object;
        j["retry"] = k;
        j["laser_detected"] = rec.laser_V.has_value();
        j["detection_success"] = detected;
        j["grasp_success"] = grasped;
        j["failure"] = workflow::name(failure);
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
        ++attempt;
        ++attempts_this_run;
        summary.attempts++;
        summary.detected += detected;
        summary.grasped += grasped;
        // A line per attempt, as it finishes (the trial's last one is marked when it is known).
        const bool last = grasped || k + 1 == o.attempts_per_object;
        const bool trial_end = last && object == order.back();
        if (trial_end) j["trial_done"] = true;
        out << j.dump() << '\n';
        out.flush();
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const int remaining_trials = o.trials - t - 1;
        char line[256];
        std::snprintf(line, sizeof line, "trial %d/%d  %-18s %-12s  grasp SR %d/%d  %.0f s elapsed, ~%.0f s to go",
                      t + 1, o.trials, object.c_str(), grasped ? "in basket" : workflow::name(failure),
                      summary.grasped, summary.attempts, elapsed,
                      elapsed / attempts_this_run * (remaining_trials * o.objects_per_trial * 1.2 +
                                                     (order.end() - std::find(order.begin(), order.end(), object) - 1)));
        progress(line);
        if (grasped) {
          world.stowObject(object);  // the user empties the basket
          break;
        }
      }
    }
    summary.trials_run++;
  }
  return summary;
}

}  // namespace scooter::experiment
