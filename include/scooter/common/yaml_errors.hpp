#pragma once
// Shared by the modules that read YAML (the twin's object catalogue, the stack's parameter file):
// loading with messages that name the file and line, and failing at a node.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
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

/// Sets a field from a node.
using Setter = std::function<void(const YAML::Node&)>;

template <typename T>
inline Setter field(T* target) {
  return [target](const YAML::Node& node) { *target = node.as<T>(); };
}

/// Applies a mapping's keys through the setters; unknown keys and bad types are errors.
inline void apply(const std::filesystem::path& file, const YAML::Node& section,
                  const std::string& prefix, const std::map<std::string, Setter>& setters) {
  if (!section.IsMap()) failAt(file, section, prefix + " must be a mapping");
  for (const auto& kv : section) {
    const auto key = kv.first.as<std::string>();
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [k, _] : setters) known += (known.empty() ? "" : ", ") + k;
      failAt(file, kv.first, "unknown key " + prefix + "." + key + " (known: " + known + ")");
    }
    try {
      it->second(kv.second);
    } catch (const YAML::Exception&) {
      failAt(file, kv.second, prefix + "." + key + " has the wrong type");
    }
  }
}

/// The stack parameter file's top level: a mapping of known module sections.
inline void checkSections(const std::filesystem::path& file, const YAML::Node& root) {
  if (!root.IsMap()) failAt(file, root, "expected a mapping of module sections");
  static const char* kModules[] = {"perception", "grasping", "motion", "interface", "workflow"};
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (std::find(std::begin(kModules), std::end(kModules), key) == std::end(kModules))
      failAt(file, kv.first,
             "unknown section '" + key +
                 "' (known: perception, grasping, motion, interface, workflow)");
  }
}

}  // namespace scooter::yaml
