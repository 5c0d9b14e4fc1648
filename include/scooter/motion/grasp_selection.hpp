#pragma once
// From detected grasps to the one the robot tries (paper §6.3, DESIGN §3): the grasp filter
// (a collision-free IK solution for the grasp and its pre-grasp), the automatic ranking
// C = Cw Cj Ca Cs Cp, the manual selection's clusters and toggle cursor, and the place pose.

#include <Eigen/Geometry>
#include <cstddef>
#include <string>
#include <vector>

#include "scooter/grasping/grasp.hpp"
#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/ur5_ik.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::motion {

struct SelectionParams {
  double width_window_m = 0.015;                // Wd: widths this close to a limit are penalised
  double min_width_m = 0.0;                     // Wmin: the 2F-85 closed
  double max_width_m = wire::kGripperStroke_m;  // Wmax: the 2F-85 open
  double joint_range_rad = 2 * M_PI;            // Jm: a grasp this far (joint-space norm) from the
                                                //   current configuration gets Cj = 0
  double side_axis_z = 0.8;           // |Gx[2]| above this: a side grasp (hand axis vertical)
  double gripper_length_m = 0.1425;   // l: the 2F-85 from flange to pad centre
  double laser_threshold_m = 0.05;    // th
  double laser_gain = 10;             // Cp = exp(-gain max(0, |p - Gb| - th))
  double pregrasp_distance_m = 0.10;  // the pre-grasp stands this far back along the approach
  // The fingers come in open to the grasp's width plus this on each side (then close): where the
  // arm's hand ends relative to the object along the closing direction, off the plan by up to
  // 13 mm in three of four approaches (results/pnp/README.md, "Fingers where they will be").
  double pregrasp_margin_m = 0.013;
  double max_branch_jump_rad = 1.0;  // pre-grasp and grasp on one IK branch: no joint moves more
  double cluster_distance_m = 0.02;  // manual selection: complete linkage, at most this inside
};

/// The tcp pose of a grasp (URDF tcp: z approach, y closing, x = -hand axis).
Eigen::Isometry3d tcpPose(const grasping::Grasp& grasp);
/// The pre-grasp: `distance` back along the approach.
Eigen::Isometry3d preGraspPose(const grasping::Grasp& grasp, double distance_m);

// The five factors, each in [0, 1] (DESIGN §3).
double widthFactor(double width_m, const SelectionParams& p);  // Cw
double jointFactor(const wire::ArmVector& q_now, const wire::ArmVector& q_grasp,
                   const SelectionParams& p);  // Cj
double approachFactor(const Eigen::Vector3d& approach_V, const Eigen::Vector3d& axis_V,
                      const SelectionParams& p);  // Ca
double surfaceFactor(const Eigen::Vector3d& bottom_V, const perception::PointCloud& sample,
                     const SelectionParams& p);  // Cs
double laserFactor(const Eigen::Vector3d& bottom_V, const Eigen::Vector3d& laser_V,
                   const SelectionParams& p);  // Cp

/// C's five factors, and ours beyond the paper's: Cg, the grasp's calibrated chance of holding
/// (grasping::Grasp::success; 1 without a calibration, the paper's C).
struct SelectionFactors {
  double width = 1, joint = 1, approach = 1, surface = 1, laser = 1, grasp = 1;
  double total() const { return width * joint * approach * surface * laser * grasp; }
};

/// A grasp the arm can take: its IK solutions (grasp and pre-grasp, on one branch, collision-free
/// with the fingers at the pre-grasp opening) and, once ranked, its factors.
struct ReachableGrasp {
  std::size_t index = 0;  // in the detector's list
  grasping::Grasp grasp;
  wire::ArmVector q_pre = wire::ArmVector::Zero();
  wire::ArmVector q_grasp = wire::ArmVector::Zero();
  // Each finger's opening on the reach and the approach (pregraspOpening); fully open until the
  // filter sets it.
  double opening_m = wire::kGripperStroke_m / 2;
  SelectionFactors factors;
};

struct RejectedGrasp {
  std::size_t index = 0;
  std::string reason;  // its nearest IK branch's: "no IK", "collision at the grasp: <link> /
                       //   <what>", ...
};

/// Each finger's opening as the hand comes in for a grasp: half its width plus the pre-grasp
/// margin, at most `max_finger_opening_m` (Kinematics::maxFingerOpening_m).
double pregraspOpening(const grasping::Grasp& grasp, const SelectionParams& p,
                       double max_finger_opening_m);

/// The grasp filter, the fingers at each grasp's pre-grasp opening (the target's own points
/// between them). The hand is symmetric about its approach, so both hand flips are tried;
/// each grasp keeps the collision-free solution pair nearest q_now. A rejected grasp's reason is
/// its nearest IK branch's (of both flips, the grasp solution nearest q_now): why the arm could
/// not take the branch it would have taken.
std::vector<ReachableGrasp> filterGrasps(const std::vector<grasping::Grasp>& grasps,
                                         const Ur5Ik& ik, const CollisionWorld& world,
                                         const wire::ArmVector& q_now, const SelectionParams& p,
                                         std::vector<RejectedGrasp>* rejected = nullptr);

/// Automatic selection: computes the factors and sorts by C, best first (stable).
void rankGrasps(std::vector<ReachableGrasp>* grasps, const wire::ArmVector& q_now,
                const perception::PointCloud& segment, const Eigen::Vector3d& laser_V,
                const SelectionParams& p);

/// Complete-linkage agglomerative clustering of positions: no two members of a cluster farther
/// apart than max_distance_m; every position in exactly one cluster. Clusters are ordered by
/// their first member's index, members ascending.
std::vector<std::vector<std::size_t>> clusterCompleteLinkage(
    const std::vector<Eigen::Vector3d>& positions, double max_distance_m);

/// The manual selection's toggle over clusters (the key stick: next, previous, confirm).
class ClusterCursor {
 public:
  explicit ClusterCursor(std::size_t clusters) : count_(clusters) {}
  std::size_t current() const { return index_; }
  std::size_t size() const { return count_; }
  void next() {
    if (count_) index_ = (index_ + 1) % count_;
  }
  void previous() {
    if (count_) index_ = (index_ + count_ - 1) % count_;
  }
  void confirm() { confirmed_ = count_ > 0; }
  bool confirmed() const { return confirmed_; }

 private:
  std::size_t count_ = 0, index_ = 0;
  bool confirmed_ = false;
};

/// Place selection: the grasp's height above the surface the object stood on, carried to the
/// place spot the laser marks; the grasp's orientation kept.
Eigen::Isometry3d placePose(const Eigen::Isometry3d& X_VTcp_grasp, double surface_height_m,
                            const Eigen::Vector3d& place_laser_V);
/// Place selection as a person places: the hand at placePose's height, turned about the vertical
/// by each of `yaws` evenly spaced angles (the grasp's own orientation first, then the nearest
/// turns; the object stays upright), and moved so that the held object's box (X_TcpB: its pose
/// in the hand, from the pick's segment) is centred over the spot: a side grasp holds the object
/// off the tcp, and its centre, not the tcp, goes to the spot.
std::vector<Eigen::Isometry3d> placePoses(const Eigen::Isometry3d& X_VTcp_grasp,
                                          double surface_height_m,
                                          const Eigen::Vector3d& place_laser_V,
                                          const Eigen::Isometry3d& X_TcpB, int yaws = 8);

}  // namespace scooter::motion
