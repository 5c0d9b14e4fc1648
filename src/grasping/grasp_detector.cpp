#include "scooter/grasping/grasp_detector.hpp"

#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>

#include "free_space.hpp"
#include "hand_search.hpp"
#include "local_frame.hpp"
#include "scooter/wire/validate.hpp"
#include "unseen_estimate.hpp"

#include "numeric.hpp"

namespace scooter::grasping {
namespace {

/// A point's 10 um cell: no sensor resolves finer, so two real surface samples never share one.
std::array<std::int64_t, 3> cellOf(const Eigen::Vector3f& p) {
  constexpr double kCell_m = 1e-5, kMax = 1e18;  // cells within +-1e13 m: int64 holds them
  std::array<std::int64_t, 3> cell;
  for (int a = 0; a < 3; ++a)
    cell[a] = static_cast<std::int64_t>(std::clamp(std::floor(p[a] / kCell_m), -kMax, kMax));
  return cell;
}

/// Whether two of `points` share a 10 um cell.
bool sharesACell(const std::vector<Eigen::Vector3f>& points) {
  std::vector<std::array<std::int64_t, 3>> cells(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) cells[i] = cellOf(points[i]);
  std::sort(cells.begin(), cells.end());
  return std::adjacent_find(cells.begin(), cells.end()) != cells.end();
}

/// The points of `all` one per 10 um cell (the first in the cell), in their order.
std::vector<Eigen::Vector3f> distinctPoints(const std::vector<Eigen::Vector3f>& all) {
  struct Keyed {
    std::array<std::int64_t, 3> cell;
    std::uint32_t index;
  };
  std::vector<Keyed> keyed(all.size());
  for (std::size_t i = 0; i < all.size(); ++i)
    keyed[i] = {cellOf(all[i]), static_cast<std::uint32_t>(i)};
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const Keyed& a, const Keyed& b) { return a.cell < b.cell; });
  std::vector<std::uint32_t> kept;
  for (std::size_t i = 0; i < keyed.size(); ++i)
    if (i == 0 || keyed[i].cell != keyed[i - 1].cell) kept.push_back(keyed[i].index);
  std::sort(kept.begin(), kept.end());
  std::vector<Eigen::Vector3f> out;
  out.reserve(kept.size());
  for (std::uint32_t i : kept) out.push_back(all[i]);
  return out;
}

/// The segment's finite points, the same thinned evenly to at most max_object_points (each
/// kept point keeping its sensor), and the surface the normals' radius searches run over.
struct ObjectPoints {
  std::vector<Eigen::Vector3f> all, distinct;
  perception::PointCloud thinned;
  /// All the points, or one per 10 um cell where the cloud holds copies of points (a degenerate
  /// cloud: 10 M identical points), so that a search costs what it would on distinct points.
  const std::vector<Eigen::Vector3f>& surface() const { return distinct.empty() ? all : distinct; }
};
ObjectPoints objectPoints(const perception::PointCloud& segment, int max_points) {
  ObjectPoints out;
  for (const auto& p : segment.points_V)
    if (p.allFinite()) out.all.push_back(p);
  if (out.all.size() < 10) return out;
  const size_t stride = (segment.size() + max_points - 1) / max_points;
  out.thinned.viewpoints_V = segment.viewpoints_V;
  for (size_t i = 0; i < segment.size(); i += std::max<size_t>(1, stride)) {
    if (!segment.points_V[i].allFinite()) continue;
    out.thinned.points_V.push_back(segment.points_V[i]);
    if (segment.sensor.size() == segment.size()) out.thinned.sensor.push_back(segment.sensor[i]);
  }
  // Copies are looked for only where the even sample holds some: a real cloud's never does, and
  // sorting a million points (0.4 s) would cost more than their normals.
  if (sharesACell(out.thinned.points_V)) out.distinct = distinctPoints(out.all);
  return out;
}

/// The full cloud within `reach` of the object's box (and the object), thinned to a voxel grid:
/// what a hand holding any seed can touch. [lo, hi]: that box.
Cloud::Ptr obstaclesNear(const perception::PointCloud& full,
                         const std::vector<Eigen::Vector3f>& object, float reach, double voxel_m,
                         const perception::Plane* support, Eigen::Vector3f* lo,
                         Eigen::Vector3f* hi) {
  *lo = Eigen::Vector3f::Constant(kInf), *hi = -*lo;
  for (const auto& p : object) {
    *lo = lo->cwiseMin(p);
    *hi = hi->cwiseMax(p);
  }
  lo->array() -= reach;
  hi->array() += reach;
  Cloud::Ptr near(new Cloud);
  for (const auto& p : full.points_V)
    if (p.allFinite() && (p.array() >= lo->array()).all() && (p.array() <= hi->array()).all() &&
        !(support && std::abs(support->signedDistance(p.cast<double>())) <= support->surface_m))
      near->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  for (const auto& p : object) near->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  Cloud::Ptr obstacles(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(voxel_m);
  grid.setInputCloud(near);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*obstacles);
  return obstacles;
}

