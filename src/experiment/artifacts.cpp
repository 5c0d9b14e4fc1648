// An attempt's artifacts, for a failure's post-mortem: --video and --dump-images.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "scooter/grasping/grasp_io.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/perception/point_cloud.hpp"
#include "trial.hpp"

namespace scooter::experiment {
namespace {

/// "t<trial>_a<attempt>_<what>": an attempt's artifacts' name.
std::string artifactName(int trial, int attempt, const std::string& what) {
  char name[160];
  std::snprintf(name, sizeof name, "t%02d_a%03d_%s", trial, attempt, what.c_str());
  return name;
}

/// The last capture's laser candidates, for a failed detection's post-mortem.
nlohmann::json laserCandidates(const workflow::AttemptRecord& record, const Recording& recording) {
  nlohmann::json laser = {{"state", record.laser.detected() ? "detected" : "not detected"},
                          {"reason", record.laser.reason},
                          {"candidates", nlohmann::json::array()}};
  const int sensors = static_cast<int>(recording.frames.size());
  for (const auto& c : record.laser.candidates)
    laser["candidates"].push_back(
        {{"sensor", c.sensor < sensors ? recording.frames[c.sensor].sensor_name : "?"},
         {"px", {c.px.x(), c.px.y()}},
         {"peak", c.peak},
         {"contrast", c.contrast},
         {"area_px", c.area_px},
         {"has_depth", c.has_depth},
         {"p_V", {c.p_V.x(), c.p_V.y(), c.p_V.z()}},
         {"on_robot", c.on_robot},
         {"kept", c.kept}});
  return laser;
}

}  // namespace

VideoOfAttempt::VideoOfAttempt(const ProtocolOptions& options, TwinRobot& robot, int trial,
                               int attempt, const std::string& what)
    : robot_(robot), on_(options.video) {
  if (!on_) return;
  std::filesystem::create_directories(options.out / "videos");
  robot_.startVideo(options.out / "videos" / (artifactName(trial, attempt, what) + ".mp4"));
}

VideoOfAttempt::~VideoOfAttempt() {
  if (on_) robot_.stopVideo();
}

void dumpAttempt(const ProtocolOptions& options, int trial, int attempt, const std::string& what,
                 TwinRobot& robot, twin::Renderer& renderer, const twin::World& world,
                 const workflow::AttemptRecord& record) {
  const std::filesystem::path dir = options.out / "images" / artifactName(trial, attempt, what);
  std::filesystem::create_directories(dir);
  const Recording& recording = robot.recording();
  // The IR images with the laser candidates of the last capture marked (green: part of a spot
  // the stack found, red: rejected).
  for (std::size_t s = 0; s < recording.frames.size(); ++s) {
    const auto& frame = recording.frames[s];
    interface::writePng(dir / ("depth_" + frame.sensor_name + ".png"),
                        interface::colorizeDepth(frame.depth));
    std::vector<Eigen::Vector2d> kept, rejected;
    for (const auto& c : record.laser.candidates)
      if (c.sensor == static_cast<int>(s)) (c.kept ? kept : rejected).push_back(c.px);
    interface::writePng(dir / ("ir_" + frame.sensor_name + ".png"),
                        interface::markSpots(frame.ir, kept, rejected));
  }
  std::ofstream(dir / "laser.json") << laserCandidates(record, recording).dump(2) << "\n";
  if (record.segment_cloud && !record.segment_cloud->empty())
    perception::savePcd(dir / "segment.pcd", *record.segment_cloud);
  if (!record.candidates.empty()) grasping::writeJson(dir / "grasps.json", record.candidates);
  if (!recording.dsar.data.empty()) interface::writePng(dir / "dsar.png", recording.dsar);
  if (!recording.lit_scene.data.empty())
    interface::writePng(dir / "lit_scene.png", recording.lit_scene);
  if (!recording.monitor_choice.image.data.empty())
    interface::writePng(dir / "monitor_choice.png", recording.monitor_choice.image);
  if (!recording.monitor_last.image.data.empty())
    interface::writePng(dir / "monitor.png", recording.monitor_last.image);
  interface::writePng(
      dir / "overview_after.png",
      renderer.renderFree(world, twin::Renderer::overviewCamera(world), 960, 540).rgb);
  robot.clearRecording();
}

}  // namespace scooter::experiment
