// scooter-twin: the digital twin's command line. Parse, load, run, and the one catch that turns
// errors into messages.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "run_commands.hpp"
#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/ladder.hpp"
#include "scooter/experiment/perceive.hpp"
#include "scooter/experiment/preview.hpp"
#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/regression.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/grasping/grasp_io.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/motion/reach.hpp"
#include "scooter/perception/perception.hpp"
#include "scooter/perception/segmenter.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/wire/paths.hpp"
#include "scooter/workflow/params.hpp"

namespace {

using scooter::experiment::PreviewOptions;

/// "X,Y,Z" as three finite numbers; throws CLI::ValidationError naming the flag.
Eigen::Vector3d parsePoint(const std::string& text, const std::string& flag) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      const double v = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(v)) throw std::invalid_argument(item);
      values.push_back(v);
    } catch (const std::exception&) {
      throw CLI::ValidationError(flag, "'" + text + "' is not X,Y,Z (three numbers in metres)");
    }
  }
  if (values.size() != 3)
    throw CLI::ValidationError(flag, "'" + text + "' is not X,Y,Z (three numbers in metres)");
  return {values[0], values[1], values[2]};
}

void addPreview(CLI::App& app, PreviewOptions& options, std::string& laser, std::string& objects) {
  CLI::App* preview = app.add_subcommand(
      "preview",
      "Look at a scene through the robot's five sensors: writes each sensor's colour-mapped depth\n"
      "and IR image (PNG), the fused cloud (cloud.pcd, vehicle frame), an overview render and\n"
      "the sensors' calibration (cameras.json) into --out.");
  preview->add_option("scene", options.scene, "Scene MJCF file (e.g. scenes/isolation.xml)")
      ->required();
  preview->add_option("--out", options.out_dir, "Output folder (created if missing)")->required();
  preview->add_option("--seed", options.seed, "Seed of the object placement and sensor noise")
      ->check(seedRule());
  preview->add_option("--laser", laser,
                      "Aim both laser beams at X,Y,Z in the vehicle frame (m; x right, y forward, "
                      "z up), e.g. 0,1.1,0.5");
  preview->add_option("--objects", objects,
                      "Objects to place on the surface nearest the robot: a number of random "
                      "catalogue objects, or a comma-separated list of names");
  preview->add_flag("--sun", options.sunlight, "Sunlight in the IR images (the paper's day)");
  preview->add_flag("!--no-noise", options.noise, "Exact depth (no structured-light noise)");
}

bool allDigits(const std::string& text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

/// A flag's "how many objects" (0 .. `most`, the catalogue's size); throws CLI::ValidationError.
int objectCount(const std::string& text, const std::string& flag, int most) {
  if (text.size() > 6 || std::stoi(text) > most)
    throw CLI::ValidationError(flag, "'" + text + "' objects: there are " + std::to_string(most) +
                                         " to choose from (a number 0 to " + std::to_string(most) +
                                         ", or names)");
  return std::stoi(text);
}

void parseObjects(const std::string& text, PreviewOptions& options) {
  if (text.empty()) return;
  if (allDigits(text)) {
    options.random_objects = objectCount(
        text, "--objects",
        static_cast<int>(scooter::twin::ObjectCatalogue::loadDefault().objects().size()));
    return;
  }
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ','))
    if (!item.empty()) options.objects.push_back(item);
}

struct PerceiveCommand {
  std::filesystem::path scene;
  std::filesystem::path params;
  std::string others = "5";
  scooter::experiment::PerceiveTrial trial;
};

void addPerceive(CLI::App& app, PerceiveCommand& command) {
  CLI::App* perceive = app.add_subcommand(
      "perceive",
      "The user aims the laser at --target among other objects and confirms; the robot's\n"
      "perception fuses the clouds, finds the laser, removes the planes and segments the target.\n"
      "Writes cloud.pcd, segment.pcd (vehicle frame), the IR images with the spots found\n"
      "(green: positions the sensors agree on, red: rejected) and overview.png into --out; prints\n"
      "the laser point and the segment with the twin's ground-truth scores.");
  perceive->add_option("scene", command.scene, "Scene MJCF file (e.g. scenes/isolation.xml)")
      ->required();
  perceive->add_option("--target", command.trial.target, "Catalogue object to aim at")->required();
  perceive->add_option("--out", command.trial.out_dir, "Output folder (created if missing)")
      ->required();
  perceive->add_option("--others", command.others,
                       "Other objects beside the target: a number of random catalogue objects "
                       "(default 5) or a comma-separated list of names");
  perceive->add_option("--seed", command.trial.seed, "Seed of placement, aim and sensor noise")
      ->check(seedRule());
  perceive
      ->add_option("--params", command.params, "Stack parameter file (default params/stack.yaml)")
      ->check(CLI::ExistingFile);
  perceive->add_flag("--sun", command.trial.sunlight,
                     "Sunlight in the IR images (the paper's day)");
  perceive->add_flag("--dump-images", command.trial.dump_images,
                     "Also each sensor's depth, the DSAR image, the lit scene and the monitor");
}

