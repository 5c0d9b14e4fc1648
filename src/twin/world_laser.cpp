// twin::World: the dual laser pointer (where the user holds it, what its beams hit).
#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

// ---- laser --------------------------------------------------------------------------------------

namespace {

// The seated user (models/README.md, "The seated user"), in the scooter's frame: a men's
// 50th-percentile body (Pheasant, Bodyspace, British adults 19-65) on the seat's top (0.64 m).
// Sitting shoulder height (seat to acromion) 0.595 m, biacromial breadth 0.40 m, sitting eye
// height 0.79 m; the eyes 6 cm ahead of the head's centre over the seat, the shoulders 8 cm
// behind them. Shoulder-grip length (acromion to a gripped object's centre, the elbow straight)
// 0.665 m. Not from a source but chosen: pointing with the elbow a little bent, 0.60 m; leaning
// forward 30 degrees at the hips (the shoulders and the eyes, 0.60 m above the hips, 0.30 m
// forward and 0.08 m down), taken to lie within the reach beyond arm's length that the functional
// reach test measures in healthy adults (Duncan et al. 1990, J Gerontol 45:M192-7; its figures
// not checked here); bending 15 degrees to a side as well, 0.155 m to that side and 0.10 m down.
constexpr double kSeatTop_m = 0.64;
const Eigen::Vector3d kEye_V(0.0, -0.26, kSeatTop_m + 0.79);
const Eigen::Vector3d kLeftShoulder_V(-0.20, -0.34, kSeatTop_m + 0.595);
constexpr double kPointingReach_m = 0.60;

// A person who cannot see the point from where they sit leans (forward, then forward and to
// either side) and holds the hand where the line is clear: first on the line from the (leaning)
// eyes, then anywhere on the pointing arm's sphere about the shoulder, on a grid of directions
// (from straight ahead to out to the left, and across the body to the right; level, below,
// above).
constexpr std::array<std::array<double, 3>, 4> kLeans{
    {{0.0, 0.0, 0.0}, {0.0, 0.30, -0.08}, {-0.155, 0.30, -0.10}, {0.155, 0.30, -0.10}}};
constexpr std::array<double, 5> kAzimuthsLeft_deg{0, 30, 60, 90, -30};
constexpr std::array<double, 3> kElevations_deg{0, -30, 30};
constexpr int kPerLean = 1 + static_cast<int>(kAzimuthsLeft_deg.size() * kElevations_deg.size());
static_assert(kPerLean * static_cast<int>(kLeans.size()) == World::kLaserHandPostures);

}  // namespace

Eigen::Vector3d World::userEye_W() const { return X_WV() * kEye_V; }

Eigen::Vector3d World::userShoulder_W() const { return X_WV() * kLeftShoulder_V; }

Eigen::Vector3d World::laserHandFor_W(const Eigen::Vector3d& target_W, int posture) const {
  posture = ((posture % kLaserHandPostures) + kLaserHandPostures) % kLaserHandPostures;
  const auto& lean = kLeans.at(static_cast<std::size_t>(posture / kPerLean));
  const Eigen::Vector3d lean_V(lean[0], lean[1], lean[2]);
  const Eigen::Vector3d e = X_WV() * (kEye_V + lean_V), s = X_WV() * (kLeftShoulder_V + lean_V);
  const int k = posture % kPerLean;
  if (k > 0) {  // on the arm's sphere
    const std::size_t i = static_cast<std::size_t>(k - 1), n = kAzimuthsLeft_deg.size();
    const double az = kAzimuthsLeft_deg.at(i % n) * M_PI / 180;
    const double el = kElevations_deg.at(i / n) * M_PI / 180;
    const Eigen::Vector3d d_V(-std::sin(az) * std::cos(el), std::cos(az) * std::cos(el),
                              std::sin(el));
    return s + kPointingReach_m * (X_WV().linear() * d_V);
  }
  // On the eye's line, the pointing reach from the shoulder: |e + t u - s| = r, the far root (the
  // eyes are 0.26 m from the shoulder, inside the reach: there is always one).
  const Eigen::Vector3d u = (target_W - e).normalized();
  const double b = u.dot(e - s), c = (e - s).squaredNorm() - kPointingReach_m * kPointingReach_m;
  return e + (-b + std::sqrt(std::max(0.0, b * b - c))) * u;
}

Eigen::Vector3d World::laserHandPosition_W() const {
  return laserHandFor_W(X_WV() * Eigen::Vector3d(0.0, 1.5, 0.0));
}

