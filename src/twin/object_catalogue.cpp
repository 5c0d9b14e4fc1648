#include "scooter/twin/object_catalogue.hpp"

#include <yaml-cpp/yaml.h>

#include "scooter/common/yaml_errors.hpp"

#include <algorithm>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const YAML::Node& node, const std::string& what) {
  yaml::failAt(file, node, what);
}

double positiveNumber(const fs::path& file, const YAML::Node& node, const std::string& field) {
  double value = 0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    fail(file, node, field + " must be a number");
  }
  if (!(value > 0)) fail(file, node, field + " = " + std::to_string(value) + "; must be > 0");
  return value;
}

ObjectSpec parseEntry(const fs::path& file, const YAML::Node& entry, size_t index) {
  const std::string where = "objects[" + std::to_string(index) + "]";
  if (!entry.IsMap()) fail(file, entry, where + " must be a mapping");
  static const std::set<std::string> kKeys = {"name", "file", "size_m", "mass_kg", "top_down_only"};
  for (const auto& kv : entry) {
    const auto key = kv.first.as<std::string>();
    if (!kKeys.count(key))
      fail(file, kv.first,
           where + ": unknown key '" + key +
               "' (expected name, file, size_m, mass_kg, top_down_only)");
  }
  for (const auto& key : kKeys)
    if (!entry[key]) fail(file, entry, where + ": missing key '" + key + "'");

  ObjectSpec spec;
  spec.name = entry["name"].as<std::string>();
  static const std::regex kName("[a-z][a-z0-9_]*");
  if (!std::regex_match(spec.name, kName))
    fail(file, entry["name"], where + ".name = '" + spec.name + "'; must match [a-z][a-z0-9_]*");
  const std::string label = "object '" + spec.name + "'";

  spec.file = fs::absolute(file.parent_path() / entry["file"].as<std::string>()).lexically_normal();
  if (!fs::is_regular_file(spec.file))
    fail(file, entry["file"], label + ": file " + spec.file.string() + " does not exist");

  const YAML::Node size = entry["size_m"];
  if (!size.IsSequence() || size.size() != 3)
    fail(file, size, label + ": size_m must be a list of 3 numbers [x, y, z] in metres");
  for (int i = 0; i < 3; ++i)
    spec.size_m[i] = positiveNumber(file, size[i], label + ": size_m[" + std::to_string(i) + "]");
  if (spec.size_m.minCoeff() > kGripperStroke_m) {
    std::ostringstream msg;
    msg << label << ": size_m = [" << spec.size_m.transpose() << "] is wider than the gripper's "
        << kGripperStroke_m * 1000
        << " mm stroke in every direction; no parallel grasp can hold it";
    fail(file, size, msg.str());
  }
  spec.mass_kg = positiveNumber(file, entry["mass_kg"], label + ": mass_kg");
  try {
    spec.top_down_only = entry["top_down_only"].as<bool>();
  } catch (const YAML::Exception&) {
    fail(file, entry["top_down_only"], label + ": top_down_only must be true or false");
  }
  return spec;
}

}  // namespace

ObjectCatalogue ObjectCatalogue::load(const fs::path& yaml_path) {
  ObjectCatalogue catalogue;
  catalogue.source_ = yaml_path;
  YAML::Node root;
  root = yaml::load(yaml_path, "the object catalogue");
  if (!root.IsMap() || !root["objects"] || !root["objects"].IsSequence())
    fail(yaml_path, root, "expected a top-level key 'objects' holding a list of entries");
  for (const auto& kv : root)
    if (kv.first.as<std::string>() != "objects")
      fail(yaml_path, kv.first, "unknown top-level key '" + kv.first.as<std::string>() + "'");

  std::set<std::string> seen;
  size_t index = 0;
  for (const auto& entry : root["objects"]) {
    ObjectSpec spec = parseEntry(yaml_path, entry, index++);
    if (!seen.insert(spec.name).second)
      fail(yaml_path, entry["name"], "duplicate object name '" + spec.name + "'");
    catalogue.objects_.push_back(std::move(spec));
  }
  if (catalogue.objects_.empty())
    fail(yaml_path, root["objects"], "the catalogue lists no objects");
  return catalogue;
}

ObjectCatalogue ObjectCatalogue::loadDefault() {
  return load(wire::projectRoot() / "models" / "objects" / "catalogue.yaml");
}

bool ObjectCatalogue::contains(const std::string& name) const {
  return std::any_of(objects_.begin(), objects_.end(),
                     [&](const ObjectSpec& s) { return s.name == name; });
}

const ObjectSpec& ObjectCatalogue::get(const std::string& name) const {
  for (const auto& s : objects_)
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : objects_) known += (known.empty() ? "" : ", ") + s.name;
  throw std::out_of_range("unknown object '" + name + "' (catalogue " + source_.string() +
                          " has: " + known + ")");
}

}  // namespace scooter::twin
