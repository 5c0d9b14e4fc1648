#include "scooter/experiment/trial_runner.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "scooter/common/durable_file.hpp"
#include "scooter/experiment/wall_ledger.hpp"
#include "scooter/workflow/stage.hpp"

namespace scooter::experiment {

ResultsFile::ResultsFile(std::filesystem::path file, const std::string& protocol,
                         std::uint64_t seed, bool resume, const std::string& oracle)
    : file_(std::move(file)) {
  if (!std::filesystem::exists(file_)) return;
  if (!std::filesystem::is_regular_file(file_))
    throw std::runtime_error(file_.string() +
                             ": not a file (expected the run's attempts, a JSON line each)");
  if (!resume) {
    if (std::filesystem::file_size(file_) > 0)
      throw std::invalid_argument(file_.string() +
                                  " exists: pass --resume to continue it, or another --out");
    return;
  }
  std::set<int> done;
  std::map<std::pair<int, int>, int> line_of;  // (trial, attempt) -> its line
  std::ifstream in(file_);
  int number = 0;
  for (std::string text; std::getline(in, text);) {
    ++number;
    if (text.empty()) continue;
    // A last line that is not JSON at all was cut by a kill: its attempt is run again. Any other
    // line must be a whole attempt line, each attempt once.
    if (!nlohmann::json::accept(text) && in.peek() == EOF) break;
    const AttemptLine line = parseLine(text, file_, number);
    if (line.protocol != protocol || line.seed != seed)
      throw std::runtime_error(file_.string() + ":" + std::to_string(number) + ": a " +
                               line.protocol + " run with seed " + std::to_string(line.seed) +
                               "; --resume continues only the same protocol and --seed");
    if (line.oracle.value_or("") != oracle)
      throw std::runtime_error(file_.string() + ":" + std::to_string(number) + ": a run with " +
                               (line.oracle ? "--oracle " + *line.oracle : "no --oracle") +
                               "; --resume continues only the same --oracle");
    if (const auto [it, fresh] = line_of.insert({{line.trial, line.attempt}, number}); !fresh)
      throw std::runtime_error(file_.string() + ":" + std::to_string(number) + ": trial " +
                               std::to_string(line.trial) + ", attempt " +
                               std::to_string(line.attempt) + " again (also line " +
                               std::to_string(it->second) + "); --resume keeps each attempt once");
    kept_[line.trial].push_back(text);
    first_line_.insert({line.trial, number});
    if (line.trial_done) done.insert(line.trial);
  }
  for (auto it = kept_.begin(); it != kept_.end();)
    it = done.count(it->first) ? std::next(it) : kept_.erase(it);
}

int ResultsFile::keptAttempts() const {
  int n = 0;
  for (const auto& [trial, lines] : kept_) n += static_cast<int>(lines.size());
  return n;
}

void ResultsFile::checkTrialsAreOfRun(int trials, int shard, int shards) const {
  for (const auto& [trial, number] : first_line_)
    if (trial >= trials || trial % shards != shard)
      throw std::runtime_error(
          file_.string() + ":" + std::to_string(number) + ": trial " + std::to_string(trial) +
          (kept_.count(trial) ? " (finished)" : " (not finished)") +
          " is not one of this run's trials, " +
          (shards > 1
               ? "those of shard " + std::to_string(shard) + "/" + std::to_string(shards) + " of "
               : std::string()) +
          "0 .. " + std::to_string(trials - 1) + " (--trials " + std::to_string(trials) +
          "): --resume continues only the same run");
}

void ResultsFile::start() const {
  std::filesystem::create_directories(file_.parent_path().empty() ? "." : file_.parent_path());
  std::string text;
  for (const auto& [trial, lines] : kept_)
    for (const auto& line : lines) text += line + '\n';
  durable::replaceFile(file_, text);
}

namespace {

/// A line's (trial, attempt), read from its JSON; nothing for a line that is not one.
std::optional<std::pair<int, int>> trialAndAttempt(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_object() || !j.contains("trial") || !j.contains("attempt") ||
      !j["trial"].is_number_integer() || !j["attempt"].is_number_integer())
    return std::nullopt;
  return std::make_pair(j["trial"].get<int>(), j["attempt"].get<int>());
}

/// The lines in (trial, attempt) order, written over `file` at once (durable::replaceFile).
void writeSorted(const std::filesystem::path& file,
                 std::vector<std::pair<std::pair<int, int>, std::string>> lines) {
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::string text;
  for (const auto& l : lines) text += l.second + '\n';
  durable::replaceFile(file, text);
}

}  // namespace

void ResultsFile::startSibling(const std::filesystem::path& file) const {
  std::vector<std::string> keep;
  {
    std::ifstream in(file);
    for (std::string text; std::getline(in, text);) {
      const auto key = trialAndAttempt(text);
      if (key && kept_.count(key->first)) keep.push_back(text);
    }
  }
  std::string text;
  for (const auto& line : keep) text += line + '\n';
  durable::replaceFile(file, text);
}

