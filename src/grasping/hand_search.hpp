#pragma once
// Steps 5-8 of the detector for one seed and one hand orientation (private to src/grasping):
// the hand placed at each lateral step across the closing direction, pushed in along the
// approach while it stays free, centred on what lies between the fingers, checked for width and
// (with calibration) for fingers in space a sensor saw free.

#include <Eigen/Core>
#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "free_space.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "unseen_estimate.hpp"

namespace scooter::grasping {

/// The surface the object stands on, in a hand's frame: the height above it of a point p_H of
/// the hand is h0 + m . p_H (m: the plane's normal in hand axes, h0: the seed's height).
struct SupportInHand {
  Eigen::Vector3f m;
  float h0 = 0;
  float clearance = 0;  // the hand stays at least this above it
};

class HandSearch {
 public:
  /// `seed`: the seed point (V); R_VH: the hand's orientation (columns approach, closing, axis);
  /// `obstacles` and `object`: the full cloud's and the segment's points near the seed, relative
  /// to it (V axes), `object_normals` the latter's normals; `occlusion`: reason with `free_space`
  /// and, where given, `unseen` (what the unseen space holds) and `far_side` (the target's unseen
  /// far side, relative to the seed: it counts in the width).
  HandSearch(const DetectorParams& params, const FreeSpace& free_space, bool occlusion,
             const Eigen::Vector3f& seed, const Eigen::Matrix3f& R_VH,
             const std::vector<Eigen::Vector3f>& obstacles,
             const std::vector<Eigen::Vector3f>& object,
             const std::vector<Eigen::Vector3f>& object_normals,
             std::optional<SupportInHand> support = std::nullopt,
             const UnseenEstimate* unseen = nullptr,
             const std::vector<Eigen::Vector3f>& far_side = {});

  /// The candidate with the hand at lateral step `l` (of params.lateral_steps across the
  /// opening), or nothing when the hand does not fit there.
  std::optional<Candidate> at(int l) const;

 private:
  /// The nearest obstacle along the approach over the bins overlapping [y0, y1] (a bin counts if
  /// any part of it does: conservative by at most one bin).
  float rangeMin(const std::vector<float>& table, float y0, float y1) const;
  /// How deep the fingertips of a hand centred at y = c, open fully, may go along the approach:
  /// `start` where they first meet a point between or under them, `cloud` the deepest position
  /// free of the cloud, `support` the deepest keeping the clearance above the support.
  struct Depth {
    float start = 0, cloud = 0, support = std::numeric_limits<float>::infinity();
    float limit() const { return std::min(cloud, support); }
  };
  Depth depth(float c) const;
  /// The object points between the fingers for a hand at y = c with its tips at `tip`; [ymin,
  /// ymax] spans them and the far side's estimate there.
  int closingRegion(float c, float tip, float* ymin, float* ymax) const;
  /// Samples over each finger's cross-section (inner and outer face by three heights) from its
  /// tip back through its final place and the approach sweep, each seen free or, with an
  /// estimate of the unseen space, outside it.
  bool fingersFree(float c, float tip) const;
  /// The fraction of the slab just inside a jaw's contact (8 mm from the outermost point between
  /// the fingers towards the other jaw), over the fingers' depth and height, that no sensor saw:
  /// high where the jaw's surface lies hidden under a seen face (a box's far face below its
  /// top), low where the jaw closes through seen free space onto an edge.
  float hiddenFraction(float y_contact, float toward, float tip) const;
  /// The lowest height above the support of the fingers (from their tips back through the
  /// approach sweep) and the palm, for a hand at y = c with its tips at `tip`.
  float supportHeight(float c, float tip) const;

  static constexpr float kBin = 0.001f;  // the obstacle tables' bins across the closing direction

  const DetectorParams& params_;
  const FreeSpace& free_space_;
  const bool occlusion_;
  const Eigen::Vector3f seed_;
  const Eigen::Matrix3f R_VH_, R_HV_;
  const float half_open_, fw_, fz_, hd_, tip_ahead_, py_;
  std::vector<Eigen::Vector3f> object_H_;    // the object's points, hand axes
  std::vector<Eigen::Vector3f> far_side_H_;  // its unseen far side, estimated
  const UnseenEstimate* unseen_;
  const std::vector<Eigen::Vector3f>& object_normals_;  // their normals, V axes
  float y_extent_;
  int bins_;
  std::vector<float> finger_min_, palm_min_;  // nearest obstacle along the approach, per bin
  std::optional<SupportInHand> support_;
};

}  // namespace scooter::grasping
