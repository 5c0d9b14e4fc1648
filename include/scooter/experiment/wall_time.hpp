#pragma once
// "Where a trial's wall time goes", from a run's lines alone (attempt_line.hpp's TimingPart and
// the stages' compute_s): each trial's wall time split into the sensors' rendering, each stack
// stage, the arm's physics, the drive, the scene's compilation, the experimenter, the judge, the
// user, I/O and what no clock names ("other"), so that the parts add up to the trial.

#include <optional>
#include <string>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::experiment {

/// One part of the trials' wall time.
struct WallTimeRow {
  std::string part;     // "capture (sensor rendering)", "plan", ..., "other"
  double median_s = 0;  // its seconds in a trial, the median over the trials
  double share = 0;     // its seconds over all trials' wall time, in [0, 1] ("other" may be < 0
                        //   by clock jitter when every moment is named)
};

struct WallTimeSplit {
  std::string protocol;
  int trials = 0;                 // trials whose every line has timing
  double median_trial_s = 0;      // a trial's wall time, the median
  double total_s = 0;             // all those trials' wall time
  std::vector<WallTimeRow> rows;  // in a fixed order, every part (zero where there is none)
};

/// The split over the trials whose lines all carry timing (a resumed run's older trials may
/// not); nothing when no trial does.
std::optional<WallTimeSplit> wallTimeSplit(const std::vector<AttemptLine>& lines);

/// The split as a Markdown table: part, median seconds per trial, share; the trial's row last.
std::string wallTimeTable(const WallTimeSplit& split);

}  // namespace scooter::experiment
