// twin::World: copies of a world's state (experiments only: the stack never sees one).
#include <mujoco/mujoco.h>

#include <stdexcept>

#include "model_edits.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {

void World::copyStateFrom(const World& other) {
  if (&other == this) return;
  if (other.scene_ != scene_)
    throw std::invalid_argument("[twin::World::copyStateFrom] the worlds run on different scenes");
  mj_copyData(data_, model_, other.data_);
  // What a world changes in its own copy of the model: sleepers' contact bits, active welds, the
  // pads' stick (model_edits.hpp).
  edits_->copyFrom(*other.edits_);
  grip_.copyStateFrom(other.grip_);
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
  laser_.copyStateFrom(other.laser_);
  diverged_ = other.diverged_;
}

}  // namespace scooter::twin
