#include "oracles.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace scooter::experiment {
namespace {

/// A joint move from q0 to q1 with a cosine velocity profile, its peak at most speed_radps.
wire::JointTrajectory jointMove(const wire::ArmVector& q0, const wire::ArmVector& q1,
                                double speed_radps) {
  const wire::ArmVector dq = q1 - q0;
  const double T = std::max(0.5, M_PI * dq.cwiseAbs().maxCoeff() / (2 * speed_radps));
  wire::JointTrajectory trajectory;
  const int n = static_cast<int>(std::ceil(T / 0.02));
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n;
    wire::TrajectoryPoint p;
    p.t_s = t;
    p.q_rad = q0 + dq * (1 - std::cos(M_PI * t / T)) / 2;
    p.qd_radps = dq * M_PI / (2 * T) * std::sin(M_PI * t / T);
    trajectory.points.push_back(p);
  }
  return trajectory;
}

}  // namespace

OracleSet OracleSet::parse(const std::string& list) {
  OracleSet set;
  std::stringstream in(list);
  for (std::string word; std::getline(in, word, ',');) {
    if (word == "laser")
      set.laser = true;
    else if (word == "segment")
      set.segment = true;
    else if (word == "grasps")
      set.grasps = true;
    else if (word == "execution")
      set.execution = true;
    else
      throw std::invalid_argument("--oracle: unknown stage '" + word +
                                  "' (a comma list of laser, segment, grasps, execution)");
  }
  return set;
}

std::string OracleSet::str() const {
  std::string out;
  auto add = [&](bool on, const char* word) {
    if (on) out += (out.empty() ? "" : ",") + std::string(word);
  };
  add(laser, "laser");
  add(segment, "segment");
  add(grasps, "grasps");
  add(execution, "execution");
  return out;
}

namespace {

/// Each of the cloud's sensors' object-id image, rendered now.
std::vector<wire::Image<std::int16_t>> objectIdImages(const twin::World& world,
                                                      twin::Renderer& renderer,
                                                      const twin::SensorRig& rig,
                                                      const perception::PointCloud& fused) {
  std::vector<wire::Image<std::int16_t>> ids;
  for (std::size_t s = 0; s < fused.cameras.size(); ++s)
    ids.push_back(rig.objectIds(world, renderer, static_cast<int>(s)));
  return ids;
}

/// The pixel the cloud's point i projects to in the sensor that saw it (rounded), if in front.
std::optional<Eigen::Vector2i> pixelOf(const perception::PointCloud& fused, std::size_t i) {
  const auto uv =
      fused.cameras[fused.sensor[i]].projectFromVehicle(fused.points_V[i].cast<double>());
  if (!uv) return std::nullopt;
  return Eigen::Vector2i(static_cast<int>(std::lround(uv->x())),
                         static_cast<int>(std::lround(uv->y())));
}

/// The image's id at (x, y); -1 outside it.
int idAt(const wire::Image<std::int16_t>& image, int x, int y) {
  if (x < 0 || y < 0 || x >= image.width_px || y >= image.height_px) return -1;
  return image.data[static_cast<std::size_t>(y) * image.width_px + x];
}

}  // namespace

std::vector<int> targetPoints(const twin::World& world, twin::Renderer& renderer,
                              const twin::SensorRig& rig, const perception::PointCloud& fused,
                              const std::string& target) {
  const auto& objects = world.scene().objects();
  const auto it = std::find_if(objects.begin(), objects.end(),
                               [&](const twin::SceneObject& o) { return o.spec.name == target; });
  if (it == objects.end()) return {};
  const int id = static_cast<int>(it - objects.begin());
  if (fused.sensor.size() != fused.size() || fused.cameras.empty())
    throw std::invalid_argument("[experiment::targetPoints] the cloud lacks its sensors");
  const auto ids = objectIdImages(world, renderer, rig, fused);
  // A fused point is a voxel's centroid, not a pixel's point: one on the object's rim projects
  // beside its silhouette as often as into it. So: the target's id within a pixel of where the
  // point projects, and the point within 1 cm of the target's box (its pose and catalogue size):
  // the rim kept, the background seen past the rim left out.
  const Eigen::Isometry3d X_OV = (world.X_WV().inverse() * world.objectPose(target)).inverse();
  const Eigen::Vector3d half = 0.5 * it->spec.size_m;
  std::vector<int> out;
  for (std::size_t i = 0; i < fused.size(); ++i) {
    const Eigen::Vector3d p_V = fused.points_V[i].cast<double>();
    if (((X_OV * p_V).cwiseAbs() - half).cwiseMax(0.0).norm() > 0.01) continue;
    const auto px = pixelOf(fused, i);
    if (!px) continue;
    const auto& image = ids[fused.sensor[i]];
    bool seen = false;
    for (int dv = -1; dv <= 1 && !seen; ++dv)
      for (int du = -1; du <= 1 && !seen; ++du)
        seen = idAt(image, px->x() + du, px->y() + dv) == id;
    if (seen) out.push_back(static_cast<int>(i));
  }
  return out;
}

