#pragma once
// The results file's schema: one JSON line per attempt (DESIGN §5). The protocols write it, and
// `report`, `regress` and `--resume` read it, through these types only. A line is the part every
// protocol writes (AttemptLine's own fields) and the parts its protocol adds: 8.4 the paired mode,
// 8.4 and 8.3 manual selection's counts, 8.2 and 8.3 the task and the drive before it, 8.3 the
// pick-and-place phase and the place's judgement. JSON keys are the field names; a part's keys sit
// at the line's top level beside the rest. Fields whose names end in `compute_s` are wall-clock;
// every other field is the same for the same seed and build.

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace scooter::experiment {

/// One workflow stage of an attempt (a stage run twice is summed: both clocks, the last `ok`).
struct StageLine {
  bool ok = false;
  double twin_s = 0;     // simulated seconds, to the microsecond
  double compute_s = 0;  // wall clock of the stack's code
};

/// 8.4: the attempt's selection mode, and the other object of the pair.
struct PairPart {
  std::string mode;  // "auto" or "manual" (workflow::name(Selection))
  std::string neighbour;
};

/// 8.4 and 8.3: what manual selection showed and what the user pressed.
struct ManualPart {
  int clusters = 0;     // grasp clusters on the monitor
  int key_presses = 0;  // toggles and the confirm
};

/// 8.2 and 8.3: the task (one object) the attempt belongs to, and the drive just before it.
struct TaskPart {
  int task = 0;                                    // its index in the trial's order
  std::string surface;                             // where the object stood
  double driving_twin_s = 0;                       // the drive's simulated seconds (0: no drive)
  double driving_m = 0;                            // its path length
  std::optional<std::string> driving_detail;       // where and on what a stopped drive stopped
  std::optional<std::uint64_t> driving_waypoints;  // 8.3: the route's waypoints, round furniture
  std::optional<double> parked_beside_m;           // 8.3: parked this far beside the spot asked for
  std::optional<int> driving_tries;                // 8.3: drives it took to get there (absent: 1)
  std::optional<bool> task_success;                // on the task's last attempt only (task_done)
};

/// How near the laser spot a placed object's centre counts as "within 5 cm of the spot" (8.3's
/// Table 5 row beside the Task SR, from place_error_m; the paper's success is on top of the
/// surface, wherever on it).
constexpr double kPlaceSpotRadius_m = 0.05;

/// 8.3: the pick-and-place phase, the place's judgement, and what the user saw.
struct PnpPart {
  std::string phase;                // pick, place, move_pick, move_place
  std::string target_surface, tag;  // where the object goes; the tag it stood on
  bool upright = true;
  std::optional<bool> place_success;        // place and move_place lines
  std::optional<double> place_error_m;      //   with the object's distance from the spot
  std::optional<std::string> place_detail;  // why it is not placed, when the stack thought it was
  std::optional<std::string> moving_for;    // move_* lines: the object the neighbour blocked
  std::optional<std::string> home_detail;   // why the arm could not go home before the pick
  std::optional<std::string> aim_detail;    // where the beam landed when it missed the target
  /// What the user changed before this trigger, seeing the last one fail (absent: nothing, or
  /// the task's first): "aim at the <part>", "park <m> along, <m> back", "moved <neighbour>
  /// aside", "another spot" (places), or "moved <neighbour> aside first" (before the first).
  std::optional<std::string> user_action;
};

/// Where the trial's wall time went between its previous line and this one (the first: since
/// the trial began), outside the stages' own clocks: summed over a trial's lines, `span` is the
/// trial's wall time, and `span` less the stages' compute_s and these parts is what no clock
/// names. All wall clock (the `compute_s` ending), all seconds; written by the protocols' sink
/// (absent in lines of runs made before it was).
struct TimingPart {
  double span_compute_s = 0;     // the whole interval
  double capture_compute_s = 0;  // the sensors' rendering and noise, inside stages.acquire
  double scene_compute_s = 0;    // compiling the trial's scene (MJCF), its world and renderer
  double drive_compute_s = 0;    // 8.2, 8.3: choosing where to park and driving there (physics)
  double settle_compute_s = 0;   // the experimenter: objects settling, put back when they fell
  double judge_compute_s = 0;    // what was dropped coming to rest, the ground-truth checks
  double user_compute_s = 0;     // the simulated user aiming, choosing and pressing keys
  double home_compute_s = 0;     // 8.3: the arm sent home before a pick (the stack, no stage)
  double io_compute_s = 0;       // writing the trial's previous line, its trace and images
};

struct AttemptLine {
  std::string protocol;  // isolation, selection, insitu, pnp
  std::uint64_t seed = 0;
  int trial = 0, attempt = 0;
  std::string target;
  bool laser_detected = false;
  bool detection_success = false;
  bool grasp_success = false;  // 8.3 place lines: placed
  std::string failure;         // workflow::name(Failure); "none" on success
  std::string detail;
  int grasps = 0, reachable = 0;
  std::map<std::string, StageLine> stages;    // by workflow::name(Stage)
  double twin_s = 0, compute_s = 0;           // the stages' sums
  std::optional<int> retry;                   // all but 8.4: the re-trigger's number (0: first)
  std::optional<bool> reset_by_experimenter;  // true: before this trigger the experimenter put
                                              //   the target back on its surface (it had fallen)
  std::optional<std::string> oracle;          // `run --oracle`: the stages replaced by the twin's
                                              //   ground truth, a comma list (absent: none)
  /// 8.1 and 8.2: the trial's drawn objects its surfaces could not hold (no room beside the
  /// others), which the trial goes without; on each of its lines (absent: all placed).
  std::optional<std::vector<std::string>> objects_not_placed;
  bool trial_done = false;  // the trial's last line
  std::optional<PairPart> pair;
  std::optional<ManualPart> manual;
  std::optional<TaskPart> task;
  std::optional<PnpPart> pnp;
  std::optional<TimingPart> timing;
  /// --trace: the attempt's trace (a JSON object's text). Not part of the line: the sink writes
  /// it to trace.jsonl beside the attempts.
  std::optional<std::string> trace;

  bool taskDone() const { return task && task->task_success.has_value(); }
  const std::string& phase() const;  // 8.3's phase, else ""
  const std::string& mode() const;   // 8.4's mode, else ""
};

void to_json(nlohmann::json& j, const AttemptLine& line);
/// Throws nlohmann::json::exception for a missing or mistyped field, and std::invalid_argument
/// naming an unknown key.
void from_json(const nlohmann::json& j, AttemptLine& line);

/// One line's text. The line's text is what the protocol writes and what --resume keeps.
std::string formatLine(const AttemptLine& line);
/// Parses one line; errors name the file, the line number and the field.
AttemptLine parseLine(const std::string& text, const std::filesystem::path& file, int line_number);

/// Every line of a results file. Throws std::runtime_error naming the file and line when it cannot
/// be read or a line is not an attempt line, and when two lines are the same (trial, attempt).
std::vector<AttemptLine> readAttempts(const std::filesystem::path& file);

}  // namespace scooter::experiment
