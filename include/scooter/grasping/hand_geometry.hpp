#pragma once
// The Robotiq 2F-85 as the grasp detector sees it: two fingers and the palm behind them, as boxes
// in the hand frame G of grasp.hpp (x approach, y closing, z hand axis; the tcp between the pads).

#include <Eigen/Geometry>
#include <vector>

#include "scooter/wire/types.hpp"

namespace scooter::grasping {

/// The hand as the detector sees it, in the hand frame G (x approach, y closing, z hand axis).
/// Defaults: Robotiq 2F-85.
struct HandGeometry {
  double max_opening_m = wire::kGripperStroke_m;  // between the pads, fully open
  double finger_width_m = 0.012;                  // finger thickness along the closing direction
  double finger_height_m = 0.022;                 // finger extent along the hand axis
  double hand_depth_m = 0.038;   // finger length along the approach (pad length + tip)
  double palm_depth_m = 0.10;    // gripper body behind the fingers, along the approach
  double palm_width_m = 0.088;   // gripper body along the closing direction
  double palm_height_m = 0.068;  // gripper body along the hand axis
  double pad_center_m = 0.018;   // tcp (pad centre) behind the fingertips, along the approach
};

/// True if any point of `cloud` lies inside the hand (fingers open at `opening_m`, palm) at the
/// tcp pose X_VG: the check every returned grasp passes against the full cloud.
bool handCollides(const HandGeometry& hand, const Eigen::Isometry3d& X_VG, double opening_m,
                  const std::vector<Eigen::Vector3f>& cloud_V, double tolerance_m = 0);

}  // namespace scooter::grasping
