// The command line as a user meets it: help, bad input, and a preview run. Label: render.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "../common/nightstand_scene.hpp"
#include "../common/run_cli.hpp"
#include "../common/without_wall_clock.hpp"
#include "scooter/wire/paths.hpp"

namespace {

using testing::HasSubstr;
namespace fs = std::filesystem;

using scooter::testing_cli::CommandResult;
using scooter::testing_cli::run;

TEST(Cli, HelpIsUseful) {
  const CommandResult top = run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_THAT(top.output, HasSubstr("preview"));
  const CommandResult preview = run("preview --help");
  EXPECT_EQ(preview.exit_code, 0);
  EXPECT_THAT(preview.output, HasSubstr("--laser"));
  EXPECT_THAT(preview.output, HasSubstr("vehicle frame"));
  EXPECT_NE(run("").exit_code, 0);
  EXPECT_NE(run("frobnicate").exit_code, 0);
}

TEST(Cli, MalformedSceneIsNamedWithItsLine) {
  const fs::path bad = fs::path(testing::TempDir()) / "malformed.xml";
  std::ofstream(bad) << "<mujoco>\n<worldbody>\n<body>\n<geom type=\"sphere\" "
                        "size=\"abc\"/>\n</body>\n</worldbody>\n</mujoco>\n";
  const CommandResult r = run("preview " + bad.string() + " --out " + testing::TempDir() + "/x");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("malformed.xml"));
  EXPECT_THAT(r.output, HasSubstr("line 4"));
  const CommandResult missing = run("preview /no/such/scene.xml --out /tmp/x");
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("/no/such/scene.xml"));
}

TEST(Cli, BadFlagsAreClearErrors) {
  const CommandResult laser = run("preview scenes/isolation.xml --out /tmp/x --laser 1,2");
  EXPECT_NE(laser.exit_code, 0);
  EXPECT_THAT(laser.output, HasSubstr("--laser"));
  const CommandResult seed = run("preview scenes/isolation.xml --out /tmp/x --seed -3");
  EXPECT_NE(seed.exit_code, 0);
  EXPECT_THAT(seed.output, HasSubstr("--seed"));
  const CommandResult object = run("preview scenes/isolation.xml --out /tmp/x --objects piano");
  EXPECT_NE(object.exit_code, 0);
  EXPECT_THAT(object.output, HasSubstr("unknown object 'piano'"));
  const CommandResult no_out = run("preview scenes/isolation.xml");
  EXPECT_NE(no_out.exit_code, 0);
  EXPECT_THAT(no_out.output, HasSubstr("--out"));
  // A job index outside the plan: said as the range of the plan's jobs, not as a range up to the
  // largest double.
  const std::string sweep_file = std::string(testing::TempDir()) + "/job_index.yaml";
  std::ofstream(sweep_file) << "out: x\nprotocols:\n  selection: {trials: 2}\nseeds: [1]\n"
                            << "params:\n  a: "
                            << (scooter::wire::projectRoot() / "params" / "stack.yaml").string()
                            << "\ntrials_per_shard: 1\n";
  for (const char* index : {"-1", "2"}) {
    const CommandResult job = run("sweep job " + sweep_file + " " + index);
    EXPECT_NE(job.exit_code, 0);
    EXPECT_THAT(job.output, HasSubstr(std::string("job ") + index + ": " + sweep_file +
                                      " plans 2 jobs; the index must be in 0 .. 1"));
    EXPECT_THAT(job.output, testing::Not(HasSubstr("1797693")));
  }
  EXPECT_THAT(run("sweep job " + sweep_file + " one").output,
              HasSubstr("expected a job index, a whole number"));
}

// run --params: a parameter file with an unknown key stops the run before any trial, naming the
// file and the line; nothing is written.
TEST(Cli, RunWithABadParameterFileStopsBeforeAnyTrial) {
  const fs::path params = fs::path(testing::TempDir()) / "bad_stack.yaml";
  std::ofstream(params) << "perception:\n  lazer: {}\n";
  const fs::path out = fs::path(testing::TempDir()) / "run_bad_params";
  fs::remove_all(out);
  const CommandResult r =
      run("run insitu --trials 1 --tasks 1 --params " + params.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("bad_stack.yaml:2"));
  EXPECT_THAT(r.output, HasSubstr("lazer"));
  EXPECT_FALSE(fs::exists(out / "attempts.jsonl"));
  const CommandResult missing = run("run insitu --params /no/such.yaml --out " + out.string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("--params"));
}

