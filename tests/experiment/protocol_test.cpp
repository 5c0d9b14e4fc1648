// The protocol runner's promises: the same seed gives the same attempts (every field
// but the wall-clock compute_s ones) whatever --jobs, and a run killed mid-way and resumed ends
// with the same file as an uninterrupted one. Small trials (3 objects) to keep it quick.
// Label: physics.

#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/attempt_line.hpp"
#include "scooter/experiment/regression.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/wire/paths.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>
#include <utility>

#include "../common/without_wall_clock.hpp"

namespace scooter::experiment {
namespace {

/// The file's lines with the wall-clock fields dropped.
std::vector<std::string> repeatable(const std::filesystem::path& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    out.push_back(testing_lines::withoutWallClock(nlohmann::json::parse(line)).dump());
  }
  return out;
}

ProtocolOptions small(const std::string& dir) {
  ProtocolOptions o;
  o.trials = 2;
  o.seed = 9;
  o.objects_per_trial = 3;
  o.out = std::filesystem::path(testing::TempDir()) / dir;
  std::filesystem::remove_all(o.out);
  return o;
}

TEST(Protocol, SameSeedSameAttemptsAndAResumedRunEndsTheSame) {
  const auto quiet = [](const std::string&) {};
  const ProtocolOptions a = small("protocol_a");
  const ProtocolSummary sa = runProtocol(a, quiet);
  EXPECT_EQ(sa.trials_run, 2);
  const auto lines_a = repeatable(a.out / "attempts.jsonl");
  ASSERT_GE(lines_a.size(), 6u);  // at least one attempt per object

  // Again, two trials at once on two simulators: the same file.
  ProtocolOptions b = small("protocol_b");
  b.jobs = 2;
  runProtocol(b, quiet);
  EXPECT_EQ(repeatable(b.out / "attempts.jsonl"), lines_a) << "--jobs 2 differs from --jobs 1";

  // Killed during trial 1: its first line written, the next cut half way.
  std::vector<std::string> raw;
  {
    std::ifstream in(a.out / "attempts.jsonl");
    for (std::string l; std::getline(in, l);) raw.push_back(l);
  }
  std::size_t first_of_trial1 = 0;
  while (nlohmann::json::parse(raw[first_of_trial1])["trial"] == 0) ++first_of_trial1;
  ProtocolOptions c = small("protocol_c");
  std::filesystem::create_directories(c.out);
  {
    std::ofstream killed(c.out / "attempts.jsonl");
    for (std::size_t i = 0; i <= first_of_trial1; ++i) killed << raw[i] << '\n';
    killed << raw[first_of_trial1 + 1].substr(0, 40);
  }
  std::filesystem::copy_file(a.out / "run.json", c.out / "run.json");  // written at the start
  c.resume = true;
  const ProtocolSummary sc = runProtocol(c, quiet);
  EXPECT_EQ(sc.trials_kept, 1);
  EXPECT_EQ(sc.trials_run, 1);
  EXPECT_EQ(repeatable(c.out / "attempts.jsonl"), lines_a);

  // What --resume refuses, each naming the file: an attempt twice, a trial that is not this
  // run's, kept trials without the run.json that says what made them.
  using Error = std::runtime_error;
  auto resumeOf = [&](const std::string& name, const std::vector<std::string>& lines,
                      bool manifest) {
    ProtocolOptions o = small(name);
    std::filesystem::create_directories(o.out);
    std::ofstream file(o.out / "attempts.jsonl");
    for (const auto& l : lines) file << l << '\n';
    file.close();
    if (manifest) std::filesystem::copy_file(a.out / "run.json", o.out / "run.json");
    o.resume = true;
    return o;
  };
  std::vector<std::string> twice(raw.begin(), raw.begin() + first_of_trial1);
  twice.push_back(raw.front());
  EXPECT_THAT([&] { runProtocol(resumeOf("protocol_twice", twice, true), quiet); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("again (also line 1)")));
  std::vector<std::string> foreign(raw.begin(), raw.begin() + first_of_trial1);
  for (auto& l : foreign) l.replace(l.find("\"trial\":0"), 9, "\"trial\":7");
  EXPECT_THAT([&] { runProtocol(resumeOf("protocol_foreign", foreign, true), quiet); },
              testing::ThrowsMessage<Error>(testing::HasSubstr(
                  "attempts.jsonl:1: trial 7 (finished) is not one of this run's trials, 0 .. "
                  "1")));
  const std::vector<std::string> kept(raw.begin(), raw.begin() + first_of_trial1);
  EXPECT_THAT([&] { runProtocol(resumeOf("protocol_no_manifest", kept, false), quiet); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("run.json: missing")));
}

// An external detector that fails (here: a command that exits 1) fails each attempt's grasp
// detection, not the run.
TEST(Protocol, AFailingExternalDetectorIsAGraspDetectionFailure) {
  ProtocolOptions o = small("protocol_external");
  o.trials = 1;
  o.objects_per_trial = 1;
  o.attempts_per_task = 1;
  o.grasp_detector = "external";
  o.grasp_command = "sh -c 'exit 1' {full} {segment} {out}";
  const ProtocolSummary s = runProtocol(o, [](const std::string&) {});
  EXPECT_EQ(s.attempts, 1);
  std::ifstream in(o.out / "attempts.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  ASSERT_TRUE(j["laser_detected"].get<bool>()) << line;  // seed 9: the spot is found
  EXPECT_EQ(j["failure"], "detect_grasp") << line;
  EXPECT_THAT(j["detail"].get<std::string>(), testing::HasSubstr("grasp detector failed"));
}

// An external detector's grasps carry no closing points; the judge works out what lies
// between the fingers itself. Our own detector run through the external interface (detect-grasps
// as the command) is judged a detection as it is run in-process.
TEST(Protocol, AnExternalDetectorsGraspsAreJudgedAsOurs) {
  ProtocolOptions o = small("protocol_external_ours");
  o.trials = 1;
  o.objects_per_trial = 1;
  o.attempts_per_task = 1;
  o.grasp_detector = "external";
  o.grasp_command =
      std::string(SCOOTER_EXE) + " detect-grasps {full} --segment {segment} --out {out}";
  const ProtocolSummary s = runProtocol(o, [](const std::string&) {});
  ASSERT_EQ(s.attempts, 1);
  std::ifstream in(o.out / "attempts.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  ASSERT_GT(j["grasps"].get<int>(), 0) << line;
  EXPECT_TRUE(j["detection_success"].get<bool>()) << line;
}

// 8.4: per trial an automatic and a manual attempt at one target beside one neighbour, from the
// same scene; --jobs 2 and --jobs 1 write the same file.
TEST(Protocol, SelectionPairsTheTwoModesOnOneScene) {
  const auto quiet = [](const std::string&) {};
  ProtocolOptions a = small("protocol_sel_a");
  a.protocol = "selection";
  a.trials = 3;
  a.jobs = 2;
  const ProtocolSummary s = runProtocol(a, quiet);
  EXPECT_EQ(s.attempts, 6);
  std::vector<nlohmann::json> lines;
  {
    std::ifstream in(a.out / "attempts.jsonl");
    for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  }
  ASSERT_EQ(lines.size(), 6u);
  for (int t = 0; t < 3; ++t) {
    const auto& autom = lines[2 * t];
    const auto& manual = lines[2 * t + 1];
    EXPECT_EQ(autom["trial"], t);
    EXPECT_EQ(autom["mode"], "auto");
    EXPECT_EQ(manual["mode"], "manual");
    EXPECT_EQ(autom["target"], manual["target"]);
    EXPECT_EQ(autom["neighbour"], manual["neighbour"]);
    EXPECT_NE(autom["target"], autom["neighbour"]);
    // Paired: the same scene, noise and aim give the same perception in both modes.
    EXPECT_EQ(autom["laser_detected"], manual["laser_detected"]);
    EXPECT_EQ(autom["grasps"], manual["grasps"]);
    EXPECT_EQ(autom["reachable"], manual["reachable"]);
    if (manual["reachable"].get<int>() > 0) {
      EXPECT_GT(manual["clusters"].get<int>(), 0);
      EXPECT_GE(manual["key_presses"].get<int>(), 1);
    }
    EXPECT_TRUE(manual.value("trial_done", false));
  }
  ProtocolOptions b = small("protocol_sel_b");
  b.protocol = "selection";
  b.trials = 3;
  runProtocol(b, quiet);
  EXPECT_EQ(repeatable(b.out / "attempts.jsonl"), repeatable(a.out / "attempts.jsonl"));
}

std::vector<nlohmann::json> readLines(const std::filesystem::path& file) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  return lines;
}

/// 8.2, two tasks: the user drives to each object (the first attempt of a task carries the drive),
/// re-triggers up to the limit, and the task's last line says how it ended.
TEST(Protocol, InsituDrivesToEachObjectAndEndsEachTask) {
  const auto quiet = [](const std::string&) {};
  ProtocolOptions o = small("protocol_insitu");
  o.protocol = "insitu";
  o.trials = 1;
  o.tasks_per_trial = 2;
  o.attempts_per_task = 2;
  runProtocol(o, quiet);
  const auto lines = readLines(o.out / "attempts.jsonl");
  ASSERT_GE(lines.size(), 2u);
  ASSERT_LE(lines.size(), 4u);
  int done = 0;
  for (const auto& l : lines) {
    EXPECT_EQ(l["protocol"], "insitu");
    EXPECT_THAT(l["surface"].get<std::string>(),
                testing::AnyOf("table73", "table31", "shelf_top", "shelf_middle"));
    if (l["retry"] == 0) {
      EXPECT_GT(l["driving_twin_s"].get<double>(), 2.0);  // metres at half a metre per second
      EXPECT_GT(l["driving_m"].get<double>(), 0.5);
      EXPECT_FALSE(l.contains("driving_detail")) << l["driving_detail"];
    } else {
      EXPECT_EQ(l["driving_twin_s"].get<double>(), 0.0);
    }
    if (l.value("task_done", false)) {
      ++done;
      EXPECT_EQ(l["task_success"], l["grasp_success"]);
    }
  }
  EXPECT_EQ(done, 2);
  EXPECT_TRUE(lines.back().value("trial_done", false));
  // The report has Tables 3 and 4, and a run regresses cleanly against itself.
  EXPECT_THAT(writeReport(o.out), testing::HasSubstr("Table 3"));
  EXPECT_TRUE(std::filesystem::exists(o.out / "table4.csv"));
  for (const auto& row : regress(o.out, o.out)) EXPECT_FALSE(row.dropped) << row.rate;
}

/// 8.3, two tasks: each a pick (manual selection) that keeps the object, then, if it is held, a
/// place on another surface judged by physics; neighbour moves are their own lines.
TEST(Protocol, PickAndPlaceKeepsThenPlacesEachObject) {
  const auto quiet = [](const std::string&) {};
  ProtocolOptions o = small("protocol_pnp");
  o.protocol = "pnp";
  o.trials = 1;
  o.tasks_per_trial = 2;
  o.attempts_per_task = 2;
  runProtocol(o, quiet);
  const auto lines = readLines(o.out / "attempts.jsonl");
  ASSERT_GE(lines.size(), 2u);
  int done = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    const std::string phase = l["phase"];
    EXPECT_THAT(phase, testing::AnyOf("pick", "place", "move_pick", "move_place"));
    EXPECT_NE(l["surface"], l["target_surface"]);
    if (phase == "place") {
      // A place follows a pick of the same object that held it, or another place.
      ASSERT_GT(i, 0u);
      EXPECT_EQ(lines[i - 1]["target"], l["target"]);
      EXPECT_TRUE(lines[i - 1]["phase"] == "place" || lines[i - 1]["grasp_success"].get<bool>());
      EXPECT_EQ(l["place_success"], l["grasp_success"]);
    }
    if (phase == "pick" || phase == "move_pick") {
      // Manual selection: with clusters shown, the expert toggles the shorter way round to the
      // one on the target and confirms: 1 .. n / 2 + 1 presses a round, a round more for each
      // chosen cluster without a plan (at most n rounds); with none shown, no press.
      const int clusters = l["clusters"].get<int>(), presses = l["key_presses"].get<int>();
      if (clusters == 0) {
        EXPECT_EQ(presses, 0) << l.dump();
      } else {
        EXPECT_GE(presses, 1) << l.dump();
        EXPECT_LE(presses, clusters * (clusters / 2 + 1)) << l.dump();
      }
    }
    if (l.value("task_done", false)) {
      ++done;
      EXPECT_EQ(l["task_success"].get<bool>(), phase == "place" && l["place_success"].get<bool>());
    }
  }
  EXPECT_EQ(done, 2);
  EXPECT_THAT(writeReport(o.out), testing::HasSubstr("Table 5"));
  EXPECT_TRUE(std::filesystem::exists(o.out / "table6.csv"));
}

/// --dump-images and --video write what the user saw, a folder and a video per attempt, and
/// change nothing of the attempts.
TEST(Protocol, DumpsAndVideosLeaveTheAttemptsAsTheyAre) {
  const auto quiet = [](const std::string&) {};
  ProtocolOptions plain = small("protocol_plain");
  plain.trials = 1;
  plain.objects_per_trial = 2;
  plain.attempts_per_task = 1;
  runProtocol(plain, quiet);
  ProtocolOptions dumped = small("protocol_dumped");
  dumped.trials = 1;
  dumped.objects_per_trial = 2;
  dumped.attempts_per_task = 1;
  dumped.dump_images = dumped.video = true;
  runProtocol(dumped, quiet);
  EXPECT_EQ(repeatable(dumped.out / "attempts.jsonl"), repeatable(plain.out / "attempts.jsonl"));
  int folders = 0, videos = 0;
  for (const auto& d : std::filesystem::directory_iterator(dumped.out / "images")) {
    ++folders;
    for (const char* f :
         {"depth_sensor_high_44.png", "ir_sensor_left_25.png", "monitor.png", "overview_after.png"})
      EXPECT_TRUE(std::filesystem::exists(d.path() / f)) << d.path() << " lacks " << f;
  }
  for (const auto& v : std::filesystem::directory_iterator(dumped.out / "videos")) {
    ++videos;
    EXPECT_GT(std::filesystem::file_size(v.path()), 10000u) << v.path();
  }
  EXPECT_EQ(folders, 2);
  EXPECT_EQ(videos, 2);
}

// A detector that crashes, or writes garbage, fails that attempt's grasp detection with its
// reason; the run goes on.
TEST(Protocol, ACrashingOrGarbageDetectorFailsTheAttemptNotTheRun) {
  for (const auto& [name, command, reason] :
       {std::tuple{"crash", "kill -SEGV $$ {full} {segment} {out}", "grasp detector failed"},
        std::tuple{"garbage", "echo 'grasps: 12' > {out} {full} {segment}",
                   "grasp detector failed"}}) {
    ProtocolOptions o = small(std::string("protocol_detector_") + name);
    o.trials = 1;
    o.objects_per_trial = 1;
    o.attempts_per_task = 2;
    o.grasp_detector = "external";
    o.grasp_command = command;
    const ProtocolSummary s = runProtocol(o, [](const std::string&) {});
    EXPECT_EQ(s.attempts, 2) << name;
    std::ifstream in(o.out / "attempts.jsonl");
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line);
      EXPECT_EQ(j["failure"], "detect_grasp") << name << ": " << line;
      EXPECT_THAT(j["detail"].get<std::string>(), testing::HasSubstr(reason)) << name;
    }
  }
}

