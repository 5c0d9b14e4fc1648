#include "unseen_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "numeric.hpp"

namespace scooter::grasping {
namespace {

/// Below or behind a seen surface the test for free space starts this far from it: nearer, the
/// test's margin still counts a sample as seen (the surface itself).
constexpr float kFirstBehind = 0.010f;

}  // namespace

UnseenEstimate::UnseenEstimate(const FreeSpace& free_space, const perception::Plane& support,
                               const std::vector<Eigen::Vector3f>& target,
                               const std::vector<Eigen::Vector3f>& obstacles,
                               const Eigen::Vector3f& view_from)
    : free_space_(free_space) {
  const Eigen::Vector3d n = support.normal.normalized();
  up_ = n.cast<float>();
  e1_ = (std::abs(up_.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY())
            .cross(up_)
            .normalized();
  e2_ = up_.cross(e1_);
  origin_ = (-support.d / support.normal.norm() * n).cast<float>();

  // The target's far side first (its mirror images), so the grid spans it.
  Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
  for (const auto& p : target) centroid += p;
  if (!target.empty()) centroid /= static_cast<float>(target.size());
  Eigen::Vector2f look = (plane(centroid) - plane(view_from)).head<2>();
  struct Sweep {
    Eigen::Vector3f from;  // (u, v, h)
    float length;
  };
  std::vector<Sweep> sweeps;
  if (look.norm() > 1e-3f && !target.empty()) {
    look.normalize();
    const Eigen::Vector2f across(-look.y(), look.x());
    float a0 = kInf, a1 = -kInf, w0 = kInf, w1 = -kInf, top = -kInf;
    for (const auto& p : target) {
      const Eigen::Vector3f uvh = plane(p);
      const Eigen::Vector2f uv = uvh.head<2>();
      a0 = std::min(a0, uv.dot(look)), a1 = std::max(a1, uv.dot(look));
      w0 = std::min(w0, uv.dot(across)), w1 = std::max(w1, uv.dot(across));
      top = std::max(top, uvh.z());
    }
    // Seen from above its top, its depth along the view is seen; from below it, not.
    const bool depth_seen = plane(view_from).z() > top + kFirstBehind;
    const float mirror =
        depth_seen ? 0.5f * (a0 + a1) : std::max(0.5f * (a0 + a1), a0 + 0.5f * (w1 - w0));
    for (const auto& p : target) {
      const Eigen::Vector3f uvh = plane(p);
      const float a = uvh.head<2>().dot(look);
      if (uvh.z() > 0 && a < mirror) sweeps.push_back({uvh, 2 * (mirror - a)});
    }
    // Each point back along the view to its mirror image, while no sensor saw the space free.
    for (Sweep& s : sweeps) {
      float t = kCell;
      for (; t <= s.length; t += kCell) {
        Eigen::Vector3f q = s.from;
        q.head<2>() += t * look;
        if (t >= kFirstBehind && free_space_.seen(vehicle(q))) break;
      }
      s.length = t - kCell;
      if (s.length <= 0) continue;
      Eigen::Vector3f end = s.from;
      end.head<2>() += s.length * look;
      far_side_.push_back(vehicle(end));
    }
  }

  // The grid over everything seen near the target and the far side, a cell to spare.
  float u0 = kInf, v0 = kInf, u1 = -kInf, v1 = -kInf;
  const auto extend = [&](const Eigen::Vector3f& p_V) {
    const Eigen::Vector3f uvh = plane(p_V);
    u0 = std::min(u0, uvh.x()), u1 = std::max(u1, uvh.x());
    v0 = std::min(v0, uvh.y()), v1 = std::max(v1, uvh.y());
  };
  for (const auto& p : obstacles) extend(p);
  for (const auto& p : target) extend(p);
  for (const auto& p : far_side_) extend(p);
  if (!(u1 >= u0 && v1 >= v0)) return;
  u0_ = u0 - kCell, v0_ = v0 - kCell;
  nu_ = static_cast<int>(std::ceil((u1 - u0_) / kCell)) + 2;
  nv_ = static_cast<int>(std::ceil((v1 - v0_) / kCell)) + 2;
  columns_.assign(static_cast<size_t>(nu_) * nv_, {});

  // The far side's columns: down to the support from each sweep's height.
  for (const Sweep& s : sweeps)
    for (float t = 0; t <= s.length; t += kCell) {
      const Eigen::Vector2f uv = s.from.head<2>() + t * look;
      fill(uv.x(), uv.y(), 0, s.from.z());
    }

  // Below each seen surface, highest first in each cell (a point inside a filled part adds
  // nothing).
  std::vector<Eigen::Vector3f> seen(obstacles.size());
  for (size_t i = 0; i < obstacles.size(); ++i) seen[i] = plane(obstacles[i]);
  std::sort(seen.begin(), seen.end(),
            [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.z() > b.z(); });
  for (const auto& uvh : seen) {
    if (uvh.z() <= 0) continue;
    const int c = cell(uvh.x(), uvh.y());
    if (c < 0) continue;
    const auto& column = columns_[c];
    if (std::any_of(column.begin(), column.end(), [&](const std::pair<float, float>& r) {
          return uvh.z() >= r.first && uvh.z() <= r.second;
        }))
      continue;
    fill(uvh.x(), uvh.y(), hiddenBelow(vehicle(uvh), uvh.z()), uvh.z());
  }
}

Eigen::Vector3f UnseenEstimate::plane(const Eigen::Vector3f& p_V) const {
  const Eigen::Vector3f d = p_V - origin_;
  return {d.dot(e1_), d.dot(e2_), d.dot(up_)};
}

Eigen::Vector3f UnseenEstimate::vehicle(const Eigen::Vector3f& uvh) const {
  return origin_ + uvh.x() * e1_ + uvh.y() * e2_ + uvh.z() * up_;
}

int UnseenEstimate::cell(float u, float v) const {
  const int i = static_cast<int>(std::floor((u - u0_) / kCell));
  const int j = static_cast<int>(std::floor((v - v0_) / kCell));
  if (i < 0 || j < 0 || i >= nu_ || j >= nv_) return -1;
  return j * nu_ + i;
}

void UnseenEstimate::fill(float u, float v, float h0, float h1) {
  const int c = cell(u, v);
  if (c < 0) return;
  auto& column = columns_[c];
  for (auto& r : column)
    if (h0 <= r.second + kCell && h1 >= r.first - kCell) {  // overlapping: one range
      r.first = std::min(r.first, h0), r.second = std::max(r.second, h1);
      return;
    }
  column.emplace_back(h0, h1);
}

float UnseenEstimate::hiddenBelow(const Eigen::Vector3f& p_V, float h) const {
  float low = h;
  for (float below = kFirstBehind; h - below > 0; below += kCell) {
    if (free_space_.seen(p_V - below * up_)) return low;
    low = h - below;
  }
  return 0;
}

bool UnseenEstimate::filled(const Eigen::Vector3f& p_V) const {
  if (columns_.empty()) return false;
  const Eigen::Vector3f uvh = plane(p_V);
  const int i = static_cast<int>(std::floor((uvh.x() - u0_) / kCell));
  const int j = static_cast<int>(std::floor((uvh.y() - v0_) / kCell));
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      const int ii = i + di, jj = j + dj;
      if (ii < 0 || jj < 0 || ii >= nu_ || jj >= nv_) continue;
      for (const auto& r : columns_[jj * nu_ + ii])
        if (uvh.z() >= r.first - kCell && uvh.z() <= r.second + kCell) return true;
    }
  return false;
}

}  // namespace scooter::grasping