std::map<std::string, int> segmentOwners(const twin::World& world, twin::Renderer& renderer,
                                         const twin::SensorRig& rig,
                                         const perception::PointCloud& fused,
                                         const std::vector<int>& segment) {
  std::map<std::string, int> owners;
  if (segment.empty() || fused.sensor.size() != fused.size() || fused.cameras.empty())
    return owners;
  const auto& objects = world.scene().objects();
  const auto ids = objectIdImages(world, renderer, rig, fused);
  for (int i : segment) {
    const auto px = pixelOf(fused, static_cast<std::size_t>(i));
    const int id = px ? idAt(ids[fused.sensor[static_cast<std::size_t>(i)]], px->x(), px->y()) : -1;
    ++owners[id >= 0 && id < static_cast<int>(objects.size()) ? objects[id].spec.name : "scene"];
  }
  return owners;
}

GraspCheck checkGrasp(const twin::World& world, twin::World& scratch, const motion::Ur5Ik& ik,
                      const std::string& target, const motion::ReachableGrasp& grasp,
                      double force_N, double speed_radps) {
  scratch.copyStateFrom(world);
  const double z0 = scratch.objectPose(target).translation().z();
  scratch.setArmConfiguration(grasp.q_pre);
  scratch.setGripperWidth(wire::kGripperStroke_m);
  auto diverged = [&] { return GraspCheck{false, "the physics diverged"}; };
  if (scratch.executeTrajectory(jointMove(grasp.q_pre, grasp.q_grasp, 0.5)).status ==
      wire::MotionStatus::kDiverged)
    return diverged();
  if (scratch.runGripper({0.0, 0.05, force_N}).status == wire::MotionStatus::kDiverged)
    return diverged();
  // Straight up from where the hand closed (the vehicle frame's z is up), on the IK branch
  // nearest the arm's configuration; without one, back to the pre-grasp.
  const wire::ArmVector q_now = scratch.armPositions();
  Eigen::Isometry3d X_lift = ik.forward(q_now);
  X_lift.translation().z() += 0.10;
  wire::ArmVector q_up = grasp.q_pre;
  double nearest = 1e9;
  for (const auto& q : ik.solveNear(X_lift, q_now))
    if ((q - q_now).norm() < nearest) nearest = (q - q_now).norm(), q_up = q;
  if (scratch.executeTrajectory(jointMove(q_now, q_up, 0.5)).status ==
          wire::MotionStatus::kDiverged ||
      !scratch.stepFor(0.5))
    return diverged();
  auto betweenThePads = [&] {
    int left = 0, right = 0;
    for (const auto& geom : scratch.objectContacts(target)) {
      left += geom.rfind("pad_left", 0) == 0;
      right += geom.rfind("pad_right", 0) == 0;
    }
    return left > 0 && right > 0;
  };
  if (!betweenThePads()) return {false, "not between the pads after the lift"};
  if (scratch.objectPose(target).translation().z() - z0 < 0.05)
    return {false, "did not come up with the hand"};
  // The shake: the wrist turned 45 degrees each way about two of its axes at the planner's joint
  // speed (the carry's turns are of that size and speed).
  for (int joint : {3, 4})
    for (double turn : {M_PI / 4, -M_PI / 4}) {
      wire::ArmVector q = q_up;
      q[joint] += turn;
      if (scratch.executeTrajectory(jointMove(scratch.armPositions(), q, speed_radps)).status ==
              wire::MotionStatus::kDiverged ||
          scratch.executeTrajectory(jointMove(scratch.armPositions(), q_up, speed_radps)).status ==
              wire::MotionStatus::kDiverged)
        return diverged();
    }
  // A grasp may let the object swing about the pads (it pivots on a two-finger grasp); it holds
  // while the object stays between them, up with the hand.
  if (!betweenThePads()) return {false, "shaken out of the hand"};
  if (scratch.objectPose(target).translation().z() - z0 < 0.05)
    return {false, "slid down in the shake"};
  return {true, ""};
}

}  // namespace scooter::experiment
