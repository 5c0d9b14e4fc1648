#include "scooter/experiment/preview.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <random>
#include <stdexcept>

#include "scooter/experiment/placement.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/perception/cloud_fusion.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/renderer.hpp"
#include "scooter/twin/scene_check.hpp"
#include "scooter/twin/sensor_rig.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::experiment {

namespace fs = std::filesystem;

namespace {

nlohmann::json cameraJson(const wire::SensorFrame& frame) {
  const auto& k = frame.camera.intrinsics;
  const Eigen::Matrix4d X = frame.camera.X_VS.matrix();
  nlohmann::json pose = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) pose.push_back({X(r, 0), X(r, 1), X(r, 2), X(r, 3)});
  return {{"name", frame.sensor_name}, {"width_px", k.width_px},
          {"height_px", k.height_px},  {"fx_px", k.fx_px},
          {"fy_px", k.fy_px},          {"cx_px", k.cx_px},
          {"cy_px", k.cy_px},          {"X_VS", pose}};
}

/// The objects asked for by name, then `random_objects` more drawn from the catalogue.
std::vector<std::string> previewObjectNames(const PreviewOptions& options,
                                            const twin::ObjectCatalogue& catalogue,
                                            std::mt19937_64& rng) {
  std::vector<std::string> names = options.objects;
  if (options.random_objects > 0) {
    std::vector<std::string> all;
    for (const auto& o : catalogue.objects()) all.push_back(o.name);
    std::shuffle(all.begin(), all.end(), rng);
    const int n = std::min<int>(options.random_objects, static_cast<int>(all.size()));
    names.insert(names.end(), all.begin(), all.begin() + n);
  }
  return names;
}

/// What a sensor saw: the share of pixels with a depth, their median, the laser spots.
SensorSummary previewSensorSummary(const wire::SensorFrame& frame, int laser_spots) {
  SensorSummary summary;
  summary.name = frame.sensor_name;
  std::vector<float> valid;
  for (float z : frame.depth.data)
    if (z > 0) valid.push_back(z);
  summary.valid_fraction = static_cast<double>(valid.size()) / frame.depth.data.size();
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    summary.median_depth_m = valid[valid.size() / 2];
  }
  summary.laser_spots_visible = laser_spots;
  return summary;
}

/// Each sensor's depth and IR images written, and its summary; the sensors' calibration (for
/// cameras.json).
nlohmann::json writePreviewSensors(const PreviewOptions& options,
                                   const std::vector<wire::SensorFrame>& frames,
                                   const twin::SensorRig& rig, PreviewReport* report) {
  nlohmann::json cameras = nlohmann::json::array();
  for (size_t s = 0; s < frames.size(); ++s) {
    const wire::SensorFrame& frame = frames[s];
    const fs::path depth_png = options.out_dir / ("depth_" + frame.sensor_name + ".png");
    const fs::path ir_png = options.out_dir / ("ir_" + frame.sensor_name + ".png");
    interface::writePng(depth_png, interface::colorizeDepth(frame.depth));
    interface::writePng(ir_png, frame.ir);
    report->files.push_back(depth_png);
    report->files.push_back(ir_png);
    cameras.push_back(cameraJson(frame));
    report->sensors.push_back(
        previewSensorSummary(frame, static_cast<int>(rig.lastLaserSpots()[s].size())));
  }
  return cameras;
}

/// The overview camera's picture, shadows and the laser device drawn, written.
void writePreviewOverview(const PreviewOptions& options, twin::Renderer& renderer,
                          const twin::World& world, PreviewReport* report) {
  twin::RenderOptions overview_options;
  overview_options.shadows = true;
  overview_options.show_laser_device = true;
  const auto overview = renderer.renderFree(world, twin::Renderer::overviewCamera(world), 1280, 960,
                                            overview_options);
  const fs::path overview_png = options.out_dir / "overview.png";
  interface::writePng(overview_png, overview.rgb);
  report->files.push_back(overview_png);
}

}  // namespace

PreviewReport runPreview(const PreviewOptions& options) {
  PreviewReport report;
  // 1. Objects from the catalogue.
  const twin::ObjectCatalogue catalogue = twin::ObjectCatalogue::loadDefault();
  std::mt19937_64 rng(options.seed);
  const std::vector<std::string> names = previewObjectNames(options, catalogue, rng);
  std::vector<twin::ObjectSpec> specs;
  for (const auto& n : names) specs.push_back(catalogue.get(n));

  // 2. The scene, the objects on the surface nearest the robot, settled.
  const auto scene = twin::SceneModel::load(options.scene, specs);
  twin::checkScene(scene, options.scene);  // what a protocol would refuse, said here first
  twin::World world(scene);
  if (!names.empty()) {
    const twin::Surface& surface = nearestSurface(world);
    const std::vector<Placement> placed = randomPlacements(*scene, surface, names, 0.02, rng);
    for (const auto& p : placed) {
      world.placeOnSurface(p.object, surface, p.x_m, p.y_m, p.yaw_rad);
      report.placed.push_back(p.object + " on " + surface.name);
    }
    for (const auto& name : notPlaced(names, placed))
      report.not_placed.push_back(name + " on " + surface.name);
  }
  world.stepFor(1.0);

  // 3. The laser, aimed by the user at a vehicle-frame point.
  if (options.laser_V) world.laser().aimAt(world.X_WV() * *options.laser_V, 2);
  for (const auto& hit : world.laser().hits())
    report.laser_hits_V.push_back(world.X_WV().inverse() * hit.p_W);

  // 4. Capture.
  twin::SensorRigOptions rig_options;
  rig_options.seed = options.seed;
  rig_options.noise = options.noise;
  rig_options.sunlight = options.sunlight;
  twin::SensorRig rig(*scene, rig_options);
  twin::Renderer renderer(scene->model());
  const auto frames = rig.capture(world, renderer);

  // 5. Write each sensor's depth and IR, the fused cloud, the overview and the calibration.
  fs::create_directories(options.out_dir);
  const nlohmann::json cameras = writePreviewSensors(options, frames, rig, &report);
  const perception::PointCloud cloud = perception::CloudFusion().compute(frames);
  report.cloud_points = cloud.size();
  const fs::path pcd = options.out_dir / "cloud.pcd";
  perception::savePcd(pcd, cloud);
  report.files.push_back(pcd);
  writePreviewOverview(options, renderer, world, &report);
  const fs::path cameras_json = options.out_dir / "cameras.json";
  std::ofstream(cameras_json) << cameras.dump(2) << "\n";
  report.files.push_back(cameras_json);
  return report;
}

}  // namespace scooter::experiment
