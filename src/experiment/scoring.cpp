#include "scooter/experiment/scoring.hpp"

#include <algorithm>
#include <cmath>

#include <stdexcept>

namespace scooter::experiment {

SegmentScore scoreSegment(const perception::PointCloud& cloud, const std::vector<int>& segment,
                          const std::vector<wire::Image<std::int16_t>>& ids, int target) {
  if (cloud.pixel.size() != cloud.size() || cloud.sensor.size() != cloud.size())
    throw std::invalid_argument("[experiment::scoreSegment] cloud lacks per-point sensor/pixel");
  auto isTarget = [&](int i) {
    const auto& image = ids.at(cloud.sensor[i]);
    return image.data.at(cloud.pixel[i]) == target;
  };
  SegmentScore score;
  score.segment_points = segment.size();
  for (size_t i = 0; i < cloud.size(); ++i) score.target_points += isTarget(static_cast<int>(i));
  size_t hits = 0;
  for (int i : segment) hits += isTarget(i);
  score.precision = segment.empty() ? 0.0 : static_cast<double>(hits) / segment.size();
  score.recall = score.target_points == 0 ? 0.0 : static_cast<double>(hits) / score.target_points;
  return score;
}

Poses_V objectPoses_V(const twin::World& world) {
  Poses_V poses;
  const Eigen::Isometry3d X_VW = world.X_WV().inverse();
  for (const auto& o : world.scene().objects())
    poses[o.spec.name] = X_VW * world.objectPose(o.spec.name);
  return poses;
}

BetweenFingers betweenFingers(const grasping::Grasp& g, const twin::SceneModel& scene,
                              const Poses_V& poses_V, const std::string& target) {
  // The closing region in the hand frame G (grasp.hpp): along the approach from the fingers' base
  // to their tips, across the grasp's opening between the pads, the fingers' height along the
  // hand axis; sampled at 2 mm, cell centres.
  const grasping::HandGeometry hand;  // the 2F-85 (hand_geometry.hpp)
  constexpr double kStep_m = 0.002;
  const Eigen::Vector3d lo(hand.pad_center_m - hand.hand_depth_m, -g.width_m / 2,
                           -hand.finger_height_m / 2);
  const Eigen::Vector3d hi(hand.pad_center_m, g.width_m / 2, hand.finger_height_m / 2);
  const Eigen::Array3i n = ((hi - lo) / kStep_m).array().ceil().cast<int>().max(1);
  // Each object's pose relative to the hand: p_O = X_OG p_G.
  struct Near {
    const twin::SceneObject* object;
    Eigen::Isometry3d X_OG;
  };
  std::vector<Near> near;
  const double reach = (hi - lo).norm();
  for (const auto& o : scene.objects()) {
    const auto at = poses_V.find(o.spec.name);
    if (at == poses_V.end()) continue;
    const Eigen::Isometry3d X_OG = at->second.inverse() * g.X_VG;
    if (X_OG.translation().norm() > reach + o.spec.size_m.norm()) continue;  // far from the hand
    near.push_back({&o, X_OG});
  }
  BetweenFingers between;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const Eigen::Vector3d p_G =
            lo + ((Eigen::Array3d(i, j, k) + 0.5) * (hi - lo).array() / n.cast<double>()).matrix();
        for (const auto& o : near)
          if (o.object->contains(o.X_OG * p_G)) {
            (o.object->spec.name == target ? between.target : between.others) += 1;
            break;
          }
      }
  return between;
}

bool graspOnTarget(const grasping::Grasp& g, const twin::SceneModel& scene, const Poses_V& poses_V,
                   const std::string& target) {
  const BetweenFingers b = betweenFingers(g, scene, poses_V, target);
  return b.target > 0 && b.target >= b.others;
}

std::string liftedOther(const twin::World& world, const Poses_V& poses_V,
                        const std::string& target) {
  for (const auto& [name, X_VO] : poses_V) {
    if (name == target) continue;
    const double z_then = (world.X_WV() * X_VO).translation().z();
    if (world.objectPose(name).translation().z() > z_then + 0.03) return name;
  }
  return "";
}

