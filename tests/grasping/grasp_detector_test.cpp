#include "scooter/grasping/grasp_detector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "scooter/grasping/grasp_io.hpp"

namespace scooter::grasping {
namespace {

/// The test's own reading of the hand's volume, from HandGeometry's documented fields and the hand
/// frame of grasp.hpp (x approach, y closing, z hand axis; the tcp at the pads' centre, the
/// fingertips pad_center_m ahead of it), not the detector's handCollides: the points of `cloud_V`
/// that lie more than `tolerance_m` inside a finger (open at `opening_m`) or the palm.
int pointsInsideHand(const HandGeometry& hand, const Eigen::Isometry3d& X_VG, double opening_m,
                     const std::vector<Eigen::Vector3f>& cloud_V, double tolerance_m) {
  using Box = Eigen::AlignedBox3d;
  const double tips = hand.pad_center_m, knuckles = hand.pad_center_m - hand.hand_depth_m;
  const double inner = opening_m / 2, outer = inner + hand.finger_width_m;
  const Box left(Eigen::Vector3d(knuckles, -outer, -hand.finger_height_m / 2),
                 Eigen::Vector3d(tips, -inner, hand.finger_height_m / 2));
  const Box right(Eigen::Vector3d(knuckles, inner, -hand.finger_height_m / 2),
                  Eigen::Vector3d(tips, outer, hand.finger_height_m / 2));
  // The gripper's body behind the fingers: as wide as the palm, or the open fingers if wider.
  const double body_y = std::max(hand.palm_width_m / 2, outer);
  const Box palm(Eigen::Vector3d(knuckles - hand.palm_depth_m, -body_y, -hand.palm_height_m / 2),
                 Eigen::Vector3d(knuckles, body_y, hand.palm_height_m / 2));
  const Eigen::Isometry3d X_GV = X_VG.inverse();
  int inside = 0;
  for (const auto& p : cloud_V) {
    const Eigen::Vector3d q = X_GV * p.cast<double>();
    for (const Box& box : {left, right, palm}) {
      // Depth inside the box: the distance to its nearest face, for a point within it.
      if (!box.contains(q)) continue;
      const double depth = std::min((q - box.min()).minCoeff(), (box.max() - q).minCoeff());
      if (depth > tolerance_m) {
        ++inside;
        break;
      }
    }
  }
  return inside;
}

/// A complete scan of an upright cylinder (radius r, height h) standing on a table at z = 0,
/// with the table's surface around it.
perception::PointCloud cylinderOnTable(double r, double h, perception::PointCloud* table) {
  perception::PointCloud c;
  for (int k = 0; k < 90; ++k)
    for (int j = 0; j <= 60; ++j) {
      const double a = 2 * M_PI * k / 90;
      c.points_V.emplace_back(r * std::cos(a), r * std::sin(a), h * j / 60.0);
    }
  for (double x = -r; x <= r; x += 0.003)
    for (double y = -r; y <= r; y += 0.003)
      if (x * x + y * y <= r * r) c.points_V.emplace_back(x, y, h);
  c.viewpoints_V = {Eigen::Vector3f::Zero()};
  *table = c;
  for (double x = -0.25; x <= 0.25; x += 0.004)
    for (double y = -0.25; y <= 0.25; y += 0.004)
      if (x * x + y * y > r * r) table->points_V.emplace_back(x, y, 0);
  return c;
}

TEST(HandGeometry, TheDetectorsCollisionCheckAgreesWithTheTestsOwnReading) {
  // Random hand poses and points around them (seeded): handCollides and pointsInsideHand agree on
  // every pose, so the detector tests below check against the hand as documented.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const HandGeometry hand;
  int collide = 0, poses = 0;
  for (int k = 0; k < 300; ++k, ++poses) {
    const Eigen::Vector3d approach(unit(rng), unit(rng), unit(rng)),
        closing(unit(rng), unit(rng), unit(rng));
    const Eigen::Isometry3d X_VG =
        handFrame(Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.05, approach, closing);
    std::vector<Eigen::Vector3f> points;
    for (int j = 0; j < 20; ++j)
      points.emplace_back((Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 0.12).cast<float>());
    const double opening = 0.085 * (0.5 + 0.5 * std::abs(unit(rng)));
    const bool ours = pointsInsideHand(hand, X_VG, opening, points, 0.003) > 0;
    EXPECT_EQ(handCollides(hand, X_VG, opening, points, 0.003), ours) << "pose " << k;
    collide += ours;
  }
  // Both outcomes occur (the check is not vacuous).
  EXPECT_GT(collide, poses / 10);
  EXPECT_LT(collide, poses - poses / 10);
}

TEST(OurGraspDetector, GraspsACanWithoutTouchingTheTableOrTheCan) {
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.033, 0.122, &full);
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  const OurGraspDetector detector(params);
  const auto grasps = detector.detect(full, can);
  ASSERT_FALSE(grasps.empty());
  for (size_t i = 1; i < grasps.size(); ++i) EXPECT_GE(grasps[i - 1].score, grasps[i].score);
  for (const auto& g : grasps) {
    EXPECT_GE(g.score, params.min_score);
    EXPECT_LE(g.score, 1.0);
    EXPECT_LE(g.width_m, 0.085);
    EXPECT_GT(g.width_m, 0.06);  // across the can's 66 mm, not a chord of its rim
    EXPECT_EQ(
        pointsInsideHand(params.hand, g.X_VG, params.hand.max_opening_m, full.points_V, 0.004), 0);
  }
}

/// The lowest point (V z) of a hand's fingers and palm, open at `opening_m` (the boxes of
/// pointsInsideHand: every corner of each).
double handBottom(const HandGeometry& hand, const Eigen::Isometry3d& X_VG, double opening_m) {
  using Box = Eigen::AlignedBox3d;
  const double tips = hand.pad_center_m, knuckles = hand.pad_center_m - hand.hand_depth_m;
  const double inner = opening_m / 2, outer = inner + hand.finger_width_m;
  const double body_y = std::max(hand.palm_width_m / 2, outer);
  const Box boxes[] = {
      Box(Eigen::Vector3d(knuckles, -outer, -hand.finger_height_m / 2),
          Eigen::Vector3d(tips, -inner, hand.finger_height_m / 2)),
      Box(Eigen::Vector3d(knuckles, inner, -hand.finger_height_m / 2),
          Eigen::Vector3d(tips, outer, hand.finger_height_m / 2)),
      Box(Eigen::Vector3d(knuckles - hand.palm_depth_m, -body_y, -hand.palm_height_m / 2),
          Eigen::Vector3d(knuckles, body_y, hand.palm_height_m / 2))};
  double lowest = 1e9;
  for (const Box& box : boxes)
    for (int corner = 0; corner < 8; ++corner)
      lowest = std::min(lowest, (X_VG * box.corner(static_cast<Box::CornerType>(corner))).z());
  return lowest;
}

/// A table at z = 0 seen from above with 2 mm depth noise: its points every 4 mm over
/// [-0.2, 0.2] x [-0.15, 0.15] m but where the object stands (|x| <= hx and |y| <= hy), into
/// `full`; the plane the segmenter gives for it (its surface at three sigmas) is returned.
perception::Plane noisyTable(double hx, double hy, std::normal_distribution<float>& noise,
                             std::mt19937_64& rng, perception::PointCloud* full) {
  for (double x = -0.2; x <= 0.2; x += 0.004)
    for (double y = -0.15; y <= 0.15; y += 0.004)
      if (std::abs(x) > hx || std::abs(y) > hy) full->points_V.emplace_back(x, y, noise(rng));
  perception::Plane table;
  table.noise_m = 0.002;
  table.surface_m = 0.006;
  table.band_m = 0.015;
  return table;
}

/// The segment's points added to the full cloud, both seen from above.
void seenFromAbove(perception::PointCloud* full, perception::PointCloud* segment) {
  full->points_V.insert(full->points_V.end(), segment->points_V.begin(), segment->points_V.end());
  full->viewpoints_V = segment->viewpoints_V = {Eigen::Vector3f(0, 0, 1)};
}

TEST(OurGraspDetector, OnItsSupportAFlatObjectsHandsStayAboveThePlane) {
  // A remote-like box 180 x 50 x 15 mm on a table at z = 0 (2 mm depth noise): its segment keeps
  // its walls from 6 mm up (the surface's three sigmas). Without the plane the fingertips stop on
  // the highest table point under them, or go down into the table's noise; with it the table's
  // surface points are no obstacles and the plane is: every hand, top-down ones among them, stays
  // the clearance above it. (Scores aside: min_score 0 here, the score is the scorer's test.)
  std::mt19937_64 rng(3);
  std::normal_distribution<float> noise(0, 0.002f);
  perception::PointCloud full, segment;
  const perception::Plane table = noisyTable(0.092, 0.027, noise, rng, &full);
  const auto wall = [&](float x, float y) {
    for (float z = 0.006f; z <= 0.015f; z += 0.002f) segment.points_V.emplace_back(x, y, z);
  };
  for (float x = -0.09f; x <= 0.09f; x += 0.002f) {
    for (float y = -0.025f; y <= 0.025f; y += 0.002f) segment.points_V.emplace_back(x, y, 0.015f);
    wall(x, -0.025f), wall(x, 0.025f);
  }
  for (float y = -0.025f; y <= 0.025f; y += 0.002f) wall(-0.09f, y), wall(0.09f, y);
  seenFromAbove(&full, &segment);
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  params.min_score = 0;
  const OurGraspDetector detector(params);
  const double open = params.hand.max_opening_m;
  int top_down = 0;
  for (const auto& g : detector.detectOn(full, segment, table)) {
    top_down += g.approach().z() < -0.9;
    EXPECT_GE(handBottom(params.hand, g.X_VG, open), params.support_clearance_m - 1e-4);
    EXPECT_EQ(pointsInsideHand(params.hand, g.X_VG, open, segment.points_V, 0.004), 0);
  }
  EXPECT_GE(top_down, 3);
  // Without it: some hands reach below the clearance (into the table's noise).
  int below = 0;
  for (const auto& g : detector.detect(full, segment))
    below += handBottom(params.hand, g.X_VG, open) < params.support_clearance_m - 1e-4;
  EXPECT_GT(below, 0);
  RecordProperty("top_down_on_support", top_down);
  RecordProperty("below_clearance_without", below);
}

TEST(OurGraspDetector, OnItsSupportAThinCylinderLyingIsTakenStraightDownBelowItsAxis) {
  // A marker-like cylinder (radius 9 mm, 140 mm long) lying on a table at z = 0 (2 mm depth
  // noise), seen from above: its axis 9 mm up. A pad closing above the axis squeezes it down
  // and slides off; the hand must come straight down (a tilted open hand's lower finger would
  // meet the clearance first) and as deep as the clearance lets it, not a push step short.
  std::mt19937_64 rng(5);
  std::normal_distribution<float> noise(0, 0.002f);
  constexpr float r = 0.009f;
  perception::PointCloud full, segment;
  const perception::Plane table = noisyTable(0.072, r, noise, rng, &full);
  for (float x = -0.07f; x <= 0.07f; x += 0.002f)
    for (float a = -1.4f; a <= 1.4f; a += 0.1f)  // the upper half, its sides to 80 deg
      if (r * (1 + std::cos(a)) >= 0.006f)       // above the surface's three sigmas
        segment.points_V.emplace_back(x + 0.5f * noise(rng), r * std::sin(a) + 0.5f * noise(rng),
                                      r * (1 + std::cos(a)) + 0.5f * noise(rng));
  seenFromAbove(&full, &segment);
  DetectorParams params;
  params.min_score = 0;
  const OurGraspDetector detector(params);
  int straight_down = 0, below_axis = 0;
  double lowest_tips = 1;
  for (const Candidate& c : detector.candidates(full, segment, &table)) {
    const Eigen::Vector3d approach = c.X_VG.linear().col(0);
    if (approach.z() > -std::cos(10 * M_PI / 180)) continue;
    ++straight_down;
    const double tips = (c.X_VG * Eigen::Vector3d(params.hand.pad_center_m, 0, 0)).z();
    below_axis += tips < r;
    lowest_tips = std::min(lowest_tips, tips);
    EXPECT_GE(handBottom(params.hand, c.X_VG, params.hand.max_opening_m),
              params.support_clearance_m - 1e-4);
  }
  RecordProperty("straight_down", straight_down);
  RecordProperty("below_axis", below_axis);
  RecordProperty("lowest_tips_um", static_cast<int>(lowest_tips * 1e6));
  EXPECT_GE(straight_down, 10);
  // Most below its axis (63% here; the push in 5 mm steps before: 9 of 606): a hand tilted
  // across the axis meets the clearance with its lower finger first, and a point of the table's
  // noise above its surface under a finger stops that hand higher.
  EXPECT_GE(below_axis, 0.5 * straight_down);
  // As deep as the clearance lets the fingertips, not a push step short of it (7.0 mm before).
  EXPECT_LT(lowest_tips, params.support_clearance_m + 0.001);
}

TEST(OurGraspDetector, TooWideObjectsGetNoGrasp) {
  perception::PointCloud full;
  const perception::PointCloud drum = cylinderOnTable(0.06, 0.10, &full);  // 120 mm across
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  // The 120 mm body cannot be spanned around: every grasp fits the stroke and misses the cloud.
  // (Known weakness: the one-side-unseen credit admits grasps across the top edge.)
  for (const auto& g : OurGraspDetector(params).detect(full, drum)) {
    EXPECT_LE(g.width_m, 0.085);
    EXPECT_EQ(
        pointsInsideHand(params.hand, g.X_VG, params.hand.max_opening_m, full.points_V, 0.004), 0);
  }
  EXPECT_TRUE(OurGraspDetector().detect(full, perception::PointCloud{}).empty());
}

/// A candidate whose left jaw (at -y) meets a seen face square to the closing direction and
/// whose right jaw meets only the top's edge (normals along the hand axis): its surface unseen,
/// the slab inside it hidden.
Candidate oneJawUnseen(float closing_up) {
  Candidate c;
  for (int i = 0; i < 5; ++i)
    for (int k = 0; k < 5; ++k) {
      const float z = -0.01f + 0.005f * k;
      c.closing_points_G.emplace_back(0.002f * i, -0.02f, z);
      c.closing_normals_G.emplace_back(0, -1, 0);
      c.closing_points_G.emplace_back(0.002f * i, 0.02f, z);
      c.closing_normals_G.emplace_back(0, 0, 1);
    }
  c.jaw_hidden[0] = 0;
  c.jaw_hidden[1] = 1;
  c.closing_up = closing_up;
  return c;
}

TEST(AntipodalScorer, CreditsAnUnseenJawOnlyWhenItClosesAlongTheSupport) {
  const AntipodalScorer scorer(0.5);
  const HandGeometry hand;
  // Across a box standing on the table: its far face unseen, half credit for the seen one.
  EXPECT_GT(scorer.score(oneJawUnseen(0), hand), 0.4);
  EXPECT_GT(scorer.score(oneJawUnseen(0.6f), hand), 0.4);  // 37 deg off the plane
  // Along the surface's normal (a lid's rim from the side): the unseen jaw is under an
  // overhang; nothing to credit, either way up.
  EXPECT_EQ(scorer.score(oneJawUnseen(0.8f), hand), 0);
  EXPECT_EQ(scorer.score(oneJawUnseen(-1), hand), 0);
  // The same jaw seen free (no hidden slab): an edge, no credit whatever the direction.
  Candidate edge = oneJawUnseen(0);
  edge.jaw_hidden[1] = 0;
  EXPECT_EQ(scorer.score(edge, hand), 0);
}

TEST(ScoreCalibration, AScoreReadsItsStepsChanceAndTheGraspCarriesIt) {
  const std::vector<std::pair<double, double>> steps = {{0.1, 0.3}, {0.4, 0.9}, {0.6, 1.0}};
  EXPECT_EQ(calibratedSuccess({}, 0.5), -1);
  EXPECT_EQ(calibratedSuccess(steps, 0.05), 0.3);  // below the first step: its chance
  EXPECT_EQ(calibratedSuccess(steps, 0.1), 0.3);
  EXPECT_EQ(calibratedSuccess(steps, 0.45), 0.9);
  EXPECT_EQ(calibratedSuccess(steps, 0.99), 1.0);
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.03, 0.12, &full);
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  params.score_calibration = steps;
  const auto grasps = OurGraspDetector(params).detect(full, can);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) EXPECT_EQ(g.success, calibratedSuccess(steps, g.score));
  params.score_calibration = {{0.0, 0.5}, {0.0, 0.6}};
  EXPECT_THROW(OurGraspDetector{params}, std::invalid_argument);
}