void World::setLaser(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                     int beams_lit) {
  const RobotIndex& r = scene_->robot();
  const Eigen::Vector3d y = direction_W.normalized();
  // The device's x axis (the beams' offset) stays horizontal, as a hand holds it.
  Eigen::Vector3d x = y.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d R;
  R << x, y, z;
  mj::fromVec(origin_W, data_->mocap_pos + 3 * r.laser_mocap);
  mj::fromQuat(Eigen::Quaterniond(R).normalized(), data_->mocap_quat + 4 * r.laser_mocap);
  // The arm holding it, from the shoulder (what the sensors and the videos see of the user).
  const Eigen::Vector3d shoulder = userShoulder_W();
  mj::fromVec(shoulder, data_->mocap_pos + 3 * r.user_arm_mocap);
  mj::fromQuat(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), origin_W - shoulder),
               data_->mocap_quat + 4 * r.user_arm_mocap);
  beams_lit_ = std::clamp(beams_lit, 0, 2);
  forward();
}

void World::aimLaserAt(const Eigen::Vector3d& target_W, int beams_lit, int posture) {
  const Eigen::Vector3d hand = laserHandFor_W(target_W, posture);
  setLaser(hand, target_W - hand, beams_lit);
}

void World::setLaserBeams(int beams_lit) { beams_lit_ = std::clamp(beams_lit, 0, 2); }

Eigen::Vector3d World::laserBeamOrigin_W(int beam) const {
  return mj::toVec(data_->site_xpos + 3 * scene_->robot().laser_site.at(beam));
}

std::optional<LaserHit> World::castBeam(const Eigen::Vector3d& origin_W,
                                        const Eigen::Vector3d& direction_W) const {
  const mjModel* m = model();
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 0, 0};  // not the device (4) nor helpers (5)
  const Eigen::Vector3d dir = direction_W.normalized();
  mjtNum from[3], vec[3];
  mj::fromVec(origin_W, from);
  mj::fromVec(dir, vec);
  int geom = -1;
  const mjtNum distance = mj_ray(m, data_, from, vec, groups, 1, scene_->robot().laser_body, &geom);
  if (distance < 0 || geom < 0) return std::nullopt;
  LaserHit hit;
  hit.p_W = origin_W + distance * dir;
  hit.geom = geom;
  hit.body = m->geom_bodyid[geom];
  return hit;
}

double World::clearanceAbove_m(const Surface& surface) const {
  const mjModel* m = model();
  double least = std::numeric_limits<double>::infinity();
  for (const auto& [fx, fy] : std::array<std::pair<double, double>, 5>{
           {{0, 0}, {0.5, 0.5}, {0.5, -0.5}, {-0.5, 0.5}, {-0.5, -0.5}}}) {
    const Eigen::Vector3d top = surface.X_WS * Eigen::Vector3d(fx * surface.half_extent_m.x(),
                                                               fy * surface.half_extent_m.y(), 0);
    Eigen::Vector3d from = top + Eigen::Vector3d(0, 0, 0.005);  // over the tags on it
    for (int hop = 0; hop < 20; ++hop) {
      const std::optional<LaserHit> hit = castBeam(from, Eigen::Vector3d::UnitZ());
      if (!hit) break;
      // Movable: under a body with joints (MuJoCo's weld id not the world's: objects, the arm) or
      // under a mocap body (the scooter and its user).
      const bool movable =
          m->body_weldid[hit->body] != 0 || m->body_mocapid[m->body_rootid[hit->body]] >= 0;
      if (!movable) {
        least = std::min(least, hit->p_W.z() - top.z());
        break;
      }
      from = hit->p_W + Eigen::Vector3d(0, 0, 0.001);
    }
  }
  return least;
}

std::vector<LaserHit> World::laserHits() const {
  const RobotIndex& r = scene_->robot();
  const mjModel* m = model();
  std::vector<LaserHit> hits;
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 0, 0};  // not the device (4) nor helpers (5)
  const int b = r.laser_body;
  const Eigen::Vector3d dir = mj::toMat(data_->xmat + 9 * b).col(1);
  for (int beam = 0; beam < beams_lit_; ++beam) {
    const int s = r.laser_site[beam];
    const mjtNum* origin = data_->site_xpos + 3 * s;
    mjtNum vec[3];
    mj::fromVec(dir, vec);
    int geom = -1;
    const mjtNum distance = mj_ray(m, data_, origin, vec, groups, 1, b, &geom);
    if (distance < 0 || geom < 0) continue;
    LaserHit hit;
    hit.beam = beam;
    hit.p_W = mj::toVec(origin) + distance * dir;
    hit.geom = geom;
    hit.body = m->geom_bodyid[geom];
    hits.push_back(hit);
  }
  return hits;
}

}  // namespace scooter::twin