// run --catalogue: another catalogue of objects (models/validation/); one that is no file, or
// whose entry is wrong, stops the run before any trial, naming the file and the field.
TEST(Cli, RunWithABadCatalogueStopsBeforeAnyTrial) {
  const fs::path out = fs::path(testing::TempDir()) / "run_bad_catalogue";
  fs::remove_all(out);
  const CommandResult missing =
      run("run isolation --trials 1 --catalogue /no/such.yaml --out " + out.string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("--catalogue /no/such.yaml: no such file"));
  const fs::path catalogue = fs::path(testing::TempDir()) / "bad_catalogue.yaml";
  std::ofstream(catalogue)
      << "objects:\n  - name: egg\n    file: "
      << (scooter::wire::projectRoot() / "models" / "validation" / "egg.xml").string()
      << "\n    size_m: [0.057, 0.044, 0.044]\n    mass_kg: 0.06\n"
      << "    top_down_only: false\n    colour: white\n";
  const CommandResult bad =
      run("run isolation --trials 1 --catalogue " + catalogue.string() + " --out " + out.string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("bad_catalogue.yaml:7"));
  EXPECT_THAT(bad.output, HasSubstr("unknown key 'colour'"));
  EXPECT_FALSE(fs::exists(out / "attempts.jsonl"));
}

TEST(Cli, PreviewWritesEverySensorsImagesTheCloudAndTheOverview) {
  const fs::path out = fs::path(testing::TempDir()) / "preview";
  fs::remove_all(out);
  const CommandResult r =
      run("preview scenes/isolation.xml --objects soda_can,mug --laser 0,1.1,0.46 --out " +
          out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("fused cloud"));
  for (const char* sensor : {"sensor_left_25", "sensor_left_55", "sensor_right_25",
                             "sensor_right_55", "sensor_high_44"}) {
    EXPECT_TRUE(fs::exists(out / (std::string("depth_") + sensor + ".png"))) << sensor;
    EXPECT_TRUE(fs::exists(out / (std::string("ir_") + sensor + ".png"))) << sensor;
  }
  EXPECT_GT(fs::file_size(out / "cloud.pcd"), 100000u);
  EXPECT_TRUE(fs::exists(out / "overview.png"));
  EXPECT_TRUE(fs::exists(out / "cameras.json"));
}

TEST(Cli, PerceiveFindsTheLaserAndWritesTheSegment) {
  const fs::path out = fs::path(testing::TempDir()) / "perceive";
  fs::remove_all(out);
  const CommandResult r =
      run("perceive scenes/isolation.xml --target soda_can --others mug,apple --seed 2 --out " +
          out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("laser point (vehicle frame)"));
  EXPECT_THAT(r.output, HasSubstr("precision"));
  EXPECT_TRUE(fs::exists(out / "segment.pcd"));
  EXPECT_TRUE(fs::exists(out / "cloud.pcd"));
  EXPECT_TRUE(fs::exists(out / "ir_sensor_high_44.png"));
  const CommandResult unknown = run("perceive scenes/isolation.xml --target piano --out /tmp/x");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_THAT(unknown.output, HasSubstr("unknown object 'piano'"));
  const CommandResult no_target = run("perceive scenes/isolation.xml --out /tmp/x");
  EXPECT_NE(no_target.exit_code, 0);
  EXPECT_THAT(no_target.output, HasSubstr("--target"));
  const CommandResult bad_params =
      run("perceive scenes/isolation.xml --target mug --out /tmp/x --params /no/such.yaml");
  EXPECT_NE(bad_params.exit_code, 0);
  EXPECT_THAT(bad_params.output, HasSubstr("--params"));
}

