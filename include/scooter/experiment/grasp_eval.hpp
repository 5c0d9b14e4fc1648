#pragma once
// The grasp evaluator: do the stack's grasps hold, whatever the arm could
// reach? Each catalogue object, upright and lying, alone at the middle of 8.1's 46 cm table (the
// hold test's seeded yaw), is pointed at by the user; the stack's perception and detector run on
// what the five sensors saw (PickWorkflow::detect). Each of the detector's top K grasps is then
// tried, from the same settled world, by a free-floating 2F-85 (SceneOptions::free_hand: the
// gripper off the arm, pulled by a weld to a mocap target; no arm, no planner): placed at the
// pre-grasp, open; along the approach to the grasp; closed at the planner's grasp force; lifted
// 20 cm; shaken (turns of +-45 degrees about the world's x and then y axis through the tcp, at
// the planner's joint speed and acceleration). A grasp succeeds when, after the shake, the
// object still touches both fingers.
//
// Output: OUT/grasp_eval.jsonl (a line per grasp tried, each case's lines written when it ends;
// a case without grasps writes one line, rank -1), OUT/grasp_eval.md (per object and pose, the
// totals and the success rate by score decile) and OUT/reliability.png (that rate as a chart).
// The lines are the data a learned scorer would train on: the grasp in the object's frame, its
// score, its outcome. OUT/calibration.json: the score's calibration (calibrate) and the
// min_score it gives (minScoreFrom).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "scooter/grasping/grasp.hpp"
#include "scooter/motion/params.hpp"

namespace scooter::twin {
class World;
}

namespace scooter::experiment {

struct GraspEvalOptions {
  std::vector<std::string> objects;  // catalogue names; empty: all 30
  bool upright = true, lying = true;
  std::uint64_t seed = 1;
  int top = 10;  // the detector's best K grasps are tried
  int jobs = 1;
  std::filesystem::path params;  // the stack's parameters (empty: params/stack.yaml)
  std::filesystem::path out;     // required
  bool resume = false;           // keep the cases OUT/grasp_eval.jsonl already holds
  bool dump_images = false;      // OUT/images/<object>_<pose>_r<rank>_<phase>.png of each try
};

/// One grasp tried by the free hand.
struct GraspTry {
  int rank = 0;  // in the detector's order, by score (0: its best)
  double score = 0, width_m = 0;
  // The grasp in the object's frame (its body frame when the sensors looked): the tcp's position
  // (between the pads' centres), its approach and closing directions.
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d approach_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d closing_O = Eigen::Vector3d::Zero();
  /// "held": touching both fingers after the shake; "missed": not touching both when closed;
  /// "lost in the lift" / "lost in the shake"; "diverged": MuJoCo's instability.
  std::string outcome;
  bool pushed = false;              // the approach moved the object 1 cm or more before the close
  double slip_m = 0, slip_deg = 0;  // held: its displacement in the hand, close to end of shake
  bool success() const { return outcome == "held"; }
};

/// A case's pose as the lines and the table name it.
inline const char* poseName(bool lying) { return lying ? "lying" : "upright"; }

struct GraspEvalCase {
  std::string object;
  bool lying = false;
  std::string failure, detail;  // the stack found no grasp: why (laser, segment, detector)
  int candidates = 0;           // the detector's grasps
  std::vector<GraspTry> tries;  // its best K, best first
};

/// Called after each phase of a try ("approached", "closed", "lifted", "shaken") with its world.
using GraspSnapshot = std::function<void(const char* phase, const twin::World& world)>;

/// One grasp (in the vehicle frame, as a detector gives it) tried by the free hand on `object`
/// where it now rests in `world` (a scene compiled with SceneOptions::free_hand): pre-grasp
/// (motion.selection's distance back), approach, close at motion.planner's grasp force, lift,
/// shake. The evaluator's try, open to grasps from anywhere (another detector's, a test's). Its
/// rank is left 0.
GraspTry tryGrasp(twin::World& world, const grasping::Grasp& grasp, const std::string& object,
                  const motion::MotionParams& motion, const GraspSnapshot& snapshot = {});

/// A step of the score's calibration: the tries scoring in [lo, hi] and how many held.
struct CalibrationStep {
  double lo = 0, hi = 0;
  int tries = 0, held = 0;
  double rate() const { return tries ? static_cast<double>(held) / tries : 0; }
};

/// The score calibrated against the evaluator's outcomes: success as a non-decreasing function
/// of the score, fitted by pooling adjacent violators over the tries sorted by score (isotonic
/// regression; equal scores pooled first, neighbours of equal rate joined). Steps in increasing
/// score.
std::vector<CalibrationStep> calibrate(const std::vector<GraspEvalCase>& cases);

/// min_score from a calibration: the lowest score from which the fitted success is at least
/// `least` (0.5: a grasp then more likely held than lost), or nothing when no step reaches it.
/// Only as low as the run's own min_score saw: run it with `min_score: 0` to set min_score.
std::optional<double> minScoreFrom(const std::vector<CalibrationStep>& steps, double least = 0.5);

/// Runs the evaluator; `progress` gets a line per case. Throws std::invalid_argument for an
/// unknown object or bad options (naming them), std::runtime_error for a --resume file that does
/// not parse (naming its line), durable::WriteError for an output that cannot be written.
std::vector<GraspEvalCase> runGraspEval(const GraspEvalOptions& options,
                                        const std::function<void(const std::string&)>& progress);

/// The report (Markdown): per object and pose the top-1 outcome and the top-K successes, the
/// totals, the success rate by score decile and the score's calibration (`run_min_score`: the
/// detector's min_score in the run, below which it saw nothing).
std::string graspEvalTable(const std::vector<GraspEvalCase>& cases, const GraspEvalOptions& options,
                           double run_min_score);

/// Writes OUT/grasp_eval.md (graspEvalTable), OUT/reliability.png and OUT/calibration.json.
void writeGraspEvalReports(const std::vector<GraspEvalCase>& cases, const GraspEvalOptions& options,
                           double run_min_score);

}  // namespace scooter::experiment
