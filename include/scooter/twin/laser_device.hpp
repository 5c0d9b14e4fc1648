#pragma once
// The dual laser pointer the seated user holds: two parallel beams 3 cm apart along the device's
// +y (models/robot.xml, laser_pointer), a mocap body of its World (World::laser()).

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace scooter::twin {

class World;

/// Where a laser beam hit the scene.
struct LaserHit {
  int beam = 0;                                   // 0 or 1
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // hit point in the world
  int geom = -1;                                  // the geom it hit
  int body = -1;                                  // that geom's body
};

class LaserDevice {
 public:
  LaserDevice(const LaserDevice&) = delete;
  LaserDevice& operator=(const LaserDevice&) = delete;

  /// Places the device at origin_W pointing along direction_W with 0, 1 (aiming) or 2
  /// (confirming) beams lit (clamped to 0 .. 2), the user's arm holding it from the shoulder;
  /// positions recomputed (World::forward).
  void set(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, int beams_lit);
  /// Aims from the user's hand, held in `posture` (SeatedUser::handFor_W), at a world point (the
  /// beams are 3 cm apart: one lands beside it).
  void aimAt(const Eigen::Vector3d& target_W, int beams_lit, int posture = 0);
  /// Switches beams on or off (0, 1, 2) without moving the device.
  void setBeams(int beams_lit);
  int beamsLit() const { return beams_lit_; }
  /// Where beam 0 or 1 leaves the device, in the world (as last computed).
  Eigen::Vector3d beamOrigin_W(int beam) const;
  /// Ray-casts the lit beams against the scene (the laser device itself excluded).
  std::vector<LaserHit> hits() const;
  /// The first thing a beam from origin_W along direction_W meets, as hits() sees it (the
  /// device and the hand holding it excluded); nothing when it meets nothing.
  std::optional<LaserHit> castBeam(const Eigen::Vector3d& origin_W,
                                   const Eigen::Vector3d& direction_W) const;

 private:
  friend class World;
  explicit LaserDevice(World& world) : world_(world) {}
  void copyStateFrom(const LaserDevice& other) { beams_lit_ = other.beams_lit_; }

  World& world_;
  int beams_lit_ = 0;
};

}  // namespace scooter::twin
