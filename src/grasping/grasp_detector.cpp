#include "scooter/grasping/grasp_detector.hpp"

#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include <opencv2/imgproc.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "scooter/wire/validate.hpp"

namespace scooter::grasping {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr toPcl(const std::vector<Eigen::Vector3f>& points) {
  Cloud::Ptr out(new Cloud);
  out->reserve(points.size());
  for (const auto& p : points) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  return out;
}

/// Surface normals of the segment, turned towards the sensor that saw each point (or away from
/// the centroid for a complete scan).
std::vector<Eigen::Vector3f> normals(const perception::PointCloud& segment, Cloud::Ptr cloud,
                                     Cloud::Ptr surface, const DetectorParams& params) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>(false));
  estimation.setInputCloud(cloud);
  estimation.setSearchSurface(surface);  // all the segment's points: normals as exact as before
  estimation.setSearchMethod(tree);
  estimation.setRadiusSearch(params.normal_radius_m);
  pcl::PointCloud<pcl::Normal> out;
  estimation.compute(out);
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : segment.points_V) centroid += p;
  centroid /= static_cast<float>(std::max<size_t>(1, segment.size()));
  std::vector<Eigen::Vector3f> n(segment.size(), Eigen::Vector3f::Zero());
  for (size_t i = 0; i < segment.size(); ++i) {
    Eigen::Vector3f v(out[i].normal_x, out[i].normal_y, out[i].normal_z);
    if (!v.allFinite() || v.norm() < 0.5f) continue;
    const Eigen::Vector3f& p = segment.points_V[i];
    Eigen::Vector3f toward;
    if (params.normals == DetectorParams::Normals::kOutwardFromCentroid) {
      toward = p - centroid;
    } else {
      const size_t s = segment.sensor.empty() ? 0 : segment.sensor[i];
      const Eigen::Vector3f view = s < segment.viewpoints_V.size() ? segment.viewpoints_V[s]
                                                                   : Eigen::Vector3f::Zero();
      toward = view - p;
    }
    n[i] = v.dot(toward) < 0 ? -v : v;
  }
  return n;
}

