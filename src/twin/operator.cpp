#include "scooter/twin/operator.hpp"

#include <cmath>

namespace scooter::twin {

bool canPoint(World& world, const Eigen::Vector3d& p_W, const std::string& object) {
  const int lit = world.laserBeamsLit();
  std::vector<Eigen::Vector3d> aims{p_W};
  int body = -1;
  if (!object.empty()) {
    const SceneObject& o = world.scene().object(object);
    body = o.body;
    const Eigen::Isometry3d X_WO = world.objectPose(object);
    const Eigen::Vector3d half = 0.5 * o.spec.size_m;
    aims = {X_WO.translation()};
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(-0.3, 0, 0), Eigen::Vector3d(0, 0.3, 0),
                                     Eigen::Vector3d(0, -0.3, 0), Eigen::Vector3d(0, 0, 0.3)})
      aims.push_back(X_WO * Eigen::Vector3d(d.cwiseProduct(half)));
  }
  bool reaches = false;
  for (const auto& aim : aims) {
    world.aimLaserAt(aim, 1);
    const auto hits = world.laserHits();
    reaches = !hits.empty() && (body >= 0 ? hits.front().body == body : (hits.front().p_W - aim).norm() < 0.02);
    if (reaches) break;
  }
  world.setLaserBeams(lit);
  return reaches;
}

Operator::Operator(std::uint64_t seed, OperatorParams params) : params_(params), rng_(seed) {}

std::vector<LaserHit> Operator::point(World& world, const Eigen::Vector3d& aimed_W,
                                      std::normal_distribution<double>& jitter, Eigen::Vector3d* origin,
                                      Eigen::Vector3d* direction) {
  const Eigen::Vector3d hand = world.laserHandPosition_W();
  // The hand's tremor tilts the device a little.
  Eigen::Vector3d d = (aimed_W - hand).normalized();
  const Eigen::Vector3d a = d.unitOrthogonal(), b = d.cross(a);
  d = (d + jitter(rng_) * a + jitter(rng_) * b).normalized();
  // The lit beam leaves the device beside its centre: shift the device so that beam runs from
  // the hand towards the chosen point, as a person correcting by eye does.
  world.setLaser(hand, d, 1);
  Eigen::Vector3d offset = world.laserBeamOrigin_W(0) - hand;
  offset -= d.dot(offset) * d;
  *origin = hand - offset;
  *direction = d;
  world.setLaser(*origin, d, 1);
  return world.laserHits();
}

Aim Operator::aimAtSpot(World& world, const Eigen::Vector3d& spot_W, double radius_m, int beams) {
  std::normal_distribution<double> jitter(0.0, params_.hand_jitter_deg * M_PI / 180.0);
  Aim aim;
  aim.aimed_W = spot_W;
  Eigen::Vector3d origin = world.laserHandPosition_W(), direction = Eigen::Vector3d::UnitY();
  for (aim.tries = 1; aim.tries <= params_.max_tries; ++aim.tries) {
    const auto hits = point(world, spot_W, jitter, &origin, &direction);
    if (hits.empty()) continue;
    aim.hit_W = hits.front().p_W;
    aim.hit_geom = world.geomName(hits.front().geom);
    if ((aim.hit_W - spot_W).norm() <= radius_m) {
      aim.on_target = true;
      break;
    }
  }
  aim.tries = std::min(aim.tries, params_.max_tries);
  world.setLaser(origin, direction, beams);
  return aim;
}

Aim Operator::aimAt(World& world, const std::string& object, int beams) {
  const SceneObject& target = world.scene().object(object);
  const Eigen::Isometry3d X_WO = world.objectPose(object);
  const Eigen::Vector3d half = target.spec.size_m / 2;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> jitter(0.0, params_.hand_jitter_deg * M_PI / 180.0);

  Aim aim;
  Eigen::Vector3d origin = world.laserHandPosition_W(), direction = Eigen::Vector3d::UnitY();
  for (aim.tries = 1; aim.tries <= params_.max_tries; ++aim.tries) {
    // A point a person would pick: near the middle of the object, wider on later tries.
    const double spread = std::min(1.0, 0.3 + 0.05 * aim.tries);
    const Eigen::Vector3d p_O(spread * 0.6 * half.x() * unit(rng_),
                              spread * 0.6 * half.y() * unit(rng_),
                              spread * 0.6 * half.z() * unit(rng_));
    aim.aimed_W = X_WO * p_O;
    const auto hits = point(world, aim.aimed_W, jitter, &origin, &direction);
    if (hits.empty()) continue;
    aim.hit_W = hits.front().p_W;
    aim.hit_geom = world.geomName(hits.front().geom);
    if (hits.front().body == target.body) {
      aim.on_target = true;
      break;
    }
  }
  aim.tries = std::min(aim.tries, params_.max_tries);
  world.setLaser(origin, direction, beams);
  return aim;
}

}  // namespace scooter::twin