TEST(OurGraspDetector, TellsTheScorerHowTheHandClosesAgainstItsSupport) {
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.03, 0.12, &full);
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  params.min_score = 0;
  perception::Plane tilted;  // a support tilted 90 deg: its normal along x
  tilted.normal = Eigen::Vector3d::UnitX();
  tilted.d = 1;  // at x = -1, far from the can
  const OurGraspDetector detector(params);
  const auto level = detector.candidates(full, can);
  const auto turned = detector.candidates(full, can, &tilted);
  ASSERT_FALSE(level.empty());
  ASSERT_FALSE(turned.empty());
  for (const auto* set : {&level, &turned})
    for (const auto& c : *set) {
      const Eigen::Vector3d up = set == &level ? Eigen::Vector3d::UnitZ() : tilted.normal;
      EXPECT_NEAR(c.closing_up, c.X_VG.linear().col(1).dot(up), 1e-5);
    }
}

/// What a pinhole camera at X_VS sees of an axis-aligned box [lo, hi] in front of a wall at
/// y = wall_y (vehicle frame, no noise), above a floor at z = floor_z if one is given: the points
/// of all, each with its sensor and pixel.
void look(const wire::CameraModel& camera, int sensor, const Eigen::Vector3d& lo,
          const Eigen::Vector3d& hi, double wall_y, perception::PointCloud* full,
          perception::PointCloud* box, double floor_z = -HUGE_VAL) {
  const wire::Intrinsics& k = camera.intrinsics;
  const Eigen::Vector3d o = camera.X_VS.translation();
  for (int v = 0; v < k.height_px; ++v)
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d d =
          camera.X_VS.linear() *
          Eigen::Vector3d((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px, 1);
      double t0 = 0, t1 = 1e9;  // slab test against the box
      for (int a = 0; a < 3; ++a) {
        const double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
        t0 = std::max(t0, std::min(ta, tb));
        t1 = std::min(t1, std::max(ta, tb));
      }
      const bool hits_box = t0 <= t1;
      double t = hits_box ? t0 : (wall_y - o.y()) / d.y();
      if (!hits_box && d.z() < 0 && std::isfinite(floor_z))
        t = std::min(t > 0 ? t : HUGE_VAL, (floor_z - o.z()) / d.z());
      if (!(t > 0)) continue;
      const Eigen::Vector3f p = (o + t * d).cast<float>();
      for (auto* c : {full, hits_box ? box : nullptr}) {
        if (!c) continue;
        c->points_V.push_back(p);
        c->sensor.push_back(static_cast<std::uint8_t>(sensor));
        c->pixel.push_back(static_cast<std::uint32_t>(v * k.width_px + u));
      }
    }
}