int runPerceiveCommand(PerceiveCommand command) {
  namespace ex = scooter::experiment;
  const auto catalogue = scooter::twin::ObjectCatalogue::loadDefault();
  catalogue.get(command.trial.target);  // a clear error for an unknown target
  if (allDigits(command.others)) {
    std::vector<std::string> pool;
    for (const auto& o : catalogue.objects())
      if (o.name != command.trial.target) pool.push_back(o.name);
    std::mt19937_64 rng(command.trial.seed + 1);
    std::shuffle(pool.begin(), pool.end(), rng);
    pool.resize(objectCount(command.others, "--others", static_cast<int>(pool.size())));
    command.trial.others = pool;
  } else {
    std::stringstream in(command.others);
    std::string item;
    while (std::getline(in, item, ','))
      if (!item.empty()) command.trial.others.push_back(catalogue.get(item).name);
  }
  const auto params_path = command.params.empty()
                               ? scooter::wire::projectRoot() / "params" / "stack.yaml"
                               : command.params;
  // Every section checked, whichever command reads the file (perceive uses perception's only).
  ex::PerceiveSession session(scooter::wire::resolveProjectPath(command.scene),
                              scooter::workflow::loadWorkflowParams(params_path).perception);
  const ex::PerceiveReport r = session.run(command.trial);
  std::printf("placed:");
  for (const auto& p : r.placed) std::printf(" %s", p.c_str());
  std::printf("\nuser aimed at %s: %s after %d tries\n", command.trial.target.c_str(),
              r.aim.on_target ? "on target" : "MISSED", r.aim.tries);
  std::printf("aiming capture: %s; confirming capture: %s (%zu spots, support",
              scooter::perception::name(r.aiming.state),
              scooter::perception::name(r.confirming.state), r.confirming.spots_V.size());
  for (int s : r.confirming.support) std::printf(" %d", s);
  std::printf(")\n");
  if (!r.laser_V) {
    std::printf("laser: not detected (%s)\n", r.confirming.reason.c_str());
  } else {
    std::printf("laser point (vehicle frame) %.3f %.3f %.3f; truth %.3f %.3f %.3f; error %.1f mm\n",
                r.laser_V->x(), r.laser_V->y(), r.laser_V->z(), r.truth_V.x(), r.truth_V.y(),
                r.truth_V.z(), 1000 * r.laser_error_m);
    std::printf(
        "planes removed: %zu (%zu points); segment: %zu points%s; precision %.3f recall %.3f\n",
        r.segment.planes.size(), r.segment.plane_points_removed, r.segment.indices.size(),
        r.segment.ball_fallback ? " (ball fallback)" : "", r.score.precision, r.score.recall);
    for (const auto& plane : r.segment.planes)
      std::printf("  plane at %.3f m: %zu points, noise %.1f mm, surface +-%.1f mm\n",
                  plane.heightAt(0, 0), plane.inliers, 1e3 * plane.noise_m, 1e3 * plane.surface_m);
    std::printf("  segment: %zu points taken back from the plane bands\n",
                r.segment.regrown_points);
  }
  std::printf("fused cloud: %zu points\nwrote %zu files to %s\n", r.cloud_points, r.files.size(),
              command.trial.out_dir.c_str());
  return 0;
}

struct DetectCommand {
  std::filesystem::path full, segment, out, params;
  std::string laser, viewpoint;
  bool outward = false;
  std::optional<int> seeds;
  std::optional<std::uint64_t> seed;
};

void addDetect(CLI::App& app, DetectCommand& command) {
  CLI::App* detect = app.add_subcommand(
      "detect-grasps",
      "Detect 6-DOF grasps for the Robotiq 2F-85 on any point cloud (PCD), e.g. from a real\n"
      "sensor. The segment seeds the candidates; the full cloud only vetoes hands that collide.\n"
      "Without --segment: the cluster at --laser (planes removed, z up) or, with no --laser, the\n"
      "whole cloud. Writes the grasps as JSON (schema: docs/command-line.md), best first.");
  detect->add_option("full", command.full, "Full cloud (PCD), the environment included")
      ->required()
      ->check(CLI::ExistingFile);
  detect->add_option("--segment", command.segment, "The object's cloud (PCD)")
      ->check(CLI::ExistingFile);
  detect->add_option("--laser", command.laser, "Segment the cluster at X,Y,Z (the cloud's frame)");
  auto* vp = detect->add_option("--viewpoint", command.viewpoint,
                                "Turn normals towards X,Y,Z (default: the PCD's VIEWPOINT)");
  detect
      ->add_flag("--normals-outward", command.outward,
                 "Normals away from the segment's centroid (a complete object scan)")
      ->excludes(vp);
  detect->add_option("--out", command.out, "Output JSON file")->required();
  detect->add_option("--seeds", command.seeds, "Points sampled from the segment (default: params)")
      ->check(CLI::Range(1, 1000000));
  detect->add_option("--seed", command.seed, "Sampling seed")->check(seedRule());
  detect->add_option("--params", command.params, "Stack parameter file (default params/stack.yaml)")
      ->check(CLI::ExistingFile);
}

