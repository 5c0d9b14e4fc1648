#pragma once
// The paper's workflow (Fig. 3) in pick-and-drop mode, on the wire only: wait for the user's
// laser (aim, key, capture, spot; confirm with the second beam, key, capture) -> detect the
// laser -> segment -> detect
// grasps -> filter -> select -> plan -> execute -> report. Every stage records its compute time
// (wall clock of this code) apart from the robot's time (its clock: sensor switching, motion).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/perception/perception.hpp"
#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/robot.hpp"
#include "scooter/workflow/stage.hpp"

namespace scooter::workflow {

struct WorkflowParams {
  perception::PerceptionParams perception;
  grasping::DetectorParams detector;
  motion::MotionParams motion;
  wire::ArmVector home = wire::armHome_rad();
  double empty_hand_width_m = 0.004;  // holding: pads closer than this hold nothing
  // Placing: let go this far above the surface as estimated (the plane fits' noise, 2.5 mm;
  // nearer, the lowering stops on contact, its normal end).
  double place_clearance_m = 0.003;
  double support_gap_m = 0.04;  // the plane an object stood on: at most this far below its segment
  /// Looks for the aiming spot before the user confirms: when the sensors saw no spot, the monitor
  /// says so and the user may aim again (at another point, from elsewhere) and press, or cancel.
  int aim_looks = 3;
  /// The projector's calibration (intrinsics by the wall procedure, pose on the scooter); none:
  /// the projector stays dark.
  std::optional<wire::CameraModel> projector;
  /// Draw the monitor's screen into each frame shown (the cloud from the user's viewpoint; costs
  /// a projection of the cloud per frame).
  bool draw_monitor = false;
  /// Keep the segment and the grasp candidates in the attempt's record (for --dump-images).
  bool keep_artifacts = false;
};

/// Replacements for a stage's output, given from outside the stack: the experiment layer's stage
/// oracles (`run --oracle`), which answer from the twin's ground truth. The stack never makes one
/// and never looks behind one; each unset oracle leaves the stage's own output.
struct StageOracles {
  /// The point of interest (vehicle frame), in place of the laser detection's.
  std::function<std::optional<Eigen::Vector3d>()> laser;
  /// The target's points: indices into the fused cloud, in place of the segmenter's.
  std::function<std::vector<int>(const perception::PointCloud& fused)> segment;
  /// Re-orders the ranked reachable grasps in place (those that hold first).
  std::function<void(std::vector<motion::ReachableGrasp>* ranked)> grasps;
  /// Not an oracle: shown each segment the stack cut (indices into the fused cloud), for the
  /// trace's judge. It changes nothing.
  std::function<void(const perception::PointCloud& fused, const std::vector<int>& segment)>
      watch_segment;
  bool any() const { return laser || segment || grasps; }
};

struct StageRecord {
  Stage stage = Stage::kAcquire;
  bool ok = true;
  double compute_s = 0;  // wall time of the stack's code
  double robot_s = 0;    // the robot's clock (the twin's simulated seconds)
  std::string detail;
};

/// What the stack knows of one attempt when it ends.
struct AttemptRecord {
  Failure failure = Failure::kNone;  // the stack's own view (the judge adds wrong object)
  std::string detail;
  std::vector<StageRecord> stages;
  std::optional<Eigen::Vector3d> laser_V;
  std::size_t cloud_points = 0, segment_points = 0, grasps = 0, reachable = 0;
  std::vector<perception::Plane> planes;            // the segmenter's removed planes, in order
  std::vector<perception::Plane> slices;            // and those it left in as slices
  std::optional<grasping::Grasp> selected;          // the grasp the plan is for
  std::vector<motion::RejectedGrasp> rejected;      // by the planner, with reasons
  std::vector<motion::RejectedGrasp> filtered_out;  // by the grasp filter, with reasons
  std::vector<float> candidate_scores;              // the detector's grasps' scores, in its order
  std::vector<motion::TaskStep::Step> steps_run;    // the plan's steps the robot was sent
  bool executed = false;                            // every step ran to its end
  std::size_t clusters = 0;                         // manual selection: clusters shown
  int key_presses = 0;                              // manual selection: toggles and the confirm
  // With WorkflowParams::keep_artifacts: what the stack worked on.
  std::shared_ptr<const perception::PointCloud> segment_cloud;
  std::vector<grasping::Grasp> candidates;
  perception::LaserDetection laser;  // the last capture's laser detection (its candidates)
  const StageRecord* find(Stage s) const;
};

class PickWorkflow {
 public:
  /// `detector` null: ours with params.detector.
  PickWorkflow(wire::Robot& robot, const motion::Kinematics& kinematics, WorkflowParams params = {},
               std::shared_ptr<const grasping::GraspDetector> detector = nullptr);
  ~PickWorkflow();

