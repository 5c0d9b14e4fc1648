#include "scooter/perception/segmenter.hpp"

#include <pcl/ModelCoefficients.h>
#include <pcl/console/print.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/octree.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <utility>

#include "scooter/wire/validate.hpp"

namespace scooter::perception {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const PointCloud& cloud,
                                          const std::vector<int>& indices) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr out(new pcl::PointCloud<pcl::PointXYZ>);
  out->reserve(indices.size());
  for (int i : indices) {
    const auto& p = cloud.points_V[i];
    out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  return out;
}

/// The unsigned distance of the cloud's point i from the plane.
double distanceToPlane(const PointCloud& cloud, const Plane& plane, int i) {
  return std::abs(plane.signedDistance(cloud.points_V[i].cast<double>()));
}

/// The median of v (its upper median for an even size).
double medianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// removePlanes' state across its passes.
struct PlaneRemoval {
  std::vector<bool> keep;      // per point: false if removed (a plane's, the robot's, not finite)
  std::vector<int> remaining;  // the points seen beyond the robot and on no plane found yet
  std::vector<Plane> found;    // in order
  std::vector<Plane> slices;   // fitted, then left in as slices
  double keep_at_least = 0;    // a pass seeks no plane once remaining holds no more than this
  bool of_pool = false;        //   (or, with of_pool, once the pass's pool does)
};

/// The finite points not flagged as the robot's; keep[i] false for every other point.
std::vector<int> seenBeyondRobot(const PointCloud& cloud, const std::vector<bool>& robot,
                                 std::vector<bool>* keep) {
  std::vector<int> seen;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (cloud.points_V[i].allFinite() && (robot.empty() || !robot[i]))
      seen.push_back(static_cast<int>(i));
    else
      (*keep)[i] = false;
  return seen;
}

/// Refits a near-horizontal plane to the surface among its inliers (of `sample`): a few rounds of
/// least squares z = a x + b y + c over the inliers within three robust sigmas (1.4826 x the
/// median absolute deviation) of their median distance. RANSAC keeps the draw with the most
/// points in the band and PCL's refinement fits all of them, the feet of what stands there with
/// the surface: through the 108 cm table's top, seen from 6 cm above it, the plane came out
/// tilted by 2.5-3.3 degrees, which spreads the top's points across the band as evenly as a
/// slice through walls (max_band_spread) and left the surface in. Points of vertical things fill
/// the band evenly and stay in the fit, so a slice stays a slice.
void refitToSurface(const PointCloud& cloud, const std::vector<int>& sample,
                    const SegmenterParams& params, Plane* plane) {
  constexpr int kRounds = 3;
  std::vector<int> band;
  std::vector<double> distance;
  for (int round = 0; round < kRounds; ++round) {
    band.clear();
    distance.clear();
    for (int i : sample) {
      const double d = plane->signedDistance(cloud.points_V[i].cast<double>());
      if (std::abs(d) <= params.plane_distance_m) band.push_back(i), distance.push_back(d);
    }
    if (band.size() < 3) return;
    const double centre = medianOf(distance);
    std::vector<double> spread(distance.size());
    for (std::size_t k = 0; k < distance.size(); ++k) spread[k] = std::abs(distance[k] - centre);
    const double limit = 3 * 1.4826 * medianOf(spread);
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    int used = 0;
    for (std::size_t k = 0; k < band.size(); ++k) {
      if (std::abs(distance[k] - centre) > limit) continue;
      const Eigen::Vector3d p = cloud.points_V[band[k]].cast<double>();
      const Eigen::Vector3d row(p.x(), p.y(), 1.0);
      normal += row * row.transpose();
      rhs += row * p.z();
      ++used;
    }
    if (used < 3) return;
    const Eigen::Vector3d abc = normal.ldlt().solve(rhs);  // z = a x + b y + c
    if (!abc.allFinite()) return;
    const Eigen::Vector3d n(-abc.x(), -abc.y(), 1.0);
    plane->normal = n.normalized();
    plane->d = -abc.z() / n.norm();
  }
}

