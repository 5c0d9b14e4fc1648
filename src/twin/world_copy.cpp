// twin::World: copies of a world's state, and the hand welds of the execution oracle
// (experiments only: the stack never sees either).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {

void World::copyStateFrom(const World& other) {
  if (&other == this) return;
  if (other.scene_ != scene_)
    throw std::invalid_argument("[twin::World::copyStateFrom] the worlds run on different scenes");
  mj_copyData(data_, model_, other.data_);
  // What a world changes in its own copy of the model: sleepers' contact bits, active welds.
  const int ngeom = model_->ngeom;
  std::copy_n(other.model_->geom_contype, ngeom, model_->geom_contype);
  std::copy_n(other.model_->geom_conaffinity, ngeom, model_->geom_conaffinity);
  std::copy_n(other.model_->eq_active, model_->neq, model_->eq_active);
  std::copy_n(other.model_->eq_data, mjNEQDATA * model_->neq, model_->eq_data);
  std::copy_n(other.model_->geom_condim, ngeom, model_->geom_condim);  // the pads' stick
  static_friction_ = other.static_friction_;
  grip_slips_ = other.grip_slips_;
  stuck_ = other.stuck_;
  grip_candidate_ = other.grip_candidate_;
  X_HO_last_ = other.X_HO_last_;
  sleeping_ = other.sleeping_;
  steps_since_sleep_check_ = other.steps_since_sleep_check_;
  still_s_ = other.still_s_;
  asleep_ = other.asleep_;
  stowed_ = other.stowed_;
  island_ = other.island_;
  ours_ = other.ours_;
  arm_ = other.arm_;
  gripper_ = other.gripper_;
  drive_forward_mps_ = other.drive_forward_mps_;
  drive_yaw_rate_radps_ = other.drive_yaw_rate_radps_;
  beams_lit_ = other.beams_lit_;
  diverged_ = other.diverged_;
  fixed_to_hand_ = other.fixed_to_hand_;
}

void World::activateHandWeld(int weld) {
  // The weld's data (MuJoCo 2.2): [0, 3) the anchor in body2's frame (its origin), [3, 6) that
  // point in body1's frame, [6, 10) body2's orientation in body1's, [10] the torque scale. Body1
  // is the hand, body2 the object, held where it is now.
  const int hand = model_->eq_obj1id[weld], body = model_->eq_obj2id[weld];
  const Eigen::Isometry3d X_WH = mj::pose(data_->xpos + 3 * hand, data_->xmat + 9 * hand);
  const Eigen::Isometry3d X_WB = mj::pose(data_->xpos + 3 * body, data_->xmat + 9 * body);
  const Eigen::Isometry3d X_HB = X_WH.inverse() * X_WB;
  mjtNum* d = model_->eq_data + mjNEQDATA * weld;
  mj::fromVec(Eigen::Vector3d::Zero(), d);
  mj::fromVec(X_HB.translation(), d + 3);
  mj::fromQuat(Eigen::Quaterniond(X_HB.linear()).normalized(), d + 6);
  d[10] = 1;
  model_->eq_active[weld] = 1;
}

bool World::fixToHand(const std::string& object) {
  freeFromHand();
  unstick();  // the oracle's weld is the same one
  const int weld = mj_name2id(model_, mjOBJ_EQUALITY, ("scooter_hold_" + object).c_str());
  if (weld < 0) return false;
  activateHandWeld(weld);
  fixed_to_hand_ = object;
  return true;
}

void World::freeFromHand() {
  if (fixed_to_hand_.empty()) return;
  const int weld = mj_name2id(model_, mjOBJ_EQUALITY, ("scooter_hold_" + fixed_to_hand_).c_str());
  if (weld >= 0) model_->eq_active[weld] = 0;
  fixed_to_hand_.clear();
}

}  // namespace scooter::twin
