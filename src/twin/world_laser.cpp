// twin::World: the dual laser pointer (where the user holds it, what its beams hit).
#include "scooter/twin/world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "mj_convert.hpp"
#include "scooter/twin/midphase.hpp"

namespace scooter::twin {

using wire::ArmVector;

// ---- laser --------------------------------------------------------------------------------------

Eigen::Vector3d World::laserHandPosition_W() const {
  // The seated user's left hand, reaching forward beside the left sensor post: from there the beams
  // clear the handlebar, the basket and the arm in its home pose on the right.
  return X_WV() * Eigen::Vector3d(-0.46, 0.56, 1.10);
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
  beams_lit_ = std::clamp(beams_lit, 0, 2);
  forward();
}

void World::aimLaserAt(const Eigen::Vector3d& target_W, int beams_lit) {
  const Eigen::Vector3d hand = laserHandPosition_W();
  setLaser(hand, target_W - hand, beams_lit);
}

void World::setLaserBeams(int beams_lit) { beams_lit_ = std::clamp(beams_lit, 0, 2); }

Eigen::Vector3d World::laserBeamOrigin_W(int beam) const {
  return mj::toVec(data_->site_xpos + 3 * scene_->robot().laser_site.at(beam));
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
