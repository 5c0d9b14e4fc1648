#include "trace.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "scooter/experiment/scoring.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;

const char* statusName(wire::MotionStatus s) {
  switch (s) {
    case wire::MotionStatus::kSucceeded:
      return "succeeded";
    case wire::MotionStatus::kCollision:
      return "collision";
    case wire::MotionStatus::kDiverged:
      return "diverged";
    case wire::MotionStatus::kTimeout:
      return "timeout";
    case wire::MotionStatus::kRejected:
      return "rejected";
  }
  return "?";
}

/// Rounded as the trace writes it: to the 0.1 mm, the 0.01 degree, the microsecond.
double mm(double v) { return std::round(1e4 * v) / 1e4; }
json vec(const Eigen::Vector3d& v) { return {mm(v.x()), mm(v.y()), mm(v.z())}; }
/// A rotation as its unit quaternion (w, x, y, z), to 1e-4.
json quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {mm(q.w()), mm(q.x()), mm(q.y()), mm(q.z())};
}

double angleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return std::round(100 * Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / M_PI) / 100;
}

/// Distance from p_W to the object's box (its catalogue size at X_WO); 0 inside.
double distanceToBox(const Eigen::Vector3d& p_W, const Eigen::Isometry3d& X_WO,
                     const Eigen::Vector3d& size_m) {
  const Eigen::Vector3d q = (X_WO.inverse() * p_W).cwiseAbs() - 0.5 * size_m;
  return q.cwiseMax(0.0).norm();
}

json countByReason(const std::vector<motion::RejectedGrasp>& rejected) {
  std::map<std::string, int> count;
  for (const auto& r : rejected) ++count[r.reason];
  json out = json::object();
  for (const auto& [reason, n] : count) out[reason] = n;
  return out;
}

/// The laser's part of the trace: whether the stack found the point, the user's last aim (in
/// the vehicle frame where the attempt began, X_WV), and how far from the target's box (its
/// catalogue size at X_WO) the point found was.
json laserTraceJson(const workflow::AttemptRecord& record, const twin::Aim& aim,
                    const Eigen::Isometry3d& X_WV, const Eigen::Isometry3d& X_WO,
                    const Eigen::Vector3d& size_m) {
  json laser = {{"detected", record.laser_V.has_value()}};
  laser["aim"] = {{"tries", aim.tries},
                  {"on_target", aim.on_target},
                  {"hand_V_m", vec(X_WV.inverse() * aim.hand_W)},
                  {"last_hit", aim.hit_geom.empty() ? "nothing" : aim.hit_geom},
                  {"last_hit_V_m", vec(X_WV.inverse() * aim.hit_W)},
                  {"aimed_V_m", vec(X_WV.inverse() * aim.aimed_W)}};
  if (record.laser_V)
    laser["to_target_m"] = mm(distanceToBox(X_WV * *record.laser_V, X_WO, size_m));
  return laser;
}

/// Planes (the removed ones or the slices left in), in order: their height under the laser point
/// (vehicle frame; at its origin when no point was found), their tilt, their inliers and their
/// noise.
json planesTraceJson(const workflow::AttemptRecord& record,
                     const std::vector<perception::Plane>& of) {
  json planes = json::array();
  const Eigen::Vector3d at_V = record.laser_V.value_or(Eigen::Vector3d::Zero());
  for (const perception::Plane& plane : of)
    planes.push_back(
        {{"height_m", mm(plane.heightAt(at_V.x(), at_V.y()))},
         {"tilt_deg",
          std::round(10 * std::acos(std::min(1.0, plane.normal.z())) * 180 / M_PI) / 10},
         {"inliers", plane.inliers},
         {"noise_m", mm(plane.noise_m)}});
  return planes;
}

/// The detector's candidates (by the decile of their score, the best score) and how many the
/// filter found reachable.
json graspsTraceJson(const workflow::AttemptRecord& record) {
  std::vector<int> by_score(10, 0);
  float best = 0;
  for (float score : record.candidate_scores) {
    ++by_score[std::clamp(static_cast<int>(score * 10), 0, 9)];
    best = std::max(best, score);
  }
  return {{"candidates", record.grasps},
          {"by_score_decile", by_score},
          {"best_score", std::round(1e4 * best) / 1e4},
          {"reachable", record.reachable}};
}

