#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "mj_convert.hpp"
#include "model_edits.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

ArmVector homeConfiguration() { return wire::armHome_rad(); }

namespace {

std::shared_ptr<const SceneModel> nonNullScene(std::shared_ptr<const SceneModel> scene) {
  if (!scene) throw std::invalid_argument("[twin::World] scene must not be null");
  return scene;
}

}  // namespace

World::World(std::shared_ptr<const SceneModel> scene)
    : scene_(nonNullScene(std::move(scene))),
      edits_(std::make_unique<ModelEdits>(scene_->model())),
      model_(edits_->model()),
      grip_(*this, *edits_) {
  installMidphase();  // the same contacts, found cheaper (midphase.hpp)
  data_ = mj_makeData(model_);
  if (!data_) throw std::runtime_error("[twin::World] MuJoCo could not allocate mjData");
  const mjModel* m = model_;
  const auto& objects = scene_->objects();
  object_radius_m_.assign(objects.size(), 0);
  object_geoms_.assign(objects.size(), {});
  object_of_body_.assign(m->nbody, -1);
  ours_.assign(m->nbody, 0);
  for (int b = 0; b < m->nbody; ++b) ours_[b] = m->body_rootid[b] == scene_->robot().scooter_body;
  for (std::size_t i = 0; i < objects.size(); ++i)
    object_of_body_[objects[i].body] = static_cast<int>(i);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    if (object_of_body_[b] >= 0) object_geoms_[object_of_body_[b]].push_back(g);
    if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;  // visual only
    if (object_of_body_[b] >= 0) {
      double& r = object_radius_m_[object_of_body_[b]];
      r = std::max(r, mju_norm3(m->geom_pos + 3 * g) + m->geom_rbound[g]);
    } else if (m->body_weldid[b] != 0) {
      robot_geoms_.push_back(g);  // moves: the scooter, its arm and hand
    }
  }
  initFreeHand();
  reset();
}

World::~World() {
  if (data_) mj_deleteData(data_);  // before edits_ deletes the model it was made for
}

void World::reset() {
  const mjModel* m = model();
  mj_resetData(m, data_);
  grip_.reset();
  still_s_.assign(scene_->objects().size(), 0);
  asleep_.assign(scene_->objects().size(), 0);
  stowed_.assign(scene_->objects().size(), 0);
  island_.assign(scene_->objects().size(), -1);
  steps_since_sleep_check_ = 0;  // the checks fall on the same steps of every trial
  for (std::size_t i = 0; i < asleep_.size(); ++i) setContacts(i, true);
  diverged_ = false;
  drive_forward_mps_ = drive_yaw_rate_radps_ = 0;
  for (const auto& object : scene_->objects()) stowObject(object.spec.name);
  setBasePose(scene_->defaultStart());
  setArmConfiguration(homeConfiguration());
  setGripperWidth(wire::kGripperStroke_m);
  laser_.set(user().handAtRest_W(), X_WV().linear().col(1), 0);
  forward();
}

double World::time_s() const { return data_->time; }

// ---- base ---------------------------------------------------------------------------------------

void World::setBasePose(const Pose2d& pose) {
  const RobotIndex& r = scene_->robot();
  data_->qpos[r.base_qpos[0]] = pose.x_m;
  data_->qpos[r.base_qpos[1]] = pose.y_m;
  data_->qpos[r.base_qpos[2]] = pose.yaw_rad;
  for (int i = 0; i < 3; ++i) data_->qvel[r.base_dof[i]] = 0;
  forward();
}

Pose2d World::basePose() const {
  const RobotIndex& r = scene_->robot();
  return {data_->qpos[r.base_qpos[0]], data_->qpos[r.base_qpos[1]], data_->qpos[r.base_qpos[2]]};
}

Eigen::Isometry3d World::X_WV() const {
  const int b = scene_->robot().scooter_body;
  return mj::pose(data_->xpos + 3 * b, data_->xmat + 9 * b);
}

void World::driveBase(double forward_mps, double yaw_rate_radps) {
  drive_forward_mps_ = forward_mps;
  drive_yaw_rate_radps_ = yaw_rate_radps;
}

std::string World::geomName(int g) const {
  const mjModel* m = model();
  if (g < 0 || g >= m->ngeom) return "nothing";
  const char* n = mj_id2name(m, mjOBJ_GEOM, g);
  const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  return n ? std::string(n)
           : "geom " + std::to_string(g) + " of " + (body ? body : "an unnamed body");
}

std::optional<std::string> World::scooterContact(const std::string& carried,
                                                 double* depth_m) const {
  const mjModel* m = model();
  const int held = carried.empty() ? -2 : scene_->object(carried).body;
  auto name = [&](int g) { return geomName(g); };
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    auto ours = [&](int g) { return ours_[m->geom_bodyid[g]] || m->geom_bodyid[g] == held; };
    const bool a = ours(c.geom1), b = ours(c.geom2);
    if (a == b) continue;
    if (depth_m) *depth_m = std::max(0.0, -c.dist);
    return a ? name(c.geom1) + " / " + name(c.geom2) : name(c.geom2) + " / " + name(c.geom1);
  }
  return std::nullopt;
}

std::vector<std::string> World::objectContacts(const std::string& object) const {
  const int body = scene_->object(object).body;
  std::vector<std::string> out;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    const int b1 = model()->geom_bodyid[c.geom1], b2 = model()->geom_bodyid[c.geom2];
    if (b1 != body && b2 != body) continue;
    const std::string other = geomName(b1 == body ? c.geom2 : c.geom1);
    if (std::find(out.begin(), out.end(), other) == out.end()) out.push_back(other);
  }
  return out;
}

