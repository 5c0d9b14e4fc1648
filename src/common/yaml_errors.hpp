#pragma once
// Shared by the modules that read YAML (the twin's object catalogue, the stack's parameter file):
// loading with messages that name the file and line, and failing at a node.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>

namespace scooter::yaml {

/// Throws std::runtime_error "<file>:<line>: <what>".
[[noreturn]] inline void failAt(const std::filesystem::path& file, const YAML::Node& node,
                                const std::string& what) {
  std::ostringstream out;
  out << file.string();
  if (node.IsDefined() && node.Mark().line >= 0) out << ":" << node.Mark().line + 1;
  out << ": " << what;
  throw std::runtime_error(out.str());
}

/// Parses a YAML file; `what` names it in the message when it cannot be read.
inline YAML::Node load(const std::filesystem::path& file, const std::string& what) {
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(file.string() + ": cannot read " + what);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(file.string() + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
}

}  // namespace scooter::yaml