PickJudgement judgePick(const twin::World& world, const workflow::AttemptRecord& rec,
                        const std::string& target, const Poses_V& poses_V) {
  using workflow::Failure;
  PickJudgement j;
  j.detected = rec.selected && graspOnTarget(*rec.selected, world.scene(), poses_V, target);
  j.grasped = world.inBasket(target);
  j.failure = rec.failure;
  if (j.failure == Failure::kNone && !j.detected) j.failure = Failure::kWrongObject;
  if (j.failure == Failure::kNone && !j.grasped) j.failure = Failure::kExecute;
  if (!j.grasped && !liftedOther(world, poses_V, target).empty()) j.failure = Failure::kWrongObject;
  if (j.grasped) j.failure = Failure::kNone;
  return j;
}

bool inHand(const twin::World& world, const std::string& target) {
  const Eigen::Vector3d p = world.objectPose(target).translation();
  const double reach = 0.5 * world.scene().object(target).spec.size_m.norm() + 0.02;
  return (p - world.X_WTcp().translation()).norm() <= reach;
}

bool heldInHand(const twin::World& world, const std::string& target) {
  const std::vector<std::string> contacts = world.objectContacts(target);
  bool left = false, right = false;
  for (const std::string& geom : contacts) {
    if (!twin::isHandGeom(geom)) return false;  // it rests on something else too
    left = left || geom.find("left") != std::string::npos;
    right = right || geom.find("right") != std::string::npos;
  }
  return left && right;
}

PickJudgement judgeHold(const twin::World& world, const workflow::AttemptRecord& rec,
                        const std::string& target, const Poses_V& poses_V) {
  using workflow::Failure;
  PickJudgement j;
  j.detected = rec.selected && graspOnTarget(*rec.selected, world.scene(), poses_V, target);
  j.grasped = heldInHand(world, target);
  j.failure = rec.failure;
  if (j.failure == Failure::kNone && !j.detected) j.failure = Failure::kWrongObject;
  if (j.failure == Failure::kNone && !j.grasped) j.failure = Failure::kExecute;
  if (!(j.grasped && j.detected) && !liftedOther(world, poses_V, target).empty())
    j.failure = Failure::kWrongObject;
  if (j.grasped && j.detected) j.failure = Failure::kNone;
  return j;
}

bool onSurface(const twin::World& world, const std::string& object, const twin::Surface& surface,
               double tolerance_m) {
  const Eigen::Vector3d p_S = surface.X_WS.inverse() * world.objectPose(object).translation();
  return std::abs(world.lowestCorner_z(object) - surface.X_WS.translation().z()) <= tolerance_m &&
         std::abs(p_S.x()) <= surface.half_extent_m.x() &&
         std::abs(p_S.y()) <= surface.half_extent_m.y();
}

PlaceJudgement judgePlace(const twin::World& world, const workflow::AttemptRecord& rec,
                          const std::string& target, const twin::Surface& surface,
                          const Eigen::Vector3d& spot_W) {
  PlaceJudgement j;
  const Eigen::Isometry3d X_WO = world.objectPose(target);
  j.error_m = (X_WO.translation() - spot_W).head<2>().norm();
  if (inHand(world, target))
    j.detail = "still in the hand";
  else if (!onSurface(world, target, surface))
    j.detail = "not on " + surface.name;
  else if (world.objectLinearVelocity(target).norm() > 0.02)
    j.detail = "not at rest";
  j.placed = j.detail.empty();
  if (j.placed) return j;  // there, whatever the stack thinks of its last step
  if (rec.failure != workflow::Failure::kNone)
    j.failure = rec.failure, j.detail = rec.detail;
  else
    j.failure = workflow::Failure::kExecute;
  return j;
}

}  // namespace scooter::experiment
