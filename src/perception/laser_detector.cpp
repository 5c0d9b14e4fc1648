#include "scooter/perception/laser_detector.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "scooter/wire/validate.hpp"

namespace scooter::perception {
namespace {

/// Candidates placed in 3D off the robot, and how many were on it.
struct PlacedCandidates {
  std::vector<const SpotCandidate*> off_robot;  // into the detection's candidates
  int on_robot = 0;
};

/// The candidates whose positions agree (a single-linkage group within agree_m).
struct SpotCluster {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();  // of the members' p_V
  int members = 0;
  std::set<int> sensors;
};

/// A spot position and the number of sensors that saw it.
using SupportedSpot = std::pair<int, Eigen::Vector3d>;  // (sensors, position)

/// Whether the candidate's sensor ray, out to its depth, or its position meets the robot.
bool rayMeetsRobot(const wire::CameraModel& camera, const SpotCandidate& c,
                   const LaserDetector::OnRobot& on_robot, double robot_padding_m) {
  // The sensor's ray through the area, from the camera out to the area's depth: if it meets the
  // robot the bright area is the robot (its arm may be nearer than the sensor's range and give no
  // depth: the median depth is then the scene behind it).
  const double z_end = (camera.X_VS.inverse() * c.p_V).z();
  for (double z = 0.05; z <= z_end; z += 0.01)
    if (on_robot(camera.X_VS * camera.backProject(c.px.x(), c.px.y(), z), 0.0)) return true;
  return on_robot(c.p_V, robot_padding_m);
}

/// Sets on_robot of each candidate placed in 3D; the placed ones off the robot, the count on it.
PlacedCandidates placeOffRobot(const std::vector<wire::SensorFrame>& frames,
                               const LaserDetector::OnRobot& on_robot, double robot_padding_m,
                               std::vector<SpotCandidate>* candidates) {
  PlacedCandidates placed;
  for (auto& c : *candidates) {
    if (!c.has_depth || !c.p_V.allFinite()) continue;
    c.on_robot = on_robot && rayMeetsRobot(frames[c.sensor].camera, c, on_robot, robot_padding_m);
    if (c.on_robot)
      ++placed.on_robot;
    else
      placed.off_robot.push_back(&c);
  }
  return placed;
}

/// The candidates' single-linkage groups within agree_m, one cluster per group.
std::vector<SpotCluster> clusterAgreeingSpots(const std::vector<const SpotCandidate*>& placed,
                                              double agree_m) {
  std::vector<int> group;
  const int groups =
      cv::partition(placed, group, [agree_m](const SpotCandidate* a, const SpotCandidate* b) {
        return (a->p_V - b->p_V).norm() <= agree_m;
      });
  std::vector<SpotCluster> clusters(groups);
  for (size_t i = 0; i < placed.size(); ++i) {
    SpotCluster& c = clusters[group[i]];
    c.sum += placed[i]->p_V;
    ++c.members;
    c.sensors.insert(placed[i]->sensor);
  }
  return clusters;
}

/// Single-sensor spots to accept: the only cluster, or the only beams' pair within one image.
std::vector<SupportedSpot> uniqueSingleSensorSpots(const std::vector<SpotCluster>& clusters,
                                                   const LaserDetectorParams& params) {
  std::vector<SupportedSpot> supported;
  auto position = [](const SpotCluster& c) { return Eigen::Vector3d(c.sum / c.members); };
  const int groups = static_cast<int>(clusters.size());
  if (groups == 1) {
    supported.emplace_back(static_cast<int>(clusters[0].sensors.size()), position(clusters[0]));
  } else {
    // Both beams in the one image that sees them, at their spacing: the confirming pair (the
    // paper's potential location), when it is the only such pair. Lone bright areas in other
    // images (a saturated dot on a pale floor close in) are no pair and do not confuse it.
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < groups; ++a)
      for (int b = a + 1; b < groups; ++b) {
        if (clusters[a].sensors.size() != 1 || clusters[a].sensors != clusters[b].sensors) continue;
        const double d = (position(clusters[a]) - position(clusters[b])).norm();
        if (d >= params.pair_min_m && d <= params.pair_max_m) pairs.emplace_back(a, b);
      }
    if (pairs.size() == 1)
      for (int c : {pairs[0].first, pairs[0].second})
        supported.emplace_back(1, position(clusters[c]));
  }
  return supported;
}

/// Positions seen by min_sensors, most sensors first; else (if accepted) unique single ones.
std::vector<SupportedSpot> supportedSpots(const std::vector<SpotCluster>& clusters,
                                          const LaserDetectorParams& params) {
  std::vector<SupportedSpot> supported;
  for (const auto& c : clusters)
    if (static_cast<int>(c.sensors.size()) >= params.min_sensors)
      supported.emplace_back(static_cast<int>(c.sensors.size()), c.sum / c.members);
  std::stable_sort(supported.begin(), supported.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  if (supported.empty() && params.accept_single_if_unique)
    supported = uniqueSingleSensorSpots(clusters, params);
  return supported;
}

/// Why no position has the sensors' support: the candidates, and how near two sensors came.
std::string noAgreementReason(const PlacedCandidates& placed, int min_sensors) {
  const std::vector<const SpotCandidate*>& off_robot = placed.off_robot;
  const int robot = placed.on_robot;
  // How far apart the closest two positions of different sensors are (the agreement missed).
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < off_robot.size(); ++i)
    for (size_t j = i + 1; j < off_robot.size(); ++j)
      if (off_robot[i]->sensor != off_robot[j]->sensor)
        nearest = std::min(nearest, (off_robot[i]->p_V - off_robot[j]->p_V).norm());
  char apart[64] = "";
  if (std::isfinite(nearest))
    std::snprintf(apart, sizeof apart, "; the nearest two of different sensors %.3f m apart",
                  nearest);
  return "no spot position seen by " + std::to_string(min_sensors) + " sensors (" +
         std::to_string(off_robot.size()) + " single-sensor candidates" + apart +
         (robot ? "; " + std::to_string(robot) + " more on the robot itself" : std::string()) + ")";
}

/// Confirming with the best supported pair at the beams' spacing, else aiming at every spot.
void chooseLaserSpots(const std::vector<SupportedSpot>& supported,
                      const LaserDetectorParams& params, LaserDetection* result) {
  int best_i = -1, best_j = -1, best_support = 0;
  for (size_t i = 0; i < supported.size(); ++i)
    for (size_t j = i + 1; j < supported.size(); ++j) {
      const double d = (supported[i].second - supported[j].second).norm();
      const int support = supported[i].first + supported[j].first;
      if (d >= params.pair_min_m && d <= params.pair_max_m && support > best_support) {
        best_i = static_cast<int>(i);
        best_j = static_cast<int>(j);
        best_support = support;
      }
    }
  if (best_i >= 0) {
    result->state = LaserDetection::State::kConfirming;
    result->spots_V = {supported[best_i].second, supported[best_j].second};
    result->support = {supported[best_i].first, supported[best_j].first};
  } else {
    // No two at the beams' spacing: every supported spot, most supported first (the second beam
    // past a small object's edge lands far behind it; the aiming spot tells which is meant).
    result->state = LaserDetection::State::kAiming;
    for (const auto& [support, position] : supported) {
      result->spots_V.push_back(position);
      result->support.push_back(support);
    }
  }
}

}  // namespace

