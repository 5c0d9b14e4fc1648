// The stack's perception scored by the twin's ground truth on seeded isolation scenes:
// laser accuracy and detection rate by night and by day, segment precision and
// recall against the object-id images. Label: render.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>

#include "../common/nightstand_scene.hpp"
#include "scooter/experiment/perceive.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

/// Target and five others drawn from the catalogue by the seed.
PerceiveTrial trial(std::uint64_t seed, bool sunlight) {
  static const twin::ObjectCatalogue catalogue = twin::ObjectCatalogue::loadDefault();
  std::vector<std::string> names;
  for (const auto& o : catalogue.objects()) names.push_back(o.name);
  std::mt19937_64 rng(seed);
  std::shuffle(names.begin(), names.end(), rng);
  PerceiveTrial t;
  t.target = names[0];
  t.others.assign(names.begin() + 1, names.begin() + 6);
  t.seed = seed;
  t.sunlight = sunlight;
  return t;
}

struct Tally {
  int runs = 0, on_target = 0, aiming = 0, confirming = 0, detected = 0;
  std::vector<double> errors_m, precision, recall;
};

Tally evaluate(PerceiveSession& session, bool sunlight, int n, bool score) {
  Tally t;
  for (int i = 0; i < n; ++i) {
    PerceiveTrial spec = trial(5000 + i, sunlight);
    spec.score = score;
    const PerceiveReport r = session.run(spec);
    ++t.runs;
    t.on_target += r.aim.on_target;
    t.aiming += r.aiming.state == perception::LaserDetection::State::kAiming;
    t.confirming += r.confirming.state == perception::LaserDetection::State::kConfirming;
    if (!r.laser_V) continue;
    ++t.detected;
    t.errors_m.push_back(r.laser_error_m);
    if (score) {
      t.precision.push_back(r.score.precision);
      t.recall.push_back(r.score.recall);
      // The table's plane is among those removed.
      bool table = false;
      for (const auto& p : r.segment.planes) table |= std::abs(-p.d - 0.46) < 0.01;
      EXPECT_TRUE(table) << "seed " << spec.seed;
    }
  }
  return t;
}

class PerceptionEval : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    session_ = new PerceiveSession(wire::projectRoot() / "scenes" / "isolation.xml");
  }
  static void TearDownTestSuite() { delete session_; }
  static PerceiveSession* session_;
};
PerceiveSession* PerceptionEval::session_ = nullptr;

TEST_F(PerceptionEval, LaserWithin1cmAndSegmentsOnTheTargetAtNight) {
  const Tally t = evaluate(*session_, false, 50, true);
  std::printf(
      "night: %d aims, on target %d, aiming detected %d, confirming detected %d, laser "
      "point found %d; median error %.1f mm; segment median precision %.3f recall %.3f "
      "(%zu scored)\n",
      t.runs, t.on_target, t.aiming, t.confirming, t.detected, 1000 * median(t.errors_m),
      median(t.precision), median(t.recall), t.precision.size());
  // Measured with the seated user (models/README.md): the beam on the target in 50
  // of 50 (46 with the earlier fixed hand: the raised arm in the way of 4), the laser point
  // found in 45 (41; median error 1.1 mm, precision 0.987, recall 0.951): the spot on the target
  // unseen by every sensor past the arm's base and shoulder in 5 (this evaluation looks once; the
  // workflow's dialogue looks again). On the guessed mount: 50 of 50. Bounds: two misses of
  // margin, and the medians with room for one more mm and 0.02.
  EXPECT_GE(t.detected, 43);
  EXPECT_LE(median(t.errors_m), 0.002);
  ASSERT_GE(t.precision.size(), 43u);
  EXPECT_GE(median(t.precision), 0.97);
  EXPECT_GE(median(t.recall), 0.90);
}

TEST_F(PerceptionEval, DetectionRateInSunlightIsReported) {
  const Tally t = evaluate(*session_, true, 50, false);
  std::printf(
      "sunlight: %d aims, aiming detected %d, confirming detected %d, laser point found "
      "%d; median error %.1f mm\n",
      t.runs, t.aiming, t.confirming, t.detected, 1000 * median(t.errors_m));
  // Measured with the seated user: the laser point found in 44 of 50 by day (median
  // error 1.0 mm; the earlier fixed hand: 44, 1.4 mm; 50 of 50 on the guessed mount: the arm in
  // the way, as at night). Bounds: two misses of margin, and the median with room for one more mm.
  EXPECT_GE(t.detected, 42);
  EXPECT_LE(median(t.errors_m), 0.002);
}

// A solid cabinet's top (one box from the floor up, 60 x 44 cm, as a nightstand) at several
// heights, and a few seeds each: the plane under the laser point is removed every time, and the
// segment is the target's. In a room this small the floor is 70% of the cloud, and the plane
// search below the laser point, held to the paper's 70% of the whole cloud, never ran: the
// segment was the whole top (6 of these 12 before).
TEST(SupportPlane, ASolidCabinetsTopIsRemovedAtEveryHeight) {
  static const twin::ObjectCatalogue catalogue = twin::ObjectCatalogue::loadDefault();
  int runs = 0, found = 0, on_target = 0, laser_missed = 0;
  for (const double height : {0.45, 0.54, 0.75, 0.90}) {
    const auto scene = testing_scenes::nightstandScene(
        "cabinet_" + std::to_string(static_cast<int>(100 * height)), 0.60, 0.44, height, true);
    PerceiveSession session(scene);
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PerceiveTrial spec = trial(7000 + seed, false);
      spec.others.resize(2);
      const PerceiveReport r = session.run(spec);
      // The laser point missed (unseen, or another bright spot taken for it) is the laser
      // detection's to answer for (its tests above); the plane under a point on the top is this
      // test's.
      if (!r.laser_V || r.laser_error_m > 0.02) {
        ++laser_missed;
        continue;
      }
      ++runs;
      bool top = false;
      for (const auto& p : r.segment.planes)
        top |= std::abs(p.heightAt(r.laser_V->x(), r.laser_V->y()) - height) < 0.01;
      found += top;
      on_target += r.score.precision >= 0.9;
      std::string slices;
      for (const auto& p : r.segment.slices)
        slices += " [" + std::to_string(p.heightAt(r.laser_V->x(), r.laser_V->y())) + " m, " +
                  std::to_string(p.inliers) + " inliers, noise " + std::to_string(p.noise_m) +
                  ", tilt " + std::to_string(std::acos(std::min(1.0, p.normal.z())) * 180 / M_PI) +
                  "]";
      EXPECT_TRUE(top) << "laser error " << r.laser_error_m << " m at " << r.laser_V->transpose()
                       << "; slices:" << slices << "; top at " << height << " m, seed " << seed
                       << ": " << r.segment.planes.size() << " planes, segment of "
                       << r.segment.indices.size();
    }
  }
  std::printf(
      "cabinet tops: %d runs with the laser point on the target (%d missed it), the top removed "
      "in %d, the segment on the target in %d\n",
      runs, laser_missed, found, on_target);
  EXPECT_GE(runs, 9);
  EXPECT_EQ(found, runs);
  EXPECT_GE(on_target, runs - 1);
}

}  // namespace
}  // namespace scooter::experiment
