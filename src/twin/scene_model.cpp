#include "scooter/twin/scene_model.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "mj_convert.hpp"

namespace scooter::twin {
namespace {

namespace fs = std::filesystem;

std::string trimmed(const char* message) {
  std::string s(message);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

/// Compiles one MJCF file from disk; nullptr and the message on failure.
mjModel* compileFile(const fs::path& path, std::string* error) {
  char err[2000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  if (!m) *error = trimmed(err);
  return m;
}

/// A file MuJoCo reads from memory in place of the disk's (MuJoCo 2.2's virtual file system
/// matches an include by its file name).
struct VirtualFile {
  fs::path path;
  std::string xml;
};

/// Compiles an in-memory wrapper as if it were the file `virtual_path` (so that MuJoCo resolves
/// the wrapper's includes relative to that file's directory, as for any main file); `overrides`
/// stand in for the included files of their names.
mjModel* compileVirtual(const fs::path& virtual_path, const std::string& xml, std::string* error,
                        const std::vector<VirtualFile>& overrides = {}) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  std::vector<VirtualFile> files = overrides;
  files.insert(files.begin(), VirtualFile{virtual_path, xml});
  for (const auto& file : files) {
    if (mj_makeEmptyFileVFS(&vfs, file.path.c_str(), static_cast<int>(file.xml.size())) != 0) {
      *error = "cannot create the virtual file " + file.path.string();
      mj_deleteVFS(&vfs);
      return nullptr;
    }
    const int slot = mj_findFileVFS(&vfs, file.path.c_str());
    std::memcpy(vfs.filedata[slot], file.xml.data(), file.xml.size());
  }
  char err[2000] = "";
  mjModel* m = mj_loadXML(virtual_path.c_str(), &vfs, err, sizeof err);
  mj_deleteVFS(&vfs);
  if (!m) *error = trimmed(err);
  return m;
}

int requireId(const mjModel* m, mjtObj type, const char* name, const fs::path& scene) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) {
    const char* kind = type == mjOBJ_BODY       ? "body"
                       : type == mjOBJ_JOINT    ? "joint"
                       : type == mjOBJ_GEOM     ? "geom"
                       : type == mjOBJ_SITE     ? "site"
                       : type == mjOBJ_CAMERA   ? "camera"
                       : type == mjOBJ_ACTUATOR ? "actuator"
                                                : "element";
    throw std::runtime_error(scene.string() + ": no " + std::string(kind) + " named '" + name +
                             "'; a scene must include models/robot.xml (as scenes/*.xml do)");
  }
  return id;
}

/// Where the free hand waits: behind and above the scooter parked at the start, out of every
/// sensor's view and touching nothing.
constexpr const char* kFreeHandParking = "0 -1.5 2.5";

tinyxml2::XMLElement* findBody(tinyxml2::XMLElement* parent, const char* name) {
  for (auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (std::strcmp(e->Name(), "body") == 0 && e->Attribute("name", name)) return e;
    if (auto* found = findBody(e, name)) return found;
  }
  return nullptr;
}

/// The robot file the scene includes (an include of a file named robot.xml at its top level).
fs::path includedRobot(const fs::path& scene) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(scene.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(scene.string() + ": not XML: " + doc.ErrorStr());
  for (auto* e = doc.RootElement()->FirstChildElement("include"); e;
       e = e->NextSiblingElement("include"))
    if (const char* file = e->Attribute("file"); file && fs::path(file).filename() == "robot.xml")
      return (scene.parent_path() / file).lexically_normal();
  throw std::runtime_error(scene.string() +
                           ": a free hand needs the scene to include models/robot.xml");
}

/// robot.xml with its gripper off the arm (SceneOptions::free_hand): gripper_base, its fingers
/// and pads as they are, moved to the world body with a free joint, parked; a mocap body
/// free_hand_target at the same pose and a weld free_hand_drive from it to the hand (World sets
/// the weld's pose: the hand at the target).
std::string freeHandRobot(const fs::path& robot) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(robot.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::runtime_error(robot.string() + ": not XML: " + doc.ErrorStr());
  tinyxml2::XMLElement* root = doc.RootElement();
  tinyxml2::XMLElement* worldbody = root->FirstChildElement("worldbody");
  tinyxml2::XMLElement* hand = worldbody ? findBody(worldbody, "gripper_base") : nullptr;
  if (!hand) throw std::runtime_error(robot.string() + ": no body named 'gripper_base'");
  auto* moved = worldbody->InsertEndChild(hand->DeepClone(&doc))->ToElement();
  hand->Parent()->DeleteChild(hand);
  moved->SetAttribute("pos", kFreeHandParking);
  moved->SetAttribute("quat", "1 0 0 0");
  moved->SetAttribute("childclass", "robot");  // as under the arm's ur5_base
  tinyxml2::XMLElement* joint = doc.NewElement("freejoint");
  joint->SetAttribute("name", "free_hand");
  moved->InsertFirstChild(joint);
  tinyxml2::XMLElement* target = doc.NewElement("body");
  target->SetAttribute("name", "free_hand_target");
  target->SetAttribute("mocap", "true");
  target->SetAttribute("pos", kFreeHandParking);
  target->SetAttribute("quat", "1 0 0 0");
  worldbody->InsertEndChild(target);
  tinyxml2::XMLElement* equality = root->FirstChildElement("equality");
  if (!equality) equality = root->InsertEndChild(doc.NewElement("equality"))->ToElement();
  tinyxml2::XMLElement* weld = doc.NewElement("weld");
  weld->SetAttribute("name", "free_hand_drive");
  weld->SetAttribute("body1", "free_hand_target");
  weld->SetAttribute("body2", "gripper_base");
  // As stiff as the hold welds: the hand follows its target within a step or two.
  weld->SetAttribute("solref", "0.004 1");
  weld->SetAttribute("solimp", "0.99 0.999 0.001");
  equality->InsertEndChild(weld);
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

/// Where the robot's parts are in a compiled scene (and, with `free_hand`, the free hand's
/// drive); throws naming the first one missing (a scene without models/robot.xml).
RobotIndex indexSceneRobot(const mjModel* m, const fs::path& scene, bool free_hand) {
  RobotIndex r;
  const char* base[3] = {"base_x", "base_y", "base_yaw"};
  const char* base_act[3] = {"base_x_vel", "base_y_vel", "base_yaw_vel"};
  for (int i = 0; i < 3; ++i) {
    const int j = requireId(m, mjOBJ_JOINT, base[i], scene);
    r.base_qpos[i] = m->jnt_qposadr[j];
    r.base_dof[i] = m->jnt_dofadr[j];
    r.base_actuator[i] = requireId(m, mjOBJ_ACTUATOR, base_act[i], scene);
  }
  const char* arm[6] = {"shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3"};
  for (int i = 0; i < 6; ++i) {
    const int j = requireId(m, mjOBJ_JOINT, arm[i], scene);
    r.arm_qpos[i] = m->jnt_qposadr[j];
    r.arm_dof[i] = m->jnt_dofadr[j];
    r.arm_actuator[i] =
        requireId(m, mjOBJ_ACTUATOR, (std::string(arm[i]) + "_motor").c_str(), scene);
  }
  const char* fingers[2] = {"finger_left", "finger_right"};
  for (int i = 0; i < 2; ++i) {
    const int j = requireId(m, mjOBJ_JOINT, fingers[i], scene);
    r.finger_qpos[i] = m->jnt_qposadr[j];
    r.finger_dof[i] = m->jnt_dofadr[j];
  }
  r.gripper_actuator = requireId(m, mjOBJ_ACTUATOR, "gripper_motor", scene);
  r.scooter_body = requireId(m, mjOBJ_BODY, "scooter", scene);
  r.gripper_body = requireId(m, mjOBJ_BODY, "gripper_base", scene);
  r.arm_base_body = requireId(m, mjOBJ_BODY, "ur5_base", scene);
  r.laser_body = requireId(m, mjOBJ_BODY, "laser_pointer", scene);
  r.laser_mocap = m->body_mocapid[r.laser_body];
  r.user_arm_mocap = m->body_mocapid[requireId(m, mjOBJ_BODY, "user_arm", scene)];
  r.tcp_site = requireId(m, mjOBJ_SITE, "tcp", scene);
  r.basket_site = requireId(m, mjOBJ_SITE, "basket_volume", scene);
  r.laser_site[0] = requireId(m, mjOBJ_SITE, "laser_beam_a", scene);
  r.laser_site[1] = requireId(m, mjOBJ_SITE, "laser_beam_b", scene);
  for (const char* pad : {"pad_left_a", "pad_left_b", "pad_right_a", "pad_right_b"})
    r.pad_geoms.push_back(requireId(m, mjOBJ_GEOM, pad, scene));
  for (int c = 0; c < m->ncam; ++c) {
    const char* name = mj_id2name(m, mjOBJ_CAMERA, c);
    if (name && startsWith(name, "sensor_")) {
      r.sensor_cameras.push_back(c);
      r.sensor_names.push_back(name);
    }
  }
  if (r.sensor_cameras.empty())
    throw std::runtime_error(scene.string() + ": no cameras named 'sensor_*' (the depth sensors)");
  r.projector_camera = requireId(m, mjOBJ_CAMERA, "projector", scene);
  if (free_hand) {
    const int joint = requireId(m, mjOBJ_JOINT, "free_hand", scene);
    r.free_hand_qpos = m->jnt_qposadr[joint];
    r.free_hand_dof = m->jnt_dofadr[joint];
    r.free_hand_mocap = m->body_mocapid[requireId(m, mjOBJ_BODY, "free_hand_target", scene)];
    r.free_hand_weld = requireId(m, mjOBJ_EQUALITY, "free_hand_drive", scene);
  }
  return r;
}

/// A catalogue object's body, free joint and geoms in the compiled scene; throws naming its file
/// when the body is missing, has other joints than one free joint, or a geom is no primitive.
void indexSceneObject(const mjModel* m, SceneObject* object) {
  const ObjectSpec& spec = object->spec;
  object->body = mj_name2id(m, mjOBJ_BODY, spec.name.c_str());
  if (object->body < 0)
    throw std::runtime_error(spec.file.string() + ": defines no body named '" + spec.name +
                             "' (the body name must equal the catalogue name)");
  const int joint = m->body_jntadr[object->body];
  if (joint < 0 || m->jnt_type[joint] != mjJNT_FREE || m->body_jntnum[object->body] != 1)
    throw std::runtime_error(spec.file.string() + ": body '" + spec.name +
                             "' must have exactly one <freejoint/>");
  object->qpos_adr = m->jnt_qposadr[joint];
  object->dof_adr = m->jnt_dofadr[joint];
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] != object->body) continue;
    const std::optional<Primitive> p = Primitive::fromGeom(m, g);
    if (!p)
      throw std::runtime_error(spec.file.string() + ": geom " + std::to_string(g) + " of '" +
                               spec.name + "' is not a primitive");
    object->shape.push_back(*p);
  }
}