  /// One pick-and-drop attempt; `seed` seeds the planner. Automatic selection plans the ranked
  /// grasps best first; manual selection shows the grasp clusters on the monitor and plans the
  /// grasps of the cluster the user confirms (next / previous toggle, confirm). Never throws for a
  /// failed stage: the failure is recorded (a detector that throws is a grasp detection failure).
  AttemptRecord pickAndDrop(std::uint64_t seed, Selection selection = Selection::kAutomatic);

  /// The user points and the stack looks, nothing more (grasp-eval tries the grasps without the
  /// arm): the laser dialogue, the segment at the point of interest and the detector's grasps,
  /// kept in the record (candidates, segment_cloud) whatever keep_artifacts says. The arm does
  /// not move.
  AttemptRecord detect();

  /// Pick-and-place, first half: as pickAndDrop up to the carry over the basket, where the
  /// object stays in the hand for the drive. On success holding() is true (the hand's encoders
  /// still feel it).
  AttemptRecord pickAndHold(std::uint64_t seed, Selection selection = Selection::kAutomatic);
  /// Second half, wherever the scooter now is: the user points the laser at the place spot;
  /// place selection (the grasp's height above the surface it was taken from, carried to the
  /// spot, the grasp's orientation kept, else turned about the vertical); plan carry -> lower ->
  /// open -> retreat -> home with the held object in the collision world; execute. A failed plan
  /// keeps the object held (the user may point again); after execution the hand is empty.
  /// Throws std::logic_error if nothing is held.
  AttemptRecord place(std::uint64_t seed);
  bool holding() const { return held_.has_value(); }
  const WorkflowParams& params() const { return params_; }
  /// The user gives up placing and takes the object: the hand opens, nothing is held.
  void release();
  /// The user presses "home" (after a pick that lost its object, or a release): the sensors
  /// look, and the arm goes to its home pose along a collision-free joint path, hand open, out
  /// of the user's line of sight and the sensors' view. False, with the arm where it was, if no
  /// path is found or the motion stops short (the reason in *why).
  bool goHome(std::uint64_t seed, std::string* why = nullptr);
  /// Experiments only: stage oracles for the attempts from now on (see StageOracles).
  void setOracles(StageOracles oracles) { oracles_ = std::move(oracles); }

 private:
  class Attempt;
  /// What the stack keeps of a held object between the two halves (its own estimates).
  struct Held {
    Eigen::Isometry3d X_VTcp_grasp;  // the grasp, in the vehicle frame where it was taken
    Eigen::Isometry3d X_tcp_box;     // the object's box in the hand
    Eigen::Vector3d half_extents;
    double support_height_m = 0;  // the surface it stood on, in that same frame
    double opening_m = 0;         // per finger, while holding
  };
  AttemptRecord pick(std::uint64_t seed, Selection selection, bool hold);

  wire::Robot& robot_;
  const motion::Kinematics& kinematics_;
  WorkflowParams params_;
  std::shared_ptr<const grasping::GraspDetector> detector_;
  perception::Perception perception_;
  std::unique_ptr<motion::Ur5Ik> ik_;
  std::optional<Held> held_;
  StageOracles oracles_;
};

}  // namespace scooter::workflow
