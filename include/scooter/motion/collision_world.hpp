#pragma once
// The robot's collision world (FCL, with the fused cloud as an octomap octree): what the arm and
// gripper may not touch, as the robot knows it — its URDF's collision primitives, the scooter's
// body (the URDF's "vehicle" link) and the cloud its sensors fused. FCL and octomap stay inside
// the .cpp.

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "scooter/motion/kinematics.hpp"
#include "scooter/perception/point_cloud.hpp"
#include "scooter/perception/segmenter.hpp"

namespace scooter::motion {

struct CollisionWorldParams {
  double voxel_m = 0.01;                // octree resolution of the cloud
  double self_filter_padding_m = 0.03;  // cloud points this close to the robot (arm at its joint
                                        //   state, scooter body, user) are the robot, not obstacles
  double target_padding_m = 0.015;      // cloud points this close to the target's box are the
                                        //   target's: obstacles but between the fingers
  double target_voxel_m = 0.003;        // their octree's resolution (the detector's collision
                                        //   voxel: the fingers checked as finely as it did)
  double held_padding_m = 0.0;          // the held object's box grows by this at its sides and top
                                        //   (at most target_padding_m - voxel_m: the cloud kept
                                        //   round it must not touch it as the lift starts)
  double held_max_tilt_deg = 50;  // held upright: its vertical axis stays this close to vertical
  double min_height_m = 0.02;     // cloud points below this (the floor under the scooter's
                                  //   footprint, noise) are ignored
};

/// An oriented box: centre, axes (columns) and half extents, in the vehicle frame.
struct OrientedBox {
  Eigen::Isometry3d X_VB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  /// The upright box around a segment: its yaw from the points' principal horizontal axis.
  static OrientedBox aroundSegment(const perception::PointCloud& segment);
};

/// Where a configuration collides: the two bodies' names ("octree" for the cloud, "target" for
/// the target's points or the held object).
struct CollisionPair {
  std::string a, b;
};

class CollisionWorld {
 public:
  explicit CollisionWorld(const Kinematics& kinematics, CollisionWorldParams params = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// The environment from a fused cloud seen with the arm at q_now: points on the arm, the
  /// scooter or its user (self filter) are dropped, the rest becomes an occupancy octree; those
  /// near the target's box (see setTarget) a finer one of their own, an obstacle to every link
  /// except where they lie between the fingers (the closing region at the fingers' opening: the
  /// pads may close on them), until the hand takes the target (attachTarget).
  void setCloud(const perception::PointCloud& cloud, const wire::ArmVector& q_now);
  /// Whether a point lies on the robot (within padding_m of the arm at q, its open hand, the
  /// scooter or its user): the self filter's test.
  bool onRobot(const Eigen::Vector3d& p_V, const wire::ArmVector& q, double padding_m) const;
  /// The same test for many points with the arm fixed at q: the link poses are computed once.
  /// The returned function refers to this world, which must outlive it.
  std::function<bool(const Eigen::Vector3d& p_V, double padding_m)> onRobotAt(
      const wire::ArmVector& q) const;
  /// The self filter over a cloud, the arm at q: which points lie on the robot (within
  /// self_filter_padding_m), decided a voxel (voxel_m) at a time as setCloud does. What the
  /// segmenter is to ignore (perception::Segmenter::compute).
  std::vector<bool> robotPoints(const perception::PointCloud& cloud,
                                const wire::ArmVector& q) const;
  /// The object to grasp: the hand may touch it; call before setCloud. `held`: it is in the
  /// hand already (a place): its points are no surface of a support plane (carried at a board's
  /// height they would make a support box inside it). Standing on its surface (a pick) the
  /// surface's points around and under it are the support's, as everywhere.
  void setTarget(const OrientedBox& target, bool held = false);
  /// The surfaces the segmenter saw as planes: each one's surface points (within its surface_m)
  /// leave the octree and the plane stands in for them exactly, as thin boxes (their top face on
  /// the plane, 2 cm deep) over the 5 cm cells of the vehicle's x-y that hold its points, ending
  /// where the points end (a board's edge inside a cell). A hand
  /// the detector kept above the surface is not turned down for the octree's 1 cm cubes of it.
  /// Planes below min_height_m are left to the floor. Call before setCloud.
  void setSupports(const std::vector<perception::Plane>& planes);
  /// The support boxes setCloud made (their pose in V and half extents), for tests and pictures.
  std::vector<OrientedBox> supportBoxes() const;
  /// After the grasp: the target's box rides with the tcp as it is at q (fingers closed on it);
  /// it then collides with everything but the gripper, and the points near its box where it
  /// stood (its own, and any within target_padding_m) are gone.
  /// Upright: the held object is to be carried without tipping (holding it for a drive and a
  /// place): a configuration that tilts its vertical axis more than held_max_tilt_deg is invalid
  /// ("target / tilted"), as a collision is. The box's z axis is taken as the object's vertical.
  void attachTarget(const wire::ArmVector& q, bool upright = false);
  void detachTarget();
  /// The target stands where it was seen again, nothing held (each grasp's plan starts so).
  void resetTarget();
  bool holding() const;

  /// The first collision of the robot at q with the fingers open by `finger_opening_m` each
  /// (0 .. 0.0425), or nothing: environment, scooter body, self-collision pairs, held object.
  std::optional<CollisionPair> collision(const wire::ArmVector& q, double finger_opening_m) const;
  /// The same with the fingers fully open (Kinematics::maxFingerOpening_m).
  std::optional<CollisionPair> collision(const wire::ArmVector& q) const {
    return collision(q, kinematics().maxFingerOpening_m());
  }
  bool collides(const wire::ArmVector& q) const { return collision(q).has_value(); }
  bool collides(const wire::ArmVector& q, double finger_opening_m) const {
    return collision(q, finger_opening_m).has_value();
  }

  /// Collision checks made so far (the planners' budget counts these).
  std::size_t checks() const;
  /// Occupied voxels in the octree.
  std::size_t occupiedVoxels() const;
  const Kinematics& kinematics() const;
  const CollisionWorldParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace scooter::motion
