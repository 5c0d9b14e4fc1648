#pragma once
// --trace (private to src/experiment): what happened in one attempt, stage by stage and step by
// step, from the stack's record and the twin's ground truth: the inputs' sizes and each stage's
// statistics, and after every arm and gripper step where the target was in the hand, how wide the
// grip was and which pads touched it; when and during which step it left the hand; the selected
// grasp in the object's frame. Reading only: an attempt is the same with and without it.

#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "scooter/experiment/scoring.hpp"
#include "scooter/twin/expert_user.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/types.hpp"
#include "scooter/workflow/pick_workflow.hpp"

namespace scooter::experiment {

/// What the target rests on (ground truth): a scene surface's name when its lowest corner is
/// within 3 cm of the surface's top and its centre over it, else "hand", "floor", "scooter" (the
/// basket, the chassis, the posts), or the first thing it touches, or "nothing (...)".
std::string restingOn(const twin::World& world, const std::string& object);

class AttemptTracer {
 public:
  explicit AttemptTracer(twin::World& world) : world_(world) {}

  /// Starts an attempt at `target` (before the user aims).
  void begin(const std::string& target);
  /// After each step the robot ran: an arm step (gripper null) or a gripper command.
  void afterStep(const wire::GripperCommand* gripper, const wire::MotionResult& result);
  /// Before each gripper command: an opening one ends the hold (what falls then is released);
  /// the target's slip in the hand from the close to here is the hold's measure.
  void beforeGripper(const wire::GripperCommand& command);
  /// While the world steps: notes when the target leaves the closed hand.
  void watch();
  /// The grasp oracle's physics checks, for the trace (how many were tried, which held).
  void noteGraspChecks(int checked, int held_rank, std::vector<std::string> why_not) {
    grasp_checks_ = checked;
    grasp_check_held_ = held_rank;
    grasp_check_why_ = std::move(why_not);
  }
  /// What the segment the stack cut holds, by owner (segmentOwners).
  void noteSegmentOwners(std::map<std::string, int> owners) { segment_owners_ = std::move(owners); }
  /// The attempt's trace: a JSON object's text. `record`: the stack's record of it; `aim`: the
  /// user's last aim at the keys.
  std::string finish(const workflow::AttemptRecord& record, const twin::Aim& aim) const;

 private:
  struct Step {
    bool gripper = false;
    std::string status;
    double t_s = 0;                     // since the attempt began
    double grip_width_m = 0;            // the pads' distance
    int pads_left = 0, pads_right = 0;  // pad geoms of each finger touching the target
    Eigen::Isometry3d X_TcpO = Eigen::Isometry3d::Identity();
    double moved_m = 0, tilted_deg = 0;  // the target from where it stood at the start
    std::string on;                      // what it rests on then (restingOn)
  };
  Step observe() const;

  twin::World& world_;
  std::string target_;
  Eigen::Isometry3d X_WO_start_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WV_start_ = Eigen::Isometry3d::Identity();
  Poses_V poses_V_start_;  // every object where the attempt found it (the judge's "then")
  std::string start_on_;
  double t0_s_ = 0;
  std::vector<Step> steps_;
  bool closed_ = false;  // the hand closed on something and has not opened since
  Eigen::Isometry3d X_TcpO_closed_ = Eigen::Isometry3d::Identity();
  /// The target's displacement in the hand from the close to the release's command, when it was
  /// still in the hand then: metres and degrees.
  std::optional<std::pair<double, double>> slip_before_release_;
  int gave_way_start_ = 0;  // twin::Grip::slips at the attempt's start
  int gave_way_ = 0;        // and how often the pads' friction gave way before the release
  std::optional<double> left_t_s_;
  int left_step_ = -1;  // the index of the step running when it left
  int grasp_checks_ = -1, grasp_check_held_ = -1;
  std::vector<std::string> grasp_check_why_;   // each check that did not hold: why
  std::map<std::string, int> segment_owners_;  // the last segment's points by owner
};

}  // namespace scooter::experiment
