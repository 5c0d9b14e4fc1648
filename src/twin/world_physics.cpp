// twin::World: stepping the physics, the observer, and objects' sleeping.
#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "mj_convert.hpp"
#include "model_edits.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

namespace {
// Sleeping: checked every 10 steps (20 ms); still below 2 mm/s and 0.05 rad/s for 0.3 s.
constexpr int kSleepCheckSteps = 10;
constexpr double kStillSpeed_mps = 0.002, kStillRate_radps = 0.05, kSleepAfter_s = 0.3;
}  // namespace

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
    data_->ctrl[a] =
        std::clamp(tau[i], m->actuator_ctrlrange[2 * a], m->actuator_ctrlrange[2 * a + 1]);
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
    const int before = data_->warning[mjWARN_BADQPOS].number +
                       data_->warning[mjWARN_BADQVEL].number +
                       data_->warning[mjWARN_BADQACC].number;
    keepGoodState();
    stepOnce();
    bool bad = data_->warning[mjWARN_BADQPOS].number + data_->warning[mjWARN_BADQVEL].number +
                   data_->warning[mjWARN_BADQACC].number !=
               before;
    for (int k = 0; k < model()->nq && !bad; ++k) bad = !std::isfinite(data_->qpos[k]);
    if (bad) {
      diverged_ = true;
      restoreGoodState();  // where it was before this step, at rest (not the model's origin)
      grip_.unstick();     // what was in the hand is let go
      return false;
    }
    grip_.update(gripper_.state(), asleep_);
    if (sleeping_ && ++steps_since_sleep_check_ >= kSleepCheckSteps) {
      steps_since_sleep_check_ = 0;
      updateSleep();
    }
    if (observer_ && data_->time >= observer_next_s_) {
      observer_next_s_ +=
          observer_period_s_ *
          std::max(1.0, std::floor((data_->time - observer_next_s_) / observer_period_s_) + 1);
      observer_();
    }
  }
  return true;
}

namespace {

/// The mjData arrays a diverging step is put back to: positions, activations, controls, the
/// forces the twin applies to bodies, the mocap bodies, time. (Velocities and the solver's warm
/// start are not kept: they are zeroed, the world put back at rest.)
template <typename F>
void forEachStateArray(const mjModel* m, mjData* d, F&& f) {
  static_assert(std::is_same_v<mjtNum, double>);
  f(d->qpos, m->nq);
  f(d->act, m->na);
  f(d->ctrl, m->nu);
  f(d->xfrc_applied, 6 * m->nbody);
  f(d->mocap_pos, 3 * m->nmocap);
  f(d->mocap_quat, 4 * m->nmocap);
  f(&d->time, 1);
}

}  // namespace

void World::keepGoodState() {
  good_state_.clear();
  forEachStateArray(model(), data_, [&](const mjtNum* a, int n) {
    good_state_.insert(good_state_.end(), a, a + n);
  });
}

void World::restoreGoodState() {
  std::size_t at = 0;
  forEachStateArray(model(), data_, [&](mjtNum* a, int n) {
    std::copy_n(good_state_.begin() + static_cast<std::ptrdiff_t>(at), n, a);
    at += static_cast<std::size_t>(n);
  });
  mju_zero(data_->qvel, model()->nv);
  mju_zero(data_->qacc_warmstart, model()->nv);
  mj_forward(model(), data_);
}

void World::setObserver(std::function<void()> observer, double period_s) {
  if (observer && !(period_s > 0))
    throw std::invalid_argument("World::setObserver: period_s must be > 0");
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
  for (int g : object_geoms_[i]) edits_->setContacts(g, on);
}

void World::holdUp(std::size_t i) {
  const int body = scene_->objects()[i].body;
  for (int k = 0; k < 3; ++k)
    data_->xfrc_applied[6 * body + k] = -model_->body_mass[body] * model_->opt.gravity[k];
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
    const int b1 = m->geom_bodyid[data_->contact[c].geom1],
              b2 = m->geom_bodyid[data_->contact[c].geom2];
    const int i1 = object_of_body_[b1], i2 = object_of_body_[b2];
    if (i1 >= 0 && i2 >= 0)
      root[find(i1)] = find(i2);
    else if (i1 >= 0 && m->body_weldid[b2] != 0)
      touches_robot[i1] = 1;
    else if (i2 >= 0 && m->body_weldid[b1] != 0)
      touches_robot[i2] = 1;
  }
  std::vector<double> speed(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    speed[i] = asleep_[i] ? 0 : mju_norm3(data_->qvel + objects[i].dof_adr);
  // Near: within the robot's reach in two checks' time (an arm link at 2.5 m/s), or that of an
  // object falling or pushed at its present speed.
  std::vector<char> near(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const mjtNum* p = data_->xpos + 3 * objects[i].body;
    for (int g : robot_geoms_)
      if (mju_dist3(p, data_->geom_xpos + 3 * g) <
          object_radius_m_[i] + m->geom_rbound[g] + 2.5 * 2 * dt) {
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
