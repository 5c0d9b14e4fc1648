#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/grasping/grasp_io.hpp"
#include "scooter/wire/validate.hpp"

namespace scooter::grasping {
namespace {

namespace fs = std::filesystem;

std::string replaceAll(std::string s, const std::string& key, const std::string& value) {
  for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
    s.replace(at, key.size(), value);
  return s;
}

/// `text` as one word of sh (not std::quoted, which ADL would pick for a non-const string): in
/// single quotes, its own single quotes written '\''.
std::string shellWord(const std::string& text) {
  return "'" + replaceAll(text, "'", "'\\''") + "'";
}
std::string shellWord(const fs::path& p) { return shellWord(p.string()); }

}  // namespace

ExternalGraspDetector::ExternalGraspDetector(std::string command_template, double timeout_s)
    : command_(std::move(command_template)), timeout_s_(timeout_s) {
  if (command_.find("{out}") == std::string::npos)
    throw std::invalid_argument("external grasp detector command '" + command_ +
                                "' must name {out} (and usually {full} and {segment})");
  if (!(timeout_s_ > 0)) throw std::invalid_argument("external grasp detector timeout must be > 0");
}

std::vector<Grasp> ExternalGraspDetector::detect(const perception::PointCloud& full,
                                                 const perception::PointCloud& segment) const {
  static std::atomic<int> counter{0};
  const fs::path dir = fs::temp_directory_path() / ("scooter-grasps-" + std::to_string(::getpid()) +
                                                    "-" + std::to_string(counter++));
  // The attempt's files go whatever happens (a throw from savePcd, a bad answer, a success).
  struct RemoveAll {
    const fs::path& dir;
    ~RemoveAll() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } remove_all{dir};
  fs::create_directories(dir);
  const fs::path full_pcd = dir / "full.pcd", segment_pcd = dir / "segment.pcd",
                 out = dir / "grasps.json";
  perception::savePcd(full_pcd, full);
  perception::savePcd(segment_pcd, segment);
  std::string command = replaceAll(command_, "{full}", shellWord(full_pcd));
  command = replaceAll(command, "{segment}", shellWord(segment_pcd));
  command = replaceAll(command, "{out}", shellWord(out));
  // coreutils' timeout ends a hung detector: SIGTERM to its process group at the timeout, SIGKILL
  // 2 s later to what ignored it (-k). timeout leads its own process group, and its -k waits on
  // its child alone: a detector's shell that dies on SIGTERM while its own child ignores it would
  // leave that child running, so whatever is left in the group is killed once timeout returns.
  // Its output goes to a log beside the files.
  std::ostringstream shell;
  shell << "timeout -k 2 " << timeout_s_ << " sh -c " << shellWord(command) << " > "
        << shellWord(dir / "log.txt") << " 2>&1 & t=$!; wait $t; rc=$?; "
        << "kill -KILL -$t 2>/dev/null; exit $rc";
  const auto started = std::chrono::steady_clock::now();
  const int status = std::system(shell.str().c_str());
  const double took_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  auto fail = [&](const std::string& why) {
    std::ifstream log(dir / "log.txt");
    std::string tail((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (tail.size() > 400) tail = "..." + tail.substr(tail.size() - 400);
    throw GraspDetectorError("external grasp detector '" + command_ + "' " + why +
                             (tail.empty() ? "" : "; its output: " + tail));
  };
  if (status == -1) fail("could not be started");
  // 124 and 137 are timeout's own answers only once the time is up (137 is also what a detector
  // killed by SIGKILL, e.g. out of memory, exits with).
  const bool time_up = took_s >= timeout_s_;
  if (time_up && WIFEXITED(status) && (WEXITSTATUS(status) == 124 || WEXITSTATUS(status) == 137))
    fail("timed out after " + wire::formatValue(timeout_s_) + " s" +
         (WEXITSTATUS(status) == 137 ? " and was killed (it ignored SIGTERM)" : ""));
  if (WIFSIGNALED(status)) fail("was killed by signal " + std::to_string(WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         (WIFEXITED(status) && WEXITSTATUS(status) == 137 ? ": killed, e.g. out of memory" : "") +
         ")");
  if (!fs::exists(out)) fail("wrote no " + out.filename().string());
  if (!fs::is_regular_file(out))
    fail("made " + out.filename().string() + " ({out}) something other than a file");
  std::ifstream in(out);
  if (!in) fail("wrote " + out.filename().string() + " unreadable");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Grasp> grasps;
  try {
    grasps = fromJson(text, "external grasp detector output");
  } catch (const std::exception& e) {
    fail(std::string("returned unusable grasps: ") + e.what());
  }
  std::stable_sort(grasps.begin(), grasps.end(),
                   [](const Grasp& a, const Grasp& b) { return a.score > b.score; });
  return grasps;
}

}  // namespace scooter::grasping