/// RANSAC's near-horizontal plane (|n| = 1, n.z > 0) through an even subsample of pool, if any.
std::optional<Plane> fitHorizontalPlane(const PointCloud& cloud, const std::vector<int>& pool,
                                        const SegmenterParams& params) {
  const size_t stride = std::max<size_t>(1, pool.size() / params.ransac_sample_points);
  std::vector<int> sample;
  for (size_t i = 0; i < pool.size(); i += stride) sample.push_back(pool[i]);
  pcl::SACSegmentation<pcl::PointXYZ> sac;  // deterministic: PCL seeds its sampler with a constant
  sac.setOptimizeCoefficients(true);
  sac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
  sac.setMethodType(pcl::SAC_RANSAC);
  sac.setAxis(Eigen::Vector3f::UnitZ());
  sac.setEpsAngle(params.plane_max_angle_deg * M_PI / 180.0);
  sac.setDistanceThreshold(params.plane_distance_m);
  sac.setMaxIterations(params.ransac_iterations);
  sac.setInputCloud(toPcl(cloud, sample));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  {
    // No plane left is an outcome here (the pass ends), not an error for the console.
    const pcl::console::VERBOSITY_LEVEL was = pcl::console::getVerbosityLevel();
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    sac.segment(inliers, coefficients);
    pcl::console::setVerbosityLevel(was);
  }
  if (inliers.indices.empty() || coefficients.values.size() != 4) return std::nullopt;

  Plane plane;
  plane.normal =
      Eigen::Vector3d(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  const double norm = plane.normal.norm();
  if (!(norm > 0)) return std::nullopt;
  plane.d = coefficients.values[3] / norm;
  plane.normal /= norm;
  if (plane.normal.z() < 0) {
    plane.normal = -plane.normal;
    plane.d = -plane.d;
  }
  if (params.refit_planes) refitToSurface(cloud, sample, params, &plane);
  // The optimised fit may tilt; hold it to the rule.
  if (std::acos(std::min(1.0, plane.normal.z())) > params.plane_max_angle_deg * M_PI / 180.0)
    return std::nullopt;
  return plane;
}

/// Moves the plane to its inliers' median distance and sets its noise_m, surface_m and band_m.
void measurePlaneNoise(const PointCloud& cloud, const std::vector<int>& on_plane,
                       const SegmenterParams& params, Plane* plane) {
  // Its noise, from an even sample of its inliers: the plane moved to their median distance
  // (objects' feet in the band pull a least-squares fit up) and their spread about it.
  std::vector<double> signed_distance;
  const size_t every = std::max<size_t>(1, on_plane.size() / 20000);
  for (size_t j = 0; j < on_plane.size(); j += every)
    signed_distance.push_back(plane->signedDistance(cloud.points_V[on_plane[j]].cast<double>()));
  const double centre = medianOf(signed_distance);
  for (double& x : signed_distance) x = std::abs(x - centre);
  plane->d -= centre;
  plane->noise_m = 1.4826 * medianOf(signed_distance);
  plane->surface_m = std::min(params.plane_distance_m, params.surface_sigmas * plane->noise_m);
  plane->band_m = params.plane_distance_m;
}

/// One pass of removePlanes: the planes RANSAC finds in pool, removed from the whole cloud.
void removePlanesFrom(std::vector<int>* pool, const PointCloud& cloud,
                      const SegmenterParams& params, PlaneRemoval* removal) {
  // RANSAC draws from `pool` (a subsample of it), the inliers are counted there and removed from
  // the whole cloud; `pool` loses each plane's points within two inlier distances (its surface's
  // noise beyond the band and the feet of what stands on it, which RANSAC would otherwise fit as
  // a second plane a few centimetres above it).
  const auto left = [&] {
    return static_cast<double>(removal->of_pool ? pool->size() : removal->remaining.size());
  };
  for (int k = 0; k < params.max_planes && pool->size() >= 3 && left() > removal->keep_at_least;
       ++k) {
    std::optional<Plane> plane = fitHorizontalPlane(cloud, *pool, params);
    if (!plane) return;
    std::size_t counted = 0;
    for (int i : *pool) counted += distanceToPlane(cloud, *plane, i) <= params.plane_distance_m;
    if (static_cast<int>(counted) < params.plane_min_inliers) return;

    // Inliers on the whole remaining cloud.
    std::vector<int> on_plane, off_plane;
    for (int i : removal->remaining)
      (distanceToPlane(cloud, *plane, i) <= params.plane_distance_m ? on_plane : off_plane)
          .push_back(i);
    plane->inliers = on_plane.size();
    measurePlaneNoise(cloud, on_plane, params, &*plane);
    // A slice through vertical things, not a surface: no plane left to remove here.
    if (plane->noise_m > params.max_band_spread * 1.4826 * params.plane_distance_m / 2)
      return removal->slices.push_back(*plane);
    for (int i : on_plane) removal->keep[i] = false;
    removal->remaining.swap(off_plane);
    removal->found.push_back(*plane);
    std::vector<int> rest;
    for (int i : *pool)
      if (distanceToPlane(cloud, *plane, i) > 2 * params.plane_distance_m) rest.push_back(i);
    pool->swap(rest);
  }
}

/// The remaining points in the crop box below below_V, beyond two inlier distances of each plane.
std::vector<int> poolBelowPoint(const PointCloud& cloud, const PlaneRemoval& removal,
                                const Eigen::Vector3d& below_V, const SegmenterParams& params) {
  const Eigen::Vector3f c = below_V.cast<float>();
  const float h = static_cast<float>(params.crop_half_extent_m);
  std::vector<int> under;
  for (int i : removal.remaining) {
    const Eigen::Vector3f d = cloud.points_V[i] - c;
    if (d.z() > 0 || (d.cwiseAbs().array() > h).any()) continue;
    bool near_found = false;
    for (const Plane& plane : removal.found)
      near_found = near_found || distanceToPlane(cloud, plane, i) <= 2 * params.plane_distance_m;
    if (!near_found) under.push_back(i);
  }
  return under;
}

}  // namespace

