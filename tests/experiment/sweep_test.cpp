// Sweep files: validated with file and line; planned into shards; run here as
// `scooter-twin run` processes, merged, reported over seeds, and regressed as a whole.
// Label: physics (the run); the file checks are quick.

#include "scooter/experiment/sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include "scooter/experiment/regression.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

using ::testing::HasSubstr;

std::filesystem::path sweepFile(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::path(testing::TempDir()) / ("sweeps_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / (name + ".yaml");
  std::ofstream(file) << text;
  return file;
}

const std::string kStack = (wire::projectRoot() / "params" / "stack.yaml").string();

TEST(SweepFile, PlansEveryRunInShards) {
  // Two parameter files (one file under two names is refused): the stack's and a copy of it.
  const auto copy = sweepFile("stack_copy", "").parent_path() / "stack_copy.yaml";
  std::filesystem::copy_file(kStack, copy, std::filesystem::copy_options::overwrite_existing);
  const auto file = sweepFile("plan", "out: " + std::string(testing::TempDir()) +
                                          "/sweep_plan\nprotocols:\n  isolation: {trials: 5}\n"
                                          "  insitu: {trials: 2, tasks: 3}\nseeds: [1, 2]\n"
                                          "params:\n  a: " +
                                          kStack + "\n  b: " + copy.string() +
                                          "\ntrials_per_shard: 2\nnight: [false, true]\n");
  const Sweep s = Sweep::load(file);
  // isolation: 2 params x 2 seeds, 3 shards each; insitu: 2 x 2 nights x 2 seeds, 1 shard each.
  EXPECT_EQ(s.runs.size(), 4u + 8u);
  EXPECT_EQ(s.jobCount(), 4 * 3 + 8 * 1);
  const std::string plan = planText(s);
  EXPECT_THAT(plan, HasSubstr("run isolation --trials 5 --seed 2 --params"));
  EXPECT_THAT(plan, HasSubstr("--shard 2/3 --out"));
  EXPECT_THAT(plan, HasSubstr("/insitu/b-night/seed-1/shard-0-of-1 --night --tasks 3"));
  EXPECT_THAT(plan, HasSubstr("20 jobs, 12 runs"));
  EXPECT_THROW(job(s, 20), std::out_of_range);
  // A scene axis: each run on each scene, named in its folder and its command.
  const auto scenes = sweepFile(
      "scenes",
      "out: x\nprotocols:\n  isolation: {trials: 1}\nseeds: [1]\nparams:\n  a: " + kStack +
          "\nscenes:\n  plain: " + (wire::projectRoot() / "scenes" / "isolation.xml").string() +
          "\n");
  const Sweep with_scene = Sweep::load(scenes);
  ASSERT_EQ(with_scene.runs.size(), 1u);
  EXPECT_EQ(with_scene.runs[0].variant(), "a-plain");
  EXPECT_THAT(planText(with_scene), HasSubstr("--scene "));
}

TEST(SweepFile, BadFilesNameTheLine) {
  auto error = [](const std::string& name, const std::string& text) {
    try {
      Sweep::load(sweepFile(name, text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string head = "out: x\nprotocols:\n  isolation:\nseeds: [1]\nparams:\n  a: " + kStack;
  EXPECT_THAT(error("key", head + "\nshards: 3\n"), HasSubstr("key.yaml:7: unknown key 'shards'"));
  EXPECT_THAT(error("seed", "out: x\nprotocols:\n  isolation:\nseeds: [1, -1]\nparams:\n  a: " +
                                kStack + "\n"),
              HasSubstr("seed.yaml:4: seeds: expected a whole number"));
  EXPECT_THAT(error("protocol",
                    "out: x\nprotocols:\n  isolaton:\nseeds: [1]\nparams:\n  a: " + kStack + "\n"),
              HasSubstr("protocol.yaml:3: unknown protocol 'isolaton'"));
  EXPECT_THAT(
      error("params", "out: x\nprotocols:\n  isolation:\nseeds: [1]\nparams:\n  a: no.yaml\n"),
      HasSubstr("params.yaml:6: params.a: no such file"));
  EXPECT_THAT(error("oracle", head + "\noracle: [laser, lazer]\n"),
              HasSubstr("oracle.yaml:7: --oracle: unknown stage 'lazer'"));
  EXPECT_THAT(error("missing", "out: x\nseeds: [1]\n"), HasSubstr("missing key 'protocols'"));
  EXPECT_THAT(error("scene", head + "\nscenes:\n  wide: no_such_scene.xml\n"),
              HasSubstr("scene.yaml:8: scenes.wide: no such file"));
  EXPECT_THAT(error("trials",
                    "out: x\nprotocols:\n  isolation: {trials: 0}\nseeds: [1]\n"
                    "params:\n  a: " +
                        kStack + "\n"),
              HasSubstr("isolation.trials: must be >= 1"));
  // What YAML would take silently: a key written twice (the first kept), a seed twice (two runs
  // into one folder), a parameter name twice, a plan with no run at all.
  EXPECT_THAT(error("twice", head + "\nseeds: [2]\n"),
              HasSubstr("twice.yaml:7: key 'seeds' written twice"));
  EXPECT_THAT(error("seeds", "out: x\nprotocols:\n  isolation:\nseeds: [5, 5]\nparams:\n  a: " +
                                 kStack + "\n"),
              HasSubstr("seeds.yaml:4: seeds: '5' written twice"));
  EXPECT_THAT(error("names", head + "\n  a: " + kStack + "\n"),
              HasSubstr("names.yaml:7: params: key 'a' written twice"));
  EXPECT_THAT(error("nights", head + "\nnight: [true]\n"),
              HasSubstr("nights.yaml:7: the sweep has no runs: night: [true] runs only insitu"));
  EXPECT_THAT(error("protocols",
                    "out: x\nprotocols:\n  isolation:\n  isolation:\nseeds: [1]\n"
                    "params:\n  a: " +
                        kStack + "\n"),
              HasSubstr("protocols.yaml:4: protocols: key 'isolation' written twice"));
}

// A value written twice in another spelling is the same value: two runs into one folder (a seed
// 05 beside 5, a night `yes` beside `true`, one set of stage oracles in two orders), or one file
// under two names (the same run twice in two folders).
TEST(SweepFile, AValueTwiceInAnotherSpellingIsRefused) {
  auto error = [](const std::string& name, const std::string& text) {
    try {
      Sweep::load(sweepFile(name, text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string scene = (wire::projectRoot() / "scenes" / "isolation.xml").string();
  const std::string head = "out: x\nprotocols:\n  insitu:\nseeds: [1]\nparams:\n  a: " + kStack;
  EXPECT_THAT(error("seed05", "out: x\nprotocols:\n  isolation:\nseeds: [5, 05]\nparams:\n  a: " +
                                  kStack + "\n"),
              HasSubstr("seed05.yaml:4: seeds: '05' is '5' again (each value once"));
  EXPECT_THAT(error("yes", head + "\nnight: [true, yes]\n"),
              HasSubstr("yes.yaml:7: night: 'yes' is 'true' again"));
  EXPECT_THAT(error("order", head + "\noracle: ['laser,segment', 'segment,laser']\n"),
              HasSubstr("order.yaml:7: oracle: 'segment,laser' is 'laser,segment' again"));
  EXPECT_THAT(error("file", head + "\n  b: " + kStack + "\n"),
              HasSubstr("file.yaml:7: params.b: " + kStack +
                        " is also params.a (one file, one "
                        "run: name it once)"));
  EXPECT_THAT(error("scene", head + "\nscenes:\n  x: " + scene + "\n  y: " + scene + "\n"),
              HasSubstr("scene.yaml:9: scenes.y: " + scene + " is also scenes.x"));
}

// `sweep job FILE K`: K outside the plan is said as the plan's range, below zero too.
TEST(SweepFile, AJobOutsideThePlanSaysThePlansRange) {
  const auto file = sweepFile("jobs",
                              "out: x\nprotocols:\n  isolation: {trials: 3}\nseeds: [1]\n"
                              "params:\n  a: " +
                                  kStack + "\ntrials_per_shard: 1\n");
  const Sweep s = Sweep::load(file);
  ASSERT_EQ(s.jobCount(), 3);
  EXPECT_EQ(job(s, 2).second, 2);
  for (const std::int64_t index : {std::int64_t{-1}, std::int64_t{3}, std::int64_t{1} << 40}) {
    try {
      job(s, index);
      ADD_FAILURE() << "job " << index << " was taken";
    } catch (const std::out_of_range& e) {
      EXPECT_THAT(e.what(), HasSubstr("job " + std::to_string(index) + ": " + file.string() +
                                      " plans 3 jobs; the index must be in 0 .. 2"));
    }
  }
}

TEST(Sweep, RunsMergesReportsAndRegressesTwoSeeds) {
  const std::string out =
      std::string(testing::TempDir()) + "/sweep_run_" + std::to_string(::getpid());
  std::filesystem::remove_all(out);
  const auto file = sweepFile("run", "out: " + out +
                                         "\nprotocols:\n  selection: {trials: 2}\n"
                                         "seeds: [3, 4]\nparams:\n  stack: " +
                                         kStack + "\ntrials_per_shard: 1\n");
  const Sweep s = Sweep::load(file);
  ASSERT_EQ(s.jobCount(), 4);
  std::vector<std::string> progress;
  EXPECT_EQ(runSweep(s, SCOOTER_EXE, 2, [&](const std::string& l) { progress.push_back(l); }), 0);
  for (const auto& run : s.runs) EXPECT_TRUE(std::filesystem::exists(run.dir / "attempts.jsonl"));
  // Again: every shard finished, nothing runs.
  progress.clear();
  EXPECT_EQ(runSweep(s, SCOOTER_EXE, 2, [&](const std::string& l) { progress.push_back(l); }), 0);
  for (const auto& line : progress) EXPECT_THAT(line, ::testing::Not(HasSubstr("started")));
  const std::string md = sweepReport(out);
  EXPECT_THAT(md, HasSubstr("| selection | stack | seed-3 | 4 |"));
  EXPECT_THAT(md, HasSubstr("| selection | stack | **pooled** | 8 |"));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / "sweep.png"));
  const auto rows = regress(out, out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].rate, "selection/stack Detect SR");
  EXPECT_FALSE(rows[0].dropped);
  EXPECT_THROW(regress(out, s.runs.front().dir), std::runtime_error);  // a sweep and a run
}

}  // namespace
}  // namespace scooter::experiment
