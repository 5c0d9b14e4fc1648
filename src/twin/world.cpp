#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

namespace {
// Sleeping: checked every 10 steps (20 ms); still below 2 mm/s and 0.05 rad/s for 0.3 s.
constexpr int kSleepCheckSteps = 10;
constexpr double kStillSpeed_mps = 0.002, kStillRate_radps = 0.05, kSleepAfter_s = 0.3;
}  // namespace

ArmVector homeConfiguration() { return wire::armHome_rad(); }

World::World(std::shared_ptr<const SceneModel> scene) : scene_(std::move(scene)) {
  if (!scene_) throw std::invalid_argument("[twin::World] scene must not be null");
  installMidphase();  // the same contacts, found cheaper (midphase.hpp)
  model_ = mj_copyModel(nullptr, scene_->model());
  if (!model_) throw std::runtime_error("[twin::World] MuJoCo could not copy the model");
  data_ = mj_makeData(model_);
  if (!data_) throw std::runtime_error("[twin::World] MuJoCo could not allocate mjData");
  const mjModel* m = model_;
  const auto& objects = scene_->objects();
  object_radius_m_.assign(objects.size(), 0);
  object_geoms_.assign(objects.size(), {});
  object_of_body_.assign(m->nbody, -1);
  ours_.assign(m->nbody, 0);
  for (int b = 0; b < m->nbody; ++b) ours_[b] = m->body_rootid[b] == scene_->robot().scooter_body;
  for (std::size_t i = 0; i < objects.size(); ++i) object_of_body_[objects[i].body] = static_cast<int>(i);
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
  reset();
}

World::~World() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void World::reset() {
  const mjModel* m = model();
  mj_resetData(m, data_);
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
  setLaser(laserHandPosition_W(), X_WV().linear().col(1), 0);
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
  return n ? std::string(n) : "geom " + std::to_string(g) + " of " + (body ? body : "an unnamed body");
}

std::optional<std::string> World::scooterContact(const std::string& carried) const {
  const mjModel* m = model();
  const int held = carried.empty() ? -2 : scene_->object(carried).body;
  auto name = [&](int g) { return geomName(g); };
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    auto ours = [&](int g) { return ours_[m->geom_bodyid[g]] || m->geom_bodyid[g] == held; };
    const bool a = ours(c.geom1), b = ours(c.geom2);
    if (a != b) return a ? name(c.geom1) + " / " + name(c.geom2) : name(c.geom2) + " / " + name(c.geom1);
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
                                                 const Eigen::Isometry3d& X_TcpO) {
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
  return scooterContact(carried);
}

// ---- objects ------------------------------------------------------------------------------------

void World::placeObject(const std::string& name, const Eigen::Isometry3d& X_WO) {
  const SceneObject& object = scene_->object(name);
  mjtNum* qpos = data_->qpos + object.qpos_adr;
  mj::fromVec(X_WO.translation(), qpos);
  mj::fromQuat(Eigen::Quaterniond(X_WO.linear()).normalized(), qpos + 3);
  for (int i = 0; i < 6; ++i) data_->qvel[object.dof_adr + i] = 0;
  const auto& objects = scene_->objects();
  const std::size_t index = &object - objects.data();
  stowed_[index] = 0;
  if (asleep_[index]) wakeIsland(index);  // what leant on it must not hang in the air
  still_s_[index] = 0;
  for (int i = 0; i < 6; ++i) data_->xfrc_applied[6 * object.body + i] = 0;  // no longer held up
}

