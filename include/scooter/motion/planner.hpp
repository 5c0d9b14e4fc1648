#pragma once
// Arm motion for a task (DESIGN §3 "Motion planning"): joint-space lines first, OMPL's
// RRTConnect in joint space when a line collides, Cartesian straight lines for the approach and
// the lift, a deterministic shortcut, and rest-to-rest trapezoidal timing within the joint
// speed and acceleration limits. Planning stops on a budget of collision checks, never on the
// clock, and every random draw comes from the seed: the same seed gives the same path on a
// loaded machine. OMPL stays inside the .cpp.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scooter/motion/collision_world.hpp"
#include "scooter/motion/grasp_selection.hpp"
#include "scooter/motion/ur5_ik.hpp"
#include "scooter/wire/types.hpp"

namespace scooter::motion {

struct PlannerParams {
  double max_velocity_radps = 1.0;       // per joint (the UR5 allows pi rad/s)
  double max_acceleration_radps2 = 2.0;  // per joint
  double sample_period_s = 0.05;         // trajectory points this far apart in time
  double check_displacement_m = 0.01;    // no robot point moves farther between two collision
                                         //   checks: every link and finger is thicker, so none
                                         //   steps through a 1 cm obstacle (the cloud's voxel)
  double cartesian_step_m = 0.005;       // Cartesian lines: an IK solution every step ...
  double max_joint_step_rad = 0.2;       // ... and no joint jumping more between steps
  int check_budget = 50000;              // collision checks one OMPL query may spend
  double range_rad = 0.6;                // RRTConnect's step
  // Known free configurations a joint move may pass through when its line collides, before
  // sampling: "ready", the hand raised over the table's right side, reached from home in a line.
  std::vector<wire::ArmVector> via = {
      (wire::ArmVector() << -1.16, -1.75, 1.31, -1.13, -1.5708, -1.16).finished()};
  int max_grasps = 10;             // the ranked grasps tried, at most, before giving up
  double lift_m = 0.20;            // straight up after closing, as far as the space
  double min_lift_m = 0.04;        //   above allows (a shelf's board), halved down to this
  double retreat_m = 0.10;         // straight back along the approach after opening
  double place_approach_m = 0.10;  // placing: lowered onto the spot from this high
  Eigen::Vector3d basket_rim_V{0, 0.52, 0.88};      // the handlebar basket's opening, centre
  double drop_clearance_m = 0.06;                   // the held object's lowest point above the rim
  double release_width_m = wire::kGripperStroke_m;  // open this wide to drop or place
  // Still after the release before the arm moves: what the hand let go falls clear of the pads
  // (5 cm of finger in 0.1 s of free fall) or settles where it was placed.
  double release_dwell_s = 0.5;
  double grasp_force_n = 100;  // the 2F-85's closing force limit
  std::uint64_t seed = 0;      // the run's seed (OMPL draws from it)
};

/// A joint path (waypoints; collision-free between them at the check resolution).
using JointPath = std::vector<wire::ArmVector>;

enum class PlanFailure { kNone, kNoIk, kCollision, kBudget };
const char* toString(PlanFailure f);

struct PathResult {
  PlanFailure failure = PlanFailure::kNone;
  std::string detail;
  JointPath path;
  bool used_sampling = false;  // the line collided; OMPL found it
  bool ok() const { return failure == PlanFailure::kNone; }
};

/// One step of a task: an arm trajectory or a gripper command.
struct TaskStep {
  /// What the step does in the task. The approach and the lowering end in contact by design.
  enum class Step {
    kOpen,
    kReach,
    kApproach,
    kClose,
    kLift,
    kStow,
    kCarry,
    kLower,
    kRelease,
    kWait,
    kRetreat,
    kHome
  };
  Step step = Step::kReach;
  enum class Kind { kArm, kGripper } kind = Kind::kArm;
  wire::JointTrajectory trajectory;
  wire::GripperCommand gripper;
  bool sampled = false;    // the joint line collided: the path came from OMPL
  std::size_t checks = 0;  // collision checks its planning spent
  std::string detail;      // when sampled: what the line met
};

/// "open", "reach", "approach", "close", "lift", "stow", "carry", "lower", "release", "wait",
/// "retreat", "home".
const char* name(TaskStep::Step step);
/// The steps that end in contact by design (the approach, the lowering, and the wait that holds
/// the lowering's end): stopping short is their normal end, not a failure.
bool endsInContact(TaskStep::Step step);

struct TaskPlan {
  PlanFailure failure = PlanFailure::kNone;
  std::string detail;     // for the grasp that was chosen, or the last rejected
  std::size_t grasp = 0;  // index into the ranked list that was feasible (a place: the pose's)
  std::vector<TaskStep> steps;
  std::vector<RejectedGrasp> rejected;  // the grasps tried before, with the reason each failed
  std::size_t collision_checks = 0;
  double wall_s = 0;  // compute time (reported apart, never a stop rule)
  bool ok() const { return failure == PlanFailure::kNone; }
};

class MotionPlanner {
 public:
  /// Plans against `world` as it was built (it must outlive the planner); each query says the
  /// hand it moves (its opening, and the target standing, held or let go).
  MotionPlanner(const Ur5Ik& ik, const CollisionWorld& world, PlannerParams params = {});