/// Where the segment was seen from: its sensors' optical centres, each weighted by the points it
/// saw (their mean when the points do not say).
Eigen::Vector3f seenFrom(const perception::PointCloud& segment) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  double n = 0;
  if (segment.sensor.size() == segment.size())
    for (std::uint8_t s : segment.sensor)
      if (s < segment.viewpoints_V.size()) sum += segment.viewpoints_V[s], ++n;
  if (n == 0)
    for (const auto& v : segment.viewpoints_V) sum += v, ++n;
  return n > 0 ? Eigen::Vector3f(sum / static_cast<float>(n)) : Eigen::Vector3f::Zero();
}

/// The straight-down rotation is added where the curvature axis is within 10 deg of the support
/// (the up direction's part across the axis at least cos 10 deg).
constexpr float kStraightDownMinCos = 0.985f;

}  // namespace

OurGraspDetector::OurGraspDetector(DetectorParams params, std::shared_ptr<const GraspScorer> scorer)
    : params_(params),
      scorer_(scorer ? std::move(scorer)
                     : std::make_shared<AntipodalScorer>(params.friction, params.hidden_contact,
                                                         params.unseen_max_tilt_deg)) {
  auto positive = [](double v, const char* field) {
    wire::requirePositive(v, std::string("grasping.") + field);
  };

  const HandGeometry& h = params_.hand;
  positive(h.max_opening_m, "hand.max_opening_m");
  positive(h.finger_width_m, "hand.finger_width_m");
  positive(h.finger_height_m, "hand.finger_height_m");
  positive(h.hand_depth_m, "hand.hand_depth_m");
  positive(h.palm_depth_m, "hand.palm_depth_m");
  positive(params_.normal_radius_m, "normal_radius_m");
  // Below a millimetre the sensors resolve nothing more, and PCL's voxel grid over the hand's
  // reach (about 0.4 m) would overflow its 32-bit cell indices.
  wire::requireInRange(params_.collision_voxel_m, 0.001, 0.05, "grasping.collision_voxel_m");
  wire::requireInRange(params_.friction, 1e-3, 10, "grasping.friction");
  wire::requireInRange(params_.width_margin_m, 0, 0.05, "grasping.width_margin_m");
  wire::requireInRange(params_.dedupe_distance_m, 0, 1, "grasping.dedupe_distance_m");
  wire::requireInRange(params_.dedupe_angle_deg, 0, 180, "grasping.dedupe_angle_deg");
  auto atLeast = [](int v, int least, const char* field) {
    if (v < least)
      throw std::invalid_argument(std::string("grasping.") + field + " = " + std::to_string(v) +
                                  "; must be >= " + std::to_string(least));
  };
  atLeast(params_.max_grasps, 1, "max_grasps");
  atLeast(params_.max_object_points, 10, "max_object_points");
  atLeast(params_.min_closing_points, 1, "min_closing_points");
  wire::requireInRange(params_.hidden_contact, 0, 1, "grasping.hidden_contact");
  wire::requireInRange(params_.unseen_max_tilt_deg, 0, 90, "grasping.unseen_max_tilt_deg");
  wire::requireInRange(params_.occlusion_margin_m, 0, 0.1, "grasping.occlusion_margin_m");
  wire::requireInRange(params_.approach_sweep_m, 0, 1, "grasping.approach_sweep_m");
  atLeast(params_.seeds, 1, "seeds");
  atLeast(params_.orientations, 1, "orientations");
  atLeast(params_.lateral_steps, 1, "lateral_steps");
  wire::requireInRange(params_.min_score, 0, 1, "grasping.min_score");
  const auto& steps = params_.score_calibration;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const std::string at = "grasping.score_calibration[" + std::to_string(i) + "] = [" +
                           std::to_string(steps[i].first) + ", " + std::to_string(steps[i].second) +
                           "]; ";
    if (!(steps[i].first >= 0 && steps[i].first <= 1 && steps[i].second >= 0 &&
          steps[i].second <= 1))
      throw std::invalid_argument(at + "its score and success must be in [0, 1]");
    if (i > 0 && !(steps[i].first > steps[i - 1].first))
      throw std::invalid_argument(at + "its score must be above the one before");
    if (i > 0 && !(steps[i].second >= steps[i - 1].second))
      throw std::invalid_argument(at + "its success must not fall below the one before");
  }
  wire::requireInRange(params_.support_clearance_m, 0, 0.05, "grasping.support_clearance_m");
}