TEST(OurGraspDetector, KeepsTheFingersOutOfSpaceNoSensorSaw) {
  // A box 40 mm wide (x), 150 mm deep (y, away from the sensors), 80 mm tall, floating in front
  // of a wall; one sensor straight in front sees its front face, one to the right its right face.
  // Its back and left faces and all of its inside are hidden.
  const Eigen::Vector3d lo(-0.02, 0.80, -0.04), hi(0.02, 0.95, 0.04);
  wire::CameraModel front, right;
  front.intrinsics = right.intrinsics = {320, 240, 285, 285, 160, 120};
  // Optical frames: z along the view, y down (vehicle z up).
  front.X_VS.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  right.X_VS.linear() =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix() * front.X_VS.linear();
  right.X_VS.translation() = Eigen::Vector3d(0.5, 0.2, 0);
  perception::PointCloud full, box;
  look(front, 0, lo, hi, 1.4, &full, &box);
  look(right, 1, lo, hi, 1.4, &full, &box);
  for (auto* c : {&full, &box}) {
    c->viewpoints_V = {front.X_VS.translation().cast<float>(),
                       right.X_VS.translation().cast<float>()};
    c->cameras = {front, right};
  }
  // The box's true volume, filled, to test the open hand against.
  std::vector<Eigen::Vector3f> solid;
  for (double x = lo.x(); x <= hi.x(); x += 0.003)
    for (double y = lo.y(); y <= hi.y(); y += 0.003)
      for (double z = lo.z(); z <= hi.z(); z += 0.003) solid.emplace_back(x, y, z);

  DetectorParams params;
  const HandGeometry& hand = params.hand;
  const auto grasps = OurGraspDetector(params).detect(full, box);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) {
    // No open finger inside the real box; every grasp closes across its 40 mm (x).
    EXPECT_EQ(pointsInsideHand(hand, g.X_VG, hand.max_opening_m, solid, 0.002), 0)
        << "grasp at " << g.position().transpose() << " closing " << g.closing().transpose()
        << " approach " << g.approach().transpose() << " width " << g.width_m << " score "
        << g.score;
    EXPECT_GT(std::abs(g.closing().x()), 0.9) << g.closing().transpose();
  }
  // Without the reasoning (or without calibration: a PCD file) the far finger goes into the box.
  params.occlusion_check = false;
  int inside = 0;
  for (const auto& g : OurGraspDetector(params).detect(full, box))
    inside += pointsInsideHand(hand, g.X_VG, hand.max_opening_m, solid, 0.002) > 0;
  EXPECT_GT(inside, 0);
}

