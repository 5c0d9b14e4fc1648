#include "scooter/perception/laser_detector.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace scooter::perception {
namespace {

/// A sensor at `origin` looking at the floor plane z = 0 straight down, 1.0 m above it.
wire::SensorFrame floorFrame(const Eigen::Vector3d& origin, const std::string& name) {
  wire::SensorFrame f;
  f.sensor_name = name;
  f.camera.intrinsics = {160, 120, 580.0, 580.0, 80.0, 60.0};  // the Structure's focal length
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = origin;
  f.camera.X_VS = X;
  f.depth = wire::DepthImage(160, 120, static_cast<float>(origin.z()));
  f.ir = wire::IrImage(160, 120, 40);
  return f;
}

/// Draws a saturated laser spot where the floor point p_V appears.
void drawSpot(wire::SensorFrame& f, const Eigen::Vector3d& p_V) {
  const auto px = f.camera.projectFromVehicle(p_V);
  ASSERT_TRUE(px);
  for (int v = 0; v < f.ir.height_px; ++v)
    for (int u = 0; u < f.ir.width_px; ++u) {
      const double d2 = std::pow(u + 0.5 - px->x(), 2) + std::pow(v + 0.5 - px->y(), 2);
      const double value = 40 + 255 * std::exp(-d2 / (2 * 1.8 * 1.8));
      f.ir.at(u, v) = static_cast<std::uint8_t>(std::min(255.0, value));
    }
}

void drawSpots(wire::SensorFrame& f, const std::vector<Eigen::Vector3d>& points) {
  wire::IrImage sum(f.ir.width_px, f.ir.height_px, 40);
  for (const auto& p : points) {
    wire::SensorFrame one = f;
    drawSpot(one, p);
    for (size_t i = 0; i < sum.data.size(); ++i)
      sum.data[i] = std::max(sum.data[i], one.ir.data[i]);
  }
  f.ir = sum;
}

TEST(LaserDetector, OneSpotSeenByTwoSensorsIsAiming) {
  const Eigen::Vector3d spot(0.05, 0.02, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.04, 0.03, 1}, "b");
  drawSpot(a, spot);
  drawSpot(b, spot);
  const LaserDetection d = LaserDetector().compute({a, b});
  ASSERT_EQ(d.state, LaserDetection::State::kAiming) << d.reason;
  EXPECT_LT((d.spots_V[0] - spot).norm(), 0.005);
  EXPECT_EQ(d.support[0], 2);
  EXPECT_LT((d.pointOfInterest() - spot).norm(), 0.005);
}

TEST(LaserDetector, TwoSpotsAtTheBeamSpacingAreConfirming) {
  const Eigen::Vector3d s1(0.0, 0.0, 0), s2(0.03, 0.0, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({-0.04, 0.02, 1}, "b");
  drawSpots(a, {s1, s2});
  drawSpots(b, {s1, s2});
  const LaserDetection d = LaserDetector().compute({a, b});
  ASSERT_EQ(d.state, LaserDetection::State::kConfirming) << d.reason;
  ASSERT_EQ(d.spots_V.size(), 2u);
  // The point of interest is the spot nearest the earlier aiming spot.
  const Eigen::Vector3d previous(0.028, 0.001, 0);
  EXPECT_LT((d.pointOfInterest(&previous) - s2).norm(), 0.005);
}

// The second beam past a small object's edge lands on the table far behind it (8.1's toothpaste
// box: 13-20 cm; here 11): no pair at the beams' spacing, two spots; the one the user means is the
// one nearest the aiming spot, whichever more sensors see.
TEST(LaserDetector, TheSecondBeamFarBehindLeavesTheSpotNearestTheAimingOne) {
  const Eigen::Vector3d on_box(0.0, 0.0, 0), behind(0.09, 0.07, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.04, 0.03, 1}, "b"),
       c = floorFrame({0.08, 0.12, 1}, "c");
  drawSpots(a, {on_box, behind});
  drawSpots(b, {on_box, behind});
  drawSpot(c, behind);
  const LaserDetection d = LaserDetector().compute({a, b, c});
  ASSERT_EQ(d.state, LaserDetection::State::kAiming) << d.reason;
  ASSERT_EQ(d.spots_V.size(), 2u);
  EXPECT_LT((d.spots_V[0] - behind).norm(), 0.005);  // three sensors see it, two the other
  EXPECT_EQ(d.support, (std::vector<int>{3, 2}));
  EXPECT_LT((d.pointOfInterest() - behind).norm(), 0.005);
  const Eigen::Vector3d aimed(0.004, -0.002, 0);
  EXPECT_LT((d.pointOfInterest(&aimed) - on_box).norm(), 0.005);
}