double calibratedSuccess(const std::vector<std::pair<double, double>>& calibration, double score) {
  if (calibration.empty()) return -1;
  double success = calibration.front().second;
  for (const auto& [from, p] : calibration)
    if (score >= from) success = p;
  return success;
}

std::vector<Candidate> OurGraspDetector::candidates(const perception::PointCloud& full,
                                                    const perception::PointCloud& segment,
                                                    const perception::Plane* support) const {
  std::vector<Candidate> out;
  const ObjectPoints points = objectPoints(segment, params_.max_object_points);
  if (points.surface().size() < 10) return out;
  const std::vector<Eigen::Vector3f>& object = points.thinned.points_V;

  const HandGeometry& h = params_.hand;
  // Everything a hand holding the seed between its fingers can touch: laterally the hand may sit
  // up to half an opening off the seed; along the approach the palm reaches a hand depth plus a
  // palm depth behind the fingertips, which are at most a hand depth past the seed.
  const float reach = static_cast<float>(std::sqrt(std::pow(h.max_opening_m + h.finger_width_m, 2) +
                                                   std::pow(h.hand_depth_m + h.palm_depth_m, 2) +
                                                   std::pow(h.palm_height_m / 2, 2)));

  // 1. The full cloud near the segment, thinned, for collision checks; what the sensors saw free.
  Eigen::Vector3f lo, hi;
  const Cloud::Ptr obstacles =
      obstaclesNear(full, points.all, reach, params_.collision_voxel_m, support, &lo, &hi);
  pcl::KdTreeFLANN<pcl::PointXYZ> obstacle_tree(false);
  obstacle_tree.setInputCloud(obstacles);
  const FreeSpace free_space(full, params_.occlusion_margin_m, lo, hi);
  const bool occlusion = params_.occlusion_check && free_space.active();
  std::optional<UnseenEstimate> unseen;
  if (occlusion && support && params_.unseen_estimate && !segment.viewpoints_V.empty()) {
    std::vector<Eigen::Vector3f> seen(obstacles->size());
    for (size_t i = 0; i < seen.size(); ++i) seen[i] = obstacles->points[i].getVector3fMap();
    unseen.emplace(free_space, *support, object, seen, seenFrom(segment));
  }

  // 2. Normals and a kd-tree of the segment.
  const Cloud::Ptr object_pcl = toPcl(object);
  const std::vector<Eigen::Vector3f> n =
      normals(points.thinned, object_pcl, toPcl(points.surface()), params_);
  pcl::KdTreeFLANN<pcl::PointXYZ> object_tree(false);
  object_tree.setInputCloud(object_pcl);

  // 3. Seeds: an even random sample of the segment.
  std::vector<int> order(object.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::mt19937_64 rng(params_.seed);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min<size_t>(order.size(), params_.seeds));

  const float fz = static_cast<float>(h.finger_height_m / 2),
              pz = static_cast<float>(h.palm_height_m / 2);
  std::vector<int> idx;
  std::vector<float> d2;
  const Eigen::Vector3f up =
      support ? support->normal.cast<float>().normalized() : Eigen::Vector3f::UnitZ();
  for (int s : order) {
    const Eigen::Vector3f seed = object[s];
    // 4. Local frame: the curvature axis is the direction the neighbours' normals vary least.
    if (object_tree.radiusSearch(object_pcl->points[s], params_.normal_radius_m, idx, d2) < 5)
      continue;
    const std::optional<LocalFrame> frame = localFrame(n, idx);
    if (!frame) continue;

    // Neighbourhoods once per seed; only points within the palm's height band can touch.
    std::vector<Eigen::Vector3f> obstacle_local, object_local, object_normals, far_local;
    obstacle_tree.radiusSearch(pcl::PointXYZ(seed.x(), seed.y(), seed.z()), reach, idx, d2);
    for (int j : idx) {
      const Eigen::Vector3f q = obstacles->points[j].getVector3fMap() - seed;
      if (std::abs(q.dot(frame->axis)) <= pz) obstacle_local.push_back(q);
    }
    object_tree.radiusSearch(object_pcl->points[s], reach, idx, d2);
    for (int j : idx) {
      const Eigen::Vector3f q = object[j] - seed;
      if (std::abs(q.dot(frame->axis)) <= fz) {
        object_local.push_back(q);
        object_normals.push_back(n[j]);
      }
    }
    if (unseen)
      for (const auto& p : unseen->farSide()) {
        const Eigen::Vector3f q = p - seed;
        if (std::abs(q.dot(frame->axis)) <= fz && q.squaredNorm() <= reach * reach)
          far_local.push_back(q);
      }

    // 5.-8. The hand at each rotation about the curvature axis and each lateral step. On a
    // support, also the rotation whose approach points straight into it, where the axis lies
    // along it: a hand tilted by the grid's up to half a step lowers one open finger's outer
    // corner by up to its reach times the tilt's sine (54 mm x sin 11 deg = 10 mm), and the
    // clearance then stops the fingertips that much higher, above the equator of a thing 18 mm
    // tall lying there.
    std::vector<float> thetas;
    for (int k = 0; k < params_.orientations; ++k)
      thetas.push_back(static_cast<float>(-M_PI / 2 + M_PI * k / params_.orientations));
    if (support) {
      const Eigen::Vector2f up_nb(up.dot(frame->normal), up.dot(frame->binormal));
      if (up_nb.norm() >= kStraightDownMinCos) thetas.push_back(std::atan2(up_nb.y(), up_nb.x()));
    }
    for (const float theta : thetas) {
      const Eigen::Vector3f approach =
          -(std::cos(theta) * frame->normal + std::sin(theta) * frame->binormal);
      const Eigen::Vector3f closing = frame->axis.cross(approach);
      Eigen::Matrix3f R_VH;
      R_VH << approach, closing, frame->axis;
      std::optional<SupportInHand> plane;
      if (support)
        plane = SupportInHand{R_VH.transpose() * support->normal.cast<float>(),
                              static_cast<float>(support->signedDistance(seed.cast<double>())),
                              static_cast<float>(params_.support_clearance_m)};
      const HandSearch search(params_, free_space, occlusion, seed, R_VH, obstacle_local,
                              object_local, object_normals, plane, unseen ? &*unseen : nullptr,
                              far_local);
      const float closing_up = closing.dot(up);
      for (int l = 0; l < params_.lateral_steps; ++l)
        if (std::optional<Candidate> candidate = search.at(l)) {
          candidate->closing_up = closing_up;
          out.push_back(std::move(*candidate));
        }
    }
  }
  return out;
}