/// The named sites in world coordinates at qpos0 (surfaces, tags and start points are static):
/// `surface_*`, `start_point*` (sorted by name) and `tag_<surface>_<k>`, appended.
void indexSceneSites(const mjModel* m, std::vector<Surface>* surfaces,
                     std::vector<std::pair<std::string, Pose2d>>* starts, std::vector<Tag>* tags) {
  mjData* d = mj_makeData(m);
  mj_kinematics(m, d);
  for (int s = 0; s < m->nsite; ++s) {
    const char* raw = mj_id2name(m, mjOBJ_SITE, s);
    if (!raw) continue;
    const std::string name(raw);
    const Eigen::Isometry3d X_WS = mj::pose(d->site_xpos + 3 * s, d->site_xmat + 9 * s);
    if (startsWith(name, "surface_")) {
      Surface surface;
      surface.name = name.substr(8);
      surface.X_WS = X_WS;
      surface.half_extent_m = Eigen::Vector2d(m->site_size[3 * s], m->site_size[3 * s + 1]);
      surfaces->push_back(surface);
    } else if (startsWith(name, "start_point")) {
      const Eigen::Vector3d y = X_WS.linear().col(1);
      starts->emplace_back(
          name, Pose2d{X_WS.translation().x(), X_WS.translation().y(), std::atan2(-y.x(), y.y())});
    } else if (startsWith(name, "tag_")) {
      const auto last = name.rfind('_');
      Tag tag;
      tag.name = name;
      tag.surface = name.substr(4, last - 4);
      tag.number = std::atoi(name.c_str() + last + 1);
      tag.p_W = X_WS.translation();
      tags->push_back(tag);
    }
  }
  mj_deleteData(d);
  std::sort(starts->begin(), starts->end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
}

}  // namespace

