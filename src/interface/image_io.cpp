#include "scooter/interface/image_io.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Core>

#include <stdexcept>

namespace scooter::interface {
namespace {

void write(const std::filesystem::path& path, const cv::Mat& mat) {
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), mat);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path.string() + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path.string() + ": cannot write PNG");
}

}  // namespace

void writePng(const std::filesystem::path& path, const wire::GrayImage& image) {
  cv::Mat mat(image.height_px, image.width_px, CV_8UC1,
              const_cast<std::uint8_t*>(image.data.data()));
  write(path, mat);
}

void writePng(const std::filesystem::path& path, const wire::RgbImage& image) {
  cv::Mat rgb(image.height_px, image.width_px, CV_8UC3,
              const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  write(path, bgr);
}

wire::RgbImage colorizeDepth(const wire::DepthImage& depth, double near_m, double far_m) {
  const int w = depth.width_px, h = depth.height_px;
  cv::Mat scaled(h, w, CV_8UC1);
  cv::Mat valid(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = depth.at(u, v);
      const double t = (z - near_m) / (far_m - near_m);
      scaled.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(255.0 * (1.0 - t));
      valid.at<std::uint8_t>(v, u) = z > 0 ? 255 : 0;
    }
  cv::Mat colored;
  cv::applyColorMap(scaled, colored, cv::COLORMAP_TURBO);
  cv::Mat black = cv::Mat::zeros(h, w, CV_8UC3);
  black.copyTo(colored, ~valid);
  cv::cvtColor(colored, colored, cv::COLOR_BGR2RGB);
  wire::RgbImage out;
  out.width_px = w;
  out.height_px = h;
  out.data.assign(colored.data, colored.data + static_cast<size_t>(w) * h * 3);
  return out;
}

wire::RgbImage markSpots(const wire::IrImage& ir, const std::vector<Eigen::Vector2d>& accepted,
                         const std::vector<Eigen::Vector2d>& rejected) {
  cv::Mat grey(ir.height_px, ir.width_px, CV_8UC1, const_cast<std::uint8_t*>(ir.data.data()));
  cv::Mat rgb;
  cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
  for (const auto& p : rejected)
    cv::circle(rgb, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 6,
               cv::Scalar(255, 40, 40), 1, cv::LINE_AA);
  for (const auto& p : accepted)
    cv::circle(rgb, cv::Point(static_cast<int>(p.x()), static_cast<int>(p.y())), 9,
               cv::Scalar(40, 255, 40), 2, cv::LINE_AA);
  wire::RgbImage out;
  out.width_px = ir.width_px;
  out.height_px = ir.height_px;
  out.data.assign(rgb.data, rgb.data + static_cast<size_t>(ir.width_px) * ir.height_px * 3);
  return out;
}

}  // namespace scooter::interface