// A parameter file with a key given twice, a number that is not finite or a value
// that breaks a rule is refused with its line, whichever command reads it (detect-grasps checks
// every section, as run does); seeds and counts out of range are refused, not wrapped.
TEST(Cli, BadParametersSeedsAndCountsAreRefusedWithTheLineOrTheFlag) {
  const fs::path dir = fs::path(testing::TempDir()) / "bad_values";
  fs::create_directories(dir);
  const fs::path pcd = dir / "two.pcd";
  std::ofstream(pcd) << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                        "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n1 1 1\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grasping:\n  seeds: 120\n  seeds: 30\n",
       "p.yaml:3: grasping.seeds given twice (first on line 2)"},
      {"grasping:\n  friction: -1\n", "p.yaml:2: grasping.friction = -1; must be in [0.001, 10]"},
      {"grasping:\n  max_grasps: 0\n", "p.yaml:2: grasping.max_grasps = 0; must be >= 1"},
      {"grasping:\n  collision_voxel_m: 1e-9\n", "p.yaml:2: grasping.collision_voxel_m = 1e-09"},
      {"perception:\n  fusion:\n    voxel_leaf_m: 1e-9\n",
       "p.yaml:3: perception.fusion.voxel_leaf_m = 1e-09; must be 0 (off) or in [0.001, 0.1]"},
      {"motion:\n  planner:\n    sample_period_s: .inf\n",
       "p.yaml:3: motion.planner.sample_period_s must be a finite number"},
      {"motion:\n  planner:\n    max_grasps: 0\n", "p.yaml:3: motion.planner.max_grasps = 0"},
      {"motion:\n  collision:\n    voxel_m: -5\n", "p.yaml:3: motion.collision.voxel_m = -5"},
      {"motion: {}\nmotion: {}\n", "p.yaml:2: motion given twice (first on line 1)"},
  };
  for (const auto& [yaml, message] : cases) {
    std::ofstream(dir / "p.yaml", std::ios::trunc) << yaml;
    const CommandResult r =
        run("detect-grasps " + pcd.string() + " --out " + (dir / "g.json").string() + " --params " +
            (dir / "p.yaml").string());
    EXPECT_EQ(r.exit_code, 1) << yaml;
    EXPECT_THAT(r.output, HasSubstr(message)) << yaml;
  }
  for (const std::string seed : {"-1", "18446744073709551616", "1e3", "abc"}) {
    const CommandResult r =
        run("run isolation --trials 1 --seed " + seed + " --out " + (dir / "never").string());
    EXPECT_NE(r.exit_code, 0) << seed;
    EXPECT_THAT(r.output, HasSubstr("--seed: '" + seed + "' is not a seed")) << seed;
  }
  EXPECT_FALSE(fs::exists(dir / "never"));
  EXPECT_EQ(run("detect-grasps " + pcd.string() + " --seed 18446744073709551615 --out " +
                (dir / "g.json").string())
                .exit_code,
            0);
  const CommandResult objects =
      run("preview scenes/isolation.xml --objects 99999999999 --out " + (dir / "p").string());
  EXPECT_NE(objects.exit_code, 0);
  EXPECT_THAT(objects.output, HasSubstr("--objects: '99999999999' objects: there are"));
  const CommandResult seeds =
      run("detect-grasps " + pcd.string() + " --seeds 0 --out " + (dir / "g.json").string());
  EXPECT_NE(seeds.exit_code, 0);
  EXPECT_THAT(seeds.output, HasSubstr("--seeds: Value 0 not in range 1 to 1000000"));
  // perceive reads perception's section only, and checks every section all the same.
  std::ofstream(dir / "p.yaml", std::ios::trunc) << "motion:\n  collision:\n    voxel_m: -5\n";
  const CommandResult perceive =
      run("perceive scenes/isolation.xml --target mug --out " + (dir / "seen").string() +
          " --params " + (dir / "p.yaml").string());
  EXPECT_EQ(perceive.exit_code, 1) << perceive.output;
  EXPECT_THAT(perceive.output, HasSubstr("p.yaml:3: motion.collision.voxel_m = -5"));
  // reach's metres: "nan" is no number in range (CLI11's range check lets it through).
  const CommandResult nan = run("reach --heights nan");
  EXPECT_NE(nan.exit_code, 0);
  EXPECT_THAT(nan.output, HasSubstr("expected metres from 0.0 to 3.0, got 'nan'"));
}