Eigen::Isometry3d Pose2d::toIsometry() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(x_m, y_m, 0);
  return X;
}

std::shared_ptr<const SceneModel> SceneModel::load(const fs::path& scene_xml,
                                                   const std::vector<ObjectSpec>& objects,
                                                   const SceneOptions& options) {
  const fs::path scene = fs::absolute(scene_xml).lexically_normal();
  if (!fs::is_regular_file(scene))
    throw std::runtime_error(scene_xml.string() + ": scene file does not exist");

  std::string error;
  mjModel* model = nullptr;
  std::vector<VirtualFile> overrides;
  if (options.free_hand) {
    const fs::path robot = includedRobot(scene);
    overrides.push_back({robot, freeHandRobot(robot)});
  }
  if (objects.empty() && overrides.empty()) {
    model = compileFile(scene, &error);
    if (!model)
      throw std::runtime_error(scene.string() + ": MuJoCo cannot load the scene: " + error);
  } else {
    // A wrapper beside the scene (virtual: MuJoCo resolves includes relative to the main file)
    // includes it and each object file, so the whole trial compiles once.
    std::ostringstream xml;
    xml << "<mujoco>\n  <include file=\"" << scene.filename().string() << "\"/>\n";
    for (const auto& spec : objects)
      xml << "  <include file=\"" << fs::relative(spec.file, scene.parent_path()).generic_string()
          << "\"/>\n";
    if (!objects.empty()) {
      xml << "  <equality>\n";
      for (const auto& spec : objects)
        xml << "    <weld name=\"scooter_hold_" << spec.name << "\" body1=\"gripper_base\" body2=\""
            << spec.name
            << "\" active=\"false\" solref=\"0.004 1\" solimp=\"0.99 0.999 0.001\"/>\n";
      xml << "  </equality>\n";
    }
    xml << "</mujoco>\n";
    const fs::path wrapper = scene.parent_path() / ("__scooter_trial_" + scene.filename().string());
    model = compileVirtual(wrapper, xml.str(), &error, overrides);
    if (!model) {
      // Only on failure: compile the parts alone, so the message names the culprit's own file
      // and lines rather than the wrapper's include element.
      std::string part_error;
      mjModel* alone = compileFile(scene, &part_error);
      if (!alone)
        throw std::runtime_error(scene.string() + ": MuJoCo cannot load the scene: " + part_error);
      mj_deleteModel(alone);
      for (const auto& spec : objects) {
        alone = compileFile(spec.file, &part_error);
        if (!alone)
          throw std::runtime_error(spec.file.string() + ": MuJoCo cannot load object '" +
                                   spec.name + "': " + part_error);
        mj_deleteModel(alone);
      }
      throw std::runtime_error(scene.string() +
                               ": MuJoCo cannot add the objects to the scene: " + error);
    }
  }

  std::shared_ptr<SceneModel> result(new SceneModel());
  result->model_ = model;
  result->scene_path_ = scene;
  result->options_ = options;
  for (const auto& spec : objects) result->objects_.push_back(SceneObject{spec});
  result->index();
  return result;
}

