#pragma once
// A World's own copy of its scene's mjModel, and every edit made to it while the world runs: the
// one place that writes to a World's model (the twin's private header; World, Grip and the free
// hand's drive call it). What is edited at run time, and why:
//   - geom_contype, geom_conaffinity of an object's geoms (setContacts): a sleeping object leaves
//     the contact solver (World::setSleeping), and is back in it when it wakes or is probed.
//   - geom_condim of the finger pads (setCondim): an object stuck to the pads by static friction
//     (Grip) has its pad contacts carry the normal force only (condim 1); sliding, their own.
//   - eq_data, eq_active of a weld (activateWeld, deactivateWeld): an object's weld to the
//     gripper's base ("scooter_hold_<object>"), holding it where it is in the hand while static
//     friction holds (Grip) or the execution oracle fixes it (Grip::fixToHand); the free hand's
//     drive (SceneOptions::free_hand), its weld to its mocap target on from the start.
//   - all of the above, copied from another world's model with its state (copyFrom).
// Nothing else of the model changes after it is copied: its sizes, masses, options and every
// other field are the scene's.

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

namespace scooter::twin {

class ModelEdits {
 public:
  /// Copies `scene` (the SceneModel's shared, read-only model). Throws std::runtime_error when
  /// MuJoCo cannot.
  explicit ModelEdits(const mjModel* scene);
  ~ModelEdits();
  ModelEdits(const ModelEdits&) = delete;
  ModelEdits& operator=(const ModelEdits&) = delete;

  /// The copy, read-only: everything but this class reads the model through it.
  const mjModel* model() const { return model_; }

  /// A geom's contact bits: the scene's (on) or none (off: it collides with nothing).
  void setContacts(int geom, bool on);
  /// A geom's contact dimensionality (MuJoCo's condim: 1, 3, 4 or 6).
  void setCondim(int geom, int condim);
  /// Turns a weld on, holding its body2 at X_12 in its body1's frame (its anchor at body2's
  /// origin).
  void activateWeld(int weld, const Eigen::Isometry3d& X_12);
  /// Turns a weld off (its data kept).
  void deactivateWeld(int weld);
  /// Makes every field edited here (above) a copy of `other`'s; both copy the same scene.
  void copyFrom(const ModelEdits& other);

 private:
  const mjModel* scene_;
  mjModel* model_ = nullptr;
};

}  // namespace scooter::twin