PointCloud select(const PointCloud& cloud, const std::vector<int>& indices) {
  PointCloud out;
  out.viewpoints_V = cloud.viewpoints_V;
  out.cameras = cloud.cameras;
  for (int i : indices) {
    out.points_V.push_back(cloud.points_V[i]);
    if (!cloud.sensor.empty()) out.sensor.push_back(cloud.sensor[i]);
    if (!cloud.pixel.empty()) out.pixel.push_back(cloud.pixel[i]);
  }
  return out;
}

Segmenter::Segmenter(SegmenterParams params) : params_(params) {
  auto positive = [](double v, const char* field) {
    wire::requirePositive(v, std::string("perception.segment.") + field);
  };

  positive(params_.plane_distance_m, "plane_distance_m");
  positive(params_.plane_max_angle_deg, "plane_max_angle_deg");
  positive(params_.cluster_tolerance_m, "cluster_tolerance_m");
  positive(params_.ball_radius_m, "ball_radius_m");
  positive(params_.crop_half_extent_m, "crop_half_extent_m");
  wire::requireInRange(params_.surface_sigmas, 0, 20, "perception.segment.surface_sigmas");
  wire::requireInRange(params_.max_band_spread, 0, 10, "perception.segment.max_band_spread");
  positive(params_.ransac_sample_points, "ransac_sample_points");
  positive(params_.ransac_iterations, "ransac_iterations");
  wire::requireInRange(params_.max_removed_fraction, 0, 1,
                       "perception.segment.max_removed_fraction");
  // The clustering grid (leaf = tolerance / 2) over the crop box must fit PCL's 32-bit indices.
  const double cells = std::pow(4 * params_.crop_half_extent_m / params_.cluster_tolerance_m, 3);
  if (cells > 1e9)
    throw std::invalid_argument(
        "perception.segment.crop_half_extent_m / cluster_tolerance_m = " +
        std::to_string(params_.crop_half_extent_m / params_.cluster_tolerance_m) +
        "; must stay under 250 (the clustering grid would overflow)");
  if (params_.plane_min_inliers < 3 || params_.min_cluster_points < 1 || params_.max_planes < 0)
    throw std::invalid_argument(
        "perception.segment: plane_min_inliers must be >= 3, min_cluster_points >= 1, "
        "max_planes >= 0");
}