TEST(Protocol, BadOptionsAreClearErrors) {
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  const auto quiet = [](const std::string&) {};
  ProtocolOptions o = small("protocol_bad");
  o.protocol = "kitchen";
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("unknown protocol 'kitchen'")));
  o = small("protocol_bad");
  o.trials = -1;
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--trials")));
  o = small("protocol_bad");
  o.jobs = 0;
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--jobs")));
  o = small("protocol_bad");
  o.scene = "/nonexistent/kitchen.xml";
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(
                  HasSubstr("--scene /nonexistent/kitchen.xml: no such file")));
  o = small("protocol_bad");
  o.grasp_detector = "gpd";
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("ours or external")));
  o.grasp_detector = "external";
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--grasp-command")));
  o.grasp_command = "my_detector {full} {segment}";
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("must name {out}")));
  // Resuming a different seed's file is refused, naming the file and line.
  o = small("protocol_bad");
  std::filesystem::create_directories(o.out);
  AttemptLine foreign;
  foreign.protocol = "isolation";
  foreign.seed = 1;
  foreign.trial_done = true;
  foreign.failure = "none";
  std::ofstream(o.out / "attempts.jsonl") << formatLine(foreign) << '\n';
  o.resume = true;
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::runtime_error>(
                  HasSubstr("attempts.jsonl:1: a isolation run with seed 1")));
  // Not resuming over an existing file is refused too: nothing is lost.
  o.resume = false;
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("--resume")));
}