/// What the sensors saw free. Each sensor's depth image is rebuilt from the full cloud's points
/// (each keeps its pixel); a pixel without data takes the farthest depth of its 3 x 3
/// neighbours, so a dropout does not hide space (an edge pixel keeps its own depth). A
/// point is seen when some sensor's ray to it ends on a surface no nearer than the point (less a
/// noise margin); behind every surface that hides it, it may be the object's unseen part.
class FreeSpace {
 public:
  /// Only the pixels whose rays pass through the box [lo, hi] (where hands will be) are kept.
  FreeSpace(const perception::PointCloud& full, double margin_m, const Eigen::Vector3f& lo,
            const Eigen::Vector3f& hi)
      : margin_(static_cast<float>(margin_m)) {
    const size_t sensors = full.cameras.size();
    if (sensors == 0 || sensors != full.viewpoints_V.size() || full.pixel.size() != full.size() ||
        full.sensor.size() != full.size())
      return;
    views_.resize(sensors);
    for (size_t s = 0; s < sensors; ++s) {
      const wire::Intrinsics& k = full.cameras[s].intrinsics;
      if (k.width_px <= 0 || k.height_px <= 0) return;
      View& view = views_[s];
      view.k = k;
      view.fx = static_cast<float>(k.fx_px), view.fy = static_cast<float>(k.fy_px);
      view.cx = static_cast<float>(k.cx_px), view.cy = static_cast<float>(k.cy_px);
      view.R_SV = full.cameras[s].X_VS.linear().transpose().cast<float>();
      view.t_V = full.cameras[s].X_VS.translation().cast<float>();
      view.far = cv::Mat(k.height_px, k.width_px, CV_32F, cv::Scalar(0));
      // The box's image: the pixel rectangle around its corners' projections (one pixel more
      // for the hole filling), the whole image if a corner is behind the camera.
      view.u0 = k.width_px, view.v0 = k.height_px, view.u1 = -1, view.v1 = -1;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3f corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                                     (c & 4) ? hi.z() : lo.z());
        const Eigen::Vector3f p = view.R_SV * (corner - view.t_V);
        if (p.z() <= 0) {
          view.u0 = view.v0 = 0, view.u1 = k.width_px - 1, view.v1 = k.height_px - 1;
          break;
        }
        const float u = static_cast<float>(k.fx_px) * p.x() / p.z() + static_cast<float>(k.cx_px);
        const float v = static_cast<float>(k.fy_px) * p.y() / p.z() + static_cast<float>(k.cy_px);
        view.u0 = std::min(view.u0, static_cast<int>(std::floor(u)) - 1);
        view.v0 = std::min(view.v0, static_cast<int>(std::floor(v)) - 1);
        view.u1 = std::max(view.u1, static_cast<int>(std::floor(u)) + 1);
        view.v1 = std::max(view.v1, static_cast<int>(std::floor(v)) + 1);
      }
      view.u0 = std::max(view.u0, 0), view.v0 = std::max(view.v0, 0);
      view.u1 = std::min(view.u1, k.width_px - 1), view.v1 = std::min(view.v1, k.height_px - 1);
    }
    for (size_t i = 0; i < full.size(); ++i) {
      View& view = views_[full.sensor[i]];
      const int u = static_cast<int>(full.pixel[i] % view.k.width_px);
      const int v = static_cast<int>(full.pixel[i] / view.k.width_px);
      if (v >= view.k.height_px) return;  // pixels that do not fit the calibration: no reasoning
      if (u < view.u0 || u > view.u1 || v < view.v0 || v > view.v1) continue;
      view.far.at<float>(v, u) = (view.R_SV * (full.points_V[i] - view.t_V)).z();
    }
    for (View& view : views_) {
      if (view.u1 < view.u0 || view.v1 < view.v0) continue;
      const cv::Rect box(view.u0, view.v0, view.u1 - view.u0 + 1, view.v1 - view.v0 + 1);
      cv::Mat far = view.far(box), around;
      cv::dilate(far, around, cv::Mat::ones(3, 3, CV_8U));
      around.copyTo(far, far == 0);  // fill holes only: an edge keeps its depth
    }
    active_ = true;
  }

  bool active() const { return active_; }

  bool seen(const Eigen::Vector3f& p_V) const {
    for (const View& view : views_) {
      const Eigen::Vector3f p = view.R_SV * (p_V - view.t_V);
      if (p.z() <= 0) continue;
      const float inv_z = 1.0f / p.z();
      const int u = static_cast<int>(std::floor(view.fx * p.x() * inv_z + view.cx));
      const int v = static_cast<int>(std::floor(view.fy * p.y() * inv_z + view.cy));
      if (u < view.u0 || v < view.v0 || u > view.u1 || v > view.v1) continue;
      const float far = view.far.at<float>(v, u);
      if (far > 0 && far >= p.z() - margin_) return true;
    }
    return false;
  }

 private:
  struct View {
    wire::Intrinsics k;
    Eigen::Matrix3f R_SV;
    Eigen::Vector3f t_V;
    cv::Mat far;  // the depth seen at each pixel, holes filled (0: nothing)
    int u0, v0, u1, v1;  // the part of the image that is filled
    float fx, fy, cx, cy;
  };
  std::vector<View> views_;
  float margin_;
  bool active_ = false;
};

struct HandBox {
  float x0, x1, y0, y1, z0, z1;
  bool contains(const Eigen::Vector3f& p) const {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1 && p.z() >= z0 && p.z() <= z1;
  }
};

/// The hand's three boxes in the tcp frame, fingers open at `opening`.
std::array<HandBox, 3> handBoxes(const HandGeometry& h, double opening, float tol) {
  const float tip = static_cast<float>(h.pad_center_m), base = static_cast<float>(h.pad_center_m - h.hand_depth_m);
  const float half = static_cast<float>(opening / 2), fw = static_cast<float>(h.finger_width_m);
  const float fz = static_cast<float>(h.finger_height_m / 2);
  const float py = std::max(static_cast<float>(h.palm_width_m / 2), half + fw);
  const float pz = static_cast<float>(h.palm_height_m / 2);
  return {HandBox{base - tol, tip + tol, -half - fw - tol, -half + tol, -fz - tol, fz + tol},
          HandBox{base - tol, tip + tol, half - tol, half + fw + tol, -fz - tol, fz + tol},
          HandBox{base - static_cast<float>(h.palm_depth_m) - tol, base + tol, -py - tol, py + tol,
                  -pz - tol, pz + tol}};
}

}  // namespace

