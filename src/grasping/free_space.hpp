#pragma once
// What the sensors saw free (the detector's occlusion reasoning; private to src/grasping).

#include <opencv2/core.hpp>

#include <Eigen/Core>
#include <vector>

#include "scooter/perception/point_cloud.hpp"

namespace scooter::grasping {

/// What the sensors saw free. Each sensor's depth image is rebuilt from the full cloud's points
/// (each keeps its pixel); a pixel without data takes the farthest depth of its 3 x 3
/// neighbours, so a dropout does not hide space (an edge pixel keeps its own depth). A
/// point is seen when some sensor's ray to it ends on a surface no nearer than the point (less a
/// noise margin); behind every surface that hides it, it may be the object's unseen part.
class FreeSpace {
 public:
  /// Only the pixels whose rays pass through the box [lo, hi] (where hands will be) are kept.
  FreeSpace(const perception::PointCloud& full, double margin_m, const Eigen::Vector3f& lo,
            const Eigen::Vector3f& hi);

  /// Whether there is calibration to reason with (cameras and pixels for every point).
  bool active() const { return active_; }
  /// Whether some sensor's ray to p_V ends on a surface no nearer than it (less the margin).
  bool seen(const Eigen::Vector3f& p_V) const;

 private:
  struct View {
    wire::Intrinsics k;
    Eigen::Matrix3f R_SV;
    Eigen::Vector3f t_V;
    cv::Mat far;         // the depth seen at each pixel, holes filled (0: nothing)
    int u0, v0, u1, v1;  // the part of the image that is filled
    float fx, fy, cx, cy;
  };
  std::vector<View> views_;
  float margin_;
  bool active_ = false;
};

}  // namespace scooter::grasping