int runDetectCommand(const DetectCommand& command) {
  namespace g = scooter::grasping;
  namespace p = scooter::perception;
  const std::filesystem::path params_file =
      command.params.empty() ? scooter::wire::projectRoot() / "params" / "stack.yaml"
                             : command.params;
  // The whole file is checked, as `run` checks it, though only grasping: is used here.
  g::DetectorParams params = scooter::workflow::loadWorkflowParams(params_file).detector;
  p::PointCloud full = p::loadPcd(command.full);
  p::PointCloud segment;
  if (!command.segment.empty()) {
    segment = p::loadPcd(command.segment);
  } else if (!command.laser.empty()) {
    const auto s = p::Segmenter().compute(full, parsePoint(command.laser, "--laser"));
    segment = p::select(full, s.indices);
    std::printf("segment at the laser point: %zu points%s\n", segment.size(),
                s.ball_fallback ? " (ball fallback)" : "");
  } else {
    segment = full;
  }
  if (!command.viewpoint.empty()) {
    const Eigen::Vector3f v = parsePoint(command.viewpoint, "--viewpoint").cast<float>();
    for (auto* c : {&full, &segment}) {
      c->viewpoints_V = {v};
      c->sensor.assign(c->size(), 0);
    }
  }
  if (command.seeds) params.seeds = *command.seeds;
  if (command.seed) params.seed = *command.seed;
  if (command.outward) params.normals = g::DetectorParams::Normals::kOutwardFromCentroid;
  const auto start = std::chrono::steady_clock::now();
  const auto grasps = g::OurGraspDetector(params).detect(full, segment);
  const double compute_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  g::writeJson(command.out, grasps, "pcd");
  std::printf("%zu grasps (best score %.3f) from %zu segment points in %.0f ms; wrote %s\n",
              grasps.size(), grasps.empty() ? 0.0 : grasps.front().score, segment.size(),
              1000 * compute_s, command.out.c_str());
  return 0;
}

struct ReachCommand {
  std::string urdf;
  std::vector<double> heights_m, ahead_m;
  std::string out;
  bool why = false;
};

void addReach(CLI::App& app, ReachCommand& command) {
  CLI::App* reach = app.add_subcommand(
      "reach",
      "The arm's reach table from the URDF: for each surface height and distance ahead of the\n"
      "arm's base, how many turns of a top-down, 45-degree and horizontal hand 10 cm above the\n"
      "surface pass the grasp filter (collision-free IK at the pose and its pre-grasp). Markdown.");
  reach->add_option("--urdf", command.urdf, "Robot URDF (default models/ur5_2f85.urdf)")
      ->check(CLI::ExistingFile);
  // CLI::Range lets "nan" through (no comparison with NaN fails): a number is checked first.
  const auto metres = [](double lo, double hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
          char* end = nullptr;
          const double v = std::strtod(text.c_str(), &end);
          if (text.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) {
            char rule[96];
            std::snprintf(rule, sizeof rule, "expected metres from %.1f to %.1f, got '", lo, hi);
            return rule + text + "'";
          }
          return "";
        },
        "M");
  };
  reach->add_option("--heights", command.heights_m, "Surface heights, m (default: the scenes')")
      ->delimiter(',')
      ->check(metres(0.0, 3.0));
  reach->add_option("--ahead", command.ahead_m, "Distances ahead of the base, m (0.2 .. 0.9)")
      ->delimiter(',')
      ->check(metres(0.0, 2.0));
  reach->add_option("--out", command.out, "Write the table here (default: standard output)");
  reach->add_flag("--why", command.why, "Also list each blocked cell's first filter reason");
}

int runReachCommand(const ReachCommand& command) {
  namespace m = scooter::motion;
  const m::Kinematics kinematics =
      command.urdf.empty() ? m::Kinematics::loadDefault() : m::Kinematics::loadUrdf(command.urdf);
  m::ReachQuery query;
  if (!command.heights_m.empty()) query.heights_m = command.heights_m;
  if (!command.ahead_m.empty()) query.ahead_m = command.ahead_m;
  const m::ReachTable table = m::reachTable(kinematics, query);
  std::string text = m::markdown(table, query);
  if (command.why) text += m::blockedReasons(table);
  if (command.out.empty()) {
    std::printf("%s", text.c_str());
    return 0;
  }
  std::ofstream file(command.out);
  file << text;
  file.close();
  if (!file) throw std::runtime_error(command.out + ": could not write the reach table");
  std::printf("wrote %s\n", command.out.c_str());
  return 0;
}

