#pragma once
// The UR5's closed-form inverse kinematics (the DH chain's three parallel axes: shoulder lift,
// elbow, wrist 1), in the URDF's frames: targets are poses of the 2F-85's tcp in the vehicle
// frame. The DH lengths and the constant frames between the DH chain and the URDF's base_link,
// tool0 and tcp are measured from the URDF's forward kinematics when the solver is built, and
// checked: a URDF that is not a UR5-type arm is an error, not a wrong answer.

#include <Eigen/Geometry>
#include <vector>

#include "scooter/motion/kinematics.hpp"

namespace scooter::motion {

struct Ur5Dh {
  double d1 = 0, a2 = 0, a3 = 0, d4 = 0, d5 = 0, d6 = 0;
};

class Ur5Ik {
 public:
  /// Throws std::runtime_error if the URDF's arm does not match the UR5's DH structure.
  explicit Ur5Ik(const Kinematics& kinematics);

  /// Every solution (up to 8) placing the tcp at X_VTcp, each joint in (-pi, pi] and inside the
  /// URDF's limits. Near-singular wrists (sin q5 ~ 0) give one q6 (0): any q6 works there.
  std::vector<wire::ArmVector> solve(const Eigen::Isometry3d& X_VTcp) const;
  /// The solutions each moved to the 2 pi-equivalent nearest `reference` (within limits), nearest
  /// first by joint distance.
  std::vector<wire::ArmVector> solveNear(const Eigen::Isometry3d& X_VTcp,
                                         const wire::ArmVector& reference) const;
  /// The tcp pose from the DH chain (the URDF's forward kinematics, faster).
  Eigen::Isometry3d forward(const wire::ArmVector& q) const;

  const Ur5Dh& dh() const { return dh_; }
  bool withinLimits(const wire::ArmVector& q) const;
  /// q with each joint shifted by multiples of 2 pi to lie nearest `reference`, within limits.
  wire::ArmVector nearestEquivalent(const wire::ArmVector& q,
                                    const wire::ArmVector& reference) const;

 private:
  Eigen::Isometry3d dhForward(const wire::ArmVector& theta) const;  // DH base -> DH flange

  Ur5Dh dh_;
  Eigen::Isometry3d X_VB_ = Eigen::Isometry3d::Identity();     // URDF base_link in V
  Eigen::Isometry3d X_BD_ = Eigen::Isometry3d::Identity();     // DH base in base_link
  Eigen::Isometry3d X_F_tcp_ = Eigen::Isometry3d::Identity();  // tcp in the DH flange frame
  wire::ArmVector lower_ = wire::ArmVector::Zero(), upper_ = wire::ArmVector::Zero();
};

}  // namespace scooter::motion
