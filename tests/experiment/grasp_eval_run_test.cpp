// The grasp evaluator (experiment/grasp_eval.hpp): a free hand's try holds a block it closes on
// and misses one it closes beside; a run writes a line per grasp, the table and the chart, and
// --resume keeps what a run wrote. Label: physics.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "scooter/common/folder_lock.hpp"
#include "scooter/experiment/grasp_eval.hpp"
#include "scooter/grasping/grasp.hpp"
#include "scooter/grasping/grasp_detector.hpp"
#include "scooter/motion/params.hpp"
#include "scooter/twin/world.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::vector<nlohmann::json> readLines(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(GraspEvalTry, AFreeHandHoldsTheBlockItClosesOnAndMissesTheOneItClosesBeside) {
  const auto catalogue = twin::ObjectCatalogue::loadDefault();
  const auto scene =
      twin::SceneModel::load(wire::projectRoot() / "scenes" / "isolation.xml",
                             {catalogue.get("toy_block")}, twin::SceneOptions{/*free_hand=*/true});
  twin::World world(scene);
  const twin::Surface& table = scene->surface("table46");
  world.placeOnSurface("toy_block", table, 0, 0, 0.3);
  ASSERT_TRUE(world.stepFor(1.0));
  const motion::MotionParams motion;
  // Top-down at the block's centre, closing across it (the detector's frame: the vehicle's).
  const Eigen::Isometry3d X_VO = world.X_WV().inverse() * world.objectPose("toy_block");
  const auto topDown = [&](const Eigen::Vector3d& offset_V) {
    grasping::Grasp g;
    g.X_VG = grasping::handFrame(X_VO.translation() + offset_V, {0, 0, -1}, X_VO.linear().col(0));
    g.width_m = catalogue.get("toy_block").size_m.x();
    g.score = 1;
    return g;
  };
  twin::World trial(scene);
  trial.copyStateFrom(world);
  const GraspTry on = tryGrasp(trial, topDown({0, 0, 0.01}), "toy_block", motion);
  EXPECT_EQ(on.outcome, "held");
  EXPECT_LT(on.slip_m, 0.005);
  EXPECT_FALSE(on.pushed);
  EXPECT_NEAR(on.approach_O.z(), -1, 1e-6);  // in the block's frame: straight down
  // 10 cm to the side: the fingers close on air.
  trial.copyStateFrom(world);
  const GraspTry beside = tryGrasp(trial, topDown({0.10, 0, 0}), "toy_block", motion);
  EXPECT_EQ(beside.outcome, "missed");
}