TEST(LaserDetector, SpotsThatDoNotAgreeAcrossSensorsAreRejected) {
  // Each sensor sees a bright spot, at different places: glints, not the laser.
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.05, 0, 1}, "b");
  drawSpot(a, {0.05, 0.05, 0});
  drawSpot(b, {-0.02, 0.06, 0});
  const LaserDetection d = LaserDetector().compute({a, b});
  EXPECT_EQ(d.state, LaserDetection::State::kNotDetected);
  EXPECT_EQ(d.candidates.size(), 2u);
  EXPECT_NE(d.reason.find("sensors"), std::string::npos);
}

TEST(LaserDetector, AUniqueSpotOnlyOneSensorSeesIsAccepted) {
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.05, 0, 1}, "b");
  drawSpot(a, {0.02, 0.01, 0});
  EXPECT_EQ(LaserDetector().compute({a, b}).state, LaserDetection::State::kAiming);
  LaserDetectorParams strict;
  strict.accept_single_if_unique = false;
  EXPECT_EQ(LaserDetector(strict).compute({a, b}).state, LaserDetection::State::kNotDetected);
}

// At night on a surface only one sensor sees well (a low coffee table close in, a high table
// seen edge-on by the lower sensors): both beams in that one image are the confirming pair.
TEST(LaserDetector, BothBeamsOnlyOneSensorSeesAreConfirming) {
  const Eigen::Vector3d s1(0.0, 0.0, 0), s2(0.03, 0.0, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.05, 0, 1}, "b");
  drawSpots(a, {s1, s2});
  const LaserDetection d = LaserDetector().compute({a, b});
  ASSERT_EQ(d.state, LaserDetection::State::kConfirming) << d.reason;
  EXPECT_EQ(d.support, (std::vector<int>{1, 1}));
  // A lone bright area in another image is no pair: it does not confuse the one pair.
  auto lone = b;
  drawSpot(lone, {0.17, -0.08, 0});
  EXPECT_EQ(LaserDetector().compute({a, lone}).state, LaserDetection::State::kConfirming);
  // Two spots, each in a different image, are glints (above), and a third spot at the beams'
  // spacing makes two pairs: a confusion.
  auto c = floorFrame({0, 0, 1}, "c");
  drawSpots(c, {s1, s2, {0.0, 0.08, 0}});
  EXPECT_EQ(LaserDetector().compute({c, b}).state, LaserDetection::State::kNotDetected);
  LaserDetectorParams strict;
  strict.accept_single_if_unique = false;
  EXPECT_EQ(LaserDetector(strict).compute({a, b}).state, LaserDetection::State::kNotDetected);
}

// The arm's pale links close to a sensor saturate its IR image in bright patches: positions on
// the robot itself are dropped before the sensors are compared, and the beams seen by one sensor
// are again the only ones.
TEST(LaserDetector, BrightAreasOnTheRobotItselfAreNotSpots) {
  const Eigen::Vector3d s1(0.0, 0.0, 0), s2(0.03, 0.0, 0), on_arm(0.17, 0.09, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.05, 0, 1}, "b");
  const auto arm = [&](const Eigen::Vector3d& p_V, double pad) {
    return (p_V - on_arm).norm() < 0.02 + pad;
  };
  // Aiming: the one beam in one image and the arm's patch in another disagree, unless the patch
  // is known for the robot.
  auto aiming = a;
  drawSpot(aiming, s1);
  drawSpot(b, on_arm);
  EXPECT_EQ(LaserDetector().compute({aiming, b}).state, LaserDetection::State::kNotDetected);
  EXPECT_EQ(LaserDetector().compute({aiming, b}, arm).state, LaserDetection::State::kAiming);
  drawSpots(a, {s1, s2});
  const LaserDetection d = LaserDetector().compute({a, b}, arm);
  ASSERT_EQ(d.state, LaserDetection::State::kConfirming) << d.reason;
  EXPECT_LT((d.spots_V[0] - s1).norm() * (d.spots_V[1] - s1).norm(), 0.005 * 0.03 + 1e-6);
  for (const auto& c : d.candidates) EXPECT_EQ(c.kept, c.sensor == 0) << c.px.transpose();
  // The arm nearer than the sensor's range (no depth on it): the depth under the bright area is
  // the floor behind, but the sensor's ray meets the arm on the way.
  const Eigen::Vector3d arm_above = 0.5 * (Eigen::Vector3d(0.05, 0, 1) + on_arm);
  const auto arm_in_front = [&](const Eigen::Vector3d& p_V, double pad) {
    return (p_V - arm_above).norm() < 0.05 + pad;
  };
  EXPECT_EQ(LaserDetector().compute({a, b}, arm_in_front).state,
            LaserDetection::State::kConfirming);
  // Only the robot lit: the reason says so.
  auto c = floorFrame({0.1, 0, 1}, "c");
  drawSpot(c, on_arm);
  EXPECT_THAT(LaserDetector().compute({c}, arm).reason,
              testing::HasSubstr("only on the robot itself"));
}