std::optional<std::string> World::probeScooterAt(const Pose2d& pose, const std::string& carried,
                                                 const Eigen::Isometry3d& X_TcpO, double* depth_m) {
  const RobotIndex& r = scene_->robot();
  data_->qpos[r.base_qpos[0]] = pose.x_m;
  data_->qpos[r.base_qpos[1]] = pose.y_m;
  data_->qpos[r.base_qpos[2]] = pose.yaw_rad;
  mj_kinematics(model(), data_);
  if (!carried.empty()) {
    placeObject(carried, X_WTcp() * X_TcpO);
    mj_kinematics(model(), data_);
  }
  // Sleeping objects are obstacles too: their contact bits back for the probe. Only pairs of the
  // robot (or what it carries) with the rest are collided: what rests on what is not asked.
  for (std::size_t i = 0; i < asleep_.size(); ++i)
    if (asleep_[i]) setContacts(i, true);
  const int held = carried.empty() ? -1 : scene_->object(carried).body;
  if (held >= 0) ours_[held] = 1;
  {
    const OnlyPairsAcross robot_with_the_rest(ours_);
    mj_collision(model(), data_);
  }
  if (held >= 0) ours_[held] = 0;
  for (std::size_t i = 0; i < asleep_.size(); ++i)
    if (asleep_[i]) setContacts(i, false);
  return scooterContact(carried, depth_m);
}

// ---- objects ------------------------------------------------------------------------------------

void World::placeObject(const std::string& name, const Eigen::Isometry3d& X_WO) {
  const SceneObject& object = scene_->object(name);
  const auto& objects = scene_->objects();
  const std::size_t index = &object - objects.data();
  grip_.unstick(static_cast<int>(index));  // taken from the hand
  mjtNum* qpos = data_->qpos + object.qpos_adr;
  mj::fromVec(X_WO.translation(), qpos);
  mj::fromQuat(Eigen::Quaterniond(X_WO.linear()).normalized(), qpos + 3);
  for (int i = 0; i < 6; ++i) data_->qvel[object.dof_adr + i] = 0;
  stowed_[index] = 0;
  if (asleep_[index]) wakeIsland(index);  // what leant on it must not hang in the air
  still_s_[index] = 0;
  for (int i = 0; i < 6; ++i) data_->xfrc_applied[6 * object.body + i] = 0;  // no longer held up
}

void World::placeOnSurface(const std::string& name, const Surface& surface, double x_m, double y_m,
                           double yaw_rad) {
  const SceneObject& object = scene_->object(name);
  Eigen::Isometry3d X_SO = Eigen::Isometry3d::Identity();
  X_SO.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // 1 mm above the top face: the object settles onto it without an impact.
  X_SO.translation() = Eigen::Vector3d(x_m, y_m, object.spec.size_m.z() / 2 + 0.001);
  placeObject(name, surface.X_WS * X_SO);
}

void World::stowObject(const std::string& name) {
  const auto& objects = scene_->objects();
  const auto it = std::find_if(objects.begin(), objects.end(),
                               [&](const SceneObject& o) { return o.spec.name == name; });
  if (it == objects.end()) throw std::out_of_range("[twin::World] no object '" + name + "'");
  const int index = static_cast<int>(it - objects.begin());
  // A row 100 m away, 0.5 m apart and 1 m above the floor, its weight cancelled: in no sensor's
  // range and touching nothing, so it adds no contact to the solver (resting on the floor, the
  // row of 30 made 137 contacts and the kitchen's physics 5.5 times slower: BM_PhysicsIdleKitchen).
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(100 + 0.5 * index, 100, 1.0);
  placeObject(name, X);
  stowed_[index] = 1;
  holdUp(index);
}

Eigen::Isometry3d World::objectPoseAtKinematics(const std::string& name) const {
  const int body = scene_->object(name).body;
  return mj::pose(data_->xpos + 3 * body, data_->xmat + 9 * body);
}

Eigen::Isometry3d World::objectPose(const std::string& name) const {
  const SceneObject& object = scene_->object(name);
  const mjtNum* qpos = data_->qpos + object.qpos_adr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = mj::toQuat(qpos + 3).normalized().toRotationMatrix();
  X.translation() = mj::toVec(qpos);
  return X;
}

Eigen::Vector3d World::objectLinearVelocity(const std::string& name) const {
  return mj::toVec(data_->qvel + scene_->object(name).dof_adr);
}

// ---- the scene ----------------------------------------------------------------------------------

double World::clearanceAbove_m(const Surface& surface) const {
  const mjModel* m = model();
  double least = std::numeric_limits<double>::infinity();
  for (const auto& [fx, fy] : std::array<std::pair<double, double>, 5>{
           {{0, 0}, {0.5, 0.5}, {0.5, -0.5}, {-0.5, 0.5}, {-0.5, -0.5}}}) {
    const Eigen::Vector3d top = surface.X_WS * Eigen::Vector3d(fx * surface.half_extent_m.x(),
                                                               fy * surface.half_extent_m.y(), 0);
    Eigen::Vector3d from = top + Eigen::Vector3d(0, 0, 0.005);  // over the tags on it
    for (int hop = 0; hop < 20; ++hop) {
      const std::optional<LaserHit> hit = laser_.castBeam(from, Eigen::Vector3d::UnitZ());
      if (!hit) break;
      // Movable: under a body with joints (MuJoCo's weld id not the world's: objects, the arm) or
      // under a mocap body (the scooter and its user).
      const bool movable =
          m->body_weldid[hit->body] != 0 || m->body_mocapid[m->body_rootid[hit->body]] >= 0;
      if (!movable) {
        least = std::min(least, hit->p_W.z() - top.z());
        break;
      }
      from = hit->p_W + Eigen::Vector3d(0, 0, 0.001);
    }
  }
  return least;
}

}  // namespace scooter::twin
