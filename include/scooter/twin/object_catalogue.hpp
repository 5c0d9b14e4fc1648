#pragma once
// The machine-readable catalogue of graspable objects (models/objects/catalogue.yaml): one MJCF
// file and one entry per object. Scenes and protocols read it.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "scooter/wire/types.hpp"

namespace scooter::twin {

/// One catalogue entry. The object's MJCF body frame is at the centre of its bounding box, +z up
/// when it stands upright.
struct ObjectSpec {
  std::string name;                                  // also the MJCF body name
  std::filesystem::path file;                        // absolute path of its MJCF file
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // bounding box (x, y, z), upright
  double mass_kg = 0;
  bool top_down_only = false;  // graspable from above only (not on a middle shelf)
};

/// The gripper's maximum opening (wire::kGripperStroke_m): an object must fit in some direction.
using wire::kGripperStroke_m;

class ObjectCatalogue {
 public:
  /// Loads and validates a catalogue. Throws std::runtime_error naming the file, the line and the
  /// rule for: unreadable YAML, unknown or missing keys, a missing MJCF file, a duplicate name,
  /// non-positive size or mass, an object wider than the gripper's stroke in every direction.
  static ObjectCatalogue load(const std::filesystem::path& yaml_path);
  /// The project's catalogue (models/objects/catalogue.yaml).
  static ObjectCatalogue loadDefault();

  const std::vector<ObjectSpec>& objects() const { return objects_; }
  /// The entry with this name; throws std::out_of_range listing the known names if absent.
  const ObjectSpec& get(const std::string& name) const;
  bool contains(const std::string& name) const;
  const std::filesystem::path& source() const { return source_; }

 private:
  std::filesystem::path source_;
  std::vector<ObjectSpec> objects_;
};

}  // namespace scooter::twin
