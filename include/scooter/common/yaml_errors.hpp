#pragma once
// Shared by the modules that read YAML (the twin's object catalogue, the stack's parameter file):
// loading with messages that name the file and line, and failing at a node.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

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

/// A value of the right type that breaks a rule every field shares (a number that is not finite).
struct BadValue : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename T>
inline Setter field(T* target) {
  return [target](const YAML::Node& node) {
    const T value = node.as<T>();
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value))
        throw BadValue("must be a finite number (got " + node.Scalar() + ")");
    }
    if constexpr (std::is_same_v<T, std::vector<double>>) {
      for (double v : value)
        if (!std::isfinite(v)) throw BadValue("must hold finite numbers");
    }
    *target = value;
  };
}

/// A mapping's keys, each once: a key given twice is an error naming both lines (yaml-cpp keeps
/// both, and a lookup would silently take the first).
inline void checkUnique(const std::filesystem::path& file, const YAML::Node& mapping,
                        const std::string& prefix) {
  std::map<std::string, int> line_of;
  for (const auto& kv : mapping) {
    const auto key = kv.first.as<std::string>();
    const auto [it, fresh] = line_of.insert({key, kv.first.Mark().line + 1});
    if (!fresh)
      failAt(file, kv.first,
             (prefix.empty() ? "" : prefix + ".") + key + " given twice (first on line " +
                 std::to_string(it->second) + ")");
  }
}

/// Applies a mapping's keys through the setters; unknown keys, keys given twice, bad types and
/// numbers that are not finite are errors.
inline void apply(const std::filesystem::path& file, const YAML::Node& section,
                  const std::string& prefix, const std::map<std::string, Setter>& setters) {
  if (!section.IsMap()) failAt(file, section, prefix + " must be a mapping");
  checkUnique(file, section, prefix);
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
    } catch (const BadValue& e) {
      failAt(file, kv.second, prefix + "." + key + " " + e.what());
    }
  }
}

/// A rule a step's constructor broke ("grasping.friction = -1; must be > 0"), re-thrown as
/// std::runtime_error with the file and, when the message starts with a field's dotted name that
/// the file gives, that field's line: "stack.yaml:57: grasping.friction = -1; must be > 0".
[[noreturn]] inline void failRule(const std::filesystem::path& file, const YAML::Node& root,
                                  const std::string& what) {
  std::size_t end = 0;
  while (end < what.size() && (std::isalnum(static_cast<unsigned char>(what[end])) ||
                               what[end] == '_' || what[end] == '.'))
    ++end;
  std::vector<std::string> keys;
  std::stringstream path(what.substr(0, end));
  for (std::string key; std::getline(path, key, '.');) keys.push_back(key);
  // Walk the file's mappings by the name (through const nodes: a lookup adds nothing).
  std::vector<YAML::Node> trail{root};
  for (const auto& key : keys) {
    const YAML::Node& at = trail.back();
    if (!at.IsMap() || !at[key]) break;
    trail.push_back(at[key]);
  }
  if (keys.size() >= 2 && trail.size() == keys.size() + 1) failAt(file, trail.back(), what);
  throw std::runtime_error(file.string() + ": " + what);
}

/// The stack parameter file's top level: a mapping of the sections a loader reads (perception,
/// grasping, motion, workflow: workflow::loadWorkflowParams reads them all). The interface has no
/// parameters of its own: a section for it would be accepted and read by nothing, so it is an
/// error too.
inline void checkSections(const std::filesystem::path& file, const YAML::Node& root) {
  if (!root.IsMap()) failAt(file, root, "expected a mapping of module sections");
  checkUnique(file, root, "");
  static const char* kModules[] = {"perception", "grasping", "motion", "workflow"};
  const std::string known = "(known: perception, grasping, motion, workflow)";
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key == "interface")
      failAt(file, kv.first,
             "section 'interface': the interface has no parameters, no loader reads it " + known);
    if (std::find(std::begin(kModules), std::end(kModules), key) == std::end(kModules))
      failAt(file, kv.first, "unknown section '" + key + "' " + known);
  }
}

}  // namespace scooter::yaml
