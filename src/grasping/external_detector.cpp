#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/grasping/grasp_io.hpp"

namespace scooter::grasping {
namespace {

namespace fs = std::filesystem;

std::string replaceAll(std::string s, const std::string& key, const std::string& value) {
  for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
    s.replace(at, key.size(), value);
  return s;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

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
  fs::create_directories(dir);
  const fs::path full_pcd = dir / "full.pcd", segment_pcd = dir / "segment.pcd",
                 out = dir / "grasps.json";
  perception::savePcd(full_pcd, full);
  perception::savePcd(segment_pcd, segment);
  std::string command = replaceAll(command_, "{full}", quoted(full_pcd));
  command = replaceAll(command, "{segment}", quoted(segment_pcd));
  command = replaceAll(command, "{out}", quoted(out));
  // coreutils' timeout ends a hung detector; its output goes to a log beside the files.
  std::ostringstream shell;
  shell << "timeout " << timeout_s_ << " sh -c " << quoted(command) << " > "
        << quoted(dir / "log.txt") << " 2>&1";
  const int status = std::system(shell.str().c_str());
  auto fail = [&](const std::string& why) {
    std::ifstream log(dir / "log.txt");
    std::string tail((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    if (tail.size() > 400) tail = "..." + tail.substr(tail.size() - 400);
    fs::remove_all(dir);
    throw GraspDetectorError("external grasp detector '" + command_ + "' " + why +
                             (tail.empty() ? "" : "; its output: " + tail));
  };
  if (status == -1) fail("could not be started");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 124)
    fail("timed out after " + std::to_string(timeout_s_) + " s");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    fail("failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
         ")");
  std::ifstream in(out);
  if (!in) fail("wrote no " + out.filename().string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<Grasp> grasps;
  try {
    grasps = fromJson(text, "external grasp detector output");
  } catch (const std::exception& e) {
    fail(std::string("returned unusable grasps: ") + e.what());
  }
  fs::remove_all(dir);
  std::stable_sort(grasps.begin(), grasps.end(),
                   [](const Grasp& a, const Grasp& b) { return a.score > b.score; });
  return grasps;
}

}  // namespace scooter::grasping
