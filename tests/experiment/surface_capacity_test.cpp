// A surface and the objects a protocol puts on it: one without room for all of them holds fewer
// and names the rest (the run goes on); one that cannot hold an object alone is refused before
// the first trial, naming the scene, the site and the object. Label: quick (no trial runs).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "../common/nightstand_scene.hpp"
#include "scooter/experiment/placement.hpp"
#include "scooter/experiment/protocol.hpp"
#include "scooter/twin/object_catalogue.hpp"
#include "scooter/twin/scene_model.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_scenes::nightstandScene;

// Six of the widest objects on a 30 x 28 cm top: each fits alone, not all six. The first stands
// on it, those without room are named, none lost or placed twice. (Before, the trial's setup
// threw "cannot place object ... at least 0.02 m from the others" and the run stopped there.)
TEST(SurfaceCapacity, ASurfaceWithoutRoomForAllHoldsFewerAndNamesTheRest) {
  const std::vector<std::string> names = {"banana",      "tv_remote",  "glasses_case",
                                          "cracker_box", "cereal_box", "mug"};
  const twin::ObjectCatalogue catalogue = twin::ObjectCatalogue::loadDefault();
  std::vector<twin::ObjectSpec> specs;
  for (const auto& n : names) specs.push_back(catalogue.get(n));
  const auto scene = twin::SceneModel::load(nightstandScene("stool", 0.30, 0.28), specs);
  const twin::Surface& top = scene->surface("nightstand");
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<Placement> placed;
    ASSERT_NO_THROW(placed = randomPlacements(*scene, top, names, 0.02, rng)) << "seed " << seed;
    ASSERT_GE(placed.size(), 1u);
    EXPECT_LT(placed.size(), names.size()) << "seed " << seed;
    EXPECT_EQ(placed.front().object, names.front());
    const std::vector<std::string> left_out = notPlaced(names, placed);
    EXPECT_EQ(placed.size() + left_out.size(), names.size());
    for (const auto& p : placed)
      EXPECT_THAT(left_out, testing::Not(testing::Contains(p.object))) << p.object;
  }
  // Room for all: none left out.
  std::mt19937_64 rng(1);
  const auto wide = twin::SceneModel::load(nightstandScene("wide", 1.2, 0.6), specs);
  EXPECT_THAT(
      notPlaced(names, randomPlacements(*wide, wide->surface("nightstand"), names, 0.02, rng)),
      testing::IsEmpty());
}

// A 16 x 14 cm top cannot hold the banana alone: 8.1 is refused before anything is written,
// naming the scene file, the site with its size and the object with its footprint; 8.4 names
// the two widest side by side on a top that holds each alone but not both.
TEST(SurfaceCapacity, ASurfaceThatCannotHoldTheProtocolsObjectsIsRefusedBeforeTheFirstTrial) {
  const auto quiet = [](const std::string&) {};
  ProtocolOptions o;
  o.protocol = "isolation";
  o.trials = 1;
  o.scene = nightstandScene("tiny_nightstand", 0.16, 0.14);
  o.out = fs::path(testing::TempDir()) / "surface_capacity_isolation";
  fs::remove_all(o.out);
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              testing::ThrowsMessage<std::runtime_error>(testing::AllOf(
                  HasSubstr("tiny_nightstand.xml: surface site 'surface_nightstand' (0.16 x "
                            "0.14 m) cannot hold object '"),
                  HasSubstr("(footprint "), HasSubstr("8.1 stands any of the catalogue's"))));
  EXPECT_FALSE(fs::exists(o.out / "attempts.jsonl"));

  o.protocol = "selection";
  o.scene = nightstandScene("pair_nightstand", 0.40, 0.30);
  o.out = fs::path(testing::TempDir()) / "surface_capacity_selection";
  fs::remove_all(o.out);
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              testing::ThrowsMessage<std::runtime_error>(testing::AllOf(
                  HasSubstr("pair_nightstand.xml: surface site 'surface_nightstand' (0.40 x "
                            "0.30 m) cannot hold objects '"),
                  HasSubstr("side by side"))));
  EXPECT_FALSE(fs::exists(o.out / "attempts.jsonl"));
}

}  // namespace
}  // namespace scooter::experiment