TEST(OurGraspDetector, AFingerEntersUnseenSpaceOnlyOutsideTheEstimateOfTheHiddenObject) {
  // A box 50 mm wide (x) and deep (y, away from the sensors), 80 mm tall, on a table at z = 0;
  // two sensors 60 mm above the table, 0.5 m away, see its front and right faces, never its top:
  // all that lies behind it is hidden (the kitchen's 108 cm table under sensors at 114 cm).
  const Eigen::Vector3d lo(-0.025, 0.80, 0), hi(0.025, 0.85, 0.08);
  wire::CameraModel front, right;
  front.intrinsics = right.intrinsics = {320, 240, 285, 285, 160, 120};
  front.X_VS.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  front.X_VS.translation() = Eigen::Vector3d(0, 0.3, 0.06);
  right.X_VS.linear() =
      Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix() * front.X_VS.linear();
  right.X_VS.translation() = Eigen::Vector3d(0.25, 0.37, 0.06);
  perception::PointCloud full, box;
  look(front, 0, lo, hi, 1.4, &full, &box, 0);
  look(right, 1, lo, hi, 1.4, &full, &box, 0);
  for (auto* c : {&full, &box}) {
    c->viewpoints_V = {front.X_VS.translation().cast<float>(),
                       right.X_VS.translation().cast<float>()};
    c->cameras = {front, right};
  }
  perception::Plane table;
  table.noise_m = 0.001, table.surface_m = 0.003, table.band_m = 0.01;
  std::vector<Eigen::Vector3f> solid;
  for (double x = lo.x(); x <= hi.x(); x += 0.003)
    for (double y = lo.y(); y <= hi.y(); y += 0.003)
      for (double z = lo.z(); z <= hi.z(); z += 0.003) solid.emplace_back(x, y, z);

  // A grasp whose far finger stands behind the box: closing away from the sensors, the hand
  // over the box's width.
  const auto behind = [&](const Grasp& g) {
    return std::abs(g.closing().y()) > 0.9 && std::abs(g.position().x()) < hi.x();
  };
  DetectorParams params;
  params.min_score = 0;
  params.unseen_estimate = false;
  int seen_free_behind = 0;
  for (const auto& g : OurGraspDetector(params).detectOn(full, box, table))
    seen_free_behind += behind(g);

  params.unseen_estimate = true;
  const HandGeometry& hand = params.hand;
  int behind_count = 0;
  for (const auto& g : OurGraspDetector(params).detectOn(full, box, table)) {
    EXPECT_EQ(pointsInsideHand(hand, g.X_VG, hand.max_opening_m, solid, 0.002), 0)
        << "grasp at " << g.position().transpose() << " closing " << g.closing().transpose()
        << " approach " << g.approach().transpose() << " width " << g.width_m;
    if (!behind(g)) continue;
    ++behind_count;
    // Its width holds the far side as estimated (as deep as wide), not the front face alone.
    EXPECT_GE(g.width_m, hi.y() - lo.y() - 0.006) << g.position().transpose();
  }
  // Every finger sample seen free leaves (nearly) no hand a finger behind the box.
  EXPECT_GT(behind_count, 2 * seen_free_behind + 5) << seen_free_behind;
}