bool handCollides(const HandGeometry& hand, const Eigen::Isometry3d& X_VG, double opening_m,
                  const std::vector<Eigen::Vector3f>& cloud_V, double tolerance_m) {
  const auto boxes = handBoxes(hand, opening_m, static_cast<float>(-tolerance_m));
  const Eigen::Matrix3f R = X_VG.linear().cast<float>().transpose();
  const Eigen::Vector3f t = X_VG.translation().cast<float>();
  for (const auto& p : cloud_V) {
    const Eigen::Vector3f q = R * (p - t);
    for (const auto& b : boxes)
      if (b.contains(q)) return true;
  }
  return false;
}

double AntipodalScorer::score(const Candidate& c, const HandGeometry& hand) const {
  if (c.closing_points_G.empty()) return 0;
  float ymin = kInf, ymax = -kInf, zmin = kInf, zmax = -kInf;
  for (const auto& p : c.closing_points_G) {
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
    zmin = std::min(zmin, p.z());
    zmax = std::max(zmax, p.z());
  }
  // Contacts: the points within 5 mm of each jaw's side of the closing region.
  constexpr float kBand = 0.005f;
  const float cone = static_cast<float>(std::cos(std::atan(friction_)));
  int left = 0, left_ok = 0, right = 0, right_ok = 0;
  for (size_t i = 0; i < c.closing_points_G.size(); ++i) {
    const auto& p = c.closing_points_G[i];
    const auto& n = c.closing_normals_G[i];
    if (n.squaredNorm() < 0.25f) continue;
    // The left jaw (at -y) pushes along +y: the surface it touches must face -y.
    if (p.y() <= ymin + kBand) {
      ++left;
      left_ok += -n.y() >= cone;
    }
    if (p.y() >= ymax - kBand) {
      ++right;
      right_ok += n.y() >= cone;
    }
  }
  if (left == 0 || right == 0) return 0;
  const double fl = static_cast<double>(left_ok) / left, fr = static_cast<double>(right_ok) / right;
  double antipodal = std::sqrt(fl * fr);
  if (antipodal == 0) {
    // One jaw without a good contact: unseen (half credit for the other jaw) or bad (none).
    const float hidden = fl == 0 ? c.jaw_hidden[0] : c.jaw_hidden[1];
    antipodal = (hidden < 0 || hidden >= hidden_contact_) ? 0.5 * std::max(fl, fr) : 0.0;
  }
  const double fill = std::min(1.0, (zmax - zmin) / hand.finger_height_m);
  return antipodal * (0.5 + 0.5 * fill);
}

OurGraspDetector::OurGraspDetector(DetectorParams params, std::shared_ptr<const GraspScorer> scorer)
    : params_(params), scorer_(scorer ? std::move(scorer)
                                      : std::make_shared<AntipodalScorer>(params.friction, params.hidden_contact)) {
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
  positive(params_.push_step_m, "push_step_m");
  positive(params_.collision_voxel_m, "collision_voxel_m");
  wire::requireInRange(params_.hidden_contact, 0, 1, "grasping.hidden_contact");
  wire::requireInRange(params_.occlusion_margin_m, 0, 0.1, "grasping.occlusion_margin_m");
  wire::requireInRange(params_.approach_sweep_m, 0, 1, "grasping.approach_sweep_m");
  if (params_.seeds < 1 || params_.orientations < 1 || params_.lateral_steps < 1)
    throw std::invalid_argument("grasping.seeds, orientations and lateral_steps must be >= 1");
  wire::requireInRange(params_.min_score, 0, 1, "grasping.min_score");
}

