#pragma once
// Ground-truth scores of the stack's perception (twin side: uses the object-id images) and the
// judge of a pick attempt (ground truth: where the target was, and where it ended).

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "scooter/twin/world.hpp"
#include "scooter/workflow/pick_workflow.hpp"

#include "scooter/perception/point_cloud.hpp"
#include "scooter/wire/image.hpp"

namespace scooter::experiment {

struct SegmentScore {
  double precision = 0;  // segment points on the target / segment points
  double recall = 0;     // segment points on the target / fused points on the target
  size_t segment_points = 0;
  size_t target_points = 0;
};

/// Scores a segment (indices into `cloud`) against per-sensor object-id images. Every point of
/// the cloud must carry its sensor and pixel (the un-voxelised fused cloud does).
SegmentScore scoreSegment(const perception::PointCloud& cloud, const std::vector<int>& segment,
                          const std::vector<wire::Image<std::int16_t>>& object_ids, int target);

/// Every object's pose in the vehicle frame, as an attempt finds them (the judge's "then").
using Poses_V = std::map<std::string, Eigen::Isometry3d>;
Poses_V objectPoses_V(const twin::World& world);

/// What lies between the fingers: the 2 mm cells of the hand's closing region (hand frame G: from
/// the fingers' base to their tips along the approach, the grasp's opening between the pads, the
/// fingers' height; hand_geometry.hpp's 2F-85) inside the target's geoms and inside any other
/// object's, with every object where `poses_V` has it. Ground truth: the grasp's pose and the
/// objects' true shapes, never what the detector says it saw, so every detector is judged alike.
struct BetweenFingers {
  int target = 0, others = 0;
};
BetweenFingers betweenFingers(const grasping::Grasp& grasp, const twin::SceneModel& scene,
                              const Poses_V& poses_V, const std::string& target);

/// The judge's detection: some of the target lies between the fingers, and at least as much of it
/// as of all the other objects together.
bool graspOnTarget(const grasping::Grasp& grasp, const twin::SceneModel& scene,
                   const Poses_V& poses_V, const std::string& target);

struct PickJudgement {
  bool detected = false;  // the selected grasp is on the target
  bool grasped = false;   // the target is in the basket
  workflow::Failure failure = workflow::Failure::kNone;
};

/// The first object other than `target` that the attempt lifted: now 3 cm or more above where
/// it stood at the attempt's start (poses_V), in the hand, in the basket or wherever it was
/// carried; "" if none was.
std::string liftedOther(const twin::World& world, const Poses_V& poses_V,
                        const std::string& target);

/// Judges a finished pick-and-drop attempt: the stack's own failure, else wrong object when the
/// selected grasp is not on the target, else execute when the target is not in the basket; a
/// pick that lifted another object (liftedOther) is wrong object whatever the stack reported;
/// a target in the basket is a success whatever was selected. poses_V: every object at the
/// attempt's start.
PickJudgement judgePick(const twin::World& world, const workflow::AttemptRecord& record,
                        const std::string& target, const Poses_V& poses_V);

/// Pick-and-place, first half: as judgePick, but success is the target held (heldInHand) at the
/// end of the pick, wherever the arm holds it (over the basket for the drive, or still at the
/// lift): the paper's pick succeeds when the object is grasped, not when it has risen.
PickJudgement judgeHold(const twin::World& world, const workflow::AttemptRecord& record,
                        const std::string& target, const Poses_V& poses_V);
/// Whether `target` is near the hand: its centre within its own half diagonal plus 2 cm of the tcp
/// (the experimenter's and the trace's quick look; the judge asks heldInHand).
bool inHand(const twin::World& world, const std::string& target);
/// Held, as a person looking at the hand would say: the object touches the pads or fingers of
/// both fingers, and nothing but the gripper (no surface, no other object, not the scooter), with
/// the contacts as last computed. An object left on its surface, lying on the scooter or resting
/// on one finger is not held; one in the closed hand is, however high or low the arm holds it.
bool heldInHand(const twin::World& world, const std::string& target);

/// Whether the object rests on `surface`: the lowest corner of its box within `tolerance_m` of the
/// top and its centre over the surface's extent (the place judge, the experimenter, the trace).
bool onSurface(const twin::World& world, const std::string& object, const twin::Surface& surface,
               double tolerance_m = 0.02);

struct PlaceJudgement {
  bool placed = false;  // at rest on top of the target surface (the paper's §8.3 success)
  double error_m = 0;   // horizontal distance of the object's centre from the spot
  workflow::Failure failure = workflow::Failure::kNone;
  std::string detail;  // why it is not placed, when the stack thought it was
};

/// Judges a finished place attempt (call after the world settled): the stack's own failure, else
/// execute unless the object rests on top of `surface` (the paper: "the object was placed on top
/// of" it, §8.3): out of the hand, its lowest corner within 2 cm of the top, its centre over the
/// top, moving under 2 cm/s. How far from spot_W it came to rest is error_m, reported beside it:
/// the paper's place pose puts the grasp, not the object, over the laser point (§7.3), so a side
/// grasp sets the object's centre off the spot by design.
PlaceJudgement judgePlace(const twin::World& world, const workflow::AttemptRecord& record,
                          const std::string& target, const twin::Surface& surface,
                          const Eigen::Vector3d& spot_W);

}  // namespace scooter::experiment