void ResultsFile::sortSibling(const std::filesystem::path& file) {
  std::vector<std::pair<std::pair<int, int>, std::string>> lines;
  {
    std::ifstream in(file);
    for (std::string text; std::getline(in, text);)
      if (const auto key = trialAndAttempt(text)) lines.push_back({*key, text});
  }
  writeSorted(file, std::move(lines));
}

void ResultsFile::sortByTrialAndAttempt() const {
  std::vector<std::pair<std::pair<int, int>, std::string>> lines;
  {
    std::ifstream in(file_);
    int number = 0;
    for (std::string text; std::getline(in, text);) {
      ++number;
      if (text.empty()) continue;
      const AttemptLine line = parseLine(text, file_, number);
      lines.push_back({{line.trial, line.attempt}, text});
    }
  }
  writeSorted(file_, std::move(lines));
}

AttemptSink::AttemptSink(const std::filesystem::path& file,
                         std::function<void(const std::string&)> progress, int expected_attempts,
                         int expected_tasks, const std::filesystem::path& trace_file,
                         int kept_attempts, int kept_trials)
    : out_(std::make_unique<durable::AppendFile>(file)),
      progress_(std::move(progress)),
      expected_(expected_attempts),
      expected_tasks_(expected_tasks),
      kept_attempts_(kept_attempts),
      kept_trials_(kept_trials),
      started_(std::chrono::steady_clock::now()) {
  if (!trace_file.empty()) trace_ = std::make_unique<durable::AppendFile>(trace_file);
}

AttemptSink::~AttemptSink() = default;

std::string AttemptSink::nothingLost() const {
  return "nothing lost: " + std::to_string(kept_attempts_ + summary_.attempts) +
         " attempts kept in " + out_->path().string() + " (" +
         std::to_string(kept_trials_ + trials_done_) +
         " trials finished); free some space and run the same command with --resume: it keeps "
         "the finished trials and runs the others again from their start";
}

void AttemptSink::write(const AttemptLine& attempt, const std::string& what,
                        const char* success_word) {
  // The line's interval ends here; the writing (and any wait for another thread's) is the next's.
  AttemptLine line = attempt;
  if (WallLedger::running()) line.timing = WallLedger::take();
  const ScopedWallPart io(WallPart::kIo);
  std::lock_guard<std::mutex> lock(mutex_);
  // A write that fails stops the run (the first error is rethrown by runTrials): the lines
  // written before it are whole, a part of this one may follow them (a cut last line, dropped
  // by --resume), and no thread writes after it.
  if (!first_error_.empty()) throw durable::WriteError(first_error_);  // the same, every thread
  auto append = [&](durable::AppendFile& file, const std::string& text) {
    try {
      file.append(text);
    } catch (const durable::WriteError& e) {
      first_error_ = std::string(e.what()) + "; " + nothingLost();
      throw durable::WriteError(first_error_);
    }
  };
  // The trace line first: a trace line without its attempt line belongs to a trial --resume runs
  // again (startSibling drops it); an attempt line without its trace line would be kept.
  if (trace_ && line.trace) {
    nlohmann::json j = {{"protocol", line.protocol},
                        {"seed", line.seed},
                        {"trial", line.trial},
                        {"attempt", line.attempt},
                        {"target", line.target}};
    if (line.pnp) j["phase"] = line.pnp->phase;
    j.update(nlohmann::json::parse(*line.trace));
    append(*trace_, j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + '\n');
  }
  append(*out_, formatLine(line) + '\n');
  ++summary_.attempts;
  trials_done_ += line.trial_done;
  summary_.detected += line.detection_success;
  summary_.grasped += line.grasp_success;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  // By tasks where the lines mark them (retries and moved neighbours make a task's attempts
  // vary), else by attempts.
  tasks_done_ += line.taskDone();
  const double to_go =
      expected_tasks_ > 0 && tasks_done_ > 0
          ? elapsed / tasks_done_ * std::max(0, expected_tasks_ - tasks_done_)
          : elapsed / summary_.attempts * std::max(0, expected_ - summary_.attempts);
  char text[320];
  std::snprintf(text, sizeof text, "%-44s %-13s grasp SR %d/%d  %.0f s elapsed, ~%.0f s to go",
                what.c_str(), line.grasp_success ? success_word : line.failure.c_str(),
                summary_.grasped, summary_.attempts, elapsed, to_go);
  progress_(text);
}

ProtocolSummary AttemptSink::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return summary_;
}

void runTrials(const std::vector<int>& trials, int jobs,
               const std::function<void(int trial, int thread)>& run) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto work = [&](int thread) {
    try {
      for (std::size_t i; !stop && (i = next++) < trials.size();) run(trials[i], thread);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
    }
  };
  const int threads =
      std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, trials.size())));
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int k = 0; k < threads; ++k) pool.emplace_back(work, k);
    for (auto& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace scooter::experiment