const char* name(LaserDetection::State state) {
  switch (state) {
    case LaserDetection::State::kNotDetected:
      return "not_detected";
    case LaserDetection::State::kAiming:
      return "aiming";
    case LaserDetection::State::kConfirming:
      return "confirming";
  }
  return "unknown";
}

Eigen::Vector3d LaserDetection::pointOfInterest(const Eigen::Vector3d* previous_V) const {
  if (spots_V.empty()) return Eigen::Vector3d::Constant(std::nan(""));
  if (!previous_V) return spots_V.front();
  return *std::min_element(spots_V.begin(), spots_V.end(), [&](const auto& a, const auto& b) {
    return (a - *previous_V).norm() < (b - *previous_V).norm();
  });
}

LaserDetector::LaserDetector(LaserDetectorParams params) : params_(params) {
  auto positive = [](double v, const char* field) {
    wire::requirePositive(v, std::string("perception.laser.") + field);
  };

  positive(params_.blur_sigma_px, "blur_sigma_px");
  positive(params_.background_sigma_px, "background_sigma_px");
  positive(params_.min_contrast, "min_contrast");
  wire::requireInRange(params_.min_contrast_fraction, 0, 1,
                       "perception.laser.min_contrast_fraction");
  wire::requireInRange(params_.min_headroom, 0, 255, "perception.laser.min_headroom");
  if (params_.washed_out_min_area_px < 0)
    throw std::invalid_argument("perception.laser.washed_out_min_area_px = " +
                                std::to_string(params_.washed_out_min_area_px) + "; must be >= 0");
  positive(params_.agree_m, "agree_m");
  positive(params_.pair_max_m, "pair_max_m");
  wire::requireInRange(params_.robot_padding_m, 0, 0.2, "perception.laser.robot_padding_m");
  if (params_.min_area_px < 1 || params_.max_area_px < params_.min_area_px)
    throw std::invalid_argument(
        "perception.laser.min_area_px/max_area_px = " + std::to_string(params_.min_area_px) + "/" +
        std::to_string(params_.max_area_px) + "; need 1 <= min_area_px <= max_area_px");
  if (params_.min_sensors < 1)
    throw std::invalid_argument(
        "perception.laser.min_sensors = " + std::to_string(params_.min_sensors) + "; must be >= 1");
}