// A scene without surfaces or without a start point is refused before the results
// file is touched (neither an empty attempts.jsonl left behind, nor a scooter at the origin).
TEST(Protocol, ASceneWithoutSurfacesOrStartPointIsRefusedBeforeAnythingIsWritten) {
  const std::filesystem::path source = wire::projectRoot() / "scenes" / "isolation.xml";
  std::ifstream in(source);
  const std::string scene((std::istreambuf_iterator<char>(in)), {});
  auto without = [&](const std::string& site, const std::string& name) {
    std::string text = scene;
    const std::string include = "file=\"../models/";
    const auto dir = std::filesystem::path(testing::TempDir());
    text.replace(
        text.find(include), include.size(),  // MuJoCo includes relative paths only
        "file=\"" + std::filesystem::relative(wire::projectRoot() / "models", dir).string() + "/");
    const std::string key = "name=\"" + site + "\"";
    text.replace(text.find(key), key.size(), "name=\"renamed_" + site + "\"");
    const auto path = std::filesystem::path(testing::TempDir()) / name;
    std::ofstream(path) << text;
    return path;
  };
  for (const auto& [site, message] :
       {std::pair<std::string, std::string>{"surface_table46", "no site named surface_*"},
        {"start_point", "no site named start_point*"}}) {
    ProtocolOptions o = small("protocol_scene_" + site);
    o.scene = without(site, site + ".xml");
    EXPECT_THAT([&] { runProtocol(o, [](const std::string&) {}); },
                testing::ThrowsMessage<std::runtime_error>(testing::AllOf(
                    testing::HasSubstr(site + ".xml: "), testing::HasSubstr(message))));
    EXPECT_FALSE(std::filesystem::exists(o.out / "attempts.jsonl")) << site;
  }
}

}  // namespace
}  // namespace scooter::experiment