TEST(GraspJson, RoundTripsAndRejectsMalformedInput) {
  Grasp g;
  g.X_VG = handFrame({0.1, 1.0, 0.5}, {0, 0, -1}, {1, 0, 0});
  g.width_m = 0.07;
  g.score = 0.8;
  g.bottom_V = {0.1, 1.0, 0.52};
  const auto back = fromJson(toJson({g}), "test");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].X_VG.isApprox(g.X_VG, 1e-9));
  EXPECT_DOUBLE_EQ(back[0].width_m, 0.07);
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  EXPECT_THAT([] { fromJson("not json", "cmd"); },
              ThrowsMessage<std::runtime_error>(HasSubstr("cmd: not JSON")));
  EXPECT_THAT(
      [] {
        fromJson(
            R"({"grasps":[{"position":[0,0],"approach":[1,0,0],"closing":[0,1,0],"width_m":0.05}]})",
            "cmd");
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("grasps[0].position")));
  EXPECT_THAT(
      [] {
        fromJson(
            R"({"grasps":[{"position":[0,0,0],"approach":[1,0,0],"closing":[1,0,0],"width_m":0.05}]})",
            "cmd");
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("orthogonal")));
  EXPECT_THAT(
      [] {
        fromJson(
            R"({"grasps":[{"position":[0,0,0],"approach":[1,0,0],"closing":[0,1,0],"width_m":0.05,"score":3}]})",
            "cmd");
      },
      ThrowsMessage<std::runtime_error>(HasSubstr("score = 3")));
}

