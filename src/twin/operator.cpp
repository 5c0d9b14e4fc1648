#include "scooter/twin/operator.hpp"

#include <cmath>

namespace scooter::twin {

Operator::Operator(std::uint64_t seed, OperatorParams params) : params_(params), rng_(seed) {}

Aim Operator::aimAt(World& world, const std::string& object, int beams) {
  const SceneObject& target = world.scene().object(object);
  const Eigen::Isometry3d X_WO = world.objectPose(object);
  const Eigen::Vector3d half = target.spec.size_m / 2;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> jitter(0.0, params_.hand_jitter_deg * M_PI / 180.0);
  const Eigen::Vector3d hand = world.laserHandPosition_W();

  Aim aim;
  Eigen::Vector3d origin = hand, direction = Eigen::Vector3d::UnitY();
  for (aim.tries = 1; aim.tries <= params_.max_tries; ++aim.tries) {
    // A point a person would pick: near the middle of the object, wider on later tries.
    const double spread = std::min(1.0, 0.3 + 0.05 * aim.tries);
    const Eigen::Vector3d p_O(spread * 0.6 * half.x() * unit(rng_),
                              spread * 0.6 * half.y() * unit(rng_),
                              spread * 0.6 * half.z() * unit(rng_));
    aim.aimed_W = X_WO * p_O;
    // The hand's tremor tilts the device a little.
    direction = (aim.aimed_W - hand).normalized();
    const Eigen::Vector3d a = direction.unitOrthogonal(), b = direction.cross(a);
    direction = (direction + jitter(rng_) * a + jitter(rng_) * b).normalized();
    // The lit beam leaves the device beside its centre: shift the device so that beam runs
    // from the hand towards the chosen point, as a person correcting by eye does.
    world.setLaser(hand, direction, 1);
    Eigen::Vector3d offset = world.laserBeamOrigin_W(0) - hand;
    offset -= direction.dot(offset) * direction;
    origin = hand - offset;
    world.setLaser(origin, direction, 1);
    const auto hits = world.laserHits();
    if (hits.empty()) continue;
    aim.hit_W = hits.front().p_W;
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