/// The selected grasp in the target's frame where the attempt began (X_OV: the vehicle frame in
/// it), and whether it was on the target.
json selectedTraceJson(const grasping::Grasp& g, const Eigen::Isometry3d& X_OV, bool on_target) {
  return {{"score", std::round(1e4 * g.score) / 1e4},
          {"width_m", mm(g.width_m)},
          {"p_O", vec(X_OV * g.position())},
          {"approach_O", vec(X_OV.linear() * g.approach())},
          {"closing_O", vec(X_OV.linear() * g.closing())},
          {"on_target", on_target}};
}

}  // namespace

std::string restingOn(const twin::World& world, const std::string& object) {
  for (const auto& s : world.scene().surfaces())
    if (onSurface(world, object, s, 0.03)) return s.name;
  const double lowest = world.lowestCorner_z(object);
  const std::vector<std::string> contacts = world.objectContacts(object);
  if (lowest < 0.03) return "floor";  // the floor is z = 0 (a sleeping object touches nothing)
  // Geoms by name, or "geom <id> of <body>" for unnamed ones (twin::World::geomName).
  auto touches = [&](const char* part) {
    return std::any_of(contacts.begin(), contacts.end(),
                       [&](const std::string& g) { return g.find(part) != std::string::npos; });
  };
  if (std::any_of(contacts.begin(), contacts.end(), twin::isHandGeom)) return "hand";
  if (touches("floor")) return "floor";
  if (touches("basket") || touches("chassis") || touches("seat") || touches("arm_bracket") ||
      touches("arm_post") || touches("arm_plate") || touches("tiller") || touches("handlebar") ||
      touches("post_") || touches("crossbar"))
    return "scooter";
  return contacts.empty() ? "nothing (in the air, or asleep off every surface)" : contacts.front();
}

void AttemptTracer::begin(const std::string& target) {
  target_ = target;
  segment_owners_.clear();
  X_WO_start_ = world_.objectPose(target);
  X_WV_start_ = world_.X_WV();
  poses_V_start_ = objectPoses_V(world_);
  start_on_ = restingOn(world_, target);
  t0_s_ = world_.time_s();
  steps_.clear();
  closed_ = false;
  slip_before_release_.reset();
  gave_way_start_ = world_.grip().slips();
  gave_way_ = 0;
  left_t_s_.reset();
  left_step_ = -1;
  grasp_checks_ = grasp_check_held_ = -1;
}

AttemptTracer::Step AttemptTracer::observe() const {
  Step s;
  s.t_s = std::round(1e6 * (world_.time_s() - t0_s_)) / 1e6;
  s.grip_width_m = world_.gripperWidth();
  for (const auto& geom : world_.objectContacts(target_)) {
    s.pads_left += geom.rfind("pad_left", 0) == 0;
    s.pads_right += geom.rfind("pad_right", 0) == 0;
  }
  const Eigen::Isometry3d X_WO = world_.objectPose(target_);
  // Both at the kinematics' instant: the integrated state is a step ahead of the tcp's, which
  // reads as a slip of speed x step (2 mm at 1 m/s) while the hand moves.
  s.X_TcpO = world_.X_WTcp().inverse() * world_.objectPoseAtKinematics(target_);
  s.moved_m = (X_WO.translation() - X_WO_start_.translation()).norm();
  s.tilted_deg = angleDeg(X_WO_start_.linear(), X_WO.linear());
  return s;
}

void AttemptTracer::afterStep(const wire::GripperCommand* gripper,
                              const wire::MotionResult& result) {
  if (target_.empty()) return;
  Step s = observe();
  s.gripper = gripper != nullptr;
  s.status = statusName(result.status);
  s.on = restingOn(world_, target_);
  if (gripper) {
    const bool closing = gripper->width_m < wire::kGripperStroke_m / 2;
    closed_ = closing && s.pads_left + s.pads_right > 0;
    if (closed_) X_TcpO_closed_ = s.X_TcpO;
  }
  steps_.push_back(std::move(s));
}

