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
#include <utility>
#include <vector>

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
  double near_target_m = 0.05;          // the other points this close to the target's box: an
                                        //   octree at target_voxel_m too (a neighbour where the
                                        //   fingers come in: 13 mm of pre-grasp margin and the
                                        //   URDF's 32 mm of pad and knuckle beyond the pad's face)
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

/// What a collision world is built from: the cloud the sensors fused with the arm at q_seen, and
/// what the stack made of it (the target's box, the surfaces the segmenter saw as planes).
struct CollisionScene {
  CollisionScene() = default;
  CollisionScene(const perception::PointCloud* seen, const wire::ArmVector& q,
                 std::optional<OrientedBox> object = std::nullopt)
      : cloud(seen), q_seen(q), target(std::move(object)) {}

  const perception::PointCloud* cloud = nullptr;     // none: the robot, the scooter and the floor
  wire::ArmVector q_seen = wire::ArmVector::Zero();  // the arm as the cloud was seen (self filter)
  /// The object to grasp: the hand may touch it. Its points (those within target_padding_m of
  /// the box) go to a finer octree of their own, an obstacle to every link except where they lie
  /// between the fingers (the pads may close on them), while it stands (Hand::Target).
  std::optional<OrientedBox> target;
  /// The target is in the hand already (a place): its points are no surface of a support plane
  /// (carried at a board's height they would make a support box inside it). Standing on its
  /// surface (a pick) the surface's points around and under it are the support's, as everywhere.
  bool target_held = false;
  /// The surfaces the segmenter saw as planes: each one's surface points (within its surface_m)
  /// leave the octree and the plane stands in for them exactly, as thin boxes (their top face on
  /// the plane, 2 cm deep) over the 5 cm cells of the vehicle's x-y that hold its points, ending
  /// where the points end (a board's edge inside a cell). A hand the detector kept above the
  /// surface is not turned down for the octree's 1 cm cubes of it. Planes below min_height_m are
  /// left to the floor.
  std::vector<perception::Plane> supports;
};

/// The hand in a collision query: each finger's opening and where the target is. Standing: where
/// it was seen, its points an obstacle but between the fingers. Held: its box rides with the tcp
/// (CollisionWorld::holding) and collides with everything but the gripper; its points where it
/// stood are gone. Gone: let go elsewhere, its points where it stood no obstacle.
struct Hand {
  enum class Target { kStanding, kHeld, kGone };
  double opening_m = 0;  // each finger, 0 .. Kinematics::maxFingerOpening_m
  Target target = Target::kStanding;
  Eigen::Isometry3d X_TcpB = Eigen::Isometry3d::Identity();  // held: the held box in tcp
  /// Held upright (for a drive and a place): a configuration that tilts the box's z axis (the
  /// object's vertical) more than held_max_tilt_deg is invalid ("target / tilted").
  bool upright = false;
  bool holds() const { return target == Target::kHeld; }
  /// The hand after it let the target go (open this wide).
  Hand released(double opening) const { return {opening, Target::kGone}; }
};

/// The robot's collision world (built once from what was seen, never changed after): queries
/// take the hand as it is.
class CollisionWorld {
 public:
  /// The environment from `scene`: cloud points on the arm (at q_seen), the scooter or its user
  /// (self filter) are dropped, the target's near ones go to its own octree, the support planes'
  /// surface points to their boxes, the rest becomes an occupancy octree.
  explicit CollisionWorld(const Kinematics& kinematics, const CollisionScene& scene = {},
                          CollisionWorldParams params = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Whether a point lies on the robot (within padding_m of the arm at q, its open hand, the
  /// scooter or its user): the self filter's test.
  bool onRobot(const Eigen::Vector3d& p_V, const wire::ArmVector& q, double padding_m) const;
  /// The same test for many points with the arm fixed at q: the link poses are computed once.
  /// The returned function refers to this world, which must outlive it.
  std::function<bool(const Eigen::Vector3d& p_V, double padding_m)> onRobotAt(
      const wire::ArmVector& q) const;
  /// The self filter over a cloud, the arm at q: which points lie on the robot (within
  /// self_filter_padding_m), decided a voxel (voxel_m) at a time as the world's making does. What
  /// the segmenter is to ignore (perception::Segmenter::compute).
  std::vector<bool> robotPoints(const perception::PointCloud& cloud,
                                const wire::ArmVector& q) const;
  /// The support boxes the world was built with (their pose in V and half extents), for tests
  /// and pictures.
  std::vector<OrientedBox> supportBoxes() const;

  /// The hand fully open (Kinematics::maxFingerOpening_m), the target standing.
  Hand openHand() const;
  /// The hand holding the target as it is at q (fingers closed on it, open `opening_m` each):
  /// the target's box grown by held_padding_m at its sides and top (the sensors saw its front
  /// only, and the arm tracks its path only so well), not at its bottom, which stands on its
  /// surface as the lift starts. Throws std::logic_error without a target.
  Hand holding(const wire::ArmVector& q, double opening_m, bool upright = false) const;

  /// The first collision of the robot at q with `hand`, or nothing: environment, scooter body,
  /// self-collision pairs, held object.
  std::optional<CollisionPair> collision(const wire::ArmVector& q, const Hand& hand) const;
  /// The fingers open by `finger_opening_m` each (0 .. 0.0425), the target standing.
  std::optional<CollisionPair> collision(const wire::ArmVector& q, double finger_opening_m) const {
    return collision(q, Hand{finger_opening_m});
  }
  /// The same with the fingers fully open.
  std::optional<CollisionPair> collision(const wire::ArmVector& q) const {
    return collision(q, openHand());
  }
  bool collides(const wire::ArmVector& q) const { return collision(q).has_value(); }
  bool collides(const wire::ArmVector& q, const Hand& hand) const {
    return collision(q, hand).has_value();
  }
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
