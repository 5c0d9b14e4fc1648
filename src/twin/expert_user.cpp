#include "scooter/twin/expert_user.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace scooter::twin {

namespace {

/// Whether the line from `hand` to `p_W` reaches it: its first hit on `body` (when >= 0), else
/// within 2 cm of p_W.
bool lineReaches(const World& world, const Eigen::Vector3d& hand, const Eigen::Vector3d& p_W,
                 int body) {
  const auto hit = world.laser().castBeam(hand, p_W - hand);
  return hit && (body >= 0 ? hit->body == body : (hit->p_W - p_W).norm() < 0.02);
}

}  // namespace

std::optional<int> clearPosture(const World& world, const Eigen::Vector3d& p_W, int body,
                                int from) {
  const SeatedUser user = world.user();
  for (int k = 0; k < SeatedUser::kHandPostures; ++k) {
    const int posture = (from + k) % SeatedUser::kHandPostures;
    if (lineReaches(world, user.handFor_W(p_W, posture), p_W, body)) return posture;
  }
  return std::nullopt;
}

bool canPoint(World& world, const Eigen::Vector3d& p_W, const std::string& object) {
  std::vector<Eigen::Vector3d> aims{p_W};
  int body = -1;
  if (!object.empty()) {
    const SceneObject& o = world.scene().object(object);
    body = o.body;
    const Eigen::Isometry3d X_WO = world.objectPose(object);
    const Eigen::Vector3d half = 0.5 * o.spec.size_m;
    aims = {X_WO.translation()};
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0, 0.3, 0),
          Eigen::Vector3d(0, -0.3, 0), Eigen::Vector3d(0, 0, 0.3)})
      aims.push_back(X_WO * Eigen::Vector3d(d.cwiseProduct(half)));
  }
  return std::any_of(aims.begin(), aims.end(),
                     [&](const Eigen::Vector3d& aim) { return clearPosture(world, aim, body); });
}

ExpertUser::ExpertUser(World& world, std::uint64_t seed, ExpertUserParams params)
    : world_(world), params_(params), rng_(seed) {}

std::vector<LaserHit> ExpertUser::point(const Eigen::Vector3d& aimed_W, int posture,
                                        std::normal_distribution<double>& jitter,
                                        Eigen::Vector3d* origin, Eigen::Vector3d* direction) {
  const Eigen::Vector3d hand = world_.user().handFor_W(aimed_W, posture);
  // The hand's tremor tilts the device a little.
  Eigen::Vector3d d = (aimed_W - hand).normalized();
  const Eigen::Vector3d a = d.unitOrthogonal(), b = d.cross(a);
  d = (d + jitter(rng_) * a + jitter(rng_) * b).normalized();
  // The lit beam leaves the device beside its centre: shift the device so that beam runs from
  // the hand towards the chosen point, as a person correcting by eye does.
  world_.laser().set(hand, d, 1);
  Eigen::Vector3d offset = world_.laser().beamOrigin_W(0) - hand;
  offset -= d.dot(offset) * d;
  *origin = hand - offset;
  *direction = d;
  world_.laser().set(*origin, d, 1);
  return world_.laser().hits();
}

bool ExpertUser::takePosture(const Eigen::Vector3d& aimed_W, int body, Aim* aim) {
  if (const auto posture = clearPosture(world_, aimed_W, body, posture_)) {
    posture_ = *posture;
    return true;
  }
  // Nowhere to point from: what the line from where the user sits meets, for the record.
  const Eigen::Vector3d hand = world_.user().handFor_W(aimed_W, 0);
  const auto hit = world_.laser().castBeam(hand, aimed_W - hand);
  aim->hand_W = hand;
  aim->hit_W = hit ? hit->p_W : aimed_W;
  aim->hit_geom = hit ? world_.geomName(hit->geom) : "";
  return false;
}

