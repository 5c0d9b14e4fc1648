#include "scooter/interface/monitor.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace scooter::interface {
namespace {

std::optional<cv::Point> pixel(const wire::CameraModel& camera, const Eigen::Vector3d& p_V) {
  const auto px = camera.projectFromVehicle(p_V);
  if (!px) return std::nullopt;
  return cv::Point(static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y())));
}

/// The 2F-85's outline in the tcp frame (z approach, y closing): two fingers, the palm, the
/// wrist stub.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> gripperOutline(double width_m) {
  const double half = std::max(0.005, width_m / 2);
  return {{{0, -half, 0.02}, {0, -half, -0.06}},
          {{0, half, 0.02}, {0, half, -0.06}},
          {{0, -half - 0.01, -0.06}, {0, half + 0.01, -0.06}},
          {{0, 0, -0.06}, {0, 0, -0.14}}};
}

}  // namespace

wire::CameraModel monitorViewpoint(int width_px, int height_px) {
  wire::CameraModel camera;
  camera.intrinsics.width_px = width_px;
  camera.intrinsics.height_px = height_px;
  camera.intrinsics.fx_px = camera.intrinsics.fy_px = 0.9 * width_px;
  camera.intrinsics.cx_px = width_px / 2.0;
  camera.intrinsics.cy_px = height_px / 2.0;
  // From above the user's head (the seat is 0.3 m behind the vehicle origin) towards the middle
  // of the workspace, 1.1 m ahead at table height.
  const Eigen::Vector3d eye(0.0, -0.25, 1.55), at(0.0, 1.1, 0.55);
  const Eigen::Vector3d z = (at - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();  // right
  const Eigen::Vector3d y = z.cross(x);                                      // down
  camera.X_VS.linear() << x, y, z;
  camera.X_VS.translation() = eye;
  return camera;
}

wire::RgbImage drawMonitor(const wire::MonitorFrame& frame, const perception::PointCloud& cloud,
                           const wire::CameraModel& viewpoint) {
  const wire::Intrinsics& k = viewpoint.intrinsics;
  wire::validate(k, "monitor viewpoint");
  cv::Mat image(k.height_px, k.width_px, CV_8UC3, cv::Scalar(30, 30, 30));
  // The cloud: nearest point per pixel, grey by height (0.3 m dark .. 1.3 m light).
  std::vector<float> nearest(static_cast<std::size_t>(k.width_px) * k.height_px,
                             std::numeric_limits<float>::infinity());
  const Eigen::Isometry3d X_SV = viewpoint.X_VS.inverse();
  for (const auto& p : cloud.points_V) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d p_S = X_SV * p.cast<double>();
    if (p_S.z() <= 0.05) continue;
    const int u = static_cast<int>(k.fx_px * p_S.x() / p_S.z() + k.cx_px);
    const int v = static_cast<int>(k.fy_px * p_S.y() / p_S.z() + k.cy_px);
    if (u < 0 || v < 0 || u >= k.width_px || v >= k.height_px) continue;
    float& z = nearest[static_cast<std::size_t>(v) * k.width_px + u];
    if (p_S.z() >= z) continue;
    z = static_cast<float>(p_S.z());
    const int grey = static_cast<int>(60 + 170 * std::clamp((p.z() - 0.3) / 1.0, 0.0, 1.0));
    image.at<cv::Vec3b>(v, u) = cv::Vec3b(grey, grey, grey);
  }
  // The grasp clusters (BGR colours: OpenCV's order; written out as RGB below).
  const int n = static_cast<int>(frame.clusters.size());
  for (int i = 0; i < n; ++i) {
    const bool current = i == frame.current;
    const cv::Scalar colour = current ? cv::Scalar(60, 220, 60) : cv::Scalar(40, 150, 255);
    const wire::MonitorGrasp& g = frame.clusters[i];
    for (const auto& [a, b] : gripperOutline(g.width_m)) {
      const auto pa = pixel(viewpoint, g.X_VTcp * a), pb = pixel(viewpoint, g.X_VTcp * b);
      if (pa && pb) cv::line(image, *pa, *pb, colour, current ? 3 : 1, cv::LINE_AA);
    }
    if (current)
      if (const auto label = pixel(viewpoint, g.X_VTcp * Eigen::Vector3d(0, 0, -0.16)))
        cv::putText(image, std::to_string(i + 1) + "/" + std::to_string(n),
                    *label + cv::Point(6, 0), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 2,
                    cv::LINE_AA);
  }
  if (frame.laser_V)
    if (const auto p = pixel(viewpoint, *frame.laser_V))
      cv::circle(image, *p, 7, cv::Scalar(40, 40, 255), 2, cv::LINE_AA);
  // The status line.
  cv::rectangle(image, cv::Rect(0, 0, k.width_px, 30), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(image, frame.status, cv::Point(10, 21), cv::FONT_HERSHEY_SIMPLEX, 0.6,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  wire::RgbImage out;
  out.width_px = k.width_px;
  out.height_px = k.height_px;
  out.data.resize(static_cast<std::size_t>(k.width_px) * k.height_px * 3);
  cv::Mat rgb(k.height_px, k.width_px, CV_8UC3, out.data.data());
  cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  return out;
}

}  // namespace scooter::interface