SceneModel::~SceneModel() {
  if (model_) mj_deleteModel(model_);
}

void SceneModel::index() {
  robot_ = indexSceneRobot(model_, scene_path_, options_.free_hand);
  for (auto& object : objects_) indexSceneObject(model_, &object);
  indexSceneSites(model_, &surfaces_, &starts_, &tags_);
}

bool Primitive::contains(const Eigen::Vector3d& p_O) const {
  const Eigen::Vector3d p = X_OP.inverse() * p_O;
  switch (type) {
    case Type::kSphere:
      return p.norm() <= size[0];
    case Type::kCapsule: {
      const double z = std::clamp(p.z(), -size[1], size[1]);
      return (p - Eigen::Vector3d(0, 0, z)).norm() <= size[0];
    }
    case Type::kCylinder:
      return p.head<2>().norm() <= size[0] && std::abs(p.z()) <= size[1];
    case Type::kEllipsoid:
      return p.cwiseQuotient(size).squaredNorm() <= 1;
    case Type::kBox:
      return (p.cwiseAbs().array() <= size.array()).all();
  }
  return false;
}

std::optional<Primitive> Primitive::fromGeom(const mjModel* m, int g) {
  Primitive p;
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      p.type = Type::kSphere;
      break;
    case mjGEOM_CAPSULE:
      p.type = Type::kCapsule;
      break;
    case mjGEOM_CYLINDER:
      p.type = Type::kCylinder;
      break;
    case mjGEOM_ELLIPSOID:
      p.type = Type::kEllipsoid;
      break;
    case mjGEOM_BOX:
      p.type = Type::kBox;
      break;
    default:
      return std::nullopt;
  }
  p.size = mj::toVec(m->geom_size + 3 * g);
  p.X_OP.linear() = mj::toQuat(m->geom_quat + 4 * g).toRotationMatrix();
  p.X_OP.translation() = mj::toVec(m->geom_pos + 3 * g);
  return p;
}

