#include "scooter/twin/object_catalogue.hpp"

#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include "scooter/common/yaml_errors.hpp"
#include "scooter/twin/scene_model.hpp"

#include <algorithm>
#include <cmath>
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

/// The entry against its MJCF, compiled alone: primitive geoms only (the scene composer copies an
/// object's file into the scene without its assets, and the judge's and trace's shape tests are
/// for primitives), and the geoms' bounding box and total mass as the entry says (within 5% or
/// 3 mm, 5% or 5 g): the stack's tests and the judge's tolerances read size_m and mass_kg.
void checkAgainstMjcf(const fs::path& file, const YAML::Node& entry, const ObjectSpec& spec) {
  char error[1000] = "";
  mjModel* m = mj_loadXML(spec.file.c_str(), nullptr, error, sizeof error);
  if (!m)
    fail(file, entry["file"],
         "object '" + spec.name + "': MuJoCo cannot load " + spec.file.string() + ": " + error);
  const int body = mj_name2id(m, mjOBJ_BODY, spec.name.c_str());
  std::string problem;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  double mass = 0;
  if (body < 0) problem = "defines no body named '" + spec.name + "'";
  for (int g = 0; g < m->ngeom && problem.empty(); ++g) {
    int owner = m->geom_bodyid[g];
    while (owner > 0 && owner != body) owner = m->body_parentid[owner];
    if (owner != body) continue;
    if (m->geom_bodyid[g] != body) {  // the judge and the scene read the object's own geoms
      problem = "has geoms in a child body; an object is one body with its geoms";
      break;
    }
    const std::optional<Primitive> primitive = Primitive::fromGeom(m, g);
    if (!primitive) {
      const int type = m->geom_type[g];
      const char* name = mj_id2name(m, mjOBJ_GEOM, g);
      problem = "geom " + (name ? "'" + std::string(name) + "'" : std::to_string(g)) + " is a " +
                (type == mjGEOM_MESH     ? "mesh"
                 : type == mjGEOM_HFIELD ? "height field"
                                         : "plane") +
                "; catalogue objects are built of sphere, capsule, cylinder, ellipsoid and box "
                "geoms";
      break;
    }
    // The geom's exact axis-aligned extent in the body's frame (an object is one body, whose
    // frame is the object's).
    const Eigen::Vector3d p = primitive->X_OP.translation();
    const Eigen::Vector3d extent = primitive->halfExtent_O();
    lo = lo.cwiseMin(p - extent);
    hi = hi.cwiseMax(p + extent);
  }
  if (problem.empty() && body >= 0) {
    mass = m->body_subtreemass[body];
    const Eigen::Vector3d size = hi - lo;
    auto off = [](double a, double b, double absolute) {
      return std::abs(a - b) > std::max(absolute, 0.05 * std::max(a, b));
    };
    if (off(mass, spec.mass_kg, 0.005)) {
      std::ostringstream msg;
      msg << "mass_kg = " << spec.mass_kg << " but the geoms of " << spec.file.filename().string()
          << " weigh " << mass << " kg";
      problem = msg.str();
    }
    for (int a = 0; a < 3 && problem.empty(); ++a)
      if (off(size[a], spec.size_m[a], 0.003)) {
        std::ostringstream msg;
        msg << "size_m = [" << spec.size_m.transpose() << "] but the geoms of "
            << spec.file.filename().string() << " span [" << size.transpose() << "] m";
        problem = msg.str();
      }
  }
  mj_deleteModel(m);
  if (!problem.empty()) fail(file, entry, "object '" + spec.name + "': " + problem);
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
    checkAgainstMjcf(yaml_path, entry, spec);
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