// A run whose results file cannot grow (a 3000-byte file-size limit, as `ulimit -f`
// sets; a full disk fails the same write with ENOSPC) stops with exit 1, the file, the reason and
// what is kept; the lines written are whole (a cut last one aside), and --resume finishes the run
// with the lines an uninterrupted run writes first.
// 8.1 on a 30 x 28 cm nightstand, which holds each object alone but not six: each trial holds
// fewer, its lines name those left out, and the run ends (exit 0) with every trial done. (Before,
// the run stopped in the trial that first had no room, "cannot place object ...", exit 1, and a
// resumed run met the same trial again.)
TEST(Cli, ASurfaceWithoutRoomForTheObjectsRunsEachTrialWithFewerAndSaysWhich) {
  const fs::path dir = fs::path(testing::TempDir());
  const fs::path scene = scooter::testing_scenes::nightstandScene("small_nightstand", 0.30, 0.28);
  const fs::path out = dir / "run_small_nightstand";
  fs::remove_all(out);
  const std::string args = "run isolation --trials 2 --retries 1 --seed 4 --scene " +
                           scene.string() + " --out " + out.string();
  const CommandResult r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "attempts.jsonl");
  int lines = 0, done = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    EXPECT_THAT(line, HasSubstr("\"objects_not_placed\":[\"")) << line;
    done += line.find("\"trial_done\":true") != std::string::npos;
  }
  EXPECT_GE(lines, 2);
  EXPECT_EQ(done, 2);
  const CommandResult report = run("report " + out.string());
  EXPECT_EQ(report.exit_code, 0) << report.output;
}