Aim ExpertUser::aimAtSpot(const Eigen::Vector3d& spot_W, double radius_m, int beams) {
  std::normal_distribution<double> jitter(0.0, params_.hand_jitter_deg * M_PI / 180.0);
  Aim aim;
  aim.aimed_W = spot_W;
  Eigen::Vector3d origin = world_.user().handAtRest_W(), direction = Eigen::Vector3d::UnitY();
  for (aim.tries = 1; aim.tries <= params_.max_tries; ++aim.tries) {
    if (!takePosture(spot_W, -1, &aim)) break;  // the spot is seen from nowhere: no try helps
    const auto hits = point(spot_W, posture_, jitter, &origin, &direction);
    aim.hand_W = origin;
    if (hits.empty()) continue;
    aim.hit_W = hits.front().p_W;
    aim.hit_geom = world_.geomName(hits.front().geom);
    if ((aim.hit_W - spot_W).norm() <= radius_m) {
      aim.on_target = true;
      break;
    }
  }
  aim.tries = std::min(aim.tries, params_.max_tries);
  world_.laser().set(origin, direction, beams);
  return aim;
}

Aim ExpertUser::aimAt(const std::string& object, int beams) {
  const SceneObject& target = world_.scene().object(object);
  const Eigen::Isometry3d X_WO = world_.objectPose(object);
  const Eigen::Vector3d half = target.spec.size_m / 2;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> jitter(0.0, params_.hand_jitter_deg * M_PI / 180.0);

  // The part aimed at (pointAt's part_V): its offset from the middle along the vehicle's axes,
  // in the object's extent as it stands now, clamped inside the box.
  const Eigen::Matrix3d R_WV = world_.X_WV().linear();
  const Eigen::Matrix3d R_VO = R_WV.transpose() * X_WO.linear();
  const Eigen::Vector3d half_V = R_VO.cwiseAbs() * half;
  const Eigen::Vector3d part_O = X_WO.linear().transpose() * R_WV * part_V_.cwiseProduct(half_V);

  Aim aim;
  Eigen::Vector3d origin = world_.user().handAtRest_W(), direction = Eigen::Vector3d::UnitY();
  for (aim.tries = 1; aim.tries <= params_.max_tries; ++aim.tries) {
    // A point a person would pick: near the middle of the part aimed at, wider on later tries.
    const double spread = std::min(1.0, 0.3 + 0.05 * aim.tries);
    const Eigen::Vector3d p_O = (part_O + Eigen::Vector3d(spread * 0.6 * half.x() * unit(rng_),
                                                          spread * 0.6 * half.y() * unit(rng_),
                                                          spread * 0.6 * half.z() * unit(rng_)))
                                    .cwiseMax(-0.9 * half)
                                    .cwiseMin(0.9 * half);
    aim.aimed_W = X_WO * p_O;
    if (!takePosture(aim.aimed_W, target.body, &aim)) continue;  // that point is hidden
    const auto hits = point(aim.aimed_W, posture_, jitter, &origin, &direction);
    aim.hand_W = origin;
    if (hits.empty()) continue;
    aim.hit_W = hits.front().p_W;
    aim.hit_geom = world_.geomName(hits.front().geom);
    if (hits.front().body == target.body) {
      aim.on_target = true;
      break;
    }
  }
  aim.tries = std::min(aim.tries, params_.max_tries);
  world_.laser().set(origin, direction, beams);
  return aim;
}

const std::vector<ExpertUser::AimPart>& ExpertUser::aimParts() {
  static const std::vector<AimPart> parts = {{"middle", {0, 0, 0}},
                                             {"top", {0, 0, 0.6}},
                                             {"left", {-0.6, 0, 0}},
                                             {"right", {0.6, 0, 0}},
                                             {"lower half", {0, 0, -0.4}}};
  return parts;
}

void ExpertUser::pointAt(const std::string& target, const Eigen::Vector3d& part_V) {
  target_ = target;
  part_V_ = part_V;
  posture_ = 0;
  spot_.reset();
  place_.reset();
  presses_ = 0;
  cancelled_off_target_ = false;
}

void ExpertUser::pointAtSpot(const Eigen::Vector3d& spot_W) {
  target_.clear();
  posture_ = 0;
  spot_ = spot_W;
  presses_ = 0;
}