std::vector<SpotCandidate> LaserDetector::candidates(const wire::SensorFrame& frame,
                                                     int sensor) const {
  std::vector<SpotCandidate> out;
  const wire::IrImage& ir = frame.ir;
  if (ir.width_px <= 0 || ir.height_px <= 0 ||
      ir.data.size() != static_cast<size_t>(ir.width_px) * ir.height_px)
    return out;

  // 1. Contrast against the local background, after smoothing at the spot's scale.
  cv::Mat image(ir.height_px, ir.width_px, CV_8UC1, const_cast<std::uint8_t*>(ir.data.data()));
  cv::Mat f, spot, background;
  image.convertTo(f, CV_32F);
  cv::GaussianBlur(f, spot, cv::Size(0, 0), params_.blur_sigma_px);
  cv::GaussianBlur(f, background, cv::Size(0, 0), params_.background_sigma_px);
  const cv::Mat contrast = spot - background;
  cv::Mat needed = (255.0 - background) * params_.min_contrast_fraction;
  needed = cv::max(needed, params_.min_contrast);
  cv::Mat mask = contrast > needed;  // 8-bit, 255 where true

  // 2. Bright areas: connected pixels above the threshold, of a laser spot's size.
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<double> su(n, 0), sv(n, 0), sw(n, 0), peak(n, 0);
  std::vector<int> raw_peak(n, 0);
  for (int v = 0; v < labels.rows; ++v)
    for (int u = 0; u < labels.cols; ++u) {
      const int l = labels.at<int>(v, u);
      if (l == 0) continue;
      const double w = contrast.at<float>(v, u);
      su[l] += w * (u + 0.5);
      sv[l] += w * (v + 0.5);
      sw[l] += w;
      peak[l] = std::max(peak[l], w);
      raw_peak[l] = std::max<int>(raw_peak[l], image.at<std::uint8_t>(v, u));
    }

  const wire::CameraModel& camera = frame.camera;
  const bool depth_ok = frame.depth.width_px == ir.width_px &&
                        frame.depth.height_px == ir.height_px &&
                        frame.depth.data.size() == ir.data.size() && camera.intrinsics.fx_px > 0 &&
                        camera.intrinsics.fy_px > 0;
  for (int l = 1; l < n; ++l) {
    const int area = stats.at<int>(l, cv::CC_STAT_AREA);
    if (area < params_.min_area_px || area > params_.max_area_px || sw[l] <= 0) continue;
    if (raw_peak[l] < params_.min_peak) continue;
    // Washed out around it (the background at the area's box centre): a few saturated dots
    // merged, unless the area is a spot's size there.
    if (area < params_.washed_out_min_area_px &&
        255.0 - background.at<float>(
                    stats.at<int>(l, cv::CC_STAT_TOP) + stats.at<int>(l, cv::CC_STAT_HEIGHT) / 2,
                    stats.at<int>(l, cv::CC_STAT_LEFT) + stats.at<int>(l, cv::CC_STAT_WIDTH) / 2) <
            params_.min_headroom)
      continue;
    SpotCandidate c;
    c.sensor = sensor;
    c.px = Eigen::Vector2d(su[l] / sw[l], sv[l] / sw[l]);
    c.contrast = peak[l];
    c.peak = raw_peak[l];
    c.area_px = area;
    // 3. Into 3D with this sensor's depth: the median of the valid depths around the spot.
    if (depth_ok) {
      std::vector<float> z;
      const int cu = static_cast<int>(c.px.x()), cv_ = static_cast<int>(c.px.y());
      for (int dv = -params_.depth_window_px; dv <= params_.depth_window_px; ++dv)
        for (int du = -params_.depth_window_px; du <= params_.depth_window_px; ++du) {
          const int u = cu + du, v = cv_ + dv;
          if (!frame.depth.contains(u, v)) continue;
          const float d = frame.depth.at(u, v);
          if (d > 0 && std::isfinite(d)) z.push_back(d);
        }
      if (!z.empty()) {
        std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
        c.has_depth = true;
        c.p_V = camera.X_VS * camera.backProject(c.px.x(), c.px.y(), z[z.size() / 2]);
      }
    }
    out.push_back(c);
  }
  return out;
}

