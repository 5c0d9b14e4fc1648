#include "scooter/interface/projector.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace scooter::interface {
namespace {

void positive(double value, const char* field) {
  if (!(value > 0))
    throw std::invalid_argument(std::string("projector wall measurement: ") + field + " = " +
                                std::to_string(value) + "; must be > 0");
}

/// A dark image at the projector's resolution.
wire::ProjectorImage darkImage(const wire::CameraModel& projector) {
  wire::validate(projector.intrinsics, "projector");
  return wire::ProjectorImage(projector.intrinsics.width_px, projector.intrinsics.height_px, 0);
}

/// The image as OpenCV sees it (no copy).
cv::Mat view(wire::ProjectorImage& image) {
  return cv::Mat(image.height_px, image.width_px, CV_8UC1, image.data.data());
}

/// Fills every outer contour of the mask (holes in the region become lit too).
void fillRegions(cv::Mat& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(mask, contours, -1, cv::Scalar(255), cv::FILLED);
}

}  // namespace

wire::Intrinsics calibrateProjector(const wire::WallMeasurement& m) {
  if (m.width_px < 1 || m.height_px < 1)
    throw std::invalid_argument(
        "projector wall measurement: width_px, height_px = " + std::to_string(m.width_px) + ", " +
        std::to_string(m.height_px) + "; must be >= 1");
  positive(m.distance_m, "distance_m (Z)");
  positive(m.width_m, "width_m (W)");
  positive(m.height_m, "height_m (H)");
  if (m.principal_x_m < 0 || m.principal_x_m > m.width_m || m.principal_y_m < 0 ||
      m.principal_y_m > m.height_m)
    throw std::invalid_argument("projector wall measurement: principal point (X, Y) = (" +
                                std::to_string(m.principal_x_m) + ", " +
                                std::to_string(m.principal_y_m) +
                                ") m; must lie on the projected image (0..W, 0..H)");
  wire::Intrinsics k;
  k.width_px = m.width_px;
  k.height_px = m.height_px;
  k.fx_px = m.width_px * m.distance_m / m.width_m;
  k.fy_px = m.height_px * m.distance_m / m.height_m;
  k.cx_px = m.width_px * m.principal_x_m / m.width_m;
  k.cy_px = m.height_px * m.principal_y_m / m.height_m;
  return k;
}

wire::ProjectorImage dsarImage(const wire::CameraModel& projector,
                               const perception::PointCloud& points_V, int close_px) {
  wire::ProjectorImage image = darkImage(projector);
  cv::Mat mask = view(image);
  for (const auto& p : points_V.points_V) {
    if (!p.allFinite()) continue;
    const auto px = projector.projectFromVehicle(p.cast<double>());
    if (!px) continue;
    const int u = static_cast<int>(std::floor(px->x())), v = static_cast<int>(std::floor(px->y()));
    if (image.contains(u, v)) image.at(u, v) = 255;
  }
  if (close_px > 0) {
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(close_px, close_px));
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  }
  fillRegions(mask);
  return image;
}

wire::ProjectorImage dsarSpot(const wire::CameraModel& projector, const Eigen::Vector3d& spot_V,
                              double radius_m) {
  wire::ProjectorImage image = darkImage(projector);
  cv::Mat mask = view(image);
  std::vector<cv::Point> outline;
  for (int i = 0; i < 72; ++i) {
    const double a = 2 * M_PI * i / 72;
    const auto px = projector.projectFromVehicle(
        spot_V + radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0));
    if (px)
      outline.emplace_back(static_cast<int>(std::lround(px->x())),
                           static_cast<int>(std::lround(px->y())));
  }
  if (outline.size() >= 3)
    cv::fillPoly(mask, std::vector<std::vector<cv::Point>>{outline}, cv::Scalar(255));
  return image;
}

}  // namespace scooter::interface
