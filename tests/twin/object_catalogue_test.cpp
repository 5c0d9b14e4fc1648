#include "scooter/twin/object_catalogue.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <regex>

#include "scooter/wire/paths.hpp"

namespace scooter::twin {
namespace {

using testing::HasSubstr;
using testing::ThrowsMessage;

std::filesystem::path writeCatalogue(const std::string& name, const std::string& entries) {
  // Beside the real object files, so that `file:` can name one of them.
  const auto dir = std::filesystem::path(testing::TempDir()) / "catalogue_test";
  std::filesystem::create_directories(dir);
  const auto objects = wire::projectRoot() / "models" / "objects";
  const auto path = dir / name;
  std::ofstream out(path);
  out << "objects:\n" << std::regex_replace(entries, std::regex("OBJDIR"), objects.string());
  return path;
}

TEST(ObjectCatalogue, TheProjectCatalogueHoldsThe30Objects) {
  const ObjectCatalogue c = ObjectCatalogue::loadDefault();
  ASSERT_EQ(c.objects().size(), 30u);
  int top_down = 0;
  for (const auto& o : c.objects()) {
    EXPECT_TRUE(std::filesystem::exists(o.file)) << o.name;
    EXPECT_LE(o.size_m.minCoeff(), kGripperStroke_m) << o.name;
    EXPECT_GT(o.mass_kg, 0.01) << o.name;
    EXPECT_LT(o.mass_kg, 1.0) << o.name;
    top_down += o.top_down_only;
  }
  EXPECT_EQ(top_down, 3);  // bowl, sponge, tape roll
  EXPECT_TRUE(c.get("bowl").top_down_only);
  EXPECT_THAT([&] { c.get("piano"); }, ThrowsMessage<std::out_of_range>(HasSubstr("soda_can")));
}

// models/validation/: objects kept apart from everything a parameter is fitted on. It loads
// under the same rules, shares no name with the project's catalogue, and holds what that one
// lacks: an ellipsoid, a very light (<= 30 g) and a heavy (>= 800 g) object, each fitting the
// gripper somewhere.
TEST(ObjectCatalogue, TheValidationCatalogueLoadsAndHoldsWhatTheProjectsLacks) {
  const ObjectCatalogue project = ObjectCatalogue::loadDefault();
  const ObjectCatalogue v =
      ObjectCatalogue::load(wire::projectRoot() / "models" / "validation" / "catalogue.yaml");
  ASSERT_GE(v.objects().size(), 10u);
  double lightest_kg = 1e9, heaviest_kg = 0;
  for (const auto& o : v.objects()) {
    EXPECT_FALSE(project.contains(o.name)) << o.name;
    EXPECT_LE(o.size_m.minCoeff(), kGripperStroke_m) << o.name;
    lightest_kg = std::min(lightest_kg, o.mass_kg);
    heaviest_kg = std::max(heaviest_kg, o.mass_kg);
  }
  EXPECT_LE(lightest_kg, 0.030);
  EXPECT_GE(heaviest_kg, 0.800);
  std::ifstream egg(v.get("egg").file);
  const std::string egg_xml((std::istreambuf_iterator<char>(egg)), {});
  EXPECT_THAT(egg_xml, HasSubstr("type=\"ellipsoid\""));
}

TEST(ObjectCatalogue, MissingFileIsAnError) {
  const auto path = writeCatalogue("missing.yaml", R"(  - name: ghost
    file: OBJDIR/ghost.xml
    size_m: [0.05, 0.05, 0.05]
    mass_kg: 0.1
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(path); },
              ThrowsMessage<std::runtime_error>(testing::AllOf(
                  HasSubstr("missing.yaml:3"), HasSubstr("ghost.xml does not exist"))));
}

TEST(ObjectCatalogue, ObjectWiderThanTheGripperEverywhereIsAnError) {
  const auto path = writeCatalogue("wide.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.30, 0.20, 0.10]
    mass_kg: 0.4
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(path); },
              ThrowsMessage<std::runtime_error>(
                  testing::AllOf(HasSubstr("wide.yaml:4"), HasSubstr("wider than the gripper"))));
}

// An entry must agree with its MJCF: the mass and bounding box its geoms give (the
// soda can's geoms weigh 0.385 kg and span 66 x 66 x 122 mm), and primitive geoms only.
TEST(ObjectCatalogue, AnEntryThatDisagreesWithItsMjcfIsAnError) {
  const auto heavy = writeCatalogue("heavy.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.066, 0.066, 0.122]
    mass_kg: 34
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(heavy); },
              ThrowsMessage<std::runtime_error>(testing::AllOf(
                  HasSubstr("heavy.yaml:2: object 'soda_can': mass_kg = 34 but the geoms of "
                            "soda_can.xml weigh 0.385 kg"))));
  const auto small = writeCatalogue("small.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.066, 0.066, 0.03]
    mass_kg: 0.385
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(small); },
              ThrowsMessage<std::runtime_error>(HasSubstr(
                  "object 'soda_can': size_m = [0.066 0.066  0.03] but the geoms of soda_can.xml "
                  "span [0.066 0.066 0.122] m")));
  const auto dir = std::filesystem::path(testing::TempDir()) / "catalogue_test";
  std::ofstream(dir / "rock.xml") << R"(<mujoco model="rock">
  <asset><mesh name="rock" vertex="0 0 0  0.05 0 0  0 0.05 0  0 0 0.05"/></asset>
  <worldbody><body name="rock"><freejoint/><geom name="rock_shell" type="mesh" mesh="rock" mass="0.2"/></body></worldbody>
</mujoco>
)";
  std::ofstream(dir / "rock.yaml") << R"(objects:
  - name: rock
    file: rock.xml
    size_m: [0.05, 0.05, 0.05]
    mass_kg: 0.2
    top_down_only: false
)";
  EXPECT_THAT([&] { ObjectCatalogue::load(dir / "rock.yaml"); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr("rock.yaml:2: object 'rock': geom 'rock_shell' is a mesh")));
}

TEST(ObjectCatalogue, UnknownAndMissingKeysAreErrors) {
  const auto typo = writeCatalogue("typo.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.066, 0.066, 0.122]
    mass_kgs: 0.4
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(typo); },
              ThrowsMessage<std::runtime_error>(HasSubstr("unknown key 'mass_kgs'")));
  const auto missing = writeCatalogue("nokey.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.066, 0.066, 0.122]
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(missing); },
              ThrowsMessage<std::runtime_error>(HasSubstr("missing key 'mass_kg'")));
  const auto negative = writeCatalogue("neg.yaml", R"(  - name: soda_can
    file: OBJDIR/soda_can.xml
    size_m: [0.066, -0.066, 0.122]
    mass_kg: 0.4
    top_down_only: false
)");
  EXPECT_THAT([&] { ObjectCatalogue::load(negative); },
              ThrowsMessage<std::runtime_error>(HasSubstr("size_m[1] = -0.066")));
}

}  // namespace
}  // namespace scooter::twin