TEST(Cli, AFullDiskStopsTheRunWithNothingLostAndResumeContinuesIt) {
  const fs::path out = fs::path(testing::TempDir()) / "run_disk_full";
  fs::remove_all(out);
  const std::string args = "run isolation --trials 1 --seed 3 --out " + out.string();
  const CommandResult full = run(args, "prlimit --fsize=3000");
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_THAT(full.output, HasSubstr("attempts.jsonl: write failed: File too large"));
  EXPECT_THAT(full.output, HasSubstr("nothing lost: "));
  EXPECT_THAT(full.output, HasSubstr("--resume"));
  std::vector<std::string> kept;
  {
    std::ifstream in(out / "attempts.jsonl");
    for (std::string line; std::getline(in, line);) kept.push_back(line);
  }
  ASSERT_GE(kept.size(), 2u);
  const CommandResult resumed = run(args + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  std::vector<std::string> all;
  {
    std::ifstream in(out / "attempts.jsonl");
    for (std::string line; std::getline(in, line);) all.push_back(line);
  }
  ASSERT_GT(all.size(), kept.size() - 1);
  // The trial was not finished, so it ran again from its start: the same attempts (the wall-clock
  // compute_s fields aside) as the lines the full disk kept whole.
  for (std::size_t i = 0; i + 1 < kept.size(); ++i)
    EXPECT_EQ(scooter::testing_lines::withoutWallClock(kept[i]),
              scooter::testing_lines::withoutWallClock(all[i]))
        << "line " << i + 1;
}

// One writer per results folder (durable::FolderLock): a second run on the folder of one still
// running is refused at once, naming the folder and the first run's process, and the first ends
// as if alone. (Two such runs once both exited 0 and left 3 of their 4 lines.)
TEST(Cli, TwoRunsOnOneFolderTheSecondIsRefused) {
  const fs::path dir = fs::path(testing::TempDir()) / "two_writers";
  const fs::path out = dir / "run";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string args = "run isolation --trials 1 --seed 5 --out " + out.string();
  const std::string first = "(" + std::string(SCOOTER_TWIN_BIN) + " " + args + " > " +
                            (dir / "first.log").string() + " 2>&1; echo $? > " +
                            (dir / "first.rc").string() + ") &";
  ASSERT_EQ(std::system(first.c_str()), 0);
  // The first holds the lock once it has written its process into the lock file.
  auto holder = [&] {
    std::ifstream in(out / ".lock");
    std::string line;
    std::getline(in, line);
    return line;
  };
  for (int i = 0; i < 600 && holder().empty(); ++i) usleep(100000);
  ASSERT_THAT(holder(), HasSubstr("process ")) << "the first run never took the folder";
  const CommandResult second = run(args);
  EXPECT_EQ(second.exit_code, 1) << second.output;
  EXPECT_THAT(second.output, HasSubstr(out.string() + ": another process is writing there"));
  EXPECT_THAT(second.output, HasSubstr(holder()));
  const CommandResult resumed = run(args + " --resume");
  EXPECT_EQ(resumed.exit_code, 1) << "--resume is a writer too: " << resumed.output;
  for (int i = 0; i < 3000 && !fs::exists(dir / "first.rc"); ++i) usleep(100000);
  std::ifstream rc(dir / "first.rc");
  int code = -1;
  rc >> code;
  EXPECT_EQ(code, 0) << std::ifstream(dir / "first.log").rdbuf();
  // The first's file is whole: every line an attempt of trial 0, the last marking it done.
  std::ifstream in(out / "attempts.jsonl");
  std::string line, last;
  int lines = 0;
  for (; std::getline(in, line); ++lines) last = line;
  EXPECT_GE(lines, 6);
  EXPECT_THAT(last, HasSubstr("\"trial_done\":true"));
  // Once it is done the folder is free: a resume finds nothing left to do and exits 0.
  EXPECT_EQ(run(args + " --resume").exit_code, 0);
}

// `sweep run` is done only when every run is merged: a parameter file edited between a run's two
// shards leaves two shards of two runs, which the merge refuses; the sweep says so and exits 1
// though no job failed.
TEST(Cli, SweepRunExitsNonZeroWhileARunIsUnmerged) {
  const fs::path dir = fs::path(testing::TempDir()) / "sweep_unmerged";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path params = dir / "p.yaml";
  fs::copy_file(scooter::wire::projectRoot() / "params" / "stack.yaml", params);
  const fs::path file = dir / "sweep.yaml";
  std::ofstream(file) << "out: " << (dir / "out").string()
                      << "\nprotocols:\n  selection: {trials: 2}\nseeds: [1]\nparams:\n  p: "
                      << params.string() << "\ntrials_per_shard: 1\n";
  ASSERT_EQ(run("sweep job " + file.string() + " 0").exit_code, 0);
  std::ofstream(params, std::ios::app) << "\n# edited between the shards\n";
  const CommandResult sweep = run("sweep run " + file.string());
  EXPECT_EQ(sweep.exit_code, 1) << sweep.output;
  EXPECT_THAT(sweep.output, HasSubstr("not merged: "));
  EXPECT_THAT(sweep.output, HasSubstr("0 jobs failed; 0 of 1 runs merged"));
}

TEST(Cli, DetectGraspsOnAPcdWritesJson) {
  const fs::path dir = fs::path(testing::TempDir()) / "detect";
  fs::create_directories(dir);
  // A cloud the CLI can read: the fused cloud perceive wrote, if that test ran; else make one.
  const fs::path out = dir / "perceive";
  ASSERT_EQ(run("perceive scenes/isolation.xml --target soda_can --others 0 --seed 3 --out " +
                out.string())
                .exit_code,
            0);
  const fs::path json = dir / "grasps.json";
  const CommandResult r = run("detect-grasps " + (out / "cloud.pcd").string() + " --segment " +
                              (out / "segment.pcd").string() + " --out " + json.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("grasps (best score"));
  std::ifstream in(json);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("\"approach\""));
  const CommandResult missing = run("detect-grasps /no/such.pcd --out " + json.string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_THAT(missing.output, HasSubstr("/no/such.pcd"));
  const fs::path garbage = dir / "garbage.pcd";
  std::ofstream(garbage) << "this is not a point cloud\n";
  const CommandResult bad = run("detect-grasps " + garbage.string() + " --out " + json.string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("garbage.pcd"));
}

}  // namespace
