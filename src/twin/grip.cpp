// twin::Grip: static friction at the finger pads, and the execution oracle's hand weld.
//
// MuJoCo's friction is a velocity-level constraint with no stick state: an object held well
// inside its friction cone still drifts in the hand while the hand moves (measured: a 75 g cube
// squeezed at 100 N between the 2F-85's capsule pads drifts 3.3 mm outward in a 1.5 rad turn of
// the hand at 0.6 m, 13 mm in a 3 rad turn, the same with noslip_iterations 0 or 50, with box or
// capsule pads, condim 3 or 4, impratio 1 to 100; the objects the hold test's carries kept slid a
// median 10.9 mm (1.6 to 24.4 mm) between the close and the release). Silicone pads closed at 100 N
// do not creep: they stick until the load exceeds what Coulomb friction can carry, then slide.
//
// The model: while the gripper squeezes (GripperDriver::kHolding) and pads of both fingers touch
// one object whose pad contacts do not slide and that does not tumble in the hand (kSliding,
// kStickSpeed_mps, kStickRate_radps below), the object sticks: its weld to the gripper's base holds
// it where it is, and the pads' contacts carry the normal force only (their condim 1; the pads have
// contact priority, so the pad's condim and friction are the contact's). Each step the weld's
// wrench on the object is checked against what friction at the pads' contacts could carry, from the
// contacts' own normal forces and the pads' friction coefficients: the tangential force and the
// twist about the closing axis on an elliptic limit surface (|F_t| / (mu N))^2 + (|tau_y| / sum N_i
// (mu r_i + mu_torsion))^2
// <= 1, and the torques in the pads' plane within what the normal forces' spread resists. Past it
// the weld lets go and MuJoCo's (kinetic) friction takes over until the object moves with the
// hand again. Opening the hand, or losing either finger's contact, ends the stick.
//
// The execution oracle (experiments only, `run --oracle`) holds an object with the same weld,
// whatever the load, from fixToHand to freeFromHand; static friction is idle meanwhile.
#include "scooter/twin/grip.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "mj_convert.hpp"
#include "model_edits.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {
namespace {

// An object sticks once no pad contact slides (each uses less than kSliding of its friction
// cone) and it no longer tumbles in the hand (slower than these relative to it; MuJoCo's
// friction lets a held object creep at mm/s to cm/s well inside the cone, which is the drift
// this model removes, so the guard is against a tumble, not the creep).
constexpr double kSliding = 0.95;
constexpr double kStickSpeed_mps = 0.02, kStickRate_radps = 0.2;

}  // namespace

Grip::Grip(const World& world, ModelEdits& edits) : world_(world), edits_(edits) {
  const mjModel* m = edits_.model();
  const RobotIndex& r = world_.scene().robot();
  const int left = mj_name2id(m, mjOBJ_BODY, "finger_left");
  for (int g : r.pad_geoms) pad_left_.push_back(m->geom_bodyid[g] == left);
  for (int g : r.pad_geoms) pad_condim_.push_back(m->geom_condim[g]);
  for (const auto& o : world_.scene().objects())
    weld_of_object_.push_back(
        mj_name2id(m, mjOBJ_EQUALITY, ("scooter_hold_" + o.spec.name).c_str()));
}

void Grip::reset() {
  freeFromHand();
  unstick();
  grip_candidate_ = -1;
  grip_slips_ = 0;
}

void Grip::copyStateFrom(const Grip& other) {
  static_friction_ = other.static_friction_;
  grip_slips_ = other.grip_slips_;
  stuck_ = other.stuck_;
  grip_candidate_ = other.grip_candidate_;
  X_HO_last_ = other.X_HO_last_;
  fixed_to_hand_ = other.fixed_to_hand_;
}

std::string Grip::stuckInHand() const {
  return stuck_ < 0 ? std::string() : world_.scene().objects()[stuck_].spec.name;
}

void Grip::setStaticFriction(bool on) {
  static_friction_ = on;
  if (!on) unstick();
}

void Grip::setPadFriction(bool on) {
  const RobotIndex& r = world_.scene().robot();
  for (std::size_t k = 0; k < r.pad_geoms.size(); ++k)
    edits_.setCondim(r.pad_geoms[k], on ? pad_condim_[k] : 1);
}

void Grip::unstick() {
  // Known: grip_candidate_ and X_HO_last_ are left as they were before the
  // stick, so the first test to stick again compares with that pose, not the last step's.
  // Resetting them here changes the references' outcomes (8.1 from trial 0): to be A/B'd.
  if (stuck_ < 0) return;
  edits_.deactivateWeld(weld_of_object_[stuck_]);
  setPadFriction(true);
  stuck_ = -1;
}