void AttemptTracer::beforeGripper(const wire::GripperCommand& command) {
  if (command.width_m < wire::kGripperStroke_m / 2) return;
  if (closed_ && !left_t_s_ && !target_.empty()) {
    const Eigen::Isometry3d X_TcpO = observe().X_TcpO;
    slip_before_release_ = {mm((X_TcpO.translation() - X_TcpO_closed_.translation()).norm()),
                            angleDeg(X_TcpO_closed_.linear(), X_TcpO.linear())};
    gave_way_ = world_.grip().slips() - gave_way_start_;
  }
  closed_ = false;
}

void AttemptTracer::watch() {
  if (!closed_ || left_t_s_ || target_.empty()) return;
  const Step s = observe();
  const double slid = (s.X_TcpO.translation() - X_TcpO_closed_.translation()).norm();
  if ((s.pads_left + s.pads_right == 0 && slid > 0.005) || slid > 0.03) {
    left_t_s_ = s.t_s;
    left_step_ = static_cast<int>(steps_.size());
  }
}

std::string AttemptTracer::finish(const workflow::AttemptRecord& record,
                                  const twin::Aim& aim) const {
  auto stepName = [&](int i) -> std::string {
    if (i >= 0 && i < static_cast<int>(record.steps_run.size()))
      return motion::name(record.steps_run[i]);
    return "command " + std::to_string(i + 1) + " (after the plan's steps)";
  };
  const twin::SceneObject& object = world_.scene().object(target_);
  json j;
  j["start_on"] = start_on_;
  j["laser"] = laserTraceJson(record, aim, X_WV_start_, X_WO_start_, object.spec.size_m);
  j["points"] = {{"cloud", record.cloud_points}, {"segment", record.segment_points}};
  if (!segment_owners_.empty()) j["segment_owners"] = segment_owners_;
  j["planes"] = planesTraceJson(record, record.planes);
  if (!record.slices.empty()) j["slices"] = planesTraceJson(record, record.slices);
  j["grasps"] = graspsTraceJson(record);
  j["filter_rejections"] = countByReason(record.filtered_out);
  j["plan_rejections"] = countByReason(record.rejected);
  if (grasp_checks_ >= 0)
    j["grasp_checks"] = {{"checked", grasp_checks_},
                         {"held_rank", grasp_check_held_},
                         {"why_not", grasp_check_why_}};
  if (record.selected) {
    const grasping::Grasp& g = *record.selected;
    j["selected"] = selectedTraceJson(g, (X_WV_start_.inverse() * X_WO_start_).inverse(),
                                      graspOnTarget(g, world_.scene(), poses_V_start_, target_));
  }
  json steps = json::array();
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    steps.push_back({{"step", stepName(static_cast<int>(i))},
                     {"kind", s.gripper ? "gripper" : "arm"},
                     {"status", s.status},
                     {"t_s", s.t_s},
                     {"grip_width_m", mm(s.grip_width_m) + 0.0},
                     {"pads", {s.pads_left, s.pads_right}},
                     {"p_tcp_O", vec(s.X_TcpO.translation())},
                     {"q_tcp_O", quat(s.X_TcpO.linear())},
                     {"moved_m", mm(s.moved_m)},
                     {"tilted_deg", s.tilted_deg},
                     {"on", s.on}});
  }
  j["steps"] = steps;
  if (left_t_s_)
    j["left_hand"] = {{"t_s", *left_t_s_}, {"step", stepName(left_step_)}};
  else
    j["left_hand"] = nullptr;
  // The hold: how far the target moved in the hand from the close to the release (null: it was
  // never closed on, or left the hand before).
  if (slip_before_release_)
    j["hold"] = {{"slip_m", slip_before_release_->first},
                 {"slip_deg", slip_before_release_->second},
                 {"gave_way", gave_way_}};
  else
    j["hold"] = nullptr;
  j["end_on"] = restingOn(world_, target_);
  return j.dump();
}

}  // namespace scooter::experiment