Eigen::Vector3d Primitive::halfExtent_O() const {
  Eigen::Vector3d extent;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d row = X_OP.linear().row(a).transpose();  // axis a in the geom's frame
    const double radial = std::sqrt(std::max(0.0, 1 - row.z() * row.z()));
    switch (type) {
      case Type::kSphere:
        extent[a] = size[0];
        break;
      case Type::kCapsule:
        extent[a] = std::abs(row.z()) * size[1] + size[0];
        break;
      case Type::kCylinder:
        extent[a] = std::abs(row.z()) * size[1] + radial * size[0];
        break;
      case Type::kEllipsoid:
        extent[a] = row.cwiseProduct(size).norm();
        break;
      case Type::kBox:
        extent[a] = row.cwiseAbs().dot(size);
        break;
    }
  }
  return extent;
}

bool SceneObject::contains(const Eigen::Vector3d& p_O) const {
  return std::any_of(shape.begin(), shape.end(),
                     [&](const Primitive& p) { return p.contains(p_O); });
}

const SceneObject& SceneModel::object(const std::string& name) const {
  for (const auto& o : objects_)
    if (o.spec.name == name) return o;
  throw std::out_of_range("scene " + scene_path_.string() + " holds no object '" + name + "'");
}

const Surface& SceneModel::surface(const std::string& name) const {
  for (const auto& s : surfaces_)
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : surfaces_) known += (known.empty() ? "" : ", ") + s.name;
  throw std::out_of_range("scene " + scene_path_.string() + " has no surface '" + name +
                          "' (it has: " + known + ")");
}

std::optional<Pose2d> SceneModel::startPoint(const std::string& name) const {
  for (const auto& [n, pose] : starts_)
    if (n == name) return pose;
  return std::nullopt;
}

Pose2d SceneModel::defaultStart() const {
  return starts_.empty() ? Pose2d{} : starts_.front().second;
}

}  // namespace scooter::twin