int runPreviewCommand(PreviewOptions options) {
  options.scene = scooter::wire::resolveProjectPath(options.scene);
  const auto report = scooter::experiment::runPreview(options);
  for (const auto& placed : report.placed) std::printf("placed %s\n", placed.c_str());
  for (const auto& left : report.not_placed)
    std::printf("not placed %s (no room for it there)\n", left.c_str());
  for (const auto& hit : report.laser_hits_V)
    std::printf("laser hit (vehicle frame) %.3f %.3f %.3f\n", hit.x(), hit.y(), hit.z());
  std::printf("%-18s %8s %10s %6s\n", "sensor", "depth %", "median m", "laser");
  for (const auto& s : report.sensors)
    std::printf("%-18s %7.1f%% %10.3f %6d\n", s.name.c_str(), 100 * s.valid_fraction,
                s.median_depth_m, s.laser_spots_visible);
  std::printf("fused cloud: %zu points\nwrote %zu files to %s\n", report.cloud_points,
              report.files.size(), options.out_dir.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "ScooterTwin: a physics-simulated digital twin of an assistive robotic mobility scooter\n"
      "(UR5 + Robotiq 2F-85 on a mobility scooter, five depth/IR sensors, dual laser pointer,\n"
      "projector) that drives the robot's whole software stack.",
      "scooter-twin"};
  app.set_version_flag("--version", std::string(SCOOTER_VERSION));
  app.require_subcommand(1);
  app.footer("Project data (models/, scenes/) is found in " +
             scooter::wire::projectRoot().string() + " (override with SCOOTER_ROOT).");

  PreviewOptions preview;
  std::string laser, objects;
  addPreview(app, preview, laser, objects);
  PerceiveCommand perceive;
  addPerceive(app, perceive);
  DetectCommand detect;
  addDetect(app, detect);
  scooter::experiment::ProtocolOptions protocol;
  std::string shard;
  addRun(app, protocol, shard);
  ReportCommand report;
  addReport(app, report);
  SweepCommand sweep;
  addSweep(app, sweep);
  ReachCommand reach;
  addReach(app, reach);
  HoldCommand hold;
  addHold(app, hold);
  GraspEvalCommand grasp_eval;
  addGraspEval(app, grasp_eval);

  // A file-size limit (ulimit -f) then fails the write with EFBIG, which the run reports and keeps
  // what it wrote, instead of SIGXFSZ ending it unannounced.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (app.got_subcommand("preview")) {
      if (!laser.empty()) preview.laser_V = parsePoint(laser, "--laser");
      parseObjects(objects, preview);
      return runPreviewCommand(preview);
    }
    if (app.got_subcommand("perceive")) return runPerceiveCommand(perceive);
    if (app.got_subcommand("detect-grasps")) return runDetectCommand(detect);
    if (app.got_subcommand("reach")) return runReachCommand(reach);
    if (app.got_subcommand("hold")) return runHoldCommand(hold);
    if (app.got_subcommand("grasp-eval")) return runGraspEvalCommand(grasp_eval);
    if (app.got_subcommand("run")) {
      parseShard(shard, protocol);
      return runProtocolCommand(protocol);
    }
    if (app.got_subcommand("report")) {
      std::printf("%s", scooter::experiment::writeReport(report.dir).c_str());
      return 0;
    }
    if (app.got_subcommand("sweep")) return runSweepCommand(app, sweep);
    if (app.got_subcommand("merge")) {
      const int n = scooter::experiment::mergeShards(report.merge_out, report.shards);
      std::printf("%d attempts from %zu shards: %s\n", n, report.shards.size(),
                  (report.merge_out / "attempts.jsonl").c_str());
      return 0;
    }
    if (app.got_subcommand("ladder")) {
      std::printf("%s", scooter::experiment::ladderTable(report.ladder).c_str());
      return 0;
    }
    if (app.got_subcommand("regress")) {
      const auto rows = scooter::experiment::regress(report.base, report.now);
      std::printf("%s", scooter::experiment::formatRegression(rows).c_str());
      if (!report.regress_html.empty())
        scooter::durable::replaceFile(report.regress_html, scooter::experiment::regressionHtml(
                                                               rows, report.base, report.now));
      for (const auto& r : rows)
        if (r.dropped) return 1;
      return 0;
    }
  } catch (const CLI::Error& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scooter-twin: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