std::vector<Candidate> OurGraspDetector::candidates(const perception::PointCloud& full,
                                                    const perception::PointCloud& segment) const {
  std::vector<Candidate> out;
  // The segment, thinned evenly to at most max_object_points (each kept point keeps its sensor).
  std::vector<Eigen::Vector3f> all_object;
  for (const auto& p : segment.points_V)
    if (p.allFinite()) all_object.push_back(p);
  if (all_object.size() < 10) return out;
  const size_t stride = (segment.size() + params_.max_object_points - 1) / params_.max_object_points;
  perception::PointCloud seg;
  seg.viewpoints_V = segment.viewpoints_V;
  std::vector<Eigen::Vector3f> object;
  for (size_t i = 0; i < segment.size(); i += std::max<size_t>(1, stride)) {
    if (!segment.points_V[i].allFinite()) continue;
    object.push_back(segment.points_V[i]);
    if (segment.sensor.size() == segment.size()) seg.sensor.push_back(segment.sensor[i]);
  }
  seg.points_V = object;

  const HandGeometry& h = params_.hand;
  // Everything a hand holding the seed between its fingers can touch: laterally the hand may sit
  // up to half an opening off the seed; along the approach the palm reaches a hand depth plus a
  // palm depth behind the fingertips, which are at most a hand depth past the seed.
  const float reach = static_cast<float>(
      std::sqrt(std::pow(h.max_opening_m + h.finger_width_m, 2) +
                std::pow(h.hand_depth_m + h.palm_depth_m, 2) + std::pow(h.palm_height_m / 2, 2)));

  // 1. The full cloud near the segment, thinned, for collision checks.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(kInf), hi = -lo;
  for (const auto& p : all_object) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= reach;
  hi.array() += reach;
  Cloud::Ptr near(new Cloud);
  for (const auto& p : full.points_V)
    if (p.allFinite() && (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
      near->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  for (const auto& p : all_object) near->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  Cloud::Ptr obstacles(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(params_.collision_voxel_m);
  grid.setInputCloud(near);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.filter(*obstacles);
  pcl::KdTreeFLANN<pcl::PointXYZ> obstacle_tree(false);
  obstacle_tree.setInputCloud(obstacles);

  const FreeSpace free_space(full, params_.occlusion_margin_m, lo, hi);
  const bool occlusion = params_.occlusion_check && free_space.active();

  // 2. Normals and a kd-tree of the segment.
  const Cloud::Ptr object_pcl = toPcl(object);
  const std::vector<Eigen::Vector3f> n = normals(seg, object_pcl, toPcl(all_object), params_);
  pcl::KdTreeFLANN<pcl::PointXYZ> object_tree(false);
  object_tree.setInputCloud(object_pcl);

  // 3. Seeds: an even random sample of the segment.
  std::vector<int> order(object.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::mt19937_64 rng(params_.seed);
  std::shuffle(order.begin(), order.end(), rng);
  order.resize(std::min<size_t>(order.size(), params_.seeds));

  const float half_open = static_cast<float>(h.max_opening_m / 2);
  const float fw = static_cast<float>(h.finger_width_m), fz = static_cast<float>(h.finger_height_m / 2);
  const float hd = static_cast<float>(h.hand_depth_m), tip_ahead = static_cast<float>(h.pad_center_m);
  const float pz = static_cast<float>(h.palm_height_m / 2);
  const float py = std::max(static_cast<float>(h.palm_width_m / 2), half_open + fw);
  std::vector<int> idx;
  std::vector<float> d2;
  for (int s : order) {
    const Eigen::Vector3f seed = object[s];
    // 4. Local frame: the curvature axis is the direction the neighbours' normals vary least.
    if (object_tree.radiusSearch(object_pcl->points[s], params_.normal_radius_m, idx, d2) < 5) continue;
    Eigen::Matrix3f M = Eigen::Matrix3f::Zero();
    Eigen::Vector3f mean_normal = Eigen::Vector3f::Zero();
    for (int j : idx) {
      M += n[j] * n[j].transpose();
      mean_normal += n[j];
    }
    if (mean_normal.norm() < 1e-3f) continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(M);
    const Eigen::Vector3f axis = eig.eigenvectors().col(0).normalized();
    Eigen::Vector3f normal = eig.eigenvectors().col(2).normalized();
    if (normal.dot(mean_normal) < 0) normal = -normal;
    const Eigen::Vector3f binormal = axis.cross(normal).normalized();

    // Neighbourhoods once per seed; only points within the palm's height band can touch.
    std::vector<Eigen::Vector3f> obstacle_local, object_local, object_normals;
    obstacle_tree.radiusSearch(pcl::PointXYZ(seed.x(), seed.y(), seed.z()), reach, idx, d2);
    for (int j : idx) {
      const Eigen::Vector3f q = obstacles->points[j].getVector3fMap() - seed;
      if (std::abs(q.dot(axis)) <= pz) obstacle_local.push_back(q);
    }
    object_tree.radiusSearch(object_pcl->points[s], reach, idx, d2);
    for (int j : idx) {
      const Eigen::Vector3f q = object[j] - seed;
      if (std::abs(q.dot(axis)) <= fz) {
        object_local.push_back(q);
        object_normals.push_back(n[j]);
      }
    }

    for (int k = 0; k < params_.orientations; ++k) {
      const float theta = static_cast<float>(-M_PI / 2 + M_PI * k / params_.orientations);
      const Eigen::Vector3f approach = -(std::cos(theta) * normal + std::sin(theta) * binormal);
      const Eigen::Vector3f closing = axis.cross(approach);
      Eigen::Matrix3f R_VH;
      R_VH << approach, closing, axis;
      const Eigen::Matrix3f R_HV = R_VH.transpose();
      std::vector<Eigen::Vector3f> obs(obstacle_local.size()), obj(object_local.size());
      for (size_t j = 0; j < obs.size(); ++j) obs[j] = R_HV * obstacle_local[j];
      for (size_t j = 0; j < obj.size(); ++j) obj[j] = R_HV * object_local[j];

      // The nearest obstacle along the approach in 1 mm bins across the closing direction: for
      // the fingers' height band and for the palm's. Queries then cost a few hundred bins.
      constexpr float kBin = 0.001f;
      const float y_extent = 2 * half_open + fw + py + kBin;
      const int bins = static_cast<int>(std::ceil(2 * y_extent / kBin)) + 1;
      std::vector<float> finger_min(bins, kInf), palm_min(bins, kInf);
      for (const auto& q : obs) {
        const int bin = static_cast<int>(std::floor((q.y() + y_extent) / kBin));
        if (bin < 0 || bin >= bins) continue;
        palm_min[bin] = std::min(palm_min[bin], q.x());
        if (std::abs(q.z()) <= fz) finger_min[bin] = std::min(finger_min[bin], q.x());
      }
      // Minimum over the bins that overlap [y0, y1] (a bin counts if any part of it does:
      // conservative by at most one bin).
      auto rangeMin = [&](const std::vector<float>& table, float y0, float y1) {
        const int b0 = std::max(0, static_cast<int>(std::floor((y0 + y_extent) / kBin)));
        const int b1 = std::min(bins - 1, static_cast<int>(std::floor((y1 + y_extent) / kBin)));
        float m = kInf;
        for (int b = b0; b <= b1; ++b) m = std::min(m, table[b]);
        return m;
      };
      // The deepest collision-free fingertip position for a hand centred at y = c, open fully;
      // `start` is where the fingertips first meet a point.
      auto deepest = [&](float c, float* start) {
        *start = rangeMin(finger_min, c - half_open - fw, c + half_open + fw);
        const float finger_limit = std::min(rangeMin(finger_min, c - half_open - fw, c - half_open),
                                            rangeMin(finger_min, c + half_open, c + half_open + fw));
        const float palm_limit = rangeMin(palm_min, c - py, c + py) + hd;  // palm front: hd behind the tips
        return std::min(finger_limit, palm_limit) - 1e-4f;
      };

      // The object points between the fingers for a hand at y = c with its tips at `tip`.
      auto closingRegion = [&](float c, float tip, float* ymin, float* ymax) {
        *ymin = kInf;
        *ymax = -kInf;
        int count = 0;
        for (const auto& q : obj)
          if (q.x() <= tip && q.x() >= tip - hd && std::abs(q.y() - c) < half_open) {
            *ymin = std::min(*ymin, q.y());
            *ymax = std::max(*ymax, q.y());
            ++count;
          }
        return count;
      };

      // Samples over each finger's cross-section (inner and outer face by three heights)
      // from its tip back through its final place and the approach sweep.
      const float sweep = static_cast<float>(params_.approach_sweep_m);
      auto fingersSeenFree = [&](float c, float tip) {
        constexpr float kStep = 0.006f;
        for (float side : {1.0f, -1.0f}) {
          for (float x = tip; x >= tip - hd - sweep; x -= kStep)
            for (float dy : {0.0f, fw})
              for (float z : {-fz, 0.0f, fz}) {
                const Eigen::Vector3f q_H(x, c + side * (half_open + dy), z);
                if (!free_space.seen(seed + R_VH * q_H)) return false;
              }
        }
        return true;
      };

      // The fraction of the slab just inside a jaw's contact (8 mm from the outermost point
      // between the fingers towards the other jaw), over the fingers' depth and height, that no
      // sensor saw: high where the jaw's surface lies hidden under a seen face (a box's far
      // face below its top), low where the jaw closes through seen free space onto an edge.
      auto hiddenFraction = [&](float y_contact, float toward, float tip) {
        int hidden = 0, total = 0;
        for (float dy : {0.001f, 0.004f, 0.008f})
          for (float x = tip; x >= tip - hd; x -= 0.004f)
            for (float z : {-fz, 0.0f, fz}) {
              ++total;
              hidden += !free_space.seen(seed + R_VH * Eigen::Vector3f(x, y_contact + toward * dy, z));
            }
        return static_cast<float>(hidden) / static_cast<float>(total);
      };

      for (int l = 0; l < params_.lateral_steps; ++l) {
        float centre = -half_open + (l + 0.5f) * 2 * half_open / params_.lateral_steps;
        float tip = 0, ymin = 0, ymax = 0;
        int count = 0;
        bool ok = false;
        // 5. Push deeper in steps while the hand stays free; 6. centre the hand on what lies
        // between the fingers, and push again from there (twice: centring frees the fingers).
        for (int pass = 0; pass < 3; ++pass) {
          float start = 0;
          const float limit = deepest(centre, &start);
          if (!std::isfinite(start) || limit < start) { ok = false; break; }
          const int steps = static_cast<int>(std::floor((limit - start) / params_.push_step_m));
          tip = start + steps * static_cast<float>(params_.push_step_m);
          count = closingRegion(centre, tip, &ymin, &ymax);
          if (count < params_.min_closing_points) { ok = false; break; }
          ok = true;
          const float next = 0.5f * (ymin + ymax);
          if (std::abs(next - centre) < 1e-4f) break;
          if (pass < 2) centre = next;
        }
        // The seed must lie between the fingers (tips at most a hand depth past it).
        if (!ok || tip < 0 || tip - hd > 0) continue;
        // 7. The hand, centred, must still be free at that depth; the width must fit.
        float start2 = 0;
        if (deepest(centre, &start2) < tip) continue;
        count = closingRegion(centre, tip, &ymin, &ymax);
        if (count < params_.min_closing_points) continue;
        const double width = (ymax - ymin) + 2 * params_.width_margin_m;
        if (width > h.max_opening_m) continue;
        // 8. Both fingers, open, and their way in must lie in space a sensor saw free.
        if (occlusion && !fingersSeenFree(centre, tip)) continue;

        Candidate cand;
        if (occlusion) {
          cand.jaw_hidden[0] = hiddenFraction(ymin, 1, tip);
          cand.jaw_hidden[1] = hiddenFraction(ymax, -1, tip);
        }
        const Eigen::Vector3f tcp_H(tip - tip_ahead, centre, 0);
        cand.X_VG.linear() = R_VH.cast<double>();
        cand.X_VG.translation() = (seed + R_VH * tcp_H).cast<double>();
        cand.width_m = width;
        for (size_t j = 0; j < obj.size(); ++j) {
          const auto& q = obj[j];
          if (q.x() <= tip && q.x() >= tip - hd && std::abs(q.y() - centre) < half_open) {
            cand.closing_points_G.push_back(q - tcp_H);
            cand.closing_normals_G.push_back(R_HV * object_normals[j]);
          }
        }
        out.push_back(std::move(cand));
      }
    }
  }
  return out;
}

std::vector<Grasp> OurGraspDetector::detect(const perception::PointCloud& full,
                                            const perception::PointCloud& segment) const {
  // 1.-8. Candidates; 9. scored; 10. best first without duplicates.
  std::vector<Candidate> cands = candidates(full, segment);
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
      if ((g.X_VG.translation() - c.X_VG.translation()).norm() > params_.dedupe_distance_m) continue;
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
    for (const auto& p : c.closing_points_G)
      g.closing_points_V.push_back((c.X_VG * p.cast<double>()).cast<float>());
    g.bottom_V = c.X_VG * Eigen::Vector3d(params_.hand.pad_center_m - params_.hand.hand_depth_m, 0, 0);
    grasps.push_back(std::move(g));
    if (static_cast<int>(grasps.size()) >= params_.max_grasps) break;
  }
  return grasps;
}

}  // namespace scooter::grasping
