// twin::World: the arm and gripper (their drivers, the hand's encoders, the basket).
#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "mj_convert.hpp"
#include "model_edits.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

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
  grip_.unstick();  // a teleport of the hand takes nothing with it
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
  grip_.unstick();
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
  // Holding: done once the fingers have stayed within 0.1 mm for 0.2 s (the 2F-85 reports an
  // object when its encoder stops; at the pads' stiff contacts the fingers' velocity chatters at
  // a few cm/s while their position holds to 0.1 mm).
  constexpr double kStillTravel_m = 1e-4, kStill_s = 0.2;
  double still_since = -1, still_q = 0;
  while (time_s() - start < timeout_s) {
    if (!step(5)) {
      result.status = wire::MotionStatus::kDiverged;
      result.reason = "physics diverged while the gripper moved";
      return result;
    }
    if (gripper_.state() == GripperDriver::State::kReached) break;
    if (gripper_.state() == GripperDriver::State::kHolding) {
      const double q = data_->qpos[r.finger_qpos[0]];
      if (still_since < 0 || std::abs(q - still_q) > kStillTravel_m)
        still_since = time_s(), still_q = q;
      else if (time_s() - still_since > kStill_s)
        break;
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

// ---- the free hand (SceneOptions::free_hand)
// -----------------------------------------------------

namespace {
/// The tcp site in gripper_base's frame (the model's constant).
Eigen::Isometry3d X_GTcp(const mjModel* m, int tcp_site) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = mj::toQuat(m->site_quat + 4 * tcp_site).toRotationMatrix();
  X.translation() = mj::toVec(m->site_pos + 3 * tcp_site);
  return X;
}
}  // namespace

void World::initFreeHand() {
  const RobotIndex& r = scene_->robot();
  if (!r.freeHand()) return;
  // The drive's weld holds the hand at its target: the weld's anchor at the hand's origin, at
  // the target's origin, in the same orientation.
  edits_->activateWeld(r.free_hand_weld, Eigen::Isometry3d::Identity());
}

void World::requireFreeHand(const char* what) const {
  if (!scene_->robot().freeHand())
    throw std::logic_error(std::string("[twin::World] ") + what +
                           ": the scene was compiled without a free hand (SceneOptions)");
}

void World::driveFreeHand(const Eigen::Isometry3d& X_WTcp) {
  requireFreeHand("driveFreeHand");
  const RobotIndex& r = scene_->robot();
  const Eigen::Isometry3d X_WG = X_WTcp * X_GTcp(model_, r.tcp_site).inverse();
  mj::fromVec(X_WG.translation(), data_->mocap_pos + 3 * r.free_hand_mocap);
  mj::fromQuat(Eigen::Quaterniond(X_WG.linear()).normalized(),
               data_->mocap_quat + 4 * r.free_hand_mocap);
}

void World::placeFreeHand(const Eigen::Isometry3d& X_WTcp) {
  requireFreeHand("placeFreeHand");
  const RobotIndex& r = scene_->robot();
  grip_.unstick();
  driveFreeHand(X_WTcp);
  mju_copy(data_->qpos + r.free_hand_qpos, data_->mocap_pos + 3 * r.free_hand_mocap, 3);
  mju_copy(data_->qpos + r.free_hand_qpos + 3, data_->mocap_quat + 4 * r.free_hand_mocap, 4);
  mju_zero(data_->qvel + r.free_hand_dof, 6);
  forward();
}

double World::tcpToWrist_m() const {
  const int b = mj_name2id(model_, mjOBJ_BODY, "wrist_3_link");
  return (X_WTcp().translation() - mj::toVec(data_->xpos + 3 * b)).norm();
}

Eigen::Vector3d World::armBase_W() const {
  return mj::toVec(data_->xpos + 3 * scene_->robot().arm_base_body);
}

bool World::inBasket(const std::string& object) const {
  const int s = scene_->robot().basket_site;
  const Eigen::Isometry3d X_WB = mj::pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
  const Eigen::Vector3d half = mj::toVec(model()->site_size + 3 * s);
  const Eigen::Vector3d p_B = X_WB.inverse() * objectPose(object).translation();
  if (std::abs(p_B.x()) > half.x() || std::abs(p_B.y()) > half.y()) return false;
  // The rim: the site's top face (the walls' top edge). The basket stays level (the scooter
  // drives on a flat floor), so heights compare in the world.
  const double rim_z = (X_WB * Eigen::Vector3d(0, 0, half.z())).z();
  if (lowestCorner_z(object) > rim_z - 0.01) return false;
  if (!atRest(object)) return false;
  const std::vector<std::string> contacts = objectContacts(object);
  return std::none_of(contacts.begin(), contacts.end(), isHandGeom);
}

bool World::atRest(const std::string& object) const {
  return asleep(object) || objectLinearVelocity(object).norm() <= 0.02;
}

bool isHandGeom(const std::string& geom) {
  for (const char* part : {"pad_", "finger", "gripper"})
    if (geom.find(part) != std::string::npos) return true;
  return false;
}

double World::lowestCorner_z(const std::string& object) const {
  const Eigen::Isometry3d X_WO = objectPose(object);
  const Eigen::Vector3d half = 0.5 * scene_->object(object).spec.size_m;
  double lowest = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c)
    lowest = std::min(
        lowest, (X_WO * Eigen::Vector3d((c & 1 ? 1 : -1) * half.x(), (c & 2 ? 1 : -1) * half.y(),
                                        (c & 4 ? 1 : -1) * half.z()))
                    .z());
  return lowest;
}

wire::JointState World::jointState() const {
  wire::JointState state;
  state.q_rad = armPositions();
  state.qd_radps = armVelocities();
  state.gripper_width_m = gripperWidth();
  state.stamp_s = time_s();
  return state;
}

}  // namespace scooter::twin
