#include "scooter/experiment/perceive.hpp"

#include <random>
#include <stdexcept>

#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/interface/monitor.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/kinematics.hpp"
#include "scooter/twin/projector.hpp"
#include "scooter/twin/renderer.hpp"
#include "scooter/twin/sensor_rig.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::experiment {

namespace fs = std::filesystem;

namespace {

/// The perceive command's files: the clouds, the IR images with the spots found (green: agreed,
/// red: rejected), with --dump-images each depth image, the DSAR image, the lit scene and the
/// monitor, and the overview. Returns the files written.
std::vector<fs::path> writeFiles(const PerceiveTrial& trial, const PerceiveReport& report,
                                 const std::vector<wire::SensorFrame>& frames, twin::World& world,
                                 twin::Renderer& renderer) {
  const perception::PerceptionResult& result = report.perception;
  fs::create_directories(trial.out_dir);
  const fs::path cloud_pcd = trial.out_dir / "cloud.pcd";
  const fs::path segment_pcd = trial.out_dir / "segment.pcd";
  perception::savePcd(cloud_pcd, result.cloud);
  perception::savePcd(segment_pcd, result.segment_cloud);
  std::vector<fs::path> files = {cloud_pcd, segment_pcd};
  for (size_t s = 0; s < frames.size(); ++s) {
    std::vector<Eigen::Vector2d> accepted, rejected;
    for (const auto& c : result.laser.candidates) {
      if (c.sensor != static_cast<int>(s)) continue;
      (c.kept ? accepted : rejected).push_back(c.px);
    }
    const fs::path png = trial.out_dir / ("ir_" + frames[s].sensor_name + ".png");
    interface::writePng(png, interface::markSpots(frames[s].ir, accepted, rejected));
    files.push_back(png);
  }
  if (trial.dump_images) {
    for (const auto& f : frames) {
      const fs::path png = trial.out_dir / ("depth_" + f.sensor_name + ".png");
      interface::writePng(png, interface::colorizeDepth(f.depth));
      files.push_back(png);
    }
    // What the user would see: the segment lit by the projector, and the monitor.
    const wire::CameraModel projector = *calibratedParams(world).projector;
    const wire::ProjectorImage dsar = result.segment_cloud.empty()
                                          ? wire::ProjectorImage()
                                          : interface::dsarImage(projector, result.segment_cloud);
    wire::MonitorFrame monitor;
    monitor.status = report.laser_V ? "detecting grasps" : "no spot seen: confirm or aim again";
    monitor.laser_V = report.laser_V;
    const std::vector<std::pair<std::string, wire::RgbImage>> images = {
        {"lit_scene.png",
         twin::renderLitScene(renderer, world, twin::Renderer::overviewCamera(world), dsar, 960,
                              540)
             .rgb},
        {"monitor.png",
         interface::drawMonitor(monitor, result.cloud, interface::monitorViewpoint())}};
    for (const auto& [name, image] : images) {
      interface::writePng(trial.out_dir / name, image);
      files.push_back(trial.out_dir / name);
    }
    if (!dsar.data.empty()) {
      interface::writePng(trial.out_dir / "dsar.png", dsar);
      files.push_back(trial.out_dir / "dsar.png");
    }
  }
  twin::RenderOptions overview;
  overview.shadows = true;
  overview.show_laser_device = true;
  const fs::path overview_png = trial.out_dir / "overview.png";
  interface::writePng(
      overview_png,
      renderer.renderFree(world, twin::Renderer::overviewCamera(world), 1280, 960, overview).rgb);
  files.push_back(overview_png);
  return files;
}

}  // namespace

PerceiveSession::PerceiveSession(const fs::path& scene, perception::PerceptionParams params)
    : scene_(twin::SceneModel::load(scene, twin::ObjectCatalogue::loadDefault().objects())),
      world_(std::make_unique<twin::World>(scene_)),
      renderer_(std::make_unique<twin::Renderer>(scene_->model())),
      perception_(params),
      self_(std::make_unique<motion::CollisionWorld>(motion::Kinematics::loadDefault())) {}