void Grip::unstick(int object) {
  if (object == stuck_) unstick();
}

void Grip::activateHandWeld(int weld) {
  // Body1 is the hand, body2 the object, held where it is now.
  const mjModel* m = edits_.model();
  const mjData* d = world_.data();
  const int hand = m->eq_obj1id[weld], body = m->eq_obj2id[weld];
  const Eigen::Isometry3d X_WH = mj::pose(d->xpos + 3 * hand, d->xmat + 9 * hand);
  const Eigen::Isometry3d X_WB = mj::pose(d->xpos + 3 * body, d->xmat + 9 * body);
  edits_.activateWeld(weld, X_WH.inverse() * X_WB);
}

bool Grip::fixToHand(const std::string& object) {
  freeFromHand();
  unstick();  // the oracle's weld is the same one
  const int weld = mj_name2id(edits_.model(), mjOBJ_EQUALITY, ("scooter_hold_" + object).c_str());
  if (weld < 0) return false;
  activateHandWeld(weld);
  fixed_to_hand_ = object;
  return true;
}

void Grip::freeFromHand() {
  if (fixed_to_hand_.empty()) return;
  const int weld =
      mj_name2id(edits_.model(), mjOBJ_EQUALITY, ("scooter_hold_" + fixed_to_hand_).c_str());
  if (weld >= 0) edits_.deactivateWeld(weld);
  fixed_to_hand_.clear();
}

Grip::PadContacts Grip::padContacts(int object) const {
  const mjModel* m = edits_.model();
  const mjData* data = world_.data();
  const RobotIndex& r = world_.scene().robot();
  const int body = world_.scene().objects()[object].body;
  PadContacts pc;
  for (int c = 0; c < data->ncon; ++c) {
    const mjContact& con = data->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    int pad = -1;
    if (b1 == body) pad = con.geom2;
    if (b2 == body) pad = con.geom1;
    const auto it = std::find(r.pad_geoms.begin(), r.pad_geoms.end(), pad);
    if (pad < 0 || it == r.pad_geoms.end()) continue;
    mjtNum f[6];
    mj_contactForce(m, data, c, f);
    if (f[0] <= 0) continue;
    const std::size_t k = it - r.pad_geoms.begin();
    (pad_left_[k] ? pc.left : pc.right) = true;
    // How much of its friction cone the contact uses (MuJoCo's elliptic cone, con.friction:
    // the pad's, by priority): 1 where it slides.
    double used = 0;
    for (int j = 1; j < con.dim; ++j) used += std::pow(f[j] / con.friction[j - 1], 2);
    pc.points.push_back({mj::toVec(con.pos), f[0], m->geom_friction[3 * pad],
                         m->geom_friction[3 * pad + 1], std::sqrt(used) / f[0]});
  }
  return pc;
}

