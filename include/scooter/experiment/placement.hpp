#pragma once
// Seeded random placement of objects on a surface, at least a gap apart (paper §8.1: random
// positions at least 2 cm from each other).

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "scooter/twin/world.hpp"

namespace scooter::experiment {

struct Placement {
  std::string object;
  double x_m = 0, y_m = 0, yaw_rad = 0;  // in the surface's frame
};

/// Positions for `objects` on `surface`, in their order, each footprint's bounding circle at least
/// gap_m from the others and inside the surface with a 3 cm margin; `front_band_m` > 0 keeps the
/// centres within that depth of the surface's front edge (its -y side, where the scooter parks).
/// An object that does not fit (alone, or beside those placed before it in 2000 draws) is left
/// out: the result holds fewer (notPlaced names them). An empty result is no error.
std::vector<Placement> randomPlacements(const twin::SceneModel& scene, const twin::Surface& surface,
                                        const std::vector<std::string>& objects, double gap_m,
                                        std::mt19937_64& rng, double front_band_m = 0);

/// The `objects` that `placed` does not hold, in their order (empty: all placed).
std::vector<std::string> notPlaced(const std::vector<std::string>& objects,
                                   const std::vector<Placement>& placed);

/// Before the first trial: each of `objects` can stand on `surface` alone at any yaw, as
/// randomPlacements places it (its footprint's bounding circle 3 cm inside the edges), so that
/// every trial holds at least its first object. Throws std::runtime_error naming the scene
/// `file`, the surface site and its size, the object and its footprint, then `why` (which
/// protocol puts what there).
void checkSurfaceHolds(const twin::SceneModel& scene, const std::filesystem::path& file,
                       const twin::Surface& surface, const std::vector<std::string>& objects,
                       const std::string& why);

/// The same for sideBySidePlacements: any two of `objects`, at any yaws and up to max_gap_m
/// apart, fit side by side on `surface` (checked on the two widest). Throws std::runtime_error
/// naming the file, the site, both objects and `why`.
void checkSurfaceHoldsPair(const twin::SceneModel& scene, const std::filesystem::path& file,
                           const twin::Surface& surface, const std::vector<std::string>& objects,
                           double max_gap_m, const std::string& why);

/// Two objects next to each other along the surface's x (left and right as seen from a scooter
/// parked at its front), each yawed at random, their footprints' boxes a random gap in
/// [min_gap_m, max_gap_m] apart, the pair at a random place on the surface (paper §8.4). Throws
/// std::runtime_error if the pair does not fit (checkSurfaceHoldsPair, before the first trial,
/// rules that out).
std::vector<Placement> sideBySidePlacements(const twin::SceneModel& scene,
                                            const twin::Surface& surface, const std::string& left,
                                            const std::string& right, double min_gap_m,
                                            double max_gap_m, std::mt19937_64& rng);

/// Lays an object placed on `surface` on its side where it stands: turned a quarter about its x
/// axis (its y axis up), resting on the surface (8.3's lying objects, perceive --lying, hold).
void layOnSide(twin::World& world, const std::string& object, const twin::Surface& surface);

/// The surface whose centre is nearest the robot's vehicle frame origin.
const twin::Surface& nearestSurface(const twin::World& world);
/// The surface whose centre is nearest p_W (x, y in the world frame): the one a protocol uses for
/// a scooter standing there.
const twin::Surface& nearestSurface(const twin::SceneModel& scene, const Eigen::Vector2d& p_W);

}  // namespace scooter::experiment
