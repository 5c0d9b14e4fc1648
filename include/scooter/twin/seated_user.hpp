#pragma once
// The seated user: the person on the scooter's seat who holds the laser device (models/README.md,
// "The seated user": a men's 50th-percentile body). A value computed from where the scooter
// stands; it reads nothing else of the world.

#include <Eigen/Geometry>

namespace scooter::twin {

class SeatedUser {
 public:
  /// How many postures the hand has (handFor_W's `posture`: 0 .. kHandPostures - 1).
  static constexpr int kHandPostures = 64;

  /// The user on the seat of a scooter whose vehicle frame V is at X_WV in the world.
  explicit SeatedUser(const Eigen::Isometry3d& X_WV) : X_WV_(X_WV) {}

  /// The user's eyes (between them), in the world.
  Eigen::Vector3d eye_W() const;
  /// The user's left shoulder (the acromion), in the world.
  Eigen::Vector3d shoulder_W() const;
  /// Where the user's left hand holds the laser device to point at `target_W`, in one of
  /// kHandPostures (taken modulo kHandPostures). Posture 0: on the line from the eyes to the
  /// target, the pointing reach (0.60 m) from the shoulder: a person points along what they see.
  /// Then, sitting up, leaning forward, leaning forward and to the left, and to the right (16
  /// each): on the line from the leaning eyes, then at 15 places on the pointing arm's sphere
  /// about the leaning shoulder (straight ahead to out to the left, across to the right; level,
  /// below, above).
  Eigen::Vector3d handFor_W(const Eigen::Vector3d& target_W, int posture = 0) const;
  /// The hand at rest: pointing straight ahead at the floor 1.5 m ahead of the scooter.
  Eigen::Vector3d handAtRest_W() const;

 private:
  Eigen::Isometry3d X_WV_;
};

}  // namespace scooter::twin
