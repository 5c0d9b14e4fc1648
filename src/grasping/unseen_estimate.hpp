#pragma once
// What lies where no sensor saw (the detector's occlusion reasoning, with FreeSpace; private to
// src/grasping): the target's unseen part and the space around it, estimated from what was seen,
// as shape-completion grasp planners do (Bohg et al. 2011, "Mind the gap": the seen surface
// mirrored about a plane across the view; Varley et al. 2017 complete the same way by learning).

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "free_space.hpp"
#include "scooter/perception/segmenter.hpp"

namespace scooter::grasping {

/// Space no sensor saw is taken as filled where it is part of some seen thing, as estimated:
/// - below a seen surface, down to where a sensor saw free space (or the support): objects
///   stand on the support; a board seen from below does not extend down, as the sensors saw
///   under it;
/// - the target's far side: its seen surface mirrored about a plane across the horizontal view
///   direction, at the middle of its seen depth or, where it is seen from below its top and
///   shallower than wide, half its width behind its front (a thing is taken as deep as it is
///   wide: a cylinder's hidden half, a box seen only from its front); each seen point is swept
///   back to its mirror image along the view (until a sample some sensor saw free) and down to
///   the support.
/// Everything else unseen and above the support is empty: a finger may enter it.
class UnseenEstimate {
 public:
  /// `target`: the segment's points; `obstacles`: the full cloud near it, without the support's
  /// surface; `view_from`: where the target was seen from (its sensors' mean optical centre).
  UnseenEstimate(const FreeSpace& free_space, const perception::Plane& support,
                 const std::vector<Eigen::Vector3f>& target,
                 const std::vector<Eigen::Vector3f>& obstacles, const Eigen::Vector3f& view_from);

  /// Whether p_V lies within the estimate (within one cell of a filled column part).
  bool filled(const Eigen::Vector3f& p_V) const;
  /// The target's far side as estimated (the mirror images, where unseen): its width counts.
  const std::vector<Eigen::Vector3f>& farSide() const { return far_side_; }

 private:
  /// (u, v) on the support, h above it.
  Eigen::Vector3f plane(const Eigen::Vector3f& p_V) const;
  Eigen::Vector3f vehicle(const Eigen::Vector3f& uvh) const;
  /// The cell of (u, v), or -1 outside the grid.
  int cell(float u, float v) const;
  void fill(float u, float v, float h0, float h1);
  /// The lowest height below p_V (above the support) down to which no sensor saw free space.
  float hiddenBelow(const Eigen::Vector3f& p_V, float h) const;

  static constexpr float kCell = 0.005f;
  const FreeSpace& free_space_;
  Eigen::Vector3f up_, e1_, e2_, origin_;
  float u0_ = 0, v0_ = 0;
  int nu_ = 0, nv_ = 0;
  std::vector<std::vector<std::pair<float, float>>> columns_;  // per cell: filled height ranges
  std::vector<Eigen::Vector3f> far_side_;
};

}  // namespace scooter::grasping