std::vector<Grasp> OurGraspDetector::detect(const perception::PointCloud& full,
                                            const perception::PointCloud& segment) const {
  return scored(candidates(full, segment));
}

std::vector<Grasp> OurGraspDetector::detectOn(const perception::PointCloud& full,
                                              const perception::PointCloud& segment,
                                              const perception::Plane& support) const {
  return scored(candidates(full, segment, &support));
}

std::vector<Grasp> OurGraspDetector::scored(std::vector<Candidate> cands) const {
  // 1.-8. Candidates; 9. scored; 10. best first without duplicates.
  std::vector<std::pair<double, size_t>> ranked;
  for (size_t i = 0; i < cands.size(); ++i) {
    const double s = scorer_->score(cands[i], params_.hand);
    if (s >= params_.min_score) ranked.emplace_back(s, i);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<Grasp> grasps;
  const double cos_limit = std::cos(params_.dedupe_angle_deg * M_PI / 180);
  for (const auto& [score, i] : ranked) {
    const Candidate& c = cands[i];
    bool duplicate = false;
    for (const auto& g : grasps) {
      if ((g.X_VG.translation() - c.X_VG.translation()).norm() > params_.dedupe_distance_m)
        continue;
      const Eigen::Matrix3d& a = g.X_VG.linear();
      const Eigen::Matrix3d& b = c.X_VG.linear();
      // The hand is symmetric about its approach: axis and -axis are the same grasp.
      if (a.col(0).dot(b.col(0)) >= cos_limit && std::abs(a.col(2).dot(b.col(2))) >= cos_limit) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) continue;
    Grasp g;
    g.X_VG = c.X_VG;
    g.width_m = c.width_m;
    g.score = score;
    g.success = calibratedSuccess(params_.score_calibration, score);
    for (const auto& p : c.closing_points_G)
      g.closing_points_V.push_back((c.X_VG * p.cast<double>()).cast<float>());
    g.bottom_V =
        c.X_VG * Eigen::Vector3d(params_.hand.pad_center_m - params_.hand.hand_depth_m, 0, 0);
    grasps.push_back(std::move(g));
    if (static_cast<int>(grasps.size()) >= params_.max_grasps) break;
  }
  return grasps;
}

}  // namespace scooter::grasping