void World::placeOnSurface(const std::string& name, const Surface& surface, double x_m,
                           double y_m, double yaw_rad) {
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

// ---- arm and gripper ----------------------------------------------------------------------------

ArmVector World::armPositions() const {
  ArmVector q;
  for (int i = 0; i < 6; ++i) q[i] = data_->qpos[scene_->robot().arm_qpos[i]];
  return q;
}

ArmVector World::armVelocities() const {
  ArmVector qd;
  for (int i = 0; i < 6; ++i) qd[i] = data_->qvel[scene_->robot().arm_dof[i]];
  return qd;
}

void World::setArmConfiguration(const ArmVector& q) {
  const RobotIndex& r = scene_->robot();
  for (int i = 0; i < 6; ++i) {
    data_->qpos[r.arm_qpos[i]] = q[i];
    data_->qvel[r.arm_dof[i]] = 0;
  }
  arm_.hold(q);
  forward();
}

void World::holdArm(const ArmVector& q) { arm_.hold(q); }

wire::MotionResult World::executeTrajectory(const wire::JointTrajectory& trajectory) {
  wire::MotionResult result;
  if (trajectory.points.empty()) return result;
  const double start = time_s();
  arm_.follow(trajectory, start);
  if (!stepFor(trajectory.duration_s())) {
    result.status = wire::MotionStatus::kDiverged;
    result.reason = "physics diverged while the arm moved";
    return result;
  }
  // Settle: at most 1 s for the tracking error to fall under 2 mrad.
  const ArmVector goal = trajectory.points.back().q_rad;
  const double settle_end = time_s() + 1.0;
  while ((armPositions() - goal).cwiseAbs().maxCoeff() > 2e-3 && time_s() < settle_end)
    if (!step(5)) {
      result.status = wire::MotionStatus::kDiverged;
      result.reason = "physics diverged while the arm settled";
      return result;
    }
  const double error = (armPositions() - goal).cwiseAbs().maxCoeff();
  if (error > 0.02) {
    result.status = wire::MotionStatus::kTimeout;
    result.reason = "arm did not reach the trajectory's end (error " + std::to_string(error) +
                    " rad): blocked by contact or torque limits";
  }
  result.duration_s = time_s() - start;
  return result;
}

void World::setGripperWidth(double width_m) {
  const RobotIndex& r = scene_->robot();
  const double q = std::clamp(width_m / 2, 0.0, GripperDriver::kMaxFingerTravel_m);
  for (int i = 0; i < 2; ++i) {
    data_->qpos[r.finger_qpos[i]] = q;
    data_->qvel[r.finger_dof[i]] = 0;
  }
  gripper_.command({2 * q, 0.15, 20}, q);
  forward();
}

wire::MotionResult World::runGripper(const wire::GripperCommand& command, double timeout_s) {
  wire::MotionResult result;
  const RobotIndex& r = scene_->robot();
  const double start = time_s();
  gripper_.command(command, data_->qpos[r.finger_qpos[0]]);
  double still_since = -1;
  while (time_s() - start < timeout_s) {
    if (!step(5)) {
      result.status = wire::MotionStatus::kDiverged;
      result.reason = "physics diverged while the gripper moved";
      return result;
    }
    if (gripper_.state() == GripperDriver::State::kReached) break;
    if (gripper_.state() == GripperDriver::State::kHolding) {
      // Holding: done once the fingers have been still for 0.2 s.
      const bool still = std::abs(data_->qvel[r.finger_dof[0]]) < 1e-3;
      if (!still) still_since = -1;
      else if (still_since < 0) still_since = time_s();
      else if (time_s() - still_since > 0.2) break;
    }
  }
  if (time_s() - start >= timeout_s) {
    result.status = wire::MotionStatus::kTimeout;
    result.reason = "gripper did not settle";
  }
  result.duration_s = time_s() - start;
  return result;
}

double World::gripperWidth() const {
  const RobotIndex& r = scene_->robot();
  return data_->qpos[r.finger_qpos[0]] + data_->qpos[r.finger_qpos[1]];
}

Eigen::Isometry3d World::X_WTcp() const {
  const int s = scene_->robot().tcp_site;
  return mj::pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
}

Eigen::Vector3d World::armBase_W() const {
  return mj::toVec(data_->xpos + 3 * scene_->robot().arm_base_body);
}

bool World::inBasket(const std::string& object) const {
  const int s = scene_->robot().basket_site;
  const Eigen::Isometry3d X_WB = mj::pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
  const Eigen::Vector3d p = X_WB.inverse() * objectPose(object).translation();
  return (p.cwiseAbs().array() <= mj::toVec(model()->site_size + 3 * s).array()).all();
}

wire::JointState World::jointState() const {
  wire::JointState state;
  state.q_rad = armPositions();
  state.qd_radps = armVelocities();
  state.gripper_width_m = gripperWidth();
  state.stamp_s = time_s();
  return state;
}

// ---- laser --------------------------------------------------------------------------------------

Eigen::Vector3d World::laserHandPosition_W() const {
  // The seated user's left hand, reaching forward beside the left sensor post: from there the beams
  // clear the handlebar, the basket and the arm in its home pose on the right.
  return X_WV() * Eigen::Vector3d(-0.46, 0.56, 1.10);
}

void World::setLaser(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                     int beams_lit) {
  const RobotIndex& r = scene_->robot();
  const Eigen::Vector3d y = direction_W.normalized();
  // The device's x axis (the beams' offset) stays horizontal, as a hand holds it.
  Eigen::Vector3d x = y.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d R;
  R << x, y, z;
  mj::fromVec(origin_W, data_->mocap_pos + 3 * r.laser_mocap);
  mj::fromQuat(Eigen::Quaterniond(R).normalized(), data_->mocap_quat + 4 * r.laser_mocap);
  beams_lit_ = std::clamp(beams_lit, 0, 2);
  forward();
}

void World::aimLaserAt(const Eigen::Vector3d& target_W, int beams_lit) {
  const Eigen::Vector3d hand = laserHandPosition_W();
  setLaser(hand, target_W - hand, beams_lit);
}

void World::setLaserBeams(int beams_lit) { beams_lit_ = std::clamp(beams_lit, 0, 2); }

Eigen::Vector3d World::laserBeamOrigin_W(int beam) const {
  return mj::toVec(data_->site_xpos + 3 * scene_->robot().laser_site.at(beam));
}

std::vector<LaserHit> World::laserHits() const {
  const RobotIndex& r = scene_->robot();
  const mjModel* m = model();
  std::vector<LaserHit> hits;
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 0, 0};  // not the device (4) nor helpers (5)
  const int b = r.laser_body;
  const Eigen::Vector3d dir = mj::toMat(data_->xmat + 9 * b).col(1);
  for (int beam = 0; beam < beams_lit_; ++beam) {
    const int s = r.laser_site[beam];
    const mjtNum* origin = data_->site_xpos + 3 * s;
    mjtNum vec[3];
    mj::fromVec(dir, vec);
    int geom = -1;
    const mjtNum distance = mj_ray(m, data_, origin, vec, groups, 1, b, &geom);
    if (distance < 0 || geom < 0) continue;
    LaserHit hit;
    hit.beam = beam;
    hit.p_W = mj::toVec(origin) + distance * dir;
    hit.geom = geom;
    hit.body = m->geom_bodyid[geom];
    hits.push_back(hit);
  }
  return hits;
}

