// The hold test (experiment/hold.hpp) on three objects that the stack picks: a ball upright, a
// cube lying and a box upright. Each is held within 5 mm and 5 degrees from the close to the
// release (with MuJoCo's friction alone, without the pads' static friction, the ball
// was lost during the carry, the cube slipped 13.5 mm and the box 13.6 mm: the same cases, the
// same seed); the files are written as results/hold/README.md says. Label: physics.

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "scooter/experiment/hold.hpp"

namespace scooter::experiment {
namespace {

TEST(Hold, TheStacksGraspsHoldABallACubeAndABoxThroughTheDropMotion) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("scooter_hold_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  HoldOptions options;
  options.out = out;
  options.objects = {"tennis_ball", "toy_block", "juice_box"};
  options.jobs = 2;
  int progress = 0;
  const auto results = runHoldTest(options, [&](const std::string&) { ++progress; });
  ASSERT_EQ(results.size(), 6u);  // upright and lying each
  EXPECT_EQ(progress, 6);
  const auto find = [&](const std::string& object, bool lying) {
    for (const auto& r : results)
      if (r.object == object && r.lying == lying) return r;
    ADD_FAILURE() << object << " missing";
    return HoldResult{};
  };
  for (const auto& [object, lying] : std::vector<std::pair<std::string, bool>>{
           {"tennis_ball", false}, {"toy_block", true}, {"juice_box", false}}) {
    const HoldResult r = find(object, lying);
    SCOPED_TRACE(object);
    EXPECT_EQ(r.outcome, "held");
    EXPECT_TRUE(r.passed()) << r.slip_m << " m, " << r.slip_deg << " deg";
    EXPECT_TRUE(r.in_basket);
    RecordProperty(object + "_slip_m", std::to_string(r.slip_m));
  }
  // One line per case in hold.jsonl, one trace each, the table.
  int lines = 0, traces = 0;
  std::ifstream jsonl(out / "hold.jsonl"), trace(out / "trace.jsonl");
  for (std::string line; std::getline(jsonl, line); ++lines) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_TRUE(j.contains("object") && j.contains("pose") && j.contains("outcome"));
  }
  for (std::string line; std::getline(trace, line); ++traces)
    EXPECT_TRUE(nlohmann::json::parse(line).contains("steps"));
  EXPECT_EQ(lines, 6);
  EXPECT_EQ(traces, 6);
  std::ifstream md(out / "hold.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| tennis_ball | upright | held |"), std::string::npos) << table;
  std::filesystem::remove_all(out);
}

TEST(Hold, AnObjectNotInTheCatalogueIsAnErrorNamingIt) {
  HoldOptions options;
  options.out = std::filesystem::temp_directory_path() / "scooter_hold_unknown";
  options.objects = {"teapot"};
  try {
    runHoldTest(options, [](const std::string&) {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'teapot'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace scooter::experiment
