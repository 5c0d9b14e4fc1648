#pragma once
// The observations and commands that cross the wire between the robot (real or twin) and the
// stack. Plain values: Eigen and std::vector only, no MuJoCo, PCL or OpenCV types.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scooter/wire/camera_model.hpp"
#include "scooter/wire/image.hpp"

namespace scooter::wire {

constexpr int kArmDof = 6;
/// The Robotiq 2F-85's stroke: the pads' distance fully open (datasheet: 85 mm); each finger
/// travels half of it.
constexpr double kGripperStroke_m = 0.085;
using ArmVector = Eigen::Matrix<double, kArmDof, 1>;

/// The arm's home pose (rad) on the derived mount (models/README.md): panned to the right, the
/// upper arm reaching right and back from the shoulder, 17 deg below level (the elbow at (0.36,
/// 0.56, 0.66) m), the forearm down and inward and the gripper pointing down beside the scooter's
/// front right corner, 10 cm above the floor: below the user's forward view, and of the
/// collision-free folds a search tried, one that blocks the fewest lines from the five sensors,
/// the projector and the user's laser hand to the surfaces ahead (the base and shoulder, 0.70-0.85
/// m high, block the most of those in every fold). The robot starts there (the twin's arm), and
/// the stack parks the arm there (workflow::WorkflowParams::home).
inline ArmVector armHome_rad() {
  return (ArmVector() << -2.10, 0.30, 1.80, -3.6708, -1.5708, 0).finished();
}

/// One capture of one depth/IR sensor. Depth and IR share the camera model (registered).
struct SensorFrame {
  std::string sensor_name;
  CameraModel camera;
  DepthImage depth;    // metres along the optical axis, 0 = no data
  IrImage ir;          // IR intensity with the projector's dot pattern and any laser spots
  double stamp_s = 0;  // robot clock at capture
};

/// Arm and gripper state as the robot's encoders report it.
struct JointState {
  ArmVector q_rad = ArmVector::Zero();
  ArmVector qd_radps = ArmVector::Zero();
  double gripper_width_m = 0;  // distance between the finger pads
  double stamp_s = 0;
};

/// A joint-space trajectory: time-stamped waypoints, starting at the current configuration.
struct TrajectoryPoint {
  double t_s = 0;  // from the start of the trajectory
  ArmVector q_rad = ArmVector::Zero();
  ArmVector qd_radps = ArmVector::Zero();
};
struct JointTrajectory {
  std::vector<TrajectoryPoint> points;
  double duration_s() const { return points.empty() ? 0.0 : points.back().t_s; }
};

/// Move the fingers to a pad distance with a speed and a force limit (Robotiq 2F-85 semantics:
/// closing stops where the force limit is reached).
struct GripperCommand {
  double width_m = kGripperStroke_m;  // 0 .. kGripperStroke_m
  double speed_mps = 0.05;            // 0.02 .. 0.15
  double force_N = 100;               // 20 .. 235
};

/// How a motion or gripper command ended.
enum class MotionStatus { kSucceeded, kCollision, kDiverged, kTimeout, kRejected };
struct MotionResult {
  MotionStatus status = MotionStatus::kSucceeded;
  std::string reason;
  double duration_s = 0;  // robot time the motion took
};

/// The image the projector shows (1920 x 1080 grey: 255 lit, 0 dark).
using ProjectorImage = GrayImage;

/// What the stack shows on the handlebar monitor (the paper's RViz screen): the status line, the
/// laser point, and in manual selection the grasp clusters with the toggle's current one. Each
/// cluster is drawn as the gripper outline of its best grasp.
struct MonitorGrasp {
  Eigen::Isometry3d X_VTcp = Eigen::Isometry3d::Identity();  // tcp: z approach, y closing
  double width_m = 0;
  int members = 1;  // grasps in the cluster
};
/// The monitor's status when the aiming look saw no spot: the user may aim again (at another
/// point, from elsewhere) and press, or cancel (workflow::WorkflowParams::aim_looks).
inline constexpr const char* kMonitorAimAgain = "no spot seen: aim again and press, or cancel";

struct MonitorFrame {
  std::string status;
  std::optional<Eigen::Vector3d> laser_V;
  std::vector<MonitorGrasp> clusters;
  int current = -1;  // the toggle's cluster; -1 when none is shown
  RgbImage image;    // the screen as the stack drew it (empty when it does not draw)
};

/// The user's inputs: the key stick and the laser device's buttons.
enum class Key { kNext, kPrevious, kConfirm, kCancel };
struct KeyEvent {
  Key key = Key::kConfirm;
  double stamp_s = 0;
};

}  // namespace scooter::wire
