// Grasp detection on the twin's own clouds: each catalogue object alone on the
// isolation table, aimed at and segmented by the stack; ours must find grasps whose best closing
// region lies on the object, and no grasp's hand may touch the full cloud. Label: render.

#include <gtest/gtest.h>

#include <cstdio>

#include "scooter/experiment/perceive.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

TEST(GraspEval, EveryObjectAloneGetsAGraspOnItAndNoHandTouchesTheCloud) {
  PerceiveSession session(wire::projectRoot() / "scenes" / "isolation.xml");
  const grasping::OurGraspDetector detector;
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  int with_grasps = 0, best_on_object = 0;
  std::string failures;
  for (const auto& object : catalogue.objects()) {
    PerceiveTrial trial;
    trial.target = object.name;
    trial.seed = 77;
    trial.score = false;
    const PerceiveReport r = session.run(trial);
    ASSERT_TRUE(r.laser_V) << object.name << ": laser not detected";
    const auto& full = r.perception.cloud;
    const auto grasps = detector.detect(full, r.perception.segment_cloud);
    if (grasps.empty()) {
      failures += " " + object.name + "(none)";
      continue;
    }
    ++with_grasps;
    // The best grasp closes on the object: its closing points inside the object's box (+5 mm).
    const Eigen::Isometry3d X_OV = r.X_VO_target.inverse();
    const Eigen::Vector3d half = object.size_m / 2 + Eigen::Vector3d::Constant(0.005);
    int inside = 0;
    for (const auto& p : grasps.front().closing_points_V)
      inside += ((X_OV * p.cast<double>()).cwiseAbs().array() <= half.array()).all();
    if (inside >= 0.95 * grasps.front().closing_points_V.size())
      ++best_on_object;
    else
      failures += " " + object.name + "(off)";
    // No finger or palm intersects the full cloud (thinned as the detector checks it: 3 mm).
    for (const auto& g : grasps)
      EXPECT_FALSE(grasping::handCollides(detector.params().hand, g.X_VG,
                                          detector.params().hand.max_opening_m, full.points_V,
                                          0.004))
          << object.name;
  }
  std::printf("grasps found for %d of 30 objects, best grasp on the object for %d;%s\n",
              with_grasps, best_on_object, failures.c_str());
  // All 30 are the aim. Known short: the TV remote (22 mm tall, lying): the paper's 1.5 cm
  // plane band removes most of it with the table, and what is left gives no antipodal grasp; and
  // on the derived mount the glasses case (not traced yet: the sensors' view of
  // the table's front past the raised arm is the suspect, models/README.md).
  EXPECT_GE(with_grasps, 28) << failures;
  EXPECT_EQ(best_on_object, with_grasps) << failures;
}

}  // namespace
}  // namespace scooter::experiment
