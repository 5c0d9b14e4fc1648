#include "scripted_robot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scooter::workflow::testing {
namespace {

// The Structure sensor's depth/IR camera at 640 x 480 (focal length as the twin's and the
// paper's sensors).
constexpr int kWidth_px = 640, kHeight_px = 480;
constexpr double kFocal_px = 580.0;
constexpr std::uint8_t kIrBackground = 40;  // the night's IR level with the dot pattern averaged
constexpr double kSpotSigma_px = 1.8;       // a 5 mW spot at about a metre
constexpr double kBeamSpacing_m = 0.03;     // the dual pointer's two beams on a facing surface
constexpr double kSensorSwitch_s = 0.3;     // one sensor at a time (IR interference)

/// A camera at `origin` looking at `target`, optical frame x right, y down, z forward.
wire::CameraModel lookAt(const Eigen::Vector3d& origin, const Eigen::Vector3d& target) {
  wire::CameraModel camera;
  camera.intrinsics = {kWidth_px, kHeight_px,      kFocal_px,
                       kFocal_px, kWidth_px / 2.0, kHeight_px / 2.0};
  const Eigen::Vector3d z = (target - origin).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  camera.X_VS.linear().col(0) = x;
  camera.X_VS.linear().col(1) = y;
  camera.X_VS.linear().col(2) = z;
  camera.X_VS.translation() = origin;
  return camera;
}

}  // namespace

std::optional<double> Box::hit(const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction) const {
  double t_in = 0, t_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(direction[a]) < 1e-12) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return std::nullopt;
      continue;
    }
    double t0 = (lo[a] - origin[a]) / direction[a], t1 = (hi[a] - origin[a]) / direction[a];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
    if (t_in > t_out) return std::nullopt;
  }
  return t_in > 0 ? std::optional<double>(t_in) : std::nullopt;
}

ScriptedRobot::ScriptedRobot(std::vector<Box> scene, Eigen::Vector3d aim_V,
                             const wire::ArmVector& home, const Eigen::Vector3d& look_at_V)
    : scene_(std::move(scene)),
      // Two sensors high on the scooter's front, left and right, looking down at the table ahead.
      cameras_{lookAt({-0.45, 0.75, 1.25}, look_at_V), lookAt({0.45, 0.75, 1.25}, look_at_V)},
      aim_V_(std::move(aim_V)),
      q_(home) {}

wire::SensorFrame ScriptedRobot::render(const wire::CameraModel& camera,
                                        const std::string& name) const {
  wire::SensorFrame frame;
  frame.sensor_name = name;
  frame.camera = camera;
  frame.stamp_s = clock_s_;
  frame.depth = wire::DepthImage(kWidth_px, kHeight_px, 0.0f);
  frame.ir = wire::IrImage(kWidth_px, kHeight_px, kIrBackground);
  const Eigen::Matrix3d& R_VS = camera.X_VS.linear();
  const Eigen::Vector3d origin = camera.X_VS.translation();
  for (int v = 0; v < kHeight_px; ++v)
    for (int u = 0; u < kWidth_px; ++u) {
      const Eigen::Vector3d ray_S = camera.backProject(u + 0.5, v + 0.5, 1.0);  // z = 1
      const Eigen::Vector3d direction = R_VS * ray_S;
      double nearest = std::numeric_limits<double>::infinity();
      for (const Box& box : scene_)
        if (const auto t = box.hit(origin, direction)) nearest = std::min(nearest, *t);
      // t along a ray with z_S = 1 is the depth along the optical axis.
      if (std::isfinite(nearest) && nearest < 6.0)
        frame.depth.at(u, v) = static_cast<float>(nearest);
    }
  // The lit beams' spots, where this sensor sees them (not behind something nearer).
  std::vector<Eigen::Vector3d> spots;
  if (beams_ >= 1) spots.push_back(aim_V_);
  if (beams_ >= 2) spots.push_back(aim_V_ + Eigen::Vector3d(kBeamSpacing_m, 0, 0));
  for (const Eigen::Vector3d& p_V : spots) {
    const auto px = camera.projectFromVehicle(p_V);
    if (!px) continue;
    const int u0 = static_cast<int>(px->x()), v0 = static_cast<int>(px->y());
    if (u0 < 0 || v0 < 0 || u0 >= kWidth_px || v0 >= kHeight_px) continue;
    const double z = (camera.X_VS.inverse() * p_V).z();
    if (std::abs(frame.depth.at(u0, v0) - z) > 0.005) continue;  // hidden from this sensor
    for (int v = std::max(0, v0 - 8); v < std::min(kHeight_px, v0 + 9); ++v)
      for (int u = std::max(0, u0 - 8); u < std::min(kWidth_px, u0 + 9); ++u) {
        const double d2 = std::pow(u + 0.5 - px->x(), 2) + std::pow(v + 0.5 - px->y(), 2);
        const double value =
            kIrBackground + 255 * std::exp(-d2 / (2 * kSpotSigma_px * kSpotSigma_px));
        frame.ir.at(u, v) =
            std::max(frame.ir.at(u, v), static_cast<std::uint8_t>(std::min(255.0, value)));
      }
  }
  return frame;
}

std::vector<wire::SensorFrame> ScriptedRobot::captureSensors() {
  ++captures;
  std::vector<wire::SensorFrame> frames;
  int k = 0;
  for (const auto& camera : cameras_) {
    clock_s_ += kSensorSwitch_s;
    frames.push_back(render(camera, "sensor_" + std::to_string(k++)));
  }
  return frames;
}

wire::JointState ScriptedRobot::jointState() {
  wire::JointState state;
  state.q_rad = q_;
  state.gripper_width_m = width_m_;
  state.stamp_s = clock_s_;
  return state;
}

wire::MotionResult ScriptedRobot::execute(const wire::JointTrajectory& trajectory) {
  trajectory_starts.push_back(q_);
  trajectories.push_back(trajectory);
  wire::MotionResult result;
  const int step = static_cast<int>(trajectories.size()) - 1;
  if (fail_arm_step && *fail_arm_step == step) {
    // Stops half way, as an arm that met something does.
    const auto& points = trajectory.points;
    if (!points.empty()) q_ = points[points.size() / 2].q_rad;
    result.status = fail_status;
    result.reason = fail_status == wire::MotionStatus::kDiverged ? "the driver lost the arm"
                                                                 : "protective stop";
    result.duration_s = 0.5 * trajectory.duration_s();
  } else {
    if (!trajectory.points.empty()) q_ = trajectory.points.back().q_rad;
    result.duration_s = trajectory.duration_s();
  }
  clock_s_ += result.duration_s;
  return result;
}

wire::MotionResult ScriptedRobot::commandGripper(const wire::GripperCommand& command) {
  gripper_commands.push_back(command);
  const bool closing = command.width_m < width_m_;
  width_m_ = closing ? std::max(command.width_m, closed_width_m) : command.width_m;
  wire::MotionResult result;
  result.duration_s = 0.8;
  clock_s_ += result.duration_s;
  return result;
}

std::optional<wire::KeyEvent> ScriptedRobot::waitForKey() {
  if (presses.empty()) return std::nullopt;
  const Press press = presses.front();
  presses.pop_front();
  beams_ = press.beams_after;
  return wire::KeyEvent{press.key, clock_s_};
}

}  // namespace scooter::workflow::testing