TEST(GraspEval, ARunWritesALinePerGraspTheTableAndTheChartAndResumes) {
  const fs::path out = tempDir("scooter_grasp_eval_test");
  GraspEvalOptions options;
  options.out = out;
  options.objects = {"soda_can"};
  options.lying = false;
  options.top = 2;
  const auto first = runGraspEval(options, [](const std::string&) {});
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(first[0].tries.size(), 2u);
  const auto lines = readLines(out / "grasp_eval.jsonl");
  ASSERT_EQ(lines.size(), 2u);
  for (const auto& j : lines)
    for (const char* key : {"object", "pose", "rank", "score", "p_O", "approach_O", "closing_O",
                            "outcome", "candidates"})
      EXPECT_TRUE(j.contains(key)) << key << " in " << j.dump();
  EXPECT_EQ(lines[0]["rank"], 0);
  EXPECT_GE(lines[0]["score"].get<double>(), lines[1]["score"].get<double>());
  EXPECT_TRUE(fs::exists(out / "reliability.png"));
  std::ifstream md(out / "grasp_eval.md");
  const std::string table((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(table.find("| soda_can | upright |"), std::string::npos) << table;
  // Resumed with the lying case added: the upright case is kept as written, the lying one runs.
  options.lying = true;
  options.resume = true;
  std::vector<std::string> progress;
  const auto second = runGraspEval(options, [&](const std::string& l) { progress.push_back(l); });
  ASSERT_EQ(second.size(), 2u);
  ASSERT_FALSE(progress.empty());
  EXPECT_NE(progress.front().find("1 of 2 cases kept"), std::string::npos) << progress.front();
  EXPECT_EQ(progress.size(), 2u);  // the note and the one case run
  const auto after = readLines(out / "grasp_eval.jsonl");
  ASSERT_GE(after.size(), 3u);
  EXPECT_EQ(after[0], lines[0]);
  EXPECT_EQ(after[1], lines[1]);
  // Resumed with the upright case alone: the lying one stays in the file.
  options.lying = false;
  runGraspEval(options, [](const std::string&) {});
  EXPECT_EQ(readLines(out / "grasp_eval.jsonl").size(), after.size());
  options.lying = true;
  // A last line cut short (a run stopped while writing) is dropped with its case, which runs
  // again; the rest is kept.
  std::ofstream(out / "grasp_eval.jsonl", std::ios::app) << "{\"object\": \"soda";
  std::vector<std::string> notes;
  runGraspEval(options, [&](const std::string& l) { notes.push_back(l); });
  ASSERT_FALSE(notes.empty());
  EXPECT_NE(notes.front().find("cut short"), std::string::npos) << notes.front();
  EXPECT_EQ(readLines(out / "grasp_eval.jsonl").size(), after.size());
  // Other settings than the lines were made with: an error naming the setting.
  options.top = 3;
  try {
    runGraspEval(options, [](const std::string&) {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("top"), std::string::npos) << e.what();
  }
  options.top = 2;
  // A line that is not the evaluator's is named with its line number.
  std::ofstream(out / "grasp_eval.jsonl", std::ios::app) << "{\"object\": 3}\n";
  try {
    runGraspEval(options, [](const std::string&) {});
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("grasp_eval.jsonl:" + std::to_string(after.size() + 1)),
              std::string::npos)
        << e.what();
  }
  // Run again without --resume into the folder with results: refused, as `run` refuses.
  options.resume = false;
  EXPECT_THAT([&] { runGraspEval(options, [](const std::string&) {}); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("grasp_eval.jsonl exists: pass --resume")));
  fs::remove_all(out);
  // The parameter file edited in place between two runs: the same path, another file.
  const fs::path params = tempDir("scooter_grasp_eval_params") / "p.yaml";
  fs::create_directories(params.parent_path());
  fs::copy_file(wire::projectRoot() / "params" / "stack.yaml", params,
                fs::copy_options::overwrite_existing);
  GraspEvalOptions edited = options;
  edited.params = params;
  edited.lying = false;
  edited.top = 1;
  runGraspEval(edited, [](const std::string&) {});
  std::ofstream(params, std::ios::app) << "\n# edited after the first run\n";
  edited.resume = true;
  EXPECT_THAT([&] { runGraspEval(edited, [](const std::string&) {}); },
              testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("params_hash")));
  // Kept cases without the settings that say what made them, or with a folder in their place.
  fs::remove(out / "grasp_eval.run.json");
  EXPECT_THAT([&] { runGraspEval(edited, [](const std::string&) {}); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("grasp_eval.run.json: missing, so --resume cannot tell")));
  fs::create_directories(out / "grasp_eval.run.json");
  EXPECT_THAT([&] { runGraspEval(edited, [](const std::string&) {}); },
              testing::ThrowsMessage<std::invalid_argument>(
                  testing::HasSubstr("grasp_eval.run.json: not a file")));
  fs::remove_all(out);
  // One writer per results folder: a grasp-eval into a folder another writer holds is refused.
  {
    const durable::FolderLock held(out);
    EXPECT_THAT([&] { runGraspEval(edited, [](const std::string&) {}); },
                testing::ThrowsMessage<std::runtime_error>(
                    testing::HasSubstr(out.string() + ": another process is writing there")));
  }
  fs::remove_all(out);
}

/// `tries` tries scoring `score`, the first `held` of them held.
void addTries(GraspEvalCase* c, double score, int tries, int held) {
  for (int i = 0; i < tries; ++i) {
    GraspTry t;
    t.score = score;
    t.outcome = i < held ? "held" : "missed";
    c->tries.push_back(t);
  }
}

TEST(GraspEvalCalibration, PoolsAdjacentViolatorsAndGivesTheLowestScoreThatHoldsHalf) {
  // Scores 0.1 (2 of 5 held), 0.2 (4 of 5), 0.3 (3 of 5: violates, pooled with 0.2: 7 of 10),
  // 0.9 (5 of 5), 0.95 (2 of 2).
  GraspEvalCase c;
  const auto add = [&](double score, int tries, int held) { addTries(&c, score, tries, held); };
  add(0.9, 5, 5);
  add(0.95, 2, 2);  // the same rate as 0.9's: one step with it
  add(0.1, 5, 2);
  add(0.3, 5, 3);
  add(0.2, 5, 4);
  const auto steps = calibrate({c});
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_DOUBLE_EQ(steps[0].lo, 0.1);
  EXPECT_EQ(steps[0].held, 2);
  EXPECT_DOUBLE_EQ(steps[1].lo, 0.2);
  EXPECT_DOUBLE_EQ(steps[1].hi, 0.3);
  EXPECT_EQ(steps[1].tries, 10);
  EXPECT_EQ(steps[1].held, 7);
  EXPECT_EQ(steps[2].held, 7);
  EXPECT_DOUBLE_EQ(steps[2].hi, 0.95);
  for (std::size_t i = 1; i < steps.size(); ++i) EXPECT_GE(steps[i].rate(), steps[i - 1].rate());
  EXPECT_DOUBLE_EQ(minScoreFrom(steps).value(), 0.2);  // 70% >= 50%; 40% is not
  EXPECT_DOUBLE_EQ(minScoreFrom(steps, 0.9).value(), 0.9);
  EXPECT_FALSE(minScoreFrom({}).has_value());
}

// The table's last lines are the stack's parameter file's: pasted into one, they load, even where
// two steps' scores agree to three decimals, and give each step's chance.
TEST(GraspEvalCalibration, ThePrintedLinesAreWhatTheStacksParameterFileTakes) {
  GraspEvalCase c;
  const auto add = [&](double score, int tries, int held) { addTries(&c, score, tries, held); };
  add(0.0, 4, 1);
  add(0.4321, 4, 2);
  add(0.4324, 4, 3);  // 0.432 both, to three decimals
  add(0.9, 4, 4);
  GraspEvalOptions options;
  const std::string md = graspEvalTable({c}, options, 0.0);
  const auto from = md.find("  min_score: ");
  ASSERT_NE(from, std::string::npos) << md;
  const std::string lines = md.substr(from, md.find("```", from) - from);
  const fs::path dir = tempDir("scooter_grasp_eval_yaml");
  fs::create_directories(dir);
  const fs::path file = dir / "stack.yaml";
  std::ofstream(file) << "grasping:\n" << lines;
  const grasping::DetectorParams p = grasping::loadDetectorParams(file);
  ASSERT_EQ(p.score_calibration.size(), 4u) << lines;
  EXPECT_NEAR(p.min_score, 0.432, 1e-9);  // the first step held half
  EXPECT_NEAR(p.score_calibration[1].first, 0.432, 1e-9);
  EXPECT_NEAR(p.score_calibration[2].first, 0.4324, 1e-9);
  EXPECT_NEAR(grasping::calibratedSuccess(p.score_calibration, 0.95), 1.0, 1e-9);
  EXPECT_NEAR(grasping::calibratedSuccess(p.score_calibration, 0.4322), 0.5, 1e-9);
}

TEST(GraspEval, BadOptionsAreErrorsNamingThem) {
  GraspEvalOptions options;
  options.out = tempDir("scooter_grasp_eval_bad");
  options.objects = {"teapot"};
  EXPECT_THROW(runGraspEval(options, [](const std::string&) {}), std::invalid_argument);
  options.objects = {"soda_can"};
  options.top = 0;
  try {
    runGraspEval(options, [](const std::string&) {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--top"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace scooter::experiment
