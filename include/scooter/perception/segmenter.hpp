#pragma once
// Steps 3 and 4 of perception (paper §5.3, DESIGN §3 "Preprocessing"): remove the roughly
// horizontal planes (tables, shelves, floor) with RANSAC, then keep the Euclidean cluster nearest
// the laser point; a cluster under min_cluster_points gives way to every point within
// ball_radius_m of the laser point.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "scooter/perception/point_cloud.hpp"

namespace scooter::perception {

struct SegmenterParams {
  double plane_distance_m = 0.015;    // RANSAC inlier distance
  double plane_max_angle_deg = 5;     // a plane's normal at most this far from vertical
  int plane_min_inliers = 13000;      // a plane is removed only with this many inliers
  double max_removed_fraction = 0.7;  // no new plane is sought once this much is removed
  int max_planes = 5;  // per pass of removePlanes (the whole cloud's, then the crop's)
  int ransac_sample_points = 20000;  // RANSAC fits on an even subsample (speed); inliers are
                                     //   then counted and removed on the whole cloud
  int ransac_iterations = 300;
  double cluster_tolerance_m = 0.005;  // Euclidean clustering
  int min_cluster_points = 500;
  double ball_radius_m = 0.1;       // the fallback
  double crop_half_extent_m = 0.3;  // clustering runs in this box around the laser point
                                    //   (every catalogue object fits in it)
  // A removed plane's surface: its points within surface_sigmas of its noise (the inliers'
  // spread about it, measured on each plane). The band above that, up to plane_distance_m, is
  // what stands on the plane: with regrow_in_band the target's cluster grows back down into it
  // (its points there within cluster_tolerance_m of it), so that an object 22 mm tall keeps more
  // than the 7 mm the paper's 15 mm band leaves.
  double surface_sigmas = 3;
  bool regrow_in_band = true;
  // A surface's inliers crowd about it (the sensors' depth noise); RANSAC's near-horizontal
  // planes through walls, a shelf's back and the objects' sides fill the band evenly (a spread
  // of 1.4826 x plane_distance_m / 2, 11 mm for the paper's 15 mm). A plane is removed only if
  // its inliers' spread (noise_m) is under this fraction of that even band's.
  double max_band_spread = 0.75;
  // RANSAC's plane refitted to the surface among its inliers (robust least squares) before its
  // spread is measured; off: PCL's least-squares refinement over the whole band alone.
  bool refit_planes = true;
};

/// A removed plane: n . p + d = 0 in the vehicle frame, |n| = 1, n.z > 0, through the median of
/// its inliers' distances (so that objects' feet in its band do not lift it).
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double d = 0;
  size_t inliers = 0;
  double noise_m = 0;    // the inliers' spread about it: 1.4826 x their distances' median
                         //   absolute deviation (the sensors' depth noise, their disagreement)
  double surface_m = 0;  // points within this of it are its surface (surface_sigmas x noise_m,
                         //   at most the inlier distance)
  double band_m = 0;     // its inlier distance, about the fitted plane before the move to the
                         //   median (what it removed lies within this plus the move)
  double signedDistance(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  /// Its height at (x, y) in the vehicle frame (n.z > 0).
  double heightAt(double x, double y) const {
    return -(d + normal.x() * x + normal.y() * y) / normal.z();
  }
};

struct Segment {
  std::vector<int> indices;  // into the input cloud
  bool ball_fallback = false;
  size_t cluster_points = 0;  // size of the nearest cluster (before any fallback)
  std::vector<Plane> planes;  // removed, in order
  std::vector<Plane> slices;  // fitted but left in: spread through their band as a slice through
                              //   vertical things is (max_band_spread), each pass's last
  size_t plane_points_removed = 0;
  size_t regrown_points = 0;  // of indices: the target's points taken back from the plane bands
};

class Segmenter {
 public:
  explicit Segmenter(SegmenterParams params = {});
  /// Removes planes, then segments around laser_V. An empty cloud or a non-finite laser point
  /// gives an empty segment (never an exception). `robot` (empty, or one flag per point) marks
  /// the robot's own points (its self filter, e.g. motion::CollisionWorld::robotPoints): they
  /// are no plane's and no segment's, as if the sensors had not seen them. The scooter's flat
  /// parts otherwise make planes of their own whose band cuts through objects at their height.
  Segment compute(const PointCloud& cloud, const Eigen::Vector3d& laser_V,
                  const std::vector<bool>& robot = {}) const;
  const SegmenterParams& params() const { return params_; }
  /// Step 3 alone: keep[i] is false for points on removed planes (and for the robot's). RANSAC
  /// draws from the whole cloud first; with `below_V` (the point of interest), then from the
  /// crop box around it, below it (the 70% held within the box): each plane found is removed
  /// from the whole cloud. `slices`, if given, gets the planes fitted but left in (a pass's last).
  std::vector<bool> removePlanes(const PointCloud& cloud, std::vector<Plane>* planes,
                                 const std::vector<bool>& robot = {},
                                 const Eigen::Vector3d* below_V = nullptr,
                                 std::vector<Plane>* slices = nullptr) const;

 private:
  void regrow(const PointCloud& cloud, const std::vector<bool>& keep,
              const std::vector<bool>& robot, const Eigen::Vector3f& laser, Segment* segment) const;
  SegmenterParams params_;
};

/// The height of the removed plane an object stands on: the highest plane under p_V (at its x, y)
/// no higher than p_V and at most max_gap_m below it; NaN if there is none. The segment stops a
/// plane's inlier distance above it, so its lowest point is not the surface.
double supportHeightBelow(const std::vector<Plane>& planes, const Eigen::Vector3d& p_V,
                          double max_gap_m);
/// That plane itself (the surface the object stands on), or nothing.
std::optional<Plane> supportBelow(const std::vector<Plane>& planes, const Eigen::Vector3d& p_V,
                                  double max_gap_m);

/// The points of a cloud at the given indices (viewpoints kept).
PointCloud select(const PointCloud& cloud, const std::vector<int>& indices);

}  // namespace scooter::perception