LaserDetection LaserDetector::compute(const std::vector<wire::SensorFrame>& frames,
                                      const OnRobot& on_robot) const {
  LaserDetection result;
  // 1.-3. Candidates in every image, placed in 3D (and not on the robot).
  for (size_t s = 0; s < frames.size(); ++s)
    for (const auto& c : candidates(frames[s], static_cast<int>(s))) result.candidates.push_back(c);
  const PlacedCandidates placed =
      placeOffRobot(frames, on_robot, params_.robot_padding_m, &result.candidates);
  const int robot = placed.on_robot;
  if (placed.off_robot.empty()) {
    result.reason =
        result.candidates.empty() ? "no bright spot in any IR image"
        : robot > 0 ? "bright spots, but only on the robot itself (" + std::to_string(robot) + ")"
                    : "bright spots, but no depth under any of them";
    return result;
  }

  // 4. Positions that agree across sensors: single-linkage groups within agree_m.
  const std::vector<SupportedSpot> supported =
      supportedSpots(clusterAgreeingSpots(placed.off_robot, params_.agree_m), params_);
  if (supported.empty()) {
    result.reason = noAgreementReason(placed, params_.min_sensors);
    return result;
  }

  // 5. One spot: aiming. Two spots at the beams' spacing: confirming (the best supported pair).
  chooseLaserSpots(supported, params_, &result);
  const double agree = params_.agree_m;
  for (auto& c : result.candidates)
    for (const auto& spot : result.spots_V) c.kept |= c.has_depth && (c.p_V - spot).norm() <= agree;
  return result;
}

}  // namespace scooter::perception
