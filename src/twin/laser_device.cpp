// twin::LaserDevice: the dual laser pointer (where the user holds it, what its beams hit).
#include "scooter/twin/laser_device.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>

#include "mj_convert.hpp"
#include "scooter/twin/world.hpp"

namespace scooter::twin {

void LaserDevice::set(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                      int beams_lit) {
  const RobotIndex& r = world_.scene().robot();
  mjData* d = world_.data();
  const Eigen::Vector3d y = direction_W.normalized();
  // The device's x axis (the beams' offset) stays horizontal, as a hand holds it.
  Eigen::Vector3d x = y.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d R;
  R << x, y, z;
  mj::fromVec(origin_W, d->mocap_pos + 3 * r.laser_mocap);
  mj::fromQuat(Eigen::Quaterniond(R).normalized(), d->mocap_quat + 4 * r.laser_mocap);
  // The arm holding it, from the shoulder (what the sensors and the videos see of the user).
  const Eigen::Vector3d shoulder = world_.user().shoulder_W();
  mj::fromVec(shoulder, d->mocap_pos + 3 * r.user_arm_mocap);
  mj::fromQuat(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitY(), origin_W - shoulder),
               d->mocap_quat + 4 * r.user_arm_mocap);
  beams_lit_ = std::clamp(beams_lit, 0, 2);
  world_.forward();
}

void LaserDevice::aimAt(const Eigen::Vector3d& target_W, int beams_lit, int posture) {
  const Eigen::Vector3d hand = world_.user().handFor_W(target_W, posture);
  set(hand, target_W - hand, beams_lit);
}

void LaserDevice::setBeams(int beams_lit) { beams_lit_ = std::clamp(beams_lit, 0, 2); }

Eigen::Vector3d LaserDevice::beamOrigin_W(int beam) const {
  const World& world = world_;
  return mj::toVec(world.data()->site_xpos + 3 * world.scene().robot().laser_site.at(beam));
}

std::optional<LaserHit> LaserDevice::castBeam(const Eigen::Vector3d& origin_W,
                                              const Eigen::Vector3d& direction_W) const {
  const World& world = world_;
  const mjModel* m = world.model();
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 0, 0};  // not the device (4) nor helpers (5)
  const Eigen::Vector3d dir = direction_W.normalized();
  mjtNum from[3], vec[3];
  mj::fromVec(origin_W, from);
  mj::fromVec(dir, vec);
  int geom = -1;
  const mjtNum distance =
      mj_ray(m, world.data(), from, vec, groups, 1, world.scene().robot().laser_body, &geom);
  if (distance < 0 || geom < 0) return std::nullopt;
  LaserHit hit;
  hit.p_W = origin_W + distance * dir;
  hit.geom = geom;
  hit.body = m->geom_bodyid[geom];
  return hit;
}

std::vector<LaserHit> LaserDevice::hits() const {
  const World& world = world_;
  const RobotIndex& r = world.scene().robot();
  const mjModel* m = world.model();
  const mjData* d = world.data();
  std::vector<LaserHit> found;
  const mjtByte groups[mjNGROUP] = {1, 1, 1, 1, 0, 0};  // not the device (4) nor helpers (5)
  const int b = r.laser_body;
  const Eigen::Vector3d dir = mj::toMat(d->xmat + 9 * b).col(1);
  for (int beam = 0; beam < beams_lit_; ++beam) {
    const int s = r.laser_site[beam];
    const mjtNum* origin = d->site_xpos + 3 * s;
    mjtNum vec[3];
    mj::fromVec(dir, vec);
    int geom = -1;
    const mjtNum distance = mj_ray(m, d, origin, vec, groups, 1, b, &geom);
    if (distance < 0 || geom < 0) continue;
    LaserHit hit;
    hit.beam = beam;
    hit.p_W = mj::toVec(origin) + distance * dir;
    hit.geom = geom;
    hit.body = m->geom_bodyid[geom];
    found.push_back(hit);
  }
  return found;
}

}  // namespace scooter::twin
