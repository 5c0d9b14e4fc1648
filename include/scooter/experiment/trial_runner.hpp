#pragma once
// What every protocol's run shares, whatever its trials do (DESIGN §5): the results file with
// --resume, the sink that writes each finished attempt at once, and the pool that runs trials on
// --jobs threads.
//
// Output: <out>/attempts.jsonl, one line per attempt (attempt_line.hpp) as it finishes. A trial's
// last line carries "trial_done": true. --resume keeps the finished trials' lines and runs the
// rest from their start (a trial continues from the physical state its earlier attempts left,
// so a partly written trial is run again from its start, its partial lines replaced). With
// --jobs J, J trials run at once; lines are written as attempts finish, and when the run ends
// the file is rewritten in (trial, attempt) order, so it ends the same as a --jobs 1 run's.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "scooter/experiment/attempt_line.hpp"

namespace scooter::durable {
class AppendFile;  // common/durable_file.hpp
}

namespace scooter::experiment {

/// A run's results file.
class ResultsFile {
 public:
  /// Reads what --resume keeps: the lines of the trials marked done, as they were written (a
  /// line cut by a kill at the end is dropped, its trial run again). Throws std::runtime_error
  /// naming the file and line for a line that is not an attempt line or is from another
  /// protocol or seed, and std::invalid_argument for an existing file without `resume`.
  /// `oracle`: the run's --oracle list; --resume continues only a run with the same.
  ResultsFile(std::filesystem::path file, const std::string& protocol, std::uint64_t seed,
              bool resume, const std::string& oracle = "");

  const std::filesystem::path& path() const { return file_; }
  /// Whether trial `t` was finished by an earlier run (--resume).
  bool finished(int t) const { return kept_.count(t) > 0; }
  int finishedCount() const { return static_cast<int>(kept_.size()); }
  /// The finished trials' indices, in order.
  std::vector<int> finishedTrials() const {
    std::vector<int> out;
    for (const auto& [trial, lines] : kept_) out.push_back(trial);
    return out;
  }
  /// The attempts of the finished trials kept from before.
  int keptAttempts() const;
  /// Every line is of one of the run's trials, finished or not: `shard` of `shards` of trials 0
  /// .. `trials` - 1 (trial % shards == shard). Throws std::runtime_error naming the file, the
  /// first line of a trial that is not one of them and the run's trials (another run's file).
  void checkTrialsAreOfRun(int trials, int shard, int shards) const;
  /// Starts the run: the file holds the kept trials' lines only (written to a temporary and
  /// renamed over it: durable::replaceFile). Throws durable::WriteError.
  void start() const;
  /// Ends it: the file rewritten in (trial, attempt) order, atomically (a write error leaves it
  /// as it was, in the order the attempts finished, and throws durable::WriteError).
  void sortByTrialAndAttempt() const;
  /// A file of lines beside it keyed like the attempts ("trial", "attempt": trace.jsonl): at the
  /// start it keeps the kept trials' lines only, at the end it is put in the same order.
  void startSibling(const std::filesystem::path& file) const;
  static void sortSibling(const std::filesystem::path& file);

 private:
  std::filesystem::path file_;
  std::map<int, std::vector<std::string>> kept_;  // finished trials' lines, by trial
  std::map<int, int> first_line_;  // every trial the file holds, finished or not -> its first line
};

struct ProtocolSummary {
  int attempts = 0, detected = 0, grasped = 0, trials_run = 0, trials_kept = 0;
};

/// Where finished attempts go: the results file (a line each, flushed at once) and one progress
/// line each (what, outcome, running Grasp SR, time elapsed and to go). Thread-safe. A write that
/// fails (a full disk) throws durable::WriteError naming the file and the reason, and saying
/// what is kept ("nothing lost: N attempts kept ..."); the sink writes nothing after it.
class AttemptSink {
 public:
  /// `expected_attempts` (and `expected_tasks` where the lines mark tasks) for the time to go.
  /// `trace_file` not empty: each line's trace (AttemptLine::trace) goes there, keyed by the
  /// line's protocol, seed, trial, attempt and target.
  /// `kept_attempts`, `kept_trials`: what the file holds from before (--resume), for the message.
  AttemptSink(const std::filesystem::path& file, std::function<void(const std::string&)> progress,
              int expected_attempts, int expected_tasks = 0,
              const std::filesystem::path& trace_file = {}, int kept_attempts = 0,
              int kept_trials = 0);
  ~AttemptSink();
  /// `success_word` names a success in the progress line ("in basket", "held", "placed"). On a
  /// thread whose WallLedger runs, the line is written with its timing (WallLedger::take()).
  void write(const AttemptLine& attempt, const std::string& what,
             const char* success_word = "in basket");
  ProtocolSummary summary() const;

 private:
  std::string nothingLost() const;

  mutable std::mutex mutex_;
  std::unique_ptr<durable::AppendFile> out_, trace_;
  std::function<void(const std::string&)> progress_;
  int expected_, expected_tasks_, tasks_done_ = 0;
  int kept_attempts_, kept_trials_, trials_done_ = 0;
  std::string first_error_;  // the first failed write's message: every later write throws it
  ProtocolSummary summary_;
  std::chrono::steady_clock::time_point started_;
};

/// Runs run(trials[i], thread) for every i on `jobs` threads (thread in [0, jobs)), each trial
/// on one thread. The first exception stops the threads taking new trials and is rethrown once
/// all have stopped.
void runTrials(const std::vector<int>& trials, int jobs,
               const std::function<void(int trial, int thread)>& run);

}  // namespace scooter::experiment