// ---- physics ------------------------------------------------------------------------------------

void World::forward() { mj_forward(model(), data_); }

void World::stepOnce() {
  const mjModel* m = model();
  const RobotIndex& r = scene_->robot();
  // Positions and velocities first, so the controllers see this step's state and bias forces.
  mj_step1(m, data_);

  ArmVector q, qd, bias;
  for (int i = 0; i < 6; ++i) {
    q[i] = data_->qpos[r.arm_qpos[i]];
    qd[i] = data_->qvel[r.arm_dof[i]];
    bias[i] = data_->qfrc_bias[r.arm_dof[i]];
  }
  const ArmVector tau = arm_.torque(data_->time, q, qd, bias);
  for (int i = 0; i < 6; ++i) {
    const int a = r.arm_actuator[i];
    data_->ctrl[a] = std::clamp(tau[i], m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
  }
  data_->ctrl[r.gripper_actuator] =
      gripper_.force(m->opt.timestep, data_->qpos[r.finger_qpos[0]], data_->qvel[r.finger_dof[0]]);

  // Planar drive: the vehicle-frame command turned into world-axis velocities.
  const double yaw = data_->qpos[r.base_qpos[2]];
  data_->ctrl[r.base_actuator[0]] = -std::sin(yaw) * drive_forward_mps_;
  data_->ctrl[r.base_actuator[1]] = std::cos(yaw) * drive_forward_mps_;
  data_->ctrl[r.base_actuator[2]] = drive_yaw_rate_radps_;

  mj_step2(m, data_);
}

bool World::step(int n) {
  for (int i = 0; i < n; ++i) {
    // MuJoCo resets the state when it finds a bad position, velocity or acceleration; any of the
    // three is a divergence.
    const int before = data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
                       data_->warning[mjWARN_BADQACC].number;
    stepOnce();
    bool bad = data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
                   data_->warning[mjWARN_BADQACC].number != before;
    for (int k = 0; k < model()->nq && !bad; ++k) bad = !std::isfinite(data_->qpos[k]);
    if (bad) {
      diverged_ = true;
      return false;
    }
    if (sleeping_ && ++steps_since_sleep_check_ >= kSleepCheckSteps) {
      steps_since_sleep_check_ = 0;
      updateSleep();
    }
    if (observer_ && data_->time >= observer_next_s_) {
      observer_next_s_ += observer_period_s_ * std::max(1.0, std::floor((data_->time - observer_next_s_) / observer_period_s_) + 1);
      observer_();
    }
  }
  return true;
}

void World::setObserver(std::function<void()> observer, double period_s) {
  if (observer && !(period_s > 0)) throw std::invalid_argument("World::setObserver: period_s must be > 0");
  observer_ = std::move(observer);
  observer_period_s_ = period_s;
  observer_next_s_ = data_->time;
}

// ---- sleeping -----------------------------------------------------------------------------------

void World::setSleeping(bool on) {
  sleeping_ = on;
  if (!on)
    for (std::size_t i = 0; i < asleep_.size(); ++i)
      if (asleep_[i]) wake(i);
}

bool World::asleep(const std::string& object) const {
  return asleep_[&scene_->object(object) - scene_->objects().data()];
}

void World::setContacts(std::size_t i, bool on) {
  for (int g : object_geoms_[i]) {
    model_->geom_contype[g] = on ? scene_->model()->geom_contype[g] : 0;
    model_->geom_conaffinity[g] = on ? scene_->model()->geom_conaffinity[g] : 0;
  }
}

void World::holdUp(std::size_t i) {
  const int body = scene_->objects()[i].body;
  for (int k = 0; k < 3; ++k) data_->xfrc_applied[6 * body + k] = -model_->body_mass[body] * model_->opt.gravity[k];
  for (int k = 3; k < 6; ++k) data_->xfrc_applied[6 * body + k] = 0;
}

void World::sleep(std::size_t i) {
  const SceneObject& o = scene_->objects()[i];
  setContacts(i, false);
  for (int k = 0; k < 6; ++k) data_->qvel[o.dof_adr + k] = 0;
  holdUp(i);
  asleep_[i] = 1;
}

void World::wake(std::size_t i) {
  const SceneObject& o = scene_->objects()[i];
  setContacts(i, true);
  if (!stowed_[i])
    for (int k = 0; k < 6; ++k) data_->xfrc_applied[6 * o.body + k] = 0;
  asleep_[i] = 0;
  still_s_[i] = 0;
}

void World::wakeIsland(std::size_t i) {
  const int island = island_[i];
  for (std::size_t j = 0; j < asleep_.size(); ++j)
    if (asleep_[j] && island_[j] == island) wake(j);
}

void World::updateSleep() {
  const mjModel* m = model_;
  const auto& objects = scene_->objects();
  const std::size_t n = objects.size();
  const double dt = kSleepCheckSteps * m->opt.timestep;
  // Islands: objects touching each other sleep and wake together; one touching the robot (a
  // body that is neither furniture nor an object) stays awake.
  std::vector<int> root(n);
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](int i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  std::vector<char> touches_robot(n, 0);
  for (int c = 0; c < data_->ncon; ++c) {
    const int b1 = m->geom_bodyid[data_->contact[c].geom1], b2 = m->geom_bodyid[data_->contact[c].geom2];
    const int i1 = object_of_body_[b1], i2 = object_of_body_[b2];
    if (i1 >= 0 && i2 >= 0) root[find(i1)] = find(i2);
    else if (i1 >= 0 && m->body_weldid[b2] != 0) touches_robot[i1] = 1;
    else if (i2 >= 0 && m->body_weldid[b1] != 0) touches_robot[i2] = 1;
  }
  std::vector<double> speed(n, 0);
  for (std::size_t i = 0; i < n; ++i) speed[i] = asleep_[i] ? 0 : mju_norm3(data_->qvel + objects[i].dof_adr);
  // Near: within the robot's reach in two checks' time (an arm link at 2.5 m/s), or that of an
  // object falling or pushed at its present speed.
  std::vector<char> near(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const mjtNum* p = data_->xpos + 3 * objects[i].body;
    for (int g : robot_geoms_)
      if (mju_dist3(p, data_->geom_xpos + 3 * g) < object_radius_m_[i] + m->geom_rbound[g] + 2.5 * 2 * dt) {
        near[i] = 1;
        break;
      }
    for (std::size_t j = 0; j < n && !near[i]; ++j)
      near[i] = j != i && speed[j] > kStillSpeed_mps &&
                mju_dist3(p, data_->xpos + 3 * objects[j].body) <
                    object_radius_m_[i] + object_radius_m_[j] + 0.02 + 2 * dt * speed[j];
  }
  for (std::size_t i = 0; i < n; ++i)
    if (asleep_[i] && near[i]) wakeIsland(i);
  std::vector<char> ready(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (asleep_[i]) continue;
    const bool still = !near[i] && !touches_robot[i] && speed[i] < kStillSpeed_mps &&
                       mju_norm3(data_->qvel + objects[i].dof_adr + 3) < kStillRate_radps;
    still_s_[i] = still ? still_s_[i] + dt : 0;
    if (still_s_[i] < kSleepAfter_s) ready[find(static_cast<int>(i))] = 0;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!asleep_[i] && ready[find(static_cast<int>(i))]) {
      sleep(i);
      island_[i] = find(static_cast<int>(i));
    }
}

bool World::stepFor(double duration_s) {
  const int n = static_cast<int>(std::ceil(duration_s / model()->opt.timestep - 1e-9));
  return step(std::max(0, n));
}

}  // namespace scooter::twin