PerceiveSession::~PerceiveSession() = default;

PerceiveReport PerceiveSession::run(const PerceiveTrial& trial) {
  PerceiveReport report;
  twin::World& world = *world_;
  world.reset();
  std::mt19937_64 rng(trial.seed);

  // 1. The objects on the surface in front of the robot, at rest.
  std::vector<std::string> names = {trial.target};
  names.insert(names.end(), trial.others.begin(), trial.others.end());
  const twin::Surface& surface = nearestSurface(world);
  for (const auto& p : randomPlacements(*scene_, surface, names, 0.02, rng)) {
    world.placeOnSurface(p.object, surface, p.x_m, p.y_m, p.yaw_rad);
    report.placed.push_back(p.object);
  }
  if (report.placed.empty() || report.placed.front() != trial.target)  // the others may be fewer
    throw std::runtime_error(scene_->scenePath().string() + ": surface '" + surface.name +
                             "' cannot hold the target '" + trial.target + "'");
  if (trial.lying) layOnSide(world, trial.target, surface);  // on its side where it stood
  if (!world.stepFor(1.0)) throw std::runtime_error("physics diverged while the objects settled");

  // 2. The user aims one beam at the target; the sensors look; then the second beam confirms.
  twin::SensorRigOptions rig_options;
  rig_options.seed = trial.seed;
  rig_options.noise = trial.noise;
  rig_options.sunlight = trial.sunlight;
  twin::SensorRig rig(*scene_, rig_options);
  twin::ExpertUser user(world, trial.seed ^ 0x9e3779b97f4a7c15ull);
  report.aim = user.aimAt(trial.target, 1);
  const Eigen::Isometry3d X_VW = world.X_WV().inverse();
  report.truth_V = X_VW * report.aim.hit_W;
  // The robot's body as the workflow tells it (the arm where it stands).
  const wire::ArmVector q = world.armPositions();
  const auto on_robot = self_->onRobotAt(q);
  const auto robot_points = [&](const perception::PointCloud& cloud) {
    return self_->robotPoints(cloud, q);
  };
  const auto aim_frames = rig.capture(world, *renderer_);
  report.aiming = perception_.laser().compute(aim_frames, on_robot);

  world.laser().setBeams(2);
  const auto frames = rig.capture(world, *renderer_);

  // 3. The stack's perception on the confirming capture, cut at the aiming spot.
  std::optional<Eigen::Vector3d> previous;
  if (report.aiming.detected()) previous = report.aiming.pointOfInterest();
  report.perception = perception_.compute(frames, previous, on_robot, robot_points);
  const perception::PerceptionResult& result = report.perception;
  report.X_VO_target = world.X_WV().inverse() * world.objectPose(trial.target);
  report.confirming = result.laser;
  report.cloud_points = result.cloud.size();
  report.segment = result.segment;
  if (result.laser.detected()) {
    report.laser_V = result.laser.pointOfInterest(previous ? &*previous : nullptr);
    report.laser_error_m = (*report.laser_V - report.truth_V).norm();
  }

  // 4. Ground truth: which fused points lie on the target.
  if (trial.score && report.laser_V) {
    std::vector<wire::Image<std::int16_t>> ids;
    for (int s = 0; s < rig.sensorCount(); ++s) ids.push_back(rig.objectIds(world, *renderer_, s));
    const auto& objects = scene_->objects();
    int target = -1;
    for (size_t o = 0; o < objects.size(); ++o)
      if (objects[o].spec.name == trial.target) target = static_cast<int>(o);
    report.score = scoreSegment(result.cloud, result.segment.indices, ids, target);
  }

  // 5. Files: clouds, IR images with the spots found, overview.
  if (!trial.out_dir.empty()) report.files = writeFiles(trial, report, frames, world, *renderer_);
  return report;
}

}  // namespace scooter::experiment