bool Grip::frictionHolds(int object, const PadContacts& pc) const {
  const mjModel* m = edits_.model();
  const mjData* data = world_.data();
  const SceneObject& o = world_.scene().objects()[object];
  const int weld = weld_of_object_[object];
  // The weld's generalized force on the object's free joint: the force (world frame) and the
  // torque about the body's origin (body frame).
  mjtNum q[6] = {0, 0, 0, 0, 0, 0};
  const bool sparse = mj_isSparse(m);
  for (int row = 0; row < data->nefc; ++row) {
    if (data->efc_type[row] != mjCNSTR_EQUALITY || data->efc_id[row] != weld) continue;
    const mjtNum f = data->efc_force[row];
    if (sparse) {
      const int adr = data->efc_J_rowadr[row];
      for (int k = 0; k < data->efc_J_rownnz[row]; ++k) {
        const int j = data->efc_J_colind[adr + k] - o.dof_adr;
        if (j >= 0 && j < 6) q[j] += data->efc_J[adr + k] * f;
      }
    } else {
      for (int j = 0; j < 6; ++j) q[j] += data->efc_J[row * m->nv + o.dof_adr + j] * f;
    }
  }
  const Eigen::Isometry3d X_WO = mj::pose(data->xpos + 3 * o.body, data->xmat + 9 * o.body);
  const Eigen::Vector3d F = mj::toVec(q);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double N = 0;
  for (const auto& p : pc.points) c += p.normal_N * p.p_W, N += p.normal_N;
  c /= N;
  const Eigen::Vector3d tau = X_WO.linear() * mj::toVec(q + 3) + (X_WO.translation() - c).cross(F);
  // The hand's axes: y closing, z approach, x across the pads.
  const Eigen::Matrix3d R_WH = mj::toMat(data->site_xmat + 9 * world_.scene().robot().tcp_site);
  const Eigen::Vector3d x = R_WH.col(0), y = R_WH.col(1), z = R_WH.col(2);
  // What friction at the contacts can carry along each of the grasp's axes: a force across the
  // pads (mu N), a twist about the closing axis (each contact's friction at its distance from
  // it, and its torsional friction), a tilt about an axis in the pads' plane (the couple of
  // opposite friction forces on the two pads, at their distance along the closing axis, and the
  // normal forces' shift across the pads). A load that needs several shares them: an ellipsoid
  // limit surface (Howe and Cutkosky 1996), sum (load / capacity)^2 <= 1.
  double f_max = 0, twist_max = 0, couple_max = 0;
  double x_lo = 0, x_hi = 0, z_lo = 0, z_hi = 0;
  for (const auto& p : pc.points) {
    const Eigen::Vector3d d = p.p_W - c;
    f_max += p.mu * p.normal_N;
    twist_max += p.normal_N * (p.mu * (d - d.dot(y) * y).norm() + p.mu_torsion_m);
    couple_max += p.mu * p.normal_N * std::abs(d.dot(y));
    x_lo = std::min(x_lo, d.dot(x)), x_hi = std::max(x_hi, d.dot(x));
    z_lo = std::min(z_lo, d.dot(z)), z_hi = std::max(z_hi, d.dot(z));
  }
  const double tilt_x_max = couple_max + 0.5 * N * (z_hi - z_lo);
  const double tilt_z_max = couple_max + 0.5 * N * (x_hi - x_lo);
  const auto share = [](double load, double capacity) {
    return std::pow(load / std::max(capacity, 1e-12), 2);
  };
  return share((F - F.dot(y) * y).norm(), f_max) + share(tau.dot(y), twist_max) +
             share(tau.dot(x), tilt_x_max) + share(tau.dot(z), tilt_z_max) <=
         1;
}

void Grip::update(GripperDriver::State gripper, const std::vector<char>& asleep) {
  if (!static_friction_ || !fixed_to_hand_.empty()) return;  // off, or the oracle holds it
  const bool squeezing = gripper == GripperDriver::State::kHolding;
  if (stuck_ >= 0) {
    const PadContacts pc = padContacts(stuck_);
    if (!squeezing || !pc.left || !pc.right) {
      unstick();
    } else if (!frictionHolds(stuck_, pc)) {
      ++grip_slips_;
      unstick();
    }
    return;
  }
  const mjData* d = world_.data();
  const int hand = world_.scene().robot().gripper_body;  // the welds' body1
  const Eigen::Isometry3d X_WH = mj::pose(d->xpos + 3 * hand, d->xmat + 9 * hand);
  // The object the pads of both fingers touch, and how it moved in the hand since the last step.
  int touched = -1;
  bool sliding = false;
  if (squeezing) {
    for (std::size_t i = 0; i < weld_of_object_.size() && touched < 0; ++i) {
      if (weld_of_object_[i] < 0 || asleep[i]) continue;
      const PadContacts pc = padContacts(static_cast<int>(i));
      if (!pc.left || !pc.right) continue;
      touched = static_cast<int>(i);
      for (const auto& p : pc.points) sliding = sliding || p.cone_used >= kSliding;
    }
  }
  if (touched < 0) {
    grip_candidate_ = -1;
    return;
  }
  const SceneObject& o = world_.scene().objects()[touched];
  const Eigen::Isometry3d X_HO =
      X_WH.inverse() * mj::pose(d->xpos + 3 * o.body, d->xmat + 9 * o.body);
  const double dt = edits_.model()->opt.timestep;
  const bool still =
      grip_candidate_ == touched && !sliding &&
      (X_HO.translation() - X_HO_last_.translation()).norm() < kStickSpeed_mps * dt &&
      Eigen::AngleAxisd(X_HO_last_.linear().transpose() * X_HO.linear()).angle() <
          kStickRate_radps * dt;
  grip_candidate_ = touched;
  X_HO_last_ = X_HO;
  if (!still) return;
  activateHandWeld(weld_of_object_[touched]);  // stick where it is
  setPadFriction(false);
  stuck_ = touched;
}

}  // namespace scooter::twin