// A pale floor close to a sensor, lit by its own dot pattern, is nearly saturated: a few
// saturated dots merge into a small bright area there, which is no candidate; a close spot's
// large one is.
TEST(LaserDetector, ASmallBrightAreaInAWashedOutRegionIsNoCandidate) {
  auto a = floorFrame({0, 0, 1}, "a");  // the pale floor on the left, a dark one on the right
  for (int v = 0; v < a.ir.height_px; ++v)
    for (int u = 0; u < a.ir.width_px; ++u) a.ir.at(u, v) = u < 80 ? 215 : 40;
  for (int u = 68; u < 72; ++u)  // four by three saturated pixels: merged dots
    for (int v = 50; v < 53; ++v) a.ir.at(u, v) = 255;
  LaserDetectorParams lenient;
  lenient.min_headroom = 0;
  const auto merged = LaserDetector(lenient).compute({a}).candidates;
  ASSERT_EQ(merged.size(), 1u);
  ASSERT_LT(merged[0].area_px, LaserDetectorParams().washed_out_min_area_px);
  const LaserDetection d = LaserDetector().compute({a});
  EXPECT_EQ(d.state, LaserDetection::State::kNotDetected);
  EXPECT_TRUE(d.candidates.empty());
  for (int u = 64; u < 72; ++u)  // a close spot: eight by six
    for (int v = 48; v < 54; ++v) a.ir.at(u, v) = 255;
  EXPECT_EQ(LaserDetector().compute({a}).state, LaserDetection::State::kAiming);
}

TEST(LaserDetector, BadInputsAreNotDetectedNeverACrash) {
  const Eigen::Vector3d spot(0.05, 0.02, 0);
  auto a = floorFrame({0, 0, 1}, "a"), b = floorFrame({0.04, 0.03, 1}, "b");
  drawSpot(a, spot);
  drawSpot(b, spot);
  // No laser visible.
  EXPECT_EQ(LaserDetector().compute({floorFrame({0, 0, 1}, "a")}).state,
            LaserDetection::State::kNotDetected);
  // All depth missing.
  auto a0 = a, b0 = b;
  std::fill(a0.depth.data.begin(), a0.depth.data.end(), 0.0f);
  std::fill(b0.depth.data.begin(), b0.depth.data.end(), 0.0f);
  const auto no_depth = LaserDetector().compute({a0, b0});
  EXPECT_EQ(no_depth.state, LaserDetection::State::kNotDetected);
  EXPECT_NE(no_depth.reason.find("no depth"), std::string::npos);
  // NaN depth and NaN calibration.
  auto an = a, bn = b;
  std::fill(an.depth.data.begin(), an.depth.data.end(), std::nanf(""));
  bn.camera.X_VS.translation().x() = std::nan("");
  EXPECT_EQ(LaserDetector().compute({an, bn}).state, LaserDetection::State::kNotDetected);
  // Malformed and empty frames.
  auto broken = a;
  broken.ir.data.resize(7);
  EXPECT_EQ(LaserDetector().compute({broken, wire::SensorFrame{}}).state,
            LaserDetection::State::kNotDetected);
  EXPECT_EQ(LaserDetector().compute({}).state, LaserDetection::State::kNotDetected);
}

TEST(LaserDetector, BadParametersNameTheField) {
  LaserDetectorParams p;
  p.agree_m = -1;
  try {
    LaserDetector{p};
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("agree_m"), std::string::npos);
  }
}

}  // namespace
}  // namespace scooter::perception