// Third-party clouds the twin did not make (../shared/data/gpd); skipped when absent.
std::filesystem::path gpdData(const char* name) {
  return std::filesystem::path(SCOOTER_SOURCE_DIR) / ".." / "shared" / "data" / "gpd" / name;
}

TEST(OurGraspDetector, GraspsTheKrylonCanScan) {
  const auto path = gpdData("krylon.pcd");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const auto cloud = perception::loadPcd(path);
  EXPECT_EQ(cloud.size(), 4467u);
  DetectorParams params;
  params.normals = DetectorParams::Normals::kOutwardFromCentroid;
  const auto grasps = OurGraspDetector(params).detect(cloud, cloud);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps)
    EXPECT_EQ(
        pointsInsideHand(params.hand, g.X_VG, params.hand.max_opening_m, cloud.points_V, 0.004), 0);
}

TEST(OurGraspDetector, GraspsTheMugInARealTableTopScene) {
  const auto path = gpdData("table_mug.pcd");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " absent";
  const auto full = perception::loadPcd(path);  // camera frame, table not removed
  EXPECT_EQ(full.size(), 104444u);
  // The mug: the points more than 2 cm in front of the table plane (measured once from this
  // file: a least-squares plane, then their bounding box), as a user's segmentation gives it.
  const Eigen::Vector3f lo(0.0f, 0.0f, 0.70f), hi(0.145f, 0.13f, 0.81f);
  perception::PointCloud mug;
  mug.viewpoints_V = full.viewpoints_V;
  for (const auto& p : full.points_V)
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
      mug.points_V.push_back(p);
      mug.sensor.push_back(0);
    }
  ASSERT_GT(mug.size(), 10000u);
  DetectorParams params;  // normals towards the PCD's viewpoint (the camera)
  const auto grasps = OurGraspDetector(params).detect(full, mug);
  ASSERT_FALSE(grasps.empty());
  for (const auto& g : grasps) {
    const Eigen::Vector3f p = g.position().cast<float>();
    EXPECT_TRUE((p.array() >= lo.array() - 0.03f).all() && (p.array() <= hi.array() + 0.03f).all());
    EXPECT_EQ(
        pointsInsideHand(params.hand, g.X_VG, params.hand.max_opening_m, full.points_V, 0.004), 0);
  }
}

