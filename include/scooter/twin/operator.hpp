#pragma once
// The simulated expert user (DESIGN §1): a person sees the object, so the operator aims with
// ground truth. It points the laser from its hand at a visible point of the target, with a
// seeded angular jitter of the hand, as a person holding a pointer would.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "scooter/twin/world.hpp"

namespace scooter::twin {

struct OperatorParams {
  double hand_jitter_deg = 0.4;  // standard deviation of the aiming direction
  int max_tries = 40;            // re-aims until the lit beam lands on the target
};

struct Aim {
  bool on_target = false;
  Eigen::Vector3d aimed_W = Eigen::Vector3d::Zero();  // the point the user meant
  Eigen::Vector3d hit_W = Eigen::Vector3d::Zero();    // where the first beam landed
  std::string hit_geom;                               // on what (nothing: into the void)
  int tries = 0;
};

/// Whether the user, from where the scooter stands, can point the beam at `p_W`: its first hit
/// is on `object`'s body when one is named (the centre or one of a few points around it a person
/// would aim at), else within 2 cm of p_W. No jitter; the lit beams are left as they were.
bool canPoint(World& world, const Eigen::Vector3d& p_W, const std::string& object = "");

class Operator {
 public:
  explicit Operator(std::uint64_t seed, OperatorParams params = {});
  /// Aims the first beam at a visible point of `object` and lights `beams` (1 aiming, 2
  /// confirming; the second beam lands where the device's geometry puts it). If the beam cannot
  /// be made to land on the object in max_tries, the last aim stays and on_target is false.
  Aim aimAt(World& world, const std::string& object, int beams);
  /// Aims the first beam at a spot on a surface (a place tag); on target when it lands within
  /// radius_m of it.
  Aim aimAtSpot(World& world, const Eigen::Vector3d& spot_W, double radius_m, int beams);

 private:
  /// Points the device from the hand at a point, with the hand's jitter; what the lit beam hits.
  std::vector<LaserHit> point(World& world, const Eigen::Vector3d& aimed_W, std::normal_distribution<double>& jitter,
                              Eigen::Vector3d* origin, Eigen::Vector3d* direction);

  OperatorParams params_;
  std::mt19937_64 rng_;
};

}  // namespace scooter::twin