std::vector<bool> Segmenter::removePlanes(const PointCloud& cloud, std::vector<Plane>* planes,
                                          const std::vector<bool>& robot,
                                          const Eigen::Vector3d* below_V,
                                          std::vector<Plane>* slices) const {
  if (!robot.empty() && robot.size() != cloud.size())
    throw std::invalid_argument("Segmenter: the robot mask has " + std::to_string(robot.size()) +
                                " flags for a cloud of " + std::to_string(cloud.size()) +
                                " points");
  PlaneRemoval removal;
  removal.keep.assign(cloud.size(), true);
  removal.remaining = seenBeyondRobot(cloud, robot, &removal.keep);
  // "We eliminate at most 70% of the points this way" (paper §6.1), read as PCL's plane
  // extraction loop does it: look for another plane while more than 30% of the cloud remains
  // (of what the sensors saw beyond the robot).
  removal.keep_at_least = (1.0 - params_.max_removed_fraction) * removal.remaining.size();

  // 1. Over the whole cloud: its largest planes (a room's floor, its tables).
  std::vector<int> everything = removal.remaining;
  removePlanesFrom(&everything, cloud, params_, &removal);
  // 2. Under the point of interest, in the crop box the cluster is cut from: what the object
  // stands on, which a room's floor and walls can hide from the first pass (a shelf's board
  // holding 15% of what remained gave RANSAC's 300 three-point draws about one chance in all of
  // them to land on it; left in, it joined the cup lying on it to the shelf). Not above the
  // point: there the object's own top would be a plane.
  // The paper's 70% holds here within the box: a small room's floor alone can be 70% of the
  // whole cloud, and a cabinet's top under the point was then never sought.
  if (below_V) {
    std::vector<int> under = poolBelowPoint(cloud, removal, *below_V, params_);
    removal.of_pool = true;
    removal.keep_at_least = (1.0 - params_.max_removed_fraction) * under.size();
    removePlanesFrom(&under, cloud, params_, &removal);
  }
  if (planes) planes->insert(planes->end(), removal.found.begin(), removal.found.end());
  if (slices) slices->insert(slices->end(), removal.slices.begin(), removal.slices.end());
  return std::move(removal.keep);
}

