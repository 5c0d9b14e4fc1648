#include "free_space.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace scooter::grasping {

FreeSpace::FreeSpace(const perception::PointCloud& full, double margin_m, const Eigen::Vector3f& lo,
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

bool FreeSpace::seen(const Eigen::Vector3f& p_V) const {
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

}  // namespace scooter::grasping
