#pragma once
// A sweep's merged runs read back (the results library: no twin, no MuJoCo): found under the
// sweep's folder, reported per seed and pooled over seeds. The sweep's running (plan, jobs,
// merges) is sweep.hpp's.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace scooter::experiment {

/// The merged runs under a sweep's folder, by group ("<protocol>/<variant>"), seeds in order.
std::map<std::string, std::vector<std::filesystem::path>> sweepRuns(
    const std::filesystem::path& dir);
/// Whether DIR is a sweep's folder (merged runs below it, no attempts.jsonl of its own).
bool isSweep(const std::filesystem::path& dir);

/// `sweep report DIR`: per protocol and variant, each seed's Detect SR, Grasp SR (and Task SR)
/// with Wilson intervals, and the rates pooled over seeds with a cluster-robust interval (each
/// trial of each seed a cluster: a trial's attempts are chained, and the seeds' spread is the
/// trials' spread); writes DIR/sweep.md and DIR/sweep.png and returns the Markdown. Throws
/// std::runtime_error when DIR holds no merged run.
std::string sweepReport(const std::filesystem::path& dir);

}  // namespace scooter::experiment