Segment Segmenter::compute(const PointCloud& cloud, const Eigen::Vector3d& laser_V,
                           const std::vector<bool>& robot) const {
  Segment segment;
  if (cloud.empty() || !laser_V.allFinite()) return segment;

  // 3. Horizontal planes out (the robot's own points with them).
  const std::vector<bool> keep =
      removePlanes(cloud, &segment.planes, robot, &laser_V, &segment.slices);
  for (const auto& plane : segment.planes) segment.plane_points_removed += plane.inliers;

  // 4. Euclidean clusters in a box around the laser point; the one holding the point nearest it.
  const Eigen::Vector3f laser = laser_V.cast<float>();
  const float h = static_cast<float>(params_.crop_half_extent_m);
  std::vector<int> crop;
  int nearest = -1;
  float nearest_d2 = std::numeric_limits<float>::max();
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (!keep[i]) continue;
    const Eigen::Vector3f d = cloud.points_V[i] - laser;
    if (std::abs(d.x()) > h || std::abs(d.y()) > h || std::abs(d.z()) > h) continue;
    if (d.squaredNorm() < nearest_d2) {
      nearest_d2 = d.squaredNorm();
      nearest = static_cast<int>(crop.size());
    }
    crop.push_back(static_cast<int>(i));
  }
  if (crop.empty()) return segment;

  // Clustering runs on a voxel grid of the crop (leaf = half the tolerance, so neighbours within
  // the tolerance stay neighbours) and each point takes its voxel's cluster: the same clusters at
  // a fraction of the radius searches on a dense five-sensor cloud.
  const auto pcl_crop = toPcl(cloud, crop);
  pcl::PointCloud<pcl::PointXYZ>::Ptr voxels(new pcl::PointCloud<pcl::PointXYZ>);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(params_.cluster_tolerance_m / 2);
  grid.setInputCloud(pcl_crop);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setSaveLeafLayout(true);
  grid.filter(*voxels);
  std::vector<int> voxel_of(crop.size());
  for (size_t j = 0; j < crop.size(); ++j) {
    const auto& p = (*pcl_crop)[j];
    voxel_of[j] = grid.getCentroidIndexAt(grid.getGridCoordinates(p.x, p.y, p.z));
  }

  // The cluster is the connected component of the laser's voxel in the graph "within the
  // tolerance": grown from that voxel alone by the octree's radius searches (about 3x faster than a
  // kd-tree's here). pcl::EuclideanClusterExtraction finds the same component, but grows every
  // other one in the crop too (the table's rim, the neighbours, the wall), most of the searches.
  pcl::search::Octree<pcl::PointXYZ> tree(2 * params_.cluster_tolerance_m);
  tree.setInputCloud(voxels);
  const int nearest_voxel = voxel_of[nearest];
  std::vector<char> in_cluster(voxels->size(), 0);
  if (nearest_voxel >= 0) {
    const float radius =
        static_cast<float>(params_.cluster_tolerance_m);  // as PCL's extraction passes it
    std::vector<int> frontier{nearest_voxel}, found;
    std::vector<float> distances;
    in_cluster[nearest_voxel] = 1;
    while (!frontier.empty()) {
      const int v = frontier.back();
      frontier.pop_back();
      tree.radiusSearch((*voxels)[v], radius, found, distances);
      for (int n : found)
        if (!in_cluster[n]) in_cluster[n] = 1, frontier.push_back(n);
    }
  }
  std::vector<int> members;
  for (size_t j = 0; j < crop.size(); ++j)
    if (voxel_of[j] >= 0 && in_cluster[voxel_of[j]]) members.push_back(crop[j]);
  segment.cluster_points = members.size();
  if (static_cast<int>(members.size()) >= params_.min_cluster_points) segment.indices = members;

  // 5. Too small: every (non-plane) point within the ball around the laser point.
  if (segment.indices.empty()) {
    segment.ball_fallback = true;
    const float r2 = static_cast<float>(params_.ball_radius_m * params_.ball_radius_m);
    for (int i : crop)
      if ((cloud.points_V[i] - laser).squaredNorm() <= r2) segment.indices.push_back(i);
  }
  // 6. The target grown back down into the plane bands: its points there stand above the
  // surface (by more than the surface's noise) and within the clustering tolerance of it.
  if (params_.regrow_in_band && !segment.ball_fallback && !segment.planes.empty())
    regrow(cloud, keep, robot, laser, &segment);
  std::sort(segment.indices.begin(), segment.indices.end());
  return segment;
}

