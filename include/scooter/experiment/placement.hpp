#pragma once
// Seeded random placement of objects on a surface, at least a gap apart (paper §8.1: random
// positions at least 2 cm from each other).

#include <random>
#include <string>
#include <vector>

#include "scooter/twin/world.hpp"

namespace scooter::experiment {

struct Placement {
  std::string object;
  double x_m = 0, y_m = 0, yaw_rad = 0;  // in the surface's frame
};

/// Positions for `objects` on `surface`, each footprint's bounding circle at least gap_m from the
/// others and inside the surface with a margin; `front_band_m` > 0 keeps the centres within that
/// depth of the surface's front edge (its -y side, where the scooter parks). Throws
/// std::runtime_error if they do not fit.
std::vector<Placement> randomPlacements(const twin::SceneModel& scene, const twin::Surface& surface,
                                        const std::vector<std::string>& objects, double gap_m,
                                        std::mt19937_64& rng, double front_band_m = 0);

/// Two objects next to each other along the surface's x (left and right as seen from a scooter
/// parked at its front), each yawed at random, their footprints' boxes a random gap in
/// [min_gap_m, max_gap_m] apart, the pair at a random place on the surface (paper §8.4). Throws
/// std::runtime_error if the pair does not fit.
std::vector<Placement> sideBySidePlacements(const twin::SceneModel& scene,
                                            const twin::Surface& surface, const std::string& left,
                                            const std::string& right, double min_gap_m,
                                            double max_gap_m, std::mt19937_64& rng);

/// Lays an object placed on `surface` on its side where it stands: turned a quarter about its x
/// axis (its y axis up), resting on the surface (8.3's lying objects, perceive --lying, hold).
void layOnSide(twin::World& world, const std::string& object, const twin::Surface& surface);

/// The surface whose centre is nearest the robot's vehicle frame origin.
const twin::Surface& nearestSurface(const twin::World& world);

}  // namespace scooter::experiment