std::optional<wire::KeyEvent> ExpertUser::press(const wire::MonitorFrame& monitor) {
  const int press = presses_++;
  auto key = [&](wire::Key k) { return wire::KeyEvent{k, world_.time_s()}; };
  if (press == 0 || monitor.status == wire::kMonitorAimAgain) {
    // Told the sensors saw no spot, a person points elsewhere: the hand's next posture, another
    // point of the target.
    if (press > 0) presses_ = 1, posture_ = (posture_ + 1) % SeatedUser::kHandPostures;
    const Aim aim = spot_ ? aimAtSpot(*spot_, 0.02, 1) : aimAt(target_, 1);
    last_aim_ = aim;
    if (!aim.on_target) return press == 0 ? std::nullopt : std::optional(key(wire::Key::kCancel));
    return key(wire::Key::kConfirm);
  }
  if (press == 1) {
    world_.laser().setBeams(2);
    return key(wire::Key::kConfirm);
  }
  // Manual selection: the toggle is on monitor.current.
  const int n = static_cast<int>(monitor.clusters.size());
  if (n == 0 || monitor.current < 0) return key(wire::Key::kConfirm);
  const int choice = chooseCluster(world_, target_, monitor, place_);
  if (choice < 0) {  // nothing shown on the target: a person does not take a grasp off it
    cancelled_off_target_ = true;
    return key(wire::Key::kCancel);
  }
  if (monitor.current == choice) return key(wire::Key::kConfirm);
  const int ahead = (choice - monitor.current + n) % n;
  return key(2 * ahead <= n ? wire::Key::kNext : wire::Key::kPrevious);
}

void ExpertUser::willPlaceOn(const Surface& surface, double lowered_from_m,
                             double top_down_reach_m) {
  place_ = PlaceIntent{surface.X_WS.translation().z(), world_.clearanceAbove_m(surface),
                       lowered_from_m, top_down_reach_m};
}

int ExpertUser::chooseCluster(const World& world, const std::string& target,
                              const wire::MonitorFrame& monitor, std::optional<PlaceIntent> place) {
  if (monitor.clusters.empty()) return -1;
  // The person sees the object and the outline's fingers: the grip point between the pads on the
  // object (its box, grown 5 mm, where it stands now) reads as "on it".
  const Eigen::Isometry3d X_VW = world.X_WV().inverse();
  const Eigen::Isometry3d X_WO = world.objectPose(target), X_VO = X_VW * X_WO;
  const Eigen::Vector3d half = 0.5 * world.scene().object(target).spec.size_m;
  const Eigen::Vector3d down_V = X_VW.linear() * -Eigen::Vector3d::UnitZ();
  const double height_m = X_WO.linear().row(2).cwiseAbs().dot(2 * half);  // as it lies now
  const bool under_board =
      place && place->clearance_m < height_m + world.tcpToWrist_m() + place->lowered_from_m;
  // The object's bottom as it lies now: it is carried without tipping (the planner's held
  // object stays within its tilt limit), so a grip point this far above it stands about that far
  // above the place surface (the 1 cm it is let go above left out).
  const double bottom_z_W = X_WO.translation().z() - height_m / 2;
  const int n = static_cast<int>(monitor.clusters.size());
  int first = -1, most_level = -1;
  double best_level = -1;
  for (int i = 0; i < n; ++i) {  // in the monitor's order (the stack's best first)
    const Eigen::Isometry3d& X_VTcp = monitor.clusters[i].X_VTcp;
    const Eigen::Vector3d q = X_VO.inverse() * X_VTcp.translation();
    const double outside_m = (q.cwiseAbs() - half).cwiseMax(0.0).norm();
    if (outside_m > 0.005) continue;
    if (!place) return i;
    if (first < 0) first = i;
    const double from_down = std::acos(std::clamp(X_VTcp.linear().col(2).dot(down_V), -1.0, 1.0));
    // Under a board: the hand nearest level (from the front, as a person puts a thing on a
    // shelf). Elsewhere: the first that is not top-down, or whose tcp over the spot stays
    // within a top-down hand's reach.
    if (!under_board) {
      const double grip_m = (world.X_WV() * X_VTcp.translation()).z() - bottom_z_W;
      if (from_down > M_PI / 8 || place->z_W + grip_m <= place->top_down_reach_m) return i;
    }
    const double level = std::min(from_down, M_PI - from_down);  // 90 degrees: level
    if (level > best_level) best_level = level, most_level = i;
  }
  return under_board && best_level > M_PI / 8 ? most_level : first;
}

std::vector<std::string> ExpertUser::order(const World& world, std::vector<std::string> objects) {
  const Eigen::Vector3d base_W = world.armBase_W();
  auto distance = [&](const std::string& o) {
    return (world.objectPose(o).translation() - base_W).norm();
  };
  std::sort(objects.begin(), objects.end(),
            [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  return objects;
}

}  // namespace scooter::twin
