#include "hand_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "numeric.hpp"

namespace scooter::grasping {
HandSearch::HandSearch(const DetectorParams& params, const FreeSpace& free_space, bool occlusion,
                       const Eigen::Vector3f& seed, const Eigen::Matrix3f& R_VH,
                       const std::vector<Eigen::Vector3f>& obstacles,
                       const std::vector<Eigen::Vector3f>& object,
                       const std::vector<Eigen::Vector3f>& object_normals,
                       std::optional<SupportInHand> support, const UnseenEstimate* unseen,
                       const std::vector<Eigen::Vector3f>& far_side)
    : params_(params),
      free_space_(free_space),
      occlusion_(occlusion),
      seed_(seed),
      R_VH_(R_VH),
      R_HV_(R_VH.transpose()),
      half_open_(static_cast<float>(params.hand.max_opening_m / 2)),
      fw_(static_cast<float>(params.hand.finger_width_m)),
      fz_(static_cast<float>(params.hand.finger_height_m / 2)),
      hd_(static_cast<float>(params.hand.hand_depth_m)),
      tip_ahead_(static_cast<float>(params.hand.pad_center_m)),
      py_(std::max(static_cast<float>(params.hand.palm_width_m / 2), half_open_ + fw_)),
      object_H_(object.size()),
      far_side_H_(far_side.size()),
      unseen_(unseen),
      object_normals_(object_normals),
      support_(support) {
  std::vector<Eigen::Vector3f> obstacles_H(obstacles.size());
  for (size_t j = 0; j < obstacles_H.size(); ++j) obstacles_H[j] = R_HV_ * obstacles[j];
  for (size_t j = 0; j < object_H_.size(); ++j) object_H_[j] = R_HV_ * object[j];
  for (size_t j = 0; j < far_side_H_.size(); ++j) far_side_H_[j] = R_HV_ * far_side[j];
  // The nearest obstacle along the approach in 1 mm bins across the closing direction: for the
  // fingers' height band and for the palm's. Queries then cost a few hundred bins.
  y_extent_ = 2 * half_open_ + fw_ + py_ + kBin;
  bins_ = static_cast<int>(std::ceil(2 * y_extent_ / kBin)) + 1;
  finger_min_.assign(bins_, kInf);
  palm_min_.assign(bins_, kInf);
  for (const auto& q : obstacles_H) {
    const int bin = static_cast<int>(std::floor((q.y() + y_extent_) / kBin));
    if (bin < 0 || bin >= bins_) continue;
    palm_min_[bin] = std::min(palm_min_[bin], q.x());
    if (std::abs(q.z()) <= fz_) finger_min_[bin] = std::min(finger_min_[bin], q.x());
  }
}

float HandSearch::rangeMin(const std::vector<float>& table, float y0, float y1) const {
  const int b0 = std::max(0, static_cast<int>(std::floor((y0 + y_extent_) / kBin)));
  const int b1 = std::min(bins_ - 1, static_cast<int>(std::floor((y1 + y_extent_) / kBin)));
  float m = kInf;
  for (int b = b0; b <= b1; ++b) m = std::min(m, table[b]);
  return m;
}

HandSearch::Depth HandSearch::depth(float c) const {
  Depth d;
  d.start = rangeMin(finger_min_, c - half_open_ - fw_, c + half_open_ + fw_);
  const float finger_limit = std::min(rangeMin(finger_min_, c - half_open_ - fw_, c - half_open_),
                                      rangeMin(finger_min_, c + half_open_, c + half_open_ + fw_));
  const float palm_limit =
      rangeMin(palm_min_, c - py_, c + py_) + hd_;  // palm front: hd behind the tips
  d.cloud = std::min(finger_limit, palm_limit) - 1e-4f;
  // The support: where going deeper brings the hand nearer it (the approach points into it),
  // the hand's height above it falls by -m.x per metre of depth.
  if (support_ && support_->m.x() < -1e-6f)
    d.support = (supportHeight(c, 0) - support_->clearance) / -support_->m.x();
  return d;
}

float HandSearch::supportHeight(float c, float tip) const {
  const Eigen::Vector3f& m = support_->m;
  // The lowest corner of a box [x0, x1] x [y0, y1] x [z0, z1] (hand frame).
  const auto low = [&](float x0, float x1, float y0, float y1, float z0, float z1) {
    return support_->h0 + std::min(m.x() * x0, m.x() * x1) + std::min(m.y() * y0, m.y() * y1) +
           std::min(m.z() * z0, m.z() * z1);
  };
  const float sweep = static_cast<float>(params_.approach_sweep_m);
  const float pd = static_cast<float>(params_.hand.palm_depth_m);
  const float pz = static_cast<float>(params_.hand.palm_height_m / 2);
  const float fingers =
      low(tip - hd_ - sweep, tip, c - half_open_ - fw_, c + half_open_ + fw_, -fz_, fz_);
  const float palm = low(tip - hd_ - pd, tip - hd_, c - py_, c + py_, -pz, pz);
  return std::min(fingers, palm);
}

int HandSearch::closingRegion(float c, float tip, float* ymin, float* ymax) const {
  *ymin = kInf;
  *ymax = -kInf;
  int count = 0;
  for (const auto& q : object_H_)
    if (q.x() <= tip && q.x() >= tip - hd_ && std::abs(q.y() - c) < half_open_) {
      *ymin = std::min(*ymin, q.y());
      *ymax = std::max(*ymax, q.y());
      ++count;
    }
  if (count > 0)
    for (const auto& q : far_side_H_)
      if (q.x() <= tip && q.x() >= tip - hd_ && std::abs(q.y() - c) < half_open_) {
        *ymin = std::min(*ymin, q.y());
        *ymax = std::max(*ymax, q.y());
      }
  return count;
}

bool HandSearch::fingersFree(float c, float tip) const {
  constexpr float kStep = 0.006f;
  const float sweep = static_cast<float>(params_.approach_sweep_m);
  for (float side : {1.0f, -1.0f}) {
    for (float x = tip; x >= tip - hd_ - sweep; x -= kStep)
      for (float dy : {0.0f, fw_})
        for (float z : {-fz_, 0.0f, fz_}) {
          const Eigen::Vector3f q_H(x, c + side * (half_open_ + dy), z);
          const Eigen::Vector3f q_V = seed_ + R_VH_ * q_H;
          if (!free_space_.seen(q_V) && (!unseen_ || unseen_->filled(q_V))) return false;
        }
  }
  return true;
}

float HandSearch::hiddenFraction(float y_contact, float toward, float tip) const {
  int hidden = 0, total = 0;
  for (float dy : {0.001f, 0.004f, 0.008f})
    for (float x = tip; x >= tip - hd_; x -= 0.004f)
      for (float z : {-fz_, 0.0f, fz_}) {
        ++total;
        hidden += !free_space_.seen(seed_ + R_VH_ * Eigen::Vector3f(x, y_contact + toward * dy, z));
      }
  return static_cast<float>(hidden) / static_cast<float>(total);
}

std::optional<Candidate> HandSearch::at(int l) const {
  float centre = -half_open_ + (l + 0.5f) * 2 * half_open_ / params_.lateral_steps;
  float tip = 0, ymin = 0, ymax = 0;
  int count = 0;
  bool ok = false;
  // 5. As deep as the hand fits: against the cloud one collision voxel short of its nearest
  // point (the obstacles are the cloud thinned to that voxel: a surface may lie up to a voxel
  // nearer than the point standing for it), against the support exactly (its clearance is the
  // margin); 6. centre the hand on what lies between the fingers, and again from there (twice:
  // centring frees the fingers).
  const float voxel = static_cast<float>(params_.collision_voxel_m);
  for (int pass = 0; pass < 3; ++pass) {
    const Depth d = depth(centre);
    if (!std::isfinite(d.start) || d.limit() < d.start) {
      ok = false;
      break;
    }
    tip = std::min(d.cloud - voxel, d.support);
    count = closingRegion(centre, tip, &ymin, &ymax);
    if (count < params_.min_closing_points) {
      ok = false;
      break;
    }
    ok = true;
    const float next = 0.5f * (ymin + ymax);
    if (std::abs(next - centre) < 1e-4f) break;
    if (pass < 2) centre = next;
  }
  // The seed must lie between the fingers (tips at most a hand depth past it).
  if (!ok || tip < 0 || tip - hd_ > 0) return std::nullopt;
  // 7. The hand, centred, must still be free at that depth; the width must fit.
  if (depth(centre).limit() < tip) return std::nullopt;
  count = closingRegion(centre, tip, &ymin, &ymax);
  if (count < params_.min_closing_points) return std::nullopt;
  const double width = (ymax - ymin) + 2 * params_.width_margin_m;
  if (width > params_.hand.max_opening_m) return std::nullopt;
  // The hand and the fingers' way in above the support.
  if (support_ && supportHeight(centre, tip) < support_->clearance - 1e-5f) return std::nullopt;
  // 8. Both fingers, open, and their way in must lie in space a sensor saw free or that the
  // estimate of the unseen leaves empty.
  if (occlusion_ && !fingersFree(centre, tip)) return std::nullopt;

  Candidate cand;
  if (occlusion_) {
    cand.jaw_hidden[0] = hiddenFraction(ymin, 1, tip);
    cand.jaw_hidden[1] = hiddenFraction(ymax, -1, tip);
  }
  const Eigen::Vector3f tcp_H(tip - tip_ahead_, centre, 0);
  cand.X_VG.linear() = R_VH_.cast<double>();
  cand.X_VG.translation() = (seed_ + R_VH_ * tcp_H).cast<double>();
  cand.width_m = width;
  for (size_t j = 0; j < object_H_.size(); ++j) {
    const auto& q = object_H_[j];
    if (q.x() <= tip && q.x() >= tip - hd_ && std::abs(q.y() - centre) < half_open_) {
      cand.closing_points_G.push_back(q - tcp_H);
      cand.closing_normals_G.push_back(R_HV_ * object_normals_[j]);
    }
  }
  return cand;
}

}  // namespace scooter::grasping
