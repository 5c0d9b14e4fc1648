#pragma once
// `scooter-twin perceive`: the user aims the laser at an object among others, confirms, and the
// stack's perception runs on what the sensors saw; the twin scores it with ground truth.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scooter/experiment/scoring.hpp"
#include "scooter/perception/perception.hpp"
#include "scooter/twin/expert_user.hpp"

namespace scooter::twin {
class Renderer;
class World;
}  // namespace scooter::twin
namespace scooter::motion {
class CollisionWorld;
}  // namespace scooter::motion

namespace scooter::experiment {

struct PerceiveTrial {
  std::string target;
  std::vector<std::string> others;  // placed around the target on the same surface
  bool lying = false;               // the target on its side (turned a quarter about its x axis)
  std::uint64_t seed = 0;
  bool sunlight = false;
  bool noise = true;
  bool score = true;              // render the object-id images and score the segment
  std::filesystem::path out_dir;  // empty: write nothing
  bool dump_images = false;       // also each sensor's depth, the DSAR image, the lit scene
                                  //   and the monitor
};

struct PerceiveReport {
  twin::Aim aim;
  perception::LaserDetection aiming;       // first capture: one beam
  perception::LaserDetection confirming;   // second capture: both beams
  std::optional<Eigen::Vector3d> laser_V;  // the point of interest the segment was cut at
  Eigen::Vector3d truth_V = Eigen::Vector3d::Zero();  // where the first beam really landed
  double laser_error_m = -1;                          // |laser_V - truth_V|, -1 if not detected
  size_t cloud_points = 0;
  perception::Segment segment;
  SegmentScore score;
  std::vector<std::string> placed;
  std::vector<std::filesystem::path> files;
  perception::PerceptionResult perception;  // the fused cloud and the segment, vehicle frame
  Eigen::Isometry3d X_VO_target = Eigen::Isometry3d::Identity();  // ground truth
};

/// One scene with every catalogue object compiled in (one model; objects not in a trial are
/// stowed), one world and one renderer, reused across trials.
class PerceiveSession {
 public:
  PerceiveSession(const std::filesystem::path& scene, perception::PerceptionParams params = {});
  ~PerceiveSession();
  /// Places the objects on the surface nearest the robot (seeded), aims, captures twice, runs
  /// perception. Throws std::runtime_error for unknown objects or objects that do not fit.
  PerceiveReport run(const PerceiveTrial& trial);
  /// The world as the last trial left it (twin side: for tests that act on what was perceived).
  twin::World& world() { return *world_; }

 private:
  std::shared_ptr<const twin::SceneModel> scene_;
  std::unique_ptr<twin::World> world_;
  std::unique_ptr<twin::Renderer> renderer_;
  perception::Perception perception_;
  // The robot's body as the stack knows it (its URDF): the workflow's self filter.
  std::unique_ptr<motion::CollisionWorld> self_;
};

}  // namespace scooter::experiment
