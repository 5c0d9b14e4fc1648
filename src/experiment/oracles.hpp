#pragma once
// Stage oracles (`run --oracle`, private to src/experiment): a stage's output replaced by what
// the twin's ground truth says it should have been, from the experiment layer (the stack only
// calls the workflow::StageOracles it is given). Running the stack, then each oracle added one at
// a time (scripts/ladder), says how many points of success each stage costs.
//
//   laser      the point the user aimed at, in place of the detected laser spot
//   segment    the fused cloud's points that lie on the target (each point projected into the
//              sensor that saw it: the target's object id within a pixel there, and the point
//              within 1 cm of the target's box)
//   grasps     the ranked reachable grasps re-ranked by a physics check of each, best first, in a
//              copy of the world (checkGrasp): the first that holds goes first
//   execution  the target fixed to the hand once the fingers close touching it (a weld), until
//              they open: no slip, no drop

#include <map>
#include <string>
#include <vector>

#include "scooter/motion/grasp_selection.hpp"
#include "scooter/motion/ur5_ik.hpp"
#include "scooter/perception/point_cloud.hpp"
#include "scooter/twin/renderer.hpp"
#include "scooter/twin/sensor_rig.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::experiment {

struct OracleSet {
  bool laser = false, segment = false, grasps = false, execution = false;
  /// From --oracle's comma list; throws std::invalid_argument naming a word it does not know.
  static OracleSet parse(const std::string& list);
  /// The canonical list (laser,segment,grasps,execution order), "" for none.
  std::string str() const;
  bool any() const { return laser || segment || grasps || execution; }
};

/// What a segment holds, for the trace: its points counted by what each shows in the object-id
/// image of the sensor that saw it (rendered now, at the projected pixel): an object's name, or
/// "scene" (furniture, walls, the robot). Judge-side; it changes nothing.
std::map<std::string, int> segmentOwners(const twin::World& world, twin::Renderer& renderer,
                                         const twin::SensorRig& rig,
                                         const perception::PointCloud& fused,
                                         const std::vector<int>& segment);

/// The segment oracle: the indices of `fused`'s points on `target`: each point projected into
/// the sensor that saw it (its calibration in the cloud), the target's id within a pixel of there
/// in that sensor's object-id image rendered now, and the point within 1 cm of the target's box
/// (a voxel centroid on the rim projects beside the silhouette as often as into it).
std::vector<int> targetPoints(const twin::World& world, twin::Renderer& renderer,
                              const twin::SensorRig& rig, const perception::PointCloud& fused,
                              const std::string& target);

struct GraspCheck {
  bool held = false;
  std::string why;  // when not held
};

/// The grasp oracle's physics check of one reachable grasp, in `scratch` (made a copy of `world`
/// first; `world` is not touched): the arm put at the pre-grasp with the hand open, the approach
/// in joint space, the close at `force_N`, a lift 10 cm straight up, a 0.5 s hold, then a shake
/// (wrist_1 and wrist_2 each turned 45 degrees both ways at `speed_radps`, the planner's joint
/// speed). Held when both fingers' pads still touch it after the shake and it is still at least
/// 5 cm above where it stood (it may swing about the pads: a two-finger grasp pivots).
GraspCheck checkGrasp(const twin::World& world, twin::World& scratch, const motion::Ur5Ik& ik,
                      const std::string& target, const motion::ReachableGrasp& grasp,
                      double force_N, double speed_radps);

}  // namespace scooter::experiment