void Segmenter::regrow(const PointCloud& cloud, const std::vector<bool>& keep,
                       const std::vector<bool>& robot, const Eigen::Vector3f& laser,
                       Segment* segment) const {
  const float h = static_cast<float>(params_.crop_half_extent_m);
  const auto inCrop = [&](const Eigen::Vector3f& p) {
    const Eigen::Vector3f d = p - laser;
    return std::abs(d.x()) <= h && std::abs(d.y()) <= h && std::abs(d.z()) <= h;
  };
  // The height above the plane whose band holds p, or nothing.
  const auto heightInBand = [&](const Eigen::Vector3f& p) -> std::optional<double> {
    for (const Plane& plane : segment->planes) {
      const double above = plane.signedDistance(p.cast<double>());
      if (std::abs(above) <= params_.plane_distance_m) return above - plane.surface_m;
    }
    return std::nullopt;
  };
  // The cluster's footprint: its points' cells (half the tolerance) across the vertical. A point
  // in the band joins only under it (the cell or a neighbour): the walls of the target go down,
  // a touching neighbour's feet stay out.
  const double cell = params_.cluster_tolerance_m / 2;
  const auto key = [&](double x, double y) {
    return (static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(x / cell))) << 32) ^
           (static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(y / cell))) &
            0xffffffffu);
  };
  std::unordered_set<std::uint64_t> footprint;
  for (int i : segment->indices)
    footprint.insert(key(cloud.points_V[i].x(), cloud.points_V[i].y()));
  const auto underTarget = [&](const Eigen::Vector3f& p) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        if (footprint.count(key(p.x() + dx * cell, p.y() + dy * cell))) return true;
    return false;
  };
  std::vector<int> band;  // removed points in the crop above their plane's surface, under it
  for (size_t i = 0; i < cloud.size(); ++i) {
    if (keep[i] || (!robot.empty() && robot[i]) || !cloud.points_V[i].allFinite() ||
        !inCrop(cloud.points_V[i]))
      continue;
    const std::optional<double> above = heightInBand(cloud.points_V[i]);
    if (above && *above > 0 && underTarget(cloud.points_V[i])) band.push_back(static_cast<int>(i));
  }
  if (band.empty()) return;
  const auto band_pcl = toPcl(cloud, band);
  pcl::search::Octree<pcl::PointXYZ> tree(2 * params_.cluster_tolerance_m);
  tree.setInputCloud(band_pcl);
  const float radius = static_cast<float>(params_.cluster_tolerance_m);
  std::vector<char> taken(band.size(), 0);
  std::vector<int> frontier, found;
  std::vector<float> distances;
  // Seeds: the cluster's points within the tolerance of the band's top.
  const double top = params_.plane_distance_m + params_.cluster_tolerance_m;
  std::vector<int> seeds;
  for (int i : segment->indices)
    for (const Plane& plane : segment->planes) {
      const double above = plane.signedDistance(cloud.points_V[i].cast<double>());
      if (above > 0 && above <= top) {
        seeds.push_back(i);
        break;
      }
    }
  const auto grow = [&](const Eigen::Vector3f& p) {
    tree.radiusSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), radius, found, distances);
    for (int n : found)
      if (!taken[n]) taken[n] = 1, frontier.push_back(n);
  };
  for (int i : seeds) grow(cloud.points_V[i]);
  while (!frontier.empty()) {
    const int n = frontier.back();
    frontier.pop_back();
    grow(cloud.points_V[band[n]]);
  }
  for (size_t n = 0; n < band.size(); ++n)
    if (taken[n]) segment->indices.push_back(band[n]), ++segment->regrown_points;
}

std::optional<Plane> supportBelow(const std::vector<Plane>& planes, const Eigen::Vector3d& p_V,
                                  double max_gap_m) {
  std::optional<Plane> best;
  double best_z = std::nan("");
  for (const Plane& plane : planes) {
    if (plane.normal.z() <= 0) continue;
    const double z = plane.heightAt(p_V.x(), p_V.y());
    if (z <= p_V.z() && z >= p_V.z() - max_gap_m && !(z <= best_z)) best_z = z, best = plane;
  }
  return best;
}

double supportHeightBelow(const std::vector<Plane>& planes, const Eigen::Vector3d& p_V,
                          double max_gap_m) {
  const std::optional<Plane> plane = supportBelow(planes, p_V, max_gap_m);
  if (!plane) return std::nan("");
  return plane->heightAt(p_V.x(), p_V.y());
}

}  // namespace scooter::perception