// Copies of one point are one point: a cloud of 300 000 identical points gives no grasp
// (one point has no surface). What it costs is measured, not asserted here:
// BM_DetectGraspsIdenticalPoints against BM_DetectGraspsFullCloud (before: 4 000 radius searches
// of 300 000 neighbours each).
TEST(OurGraspDetector, ACloudOfIdenticalPointsGivesNoGrasp) {
  perception::PointCloud same;
  same.viewpoints_V = {Eigen::Vector3f(0, 0, 1.2f)};
  same.points_V.assign(300000, Eigen::Vector3f(0.1f, 1.1f, 0.5f));
  same.sensor.assign(same.size(), 0);
  EXPECT_TRUE(OurGraspDetector().detect(same, same).empty());
}

TEST(ExternalGraspDetector, RunsAProgramAndReadsItsGrasps) {
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.033, 0.122, &full);
  // A "detector" that checks its inputs exist and answers with one grasp.
  const ExternalGraspDetector external(
      "test -s {full} && test -s {segment} && echo '{\"grasps\":[{\"position\":[0,0,0.1],"
      "\"approach\":[0,0,-1],\"closing\":[1,0,0],\"width_m\":0.07,\"score\":0.9}]}' > {out}");
  const auto grasps = external.detect(full, can);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_NEAR(grasps[0].position().z(), 0.1, 1e-12);
  EXPECT_NEAR(grasps[0].approach().z(), -1, 1e-12);
}

TEST(ExternalGraspDetector, CrashGarbageAndHangAreDetectorErrors) {
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.033, 0.122, &full);
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  EXPECT_THAT([&] { ExternalGraspDetector("echo boom >&2; exit 3 # {out}").detect(full, can); },
              ThrowsMessage<GraspDetectorError>(
                  testing::AllOf(HasSubstr("exit status 3"), HasSubstr("boom"))));
  EXPECT_THAT([&] { ExternalGraspDetector("echo garbage > {out}").detect(full, can); },
              ThrowsMessage<GraspDetectorError>(HasSubstr("not JSON")));
  EXPECT_THAT([&] { ExternalGraspDetector("true # {out}").detect(full, can); },
              ThrowsMessage<GraspDetectorError>(HasSubstr("wrote no grasps.json")));
  EXPECT_THAT([&] { ExternalGraspDetector("sleep 5 # {out}", 0.5).detect(full, can); },
              ThrowsMessage<GraspDetectorError>(HasSubstr("timed out")));
  EXPECT_THROW(ExternalGraspDetector("no placeholder"), std::invalid_argument);
}

