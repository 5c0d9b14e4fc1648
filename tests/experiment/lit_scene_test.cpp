// What the user sees: the stack's DSAR image of the segment, projected by the twin's
// projector into the overview, lights the target and not its neighbours. Over 20 seeded isolation
// scenes (a target and three others), the lit region's IoU with the target's ground-truth mask in
// the overview and the share of each neighbour it lights. The masks come from depth: the pixels
// whose depth changes when that object is taken away. The lit scenes go to the test's temp dir.
// Label: render.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>

#include "scooter/experiment/perceive.hpp"
#include "scooter/experiment/twin_robot.hpp"
#include "scooter/interface/image_io.hpp"
#include "scooter/interface/projector.hpp"
#include "scooter/twin/projector.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

/// Pixels where `object` is the nearest surface in the view (its depth goes when it goes).
wire::Image<std::uint8_t> maskOf(twin::Renderer& renderer, twin::World& world,
                                 const twin::FreeCamera& camera, const wire::DepthImage& with,
                                 const std::string& object) {
  const Eigen::Isometry3d pose = world.objectPose(object);
  world.stowObject(object);
  world.forward();
  const twin::RenderedView without =
      renderer.renderFree(world, camera, with.width_px, with.height_px);
  world.placeObject(object, pose);
  world.forward();
  wire::Image<std::uint8_t> mask(with.width_px, with.height_px, 0);
  for (int v = 0; v < with.height_px; ++v)
    for (int u = 0; u < with.width_px; ++u) {
      const float a = with.at(u, v), b = without.depth.at(u, v);
      mask.at(u, v) = a > 0 && (b <= 0 || b > a + 0.005f);
    }
  return mask;
}

TEST(LitScene, TheProjectorLightsTheTargetAndNotItsNeighbours) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const auto names = twin::ObjectCatalogue::loadDefault().objects();
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "lit_scene";
  std::filesystem::create_directories(out);
  std::mt19937_64 rng(8);
  std::vector<double> ious;
  double worst_neighbour = 0;
  int scenes = 0;
  std::unique_ptr<twin::Renderer> renderer;
  for (std::uint64_t seed = 1; scenes < 20 && seed <= 40; ++seed) {
    std::vector<std::string> pick;
    for (const auto& o : names) pick.push_back(o.name);
    std::shuffle(pick.begin(), pick.end(), rng);
    PerceiveTrial trial;
    trial.target = pick[0];
    trial.others = {pick[1], pick[2], pick[3]};
    trial.seed = seed;
    trial.score = false;
    const PerceiveReport report = session.run(trial);
    if (!report.laser_V || report.perception.segment_cloud.empty()) continue;  // nothing to light
    // A laser point off the target lights what it points at, which is not this test's subject:
    // seed 15's tennis ball, the aiming spot on it unseen by every sensor and the second beam past
    // its edge on the table 13 cm behind it, by the tea box (the workflow looks again then).
    if (report.laser_error_m > 0.05) continue;
    twin::World& world = session.world();
    if (!renderer) renderer = std::make_unique<twin::Renderer>(world.model());
    const workflow::WorkflowParams params = calibratedParams(world);
    const wire::ProjectorImage dsar =
        interface::dsarImage(*params.projector, report.perception.segment_cloud);
    const twin::FreeCamera camera = twin::Renderer::overviewCamera(world);
    const twin::LitScene lit = twin::renderLitScene(*renderer, world, camera, dsar, 640, 480);
    const auto target = maskOf(*renderer, world, camera, lit.view.depth, trial.target);
    int both = 0, either = 0;
    for (std::size_t i = 0; i < target.data.size(); ++i)
      both += target.data[i] && lit.lit.data[i], either += target.data[i] || lit.lit.data[i];
    const double iou = either ? static_cast<double>(both) / either : 0;
    ious.push_back(iou);
    std::string line =
        "seed " + std::to_string(seed) + " " + trial.target + ": IoU " + std::to_string(iou);
    for (const auto& other : trial.others) {
      const auto mask = maskOf(*renderer, world, camera, lit.view.depth, other);
      int on = 0, all = 0;
      for (std::size_t i = 0; i < mask.data.size(); ++i)
        all += mask.data[i], on += mask.data[i] && lit.lit.data[i];
      const double share = all ? static_cast<double>(on) / all : 0;
      worst_neighbour = std::max(worst_neighbour, share);
      EXPECT_LE(share, 0.10) << line << "; " << other << " lit " << share;
    }
    std::printf("%s\n", line.c_str());
    interface::writePng(out / ("lit_" + std::to_string(seed) + "_" + trial.target + ".png"),
                        lit.rgb);
    ++scenes;
  }
  ASSERT_GE(scenes, 20);
  std::sort(ious.begin(), ious.end());
  double mean = 0;
  for (double x : ious) mean += x / ious.size();
  std::printf("IoU over %d scenes: mean %.3f, median %.3f, worst %.3f; worst neighbour lit %.3f\n",
              scenes, mean, ious[ious.size() / 2], ious.front(), worst_neighbour);
  EXPECT_GE(mean, 0.7);
}

}  // namespace
}  // namespace scooter::experiment
