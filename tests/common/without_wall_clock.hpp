#pragma once
// Test utility: an attempt line without its wall-clock fields, every key whose name ends in
// compute_s (attempt_line.hpp: the line's, each stage's, its timing's), for comparing the lines
// of two runs that must be the same.

#include <nlohmann/json.hpp>

#include <string>

namespace scooter::testing_lines {

/// Whether a line's key is wall clock.
inline bool isWallClock(const std::string& key) {
  static const std::string kEnd = "compute_s";
  return key.size() >= kEnd.size() && key.compare(key.size() - kEnd.size(), kEnd.size(), kEnd) == 0;
}

/// The line's JSON without them, at its top level and in its stages.
inline nlohmann::json withoutWallClock(nlohmann::json j) {
  for (auto it = j.begin(); it != j.end();) it = isWallClock(it.key()) ? j.erase(it) : ++it;
  if (j.contains("stages"))
    for (auto& [name, stage] : j["stages"].items()) stage = withoutWallClock(stage);
  return j;
}

/// The same for a line's text (a line that is not JSON comes back as it is).
inline std::string withoutWallClock(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  return j.is_discarded() ? text : withoutWallClock(j).dump();
}

}  // namespace scooter::testing_lines