// A detector that ignores SIGTERM is killed with what it started (SIGKILL to its
// process group 2 s after the timeout); one that makes {out} a folder is named in the error;
// neither leaves its temporary files behind.
TEST(ExternalGraspDetector, OneThatIgnoresTermIsKilledAndNothingIsLeftBehind) {
  perception::PointCloud full;
  const perception::PointCloud can = cylinderOnTable(0.033, 0.122, &full);
  const std::filesystem::path tmp = std::filesystem::path(testing::TempDir()) / "external_tmp";
  std::filesystem::remove_all(tmp);
  std::filesystem::create_directories(tmp);
  ::setenv("TMPDIR", tmp.c_str(), 1);
  const std::filesystem::path pid_file = tmp / "child.pid";
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  EXPECT_THAT(
      [&] {
        ExternalGraspDetector(
            "trap '' TERM; sleep 60 & echo $! > " + pid_file.string() + "; wait; wait # {out}", 0.5)
            .detect(full, can);
      },
      ThrowsMessage<GraspDetectorError>(HasSubstr("killed (it ignored SIGTERM)")));
  std::ifstream in(pid_file);
  pid_t child = 0;
  ASSERT_TRUE(in >> child);
  // Gone: no such process, or a zombie (killed, waiting for init to reap it).
  auto running = [](pid_t pid) {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string pid_text, name, state;
    return static_cast<bool>(stat >> pid_text >> name >> state) && state != "Z";
  };
  // Gone within a second.
  auto goneSoon = [&](pid_t pid) {
    for (int i = 0; i < 50; ++i) {
      if (!running(pid)) return true;
      ::usleep(20000);
    }
    return false;
  };
  EXPECT_TRUE(goneSoon(child)) << "the detector's child " << child << " outlived the timeout";
  // A detector whose shell dies on SIGTERM while its child ignores it: timeout's -k waits on the
  // shell alone and never sends the SIGKILL; the child is killed with the group all the same.
  const std::filesystem::path orphan_file = tmp / "orphan.pid";
  EXPECT_THAT(
      [&] {
        ExternalGraspDetector(
            "(trap '' TERM; sleep 60) & echo $! > " + orphan_file.string() + "; wait # {out}", 0.5)
            .detect(full, can);
      },
      ThrowsMessage<GraspDetectorError>(HasSubstr("timed out after 0.5 s")));
  std::ifstream orphan_in(orphan_file);
  pid_t orphan = 0;
  ASSERT_TRUE(orphan_in >> orphan);
  EXPECT_TRUE(goneSoon(orphan)) << "the detector's child " << orphan << " outlived its shell";
  // Killed (SIGKILL, as the kernel's out-of-memory killer does) long before its time is up: not
  // a timeout.
  EXPECT_THAT([&] { ExternalGraspDetector("kill -KILL $$ # {out}", 60).detect(full, can); },
              ThrowsMessage<GraspDetectorError>(
                  testing::AllOf(HasSubstr("killed"), testing::Not(HasSubstr("timed out")))));
  EXPECT_THAT([&] { ExternalGraspDetector("mkdir {out}").detect(full, can); },
              ThrowsMessage<GraspDetectorError>(testing::AllOf(
                  HasSubstr("'mkdir {out}'"), HasSubstr("something other than a file"))));
  EXPECT_THAT(
      [&] {
        ExternalGraspDetector("printf 'bad \\377\\376' >&2; exit 2 # {out}").detect(full, can);
      },
      ThrowsMessage<GraspDetectorError>(HasSubstr("exit status 2")));
  int left = 0;
  for (const auto& entry : std::filesystem::directory_iterator(tmp))
    left += entry.path().filename().string().rfind("scooter-grasps-", 0) == 0;
  EXPECT_EQ(left, 0) << "temporary folders left in " << tmp;
  ::unsetenv("TMPDIR");
}

TEST(DetectorParams, TheProjectFileLoadsAndBadValuesAreNamed) {
  const auto p =
      loadDetectorParams(std::filesystem::path(SCOOTER_SOURCE_DIR) / "params" / "stack.yaml");
  EXPECT_DOUBLE_EQ(p.hand.max_opening_m, 0.085);
  EXPECT_EQ(p.orientations, 8);
  const auto bad = std::filesystem::path(testing::TempDir()) / "bad_grasping.yaml";
  std::ofstream(bad) << "grasping:\n  hand:\n    hand_depth_m: -0.01\n";
  EXPECT_THAT([&] { loadDetectorParams(bad); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("grasping.hand.hand_depth_m = -0.01")));
  // The project's calibration is read, and a broken one is named with its line.
  ASSERT_FALSE(p.score_calibration.empty());
  EXPECT_GT(p.min_score, 0);
  EXPECT_GE(calibratedSuccess(p.score_calibration, p.min_score), 0.5);
  // A file's text is refused naming its line and what is wrong.
  const auto refused = [&](const std::string& text, const std::string& line,
                           const std::string& what) {
    std::ofstream(bad) << text;
    EXPECT_THAT([&] { loadDetectorParams(bad); },
                testing::ThrowsMessage<std::runtime_error>(testing::AllOf(
                    testing::HasSubstr("bad_grasping.yaml:" + line), testing::HasSubstr(what))))
        << text;
  };
  refused("grasping:\n  score_calibration:\n    - [0.0, 0.2]\n    - [0.3, 0.1]\n", "4",
          "score_calibration[1] has a success below");
  refused("grasping:\n  score_calibration: [[0.0, 0.2], [1.5, 0.9]]\n", "2", "each in [0, 1]");
  refused("grasping:\n  score_calibration:\n    - [0.0, 0.2]\n    - [0.3]\n", "4",
          "must be [score, success]");
  std::ofstream(bad) << "grasping:\n  seedz: 3\n";
  EXPECT_THAT([&] { loadDetectorParams(bad); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::AllOf(testing::HasSubstr("bad_grasping.yaml:2"),
                                 testing::HasSubstr("unknown key grasping.seedz"))));
}

}  // namespace
}  // namespace scooter::grasping
