#pragma once
// The hand's grip on an object (World::grip()): static friction at the finger pads, and the hand
// weld of the execution oracle. Both hold an object by its weld to the gripper's base
// ("scooter_hold_<object>", SceneModel::load); src/twin/grip.cpp says why and how.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "scooter/twin/arm_driver.hpp"

namespace scooter::twin {

class ModelEdits;
class World;

class Grip {
 public:
  Grip(const Grip&) = delete;
  Grip& operator=(const Grip&) = delete;

  /// The object the pads hold by static friction now, or "".
  std::string stuckInHand() const;
  /// Static friction at the pads on (the default) or off (MuJoCo's friction alone: for measuring
  /// what it changes and costs). Off lets go of what it holds.
  void setStaticFriction(bool on);
  /// How often the pads' friction gave way (a stuck object's load past the limit) since reset.
  int slips() const { return grip_slips_; }

  // ---- the execution oracle (experiments, never the stack) ----
  /// Fixes `object` to the gripper's base where it now is in the hand (its weld) until
  /// freeFromHand, whatever the load. False, nothing fixed, when the scene has no weld for it.
  bool fixToHand(const std::string& object);
  /// Frees whatever fixToHand fixed.
  void freeFromHand();
  /// The object fixed to the hand, or "".
  const std::string& fixedToHand() const { return fixed_to_hand_; }

 private:
  friend class World;
  /// The grip of `world`'s hand, writing its welds and pads through `edits` (the world's own).
  Grip(const World& world, ModelEdits& edits);
  /// As after a reset: nothing held, no slip counted.
  void reset();
  /// Lets go of what the pads hold (a teleport of the hand, a diverged step).
  void unstick();
  /// Lets go of `object` (by its index in the scene) if the pads hold it (it is placed).
  void unstick(int object);
  /// After each physics step: sticks, holds or lets go. `asleep`: per object, whether it sleeps.
  void update(GripperDriver::State gripper, const std::vector<char>& asleep);
  /// What World::copyStateFrom copies (the model's edits aside: ModelEdits::copyFrom).
  void copyStateFrom(const Grip& other);

  struct PadContacts {
    struct Point {
      Eigen::Vector3d p_W;
      double normal_N, mu, mu_torsion_m;
      double cone_used;  // of its friction cone (1: it slides)
    };
    std::vector<Point> points;
    bool left = false, right = false;  // a pad of that finger presses on the object
  };
  void setPadFriction(bool on);
  void activateHandWeld(int weld);  // the object's weld to the hand, where it is now
  PadContacts padContacts(int object) const;
  bool frictionHolds(int object, const PadContacts& contacts) const;

  const World& world_;
  ModelEdits& edits_;
  std::vector<char> pad_left_;       // per pad geom: on the left finger
  std::vector<int> pad_condim_;      // per pad geom: its condim while it slides
  std::vector<int> weld_of_object_;  // per object: its weld to the hand (-1: none)
  bool static_friction_ = true;
  int grip_slips_ = 0;
  int stuck_ = -1;           // the object stuck to the pads, or -1
  int grip_candidate_ = -1;  // the object both fingers touched at the last step
  Eigen::Isometry3d X_HO_last_ = Eigen::Isometry3d::Identity();  // and where it was in the hand
  std::string fixed_to_hand_;
};

}  // namespace scooter::twin
