#pragma once
// Where the project's data lives: models/, scenes/ and the parameter files.

#include <cstdlib>
#include <filesystem>

namespace scooter::wire {

/// The project root: $SCOOTER_ROOT if set, else the source tree this binary was built from.
inline std::filesystem::path projectRoot() {
  if (const char* env = std::getenv("SCOOTER_ROOT"); env && *env) return env;
#ifdef SCOOTER_SOURCE_DIR
  return SCOOTER_SOURCE_DIR;
#else
  return std::filesystem::current_path();
#endif
}

/// A path relative to the project root, unless it is absolute or exists relative to the
/// working directory.
inline std::filesystem::path resolveProjectPath(const std::filesystem::path& p) {
  if (p.is_absolute() || std::filesystem::exists(p)) return p;
  return projectRoot() / p;
}

}  // namespace scooter::wire