  /// What the straight joint-space segment a -> b meets first at the check resolution ("<link> /
  /// <what> at N%"), or nothing if it is free.
  std::optional<std::string> firstCollision(const wire::ArmVector& a, const wire::ArmVector& b,
                                            const Hand& hand) const;
  bool segmentFree(const wire::ArmVector& a, const wire::ArmVector& b, const Hand& hand) const {
    return !firstCollision(a, b, hand);
  }
  /// a -> b: the line if free, else two lines through a `via` configuration, else RRTConnect
  /// seeded from `seed_salt` and the run's seed, shortcut.
  PathResult planJoint(const wire::ArmVector& a, const wire::ArmVector& b, const Hand& hand,
                       std::uint64_t seed_salt) const;
  /// a -> any of `goals` (collision-free ones; in order of preference): each goal's line, then its
  /// `via`s, as planJoint; if none is free, one RRTConnect query toward all of them at once (its
  /// goal tree rooted at each), within the one check budget. The path ends at the goal it reached.
  /// What a hand pose with several IK solutions, or several hand poses, is planned with: one
  /// query, not one failed query per unreachable solution.
  PathResult planJointToAny(const wire::ArmVector& a, const std::vector<wire::ArmVector>& goals,
                            const Hand& hand, std::uint64_t seed_salt) const;
  /// A straight tcp line from the tcp at q_from to X_to, orientation slerped, IK continuous.
  PathResult planCartesian(const wire::ArmVector& q_from, const Eigen::Isometry3d& X_to,
                           const Hand& hand) const;
  /// Rest-to-rest trapezoidal timing of a path within the joint limits (synchronised joints).
  wire::JointTrajectory timeParameterise(const JointPath& path) const;

  /// The pick-and-drop task for the first grasp (in ranked order) whose whole plan works: open
  /// the fingers to the grasp's pre-grasp opening (ReachableGrasp::opening_m), reach the
  /// pre-grasp and approach with them so, close, lift, carry above the basket with the object
  /// attached, release, return to q_now ("home"). The world must have been built with `target`.
  TaskPlan planPickAndDrop(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                           const OrientedBox& target) const;
  /// Pick-and-place's first half: reach, approach, close, lift, and over the basket ("stow": as
  /// the drop's carry, inside the scooter's footprint for the drive) with the object in the
  /// hand.
  TaskPlan planPickAndHold(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                           const OrientedBox& target) const;

  /// The placing task, the object held by `held` (CollisionWorld::holding): carry to
  /// `place_approach_m` above the place pose, lower along a straight line, open, retreat
  /// straight back along the approach, return to q_home. A hand more than 22.5° from top-down
  /// that cannot come from above comes from the front: that far back along its approach, then
  /// straight in (as a thing is slid onto a shelf under the next board).
  TaskPlan planPlace(const wire::ArmVector& q_now, const Eigen::Isometry3d& X_VTcp_place,
                     const Hand& held, const wire::ArmVector& q_home) const {
    return planPlace(q_now, std::vector<Eigen::Isometry3d>{X_VTcp_place}, held, q_home);
  }
  /// The same toward any of several place poses (placePoses, in order of preference): each way
  /// (from above, then from the front for the hands that are not top-down) one query toward the
  /// free IK solutions of every pose's start, then the line down to the pose it reached (another
  /// pose's if that line fails).
  TaskPlan planPlace(const wire::ArmVector& q_now, const std::vector<Eigen::Isometry3d>& X_places,
                     const Hand& held, const wire::ArmVector& q_home) const;

  const PlannerParams& params() const { return params_; }

 private:
  TaskPlan planPick(const std::vector<ReachableGrasp>& ranked, const wire::ArmVector& q_now,
                    const OrientedBox& target, bool hold) const;
  /// A task step from a planned path (timed), charged the checks spent since *since.
  TaskStep armStep(TaskStep::Step step, const PathResult& r, std::size_t* since) const;
  TaskStep gripperStep(TaskStep::Step step, double width_m) const;
  /// Straight up from the grasp X_grasp by lift_m, or as far as the space above allows (halving,
  /// down to min_lift_m): under a shelf's board the object comes up a little and the carry takes
  /// it out. If every height fails, the full lift's reason.
  PathResult planLift(const wire::ArmVector& q_grasp, const Eigen::Isometry3d& X_grasp,
                      const Hand& held) const;
  /// From q_lift to above the basket: the held object's box (X_TcpO, half_extents) centred over
  /// the rim, its lowest corner drop_clearance_m clear of it, the hand turned about the vertical
  /// as needed, and if that does not fit, tilted about the closing axis too (a hand that took the
  /// object from the front cannot point forward or sideways over the basket, behind the arm,
  /// between the posts: it points down into it). One query toward every free IK solution.
  PathResult planOverBasket(const wire::ArmVector& q_lift, const Eigen::Isometry3d& X_TcpO,
                            const Eigen::Vector3d& half_extents, const Hand& held,
                            std::uint64_t seed_salt) const;
  /// From q_now to any free IK solution of any of X_tos (`where` names them in the failure: "no
  /// IK <where>", "<where> in collision: <pair>" of the first pose's nearest branch), one query
  /// toward all of them; `reached`: the index of the pose the path ends at.
  PathResult planCarryTo(const wire::ArmVector& q_now, const std::vector<Eigen::Isometry3d>& X_tos,
                         const std::string& where, const Hand& held, std::uint64_t seed_salt,
                         std::size_t* reached = nullptr) const;
  /// The arm held still at q for release_dwell_s.
  TaskStep waitStep(const wire::ArmVector& q) const;

  const Ur5Ik& ik_;
  const CollisionWorld& world_;
  PlannerParams params_;
};

}  // namespace scooter::motion
