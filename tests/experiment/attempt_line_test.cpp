#include "scooter/experiment/attempt_line.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <fstream>
#include <iterator>

#include "scooter/common/durable_file.hpp"
#include "scooter/common/folder_lock.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/experiment/trial_runner.hpp"

namespace scooter::experiment {
namespace {

// Lines as the four protocols wrote them (seed 1, the references of 1004b73), one of each kind with
// the most optional fields: every key must parse into its field and print back byte for byte.
const char* const
    kLines[] =
        {
            R"line({"attempt":0,"compute_s":9.537261928,"detail":"","detection_success":true,"failure":"execute","grasp_success":false,"grasps":25,"laser_detected":true,"protocol":"isolation","reachable":20,"retry":0,"seed":1,"stages":{"acquire":{"compute_s":3.116766715,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.546674999,"ok":true,"twin_s":0.0},"detect_laser":{"compute_s":0.411321363,"ok":true,"twin_s":0.0},"execute":{"compute_s":4.356030123,"ok":true,"twin_s":23.158},"filter_grasps":{"compute_s":0.188928101,"ok":true,"twin_s":0.0},"plan":{"compute_s":0.510901415,"ok":true,"twin_s":0.0},"segment":{"compute_s":0.401638764,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":0.005000448,"ok":true,"twin_s":0.0}},"target":"cracker_box","trial":0,"twin_s":26.158})line",
            R"line({"attempt":1,"clusters":2,"compute_s":6.9192592489999996,"detail":"","detection_success":false,"failure":"wrong_object","grasp_success":false,"grasps":18,"key_presses":1,"laser_detected":true,"mode":"manual","neighbour":"medicine_bottle","protocol":"selection","reachable":7,"seed":1,"stages":{"acquire":{"compute_s":2.223799758,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.752350501,"ok":true,"twin_s":0.0},"detect_laser":{"compute_s":0.33207602199999997,"ok":true,"twin_s":0.0},"execute":{"compute_s":2.970575499,"ok":true,"twin_s":17.086},"filter_grasps":{"compute_s":0.214675994,"ok":true,"twin_s":0.0},"plan":{"compute_s":0.205372423,"ok":true,"twin_s":0.0},"segment":{"compute_s":0.220282014,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":0.000127038,"ok":true,"twin_s":0.0}},"target":"puzzle_cube","trial":0,"trial_done":true,"twin_s":20.086})line",
            R"line({"attempt":2,"compute_s":10.040940312,"detail":"lift: collision (line collides at 2%: finger_left / octree at 33%)","detection_success":false,"driving_m":0.0,"driving_twin_s":0.0,"failure":"ik_planning","grasp_success":false,"grasps":36,"laser_detected":true,"protocol":"insitu","reachable":3,"retry":2,"seed":1,"stages":{"acquire":{"compute_s":2.772511896,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.573892032,"ok":true,"twin_s":0.0},"detect_laser":{"compute_s":0.393823456,"ok":true,"twin_s":0.0},"filter_grasps":{"compute_s":0.641556381,"ok":true,"twin_s":0.0},"plan":{"compute_s":5.43491794,"ok":false,"twin_s":0.0},"segment":{"compute_s":0.224202154,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":3.6453e-05,"ok":true,"twin_s":0.0}},"surface":"table73","target":"cracker_box","task":0,"task_done":true,"task_success":false,"trial":0,"twin_s":3.0})line",
            R"line({"attempt":17,"compute_s":0.0,"detail":"the user did not aim","detection_success":false,"driving_detail":"physics diverged while driving to the staging point at (1.40, -0.28, -90 deg): arm_pedestal / table31_top","driving_m":1.2465,"driving_twin_s":19.72,"failure":"detect_laser","grasp_success":false,"grasps":0,"laser_detected":false,"protocol":"insitu","reachable":0,"retry":0,"seed":1,"stages":{},"surface":"table73","target":"shampoo_bottle","task":7,"trial":2,"twin_s":0.0})line",
            R"line({"attempt":74,"clusters":0,"compute_s":2.371763829,"detail":"the segment at the laser point is empty","detection_success":false,"driving_detail":"blocked while driving to the staging point at (-1.34, 0.16, 113 deg): geom 35 of shoulder_link / table73_leg_fr","driving_m":1.4777,"driving_twin_s":29.08,"failure":"detect_grasp","grasp_success":false,"grasps":0,"home_detail":"home: planner budget spent (no joint path within 50000 collision checks; the line meets forearm_link / vehicle:post_right at 10%)","key_presses":0,"laser_detected":true,"phase":"pick","protocol":"pnp","reachable":0,"retry":0,"seed":1,"stages":{"acquire":{"compute_s":2.10612978,"ok":true,"twin_s":3.0},"detect_laser":{"compute_s":0.148312476,"ok":true,"twin_s":0.0},"segment":{"compute_s":0.117321573,"ok":false,"twin_s":0.0}},"surface":"table31","tag":"tag_table31_4","target":"orange","target_surface":"counter87","task":20,"trial":0,"twin_s":3.0,"upright":true})line",
            R"line({"attempt":33,"clusters":0,"compute_s":6.976408523,"detail":"","detection_success":false,"driving_m":0.0,"driving_twin_s":0.0,"failure":"execute","grasp_success":false,"grasps":0,"key_presses":0,"laser_detected":true,"moving_for":"mug","phase":"move_place","place_detail":"not on table31","place_error_m":0.8694,"place_success":false,"protocol":"pnp","reachable":0,"retry":0,"seed":1,"stages":{"acquire":{"compute_s":2.4867863449999996,"ok":true,"twin_s":3.0},"detect_laser":{"compute_s":0.204022285,"ok":true,"twin_s":0.0},"execute":{"compute_s":2.917257841,"ok":true,"twin_s":16.042},"plan":{"compute_s":0.918809329,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":0.449532723,"ok":true,"twin_s":0.0}},"surface":"table31","tag":"tag_table31_3","target":"orange","target_surface":"ground","task":8,"trial":0,"twin_s":19.042,"upright":false})line",
            R"line({"attempt":9,"clusters":0,"compute_s":3.7238482410000007,"detail":"no grasp on the segment","detection_success":false,"driving_m":2.6144,"driving_twin_s":20.38,"driving_waypoints":2,"failure":"detect_grasp","grasp_success":false,"grasps":0,"key_presses":0,"laser_detected":true,"parked_beside_m":0.2,"phase":"pick","protocol":"pnp","reachable":0,"retry":0,"seed":1,"stages":{"acquire":{"compute_s":2.787057592,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.565630874,"ok":false,"twin_s":0.0},"detect_laser":{"compute_s":0.223876428,"ok":true,"twin_s":0.0},"segment":{"compute_s":0.147283347,"ok":true,"twin_s":0.0}},"surface":"counter87","tag":"tag_counter87_4","target":"toothpaste_box","target_surface":"table108","task":2,"trial":0,"twin_s":3.0,"upright":true})line",
            R"line({"aim_detail":"40 tries; the beam last landed on basket_left, 0.95 m from the point meant","attempt":21,"clusters":0,"compute_s":0.0,"detail":"the user did not aim","detection_success":false,"driving_m":0.0,"driving_twin_s":0.0,"failure":"detect_laser","grasp_success":false,"grasps":0,"key_presses":0,"laser_detected":false,"phase":"pick","protocol":"pnp","reachable":0,"retry":1,"seed":1,"stages":{},"surface":"table73","tag":"tag_table73_4","target":"tea_box","target_surface":"shelf_middle","task":5,"trial":0,"twin_s":0.0,"upright":true})line",
            // 8.1 on a 60 x 44 cm nightstand with no room for the sixth object (seed 1, trial 2).
            R"line({"attempt":0,"compute_s":1.381018367,"detail":"lift: collision (line collides at 2%: target / vehicle:arm_plate at 25%)","detection_success":false,"failure":"ik_planning","grasp_success":false,"grasps":22,"laser_detected":true,"objects_not_placed":["banana"],"protocol":"isolation","reachable":6,"retry":0,"seed":1,"stages":{"acquire":{"compute_s":0.503818135,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.162369181,"ok":true,"twin_s":0.0},"detect_laser":{"compute_s":0.113868099,"ok":true,"twin_s":0.0},"filter_grasps":{"compute_s":0.195892777,"ok":true,"twin_s":0.0},"plan":{"compute_s":0.228634636,"ok":false,"twin_s":0.0},"segment":{"compute_s":0.175216402,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":0.001219137,"ok":true,"twin_s":0.0}},"target":"shampoo_bottle","trial":2,"twin_s":3.0})line",
            // 8.3 with what the user changed after a failure and a drive made twice (this
            // build's judge, seed 1).
            R"line({"attempt":3,"clusters":1,"compute_s":0.9573303380000001,"detail":"the user did not confirm a grasp (no grasp shown was on the target)","detection_success":false,"driving_m":5.0058,"driving_tries":2,"driving_twin_s":29.38,"failure":"detect_grasp","grasp_success":false,"grasps":25,"key_presses":1,"laser_detected":true,"phase":"pick","protocol":"pnp","reachable":1,"retry":1,"seed":1,"stages":{"acquire":{"compute_s":0.6060376510000001,"ok":true,"twin_s":3.0},"detect_grasps":{"compute_s":0.07429454,"ok":true,"twin_s":0.0},"detect_laser":{"compute_s":0.055832260999999994,"ok":true,"twin_s":0.0},"filter_grasps":{"compute_s":0.096696183,"ok":true,"twin_s":0.0},"segment":{"compute_s":0.124442762,"ok":true,"twin_s":0.0},"select_grasp":{"compute_s":2.6941e-05,"ok":false,"twin_s":0.0}},"surface":"shelf_middle","tag":"tag_shelf_middle_1","target":"plastic_cup","target_surface":"table31","task":0,"trial":0,"twin_s":3.0,"upright":false,"user_action":"park +0.21 m along, +0.00 m back"})line",
};

TEST(AttemptLine, EveryKindOfLineReadsAndPrintsBackTheSame) {
  for (const char* text : kLines) {
    const AttemptLine line = parseLine(text, "lines", 1);
    EXPECT_EQ(formatLine(line), text);
  }
}

TEST(AttemptLine, ThePartsAreTheProtocols) {
  const AttemptLine isolation = parseLine(kLines[0], "lines", 1);
  EXPECT_EQ(isolation.protocol, "isolation");
  EXPECT_TRUE(isolation.retry.has_value());
  EXPECT_FALSE(isolation.pair || isolation.manual || isolation.task || isolation.pnp);
  const AttemptLine selection = parseLine(kLines[1], "lines", 1);
  ASSERT_TRUE(selection.pair && selection.manual);
  EXPECT_EQ(selection.mode(), "manual");
  EXPECT_FALSE(selection.retry.has_value());
  const AttemptLine insitu = parseLine(kLines[2], "lines", 1);
  ASSERT_TRUE(insitu.task);
  EXPECT_TRUE(insitu.taskDone());
  const AttemptLine pnp = parseLine(kLines[5], "lines", 1);
  ASSERT_TRUE(pnp.pnp && pnp.task && pnp.manual);
  EXPECT_EQ(pnp.phase(), "move_place");
  EXPECT_TRUE(pnp.pnp->place_success.has_value() && pnp.pnp->moving_for.has_value());
  const AttemptLine reacted = parseLine(kLines[std::size(kLines) - 1], "lines", 1);
  ASSERT_TRUE(reacted.pnp && reacted.task);
  EXPECT_THAT(reacted.pnp->user_action.value_or(""), testing::StartsWith("park "));
  EXPECT_EQ(reacted.task->driving_tries.value_or(1), 2);
}

TEST(AttemptLine, UnknownMissingAndMistypedFieldsAreErrorsNamingThem) {
  std::string unknown = kLines[0];
  unknown.insert(1, R"("colour":"red",)");
  EXPECT_THAT([&] { parseLine(unknown, "run/attempts.jsonl", 7); },
              testing::ThrowsMessage<std::runtime_error>(testing::AllOf(
                  testing::HasSubstr("run/attempts.jsonl:7"), testing::HasSubstr("\"colour\""))));
  std::string missing = kLines[0];
  missing.replace(missing.find(R"("target":)"), std::string(R"("target":)").size(), R"("tarjet":)");
  EXPECT_THAT([&] { parseLine(missing, "f", 2); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("target")));
  std::string mistyped = kLines[0];
  mistyped.replace(mistyped.find(R"("trial":0)"), 9, R"("trial":"zero")");
  EXPECT_THAT([&] { parseLine(mistyped, "f", 3); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                  "f:3: not an attempt line (field \"trial\" must be a whole number (got "
                  "\"zero\"))")));
  std::string huge = kLines[0];
  huge.replace(huge.find(R"("trial":0)"), 9, R"("trial":4294967296)");
  EXPECT_THAT([&] { parseLine(huge, "f", 5); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("field \"trial\" must be a whole number (got 4294967296)")));
  std::string list = kLines[0];
  list.insert(1, R"("objects_not_placed":"banana",)");
  EXPECT_THAT([&] { parseLine(list, "f", 6); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                  "field \"objects_not_placed\" must be a list of strings (got \"banana\")")));
  std::string stage = kLines[0];
  stage.replace(stage.find(R"("ok":true)"), 9, R"("ok":5)");
  EXPECT_THAT([&] { parseLine(stage, "f", 4); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("field \"stages.acquire.ok\" must be true or false (got 5)")));
}

std::filesystem::path fileWith(const std::string& name, const std::vector<std::string>& lines) {
  const auto file = std::filesystem::path(testing::TempDir()) / name / "attempts.jsonl";
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::trunc);
  for (const auto& l : lines) out << l << '\n';
  return file;
}

TEST(AttemptLine, AFileWithAnAttemptTwiceIsAnError) {
  const auto file = fileWith("twice", {kLines[0], kLines[0]});
  EXPECT_THAT([&] { readAttempts(file); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempts.jsonl:2: trial 0 attempt 0 again")));
}

/// An isolation line of trial `t`, attempt `a`, marked as the trial's last if `done`.
std::string isolationLine(int t, int a, bool done) {
  AttemptLine line = parseLine(kLines[0], "lines", 1);
  line.trial = t;
  line.attempt = a;
  line.trial_done = done;
  return formatLine(line);
}

TEST(ResultsFile, ResumeKeepsTheFinishedTrialsOnlyAndDropsACutLastLine) {
  const std::string cut = isolationLine(2, 0, false).substr(0, 40);
  const auto file =
      fileWith("resume", {isolationLine(0, 0, false), isolationLine(0, 1, true),
                          isolationLine(1, 0, false), isolationLine(2, 0, true), cut});
  const ResultsFile results(file, "isolation", 1, true);
  EXPECT_TRUE(results.finished(0));
  EXPECT_FALSE(results.finished(1));  // not marked done: run again from its start
  EXPECT_TRUE(results.finished(2));
  EXPECT_EQ(results.finishedCount(), 2);
  results.start();
  EXPECT_EQ(readAttempts(file).size(), 3u);  // trial 0's two lines and trial 2's
}

TEST(ResultsFile, ResumeRefusesAnotherProtocolOrSeedAndAFileWithoutResume) {
  const auto file = fileWith("foreign", {isolationLine(0, 0, true)});
  EXPECT_THAT([&] { ResultsFile(file, "isolation", 2, true); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempts.jsonl:1: a isolation run with seed 1")));
  EXPECT_THAT([&] { ResultsFile(file, "pnp", 1, true); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("--resume continues only the same protocol")));
  EXPECT_THAT(
      [&] { ResultsFile(file, "isolation", 1, false); },
      testing::ThrowsMessage<std::invalid_argument>(testing::HasSubstr("exists: pass --resume")));
  // A last line that is JSON but not a whole attempt line was not cut by a kill: an error too.
  const auto partial = fileWith(
      "partial", {isolationLine(0, 0, true), R"({"protocol":"isolation","seed":1,"trial":1})"});
  EXPECT_THAT([&] { ResultsFile(partial, "isolation", 1, true); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempts.jsonl:2: not an attempt line")));
  const auto garbage = fileWith("garbage", {"{not json", isolationLine(0, 0, true)});
  EXPECT_THAT([&] { ResultsFile(garbage, "isolation", 1, true); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempts.jsonl:1: not a JSON line")));
}

// A resumed file's trials are the run's, finished or not: a line of trial 7 in a 2-trial run's
// file, or of another shard's trial, is another run's, named by its line.
TEST(ResultsFile, ATrialThatIsNotTheRunsIsRefusedNamingItsLine) {
  const auto file = fileWith("not_the_runs", {isolationLine(0, 0, true), isolationLine(1, 0, true),
                                              isolationLine(7, 0, false)});
  const ResultsFile results(file, "isolation", 1, true);
  EXPECT_NO_THROW(results.checkTrialsAreOfRun(8, 0, 1));
  EXPECT_THAT([&] { results.checkTrialsAreOfRun(2, 0, 1); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                  "attempts.jsonl:3: trial 7 (not finished) is not one of this run's trials, "
                  "0 .. 1 (--trials 2)")));
  EXPECT_THAT([&] { results.checkTrialsAreOfRun(8, 0, 2); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                  "attempts.jsonl:2: trial 1 (finished) is not one of this run's trials, those "
                  "of shard 0/2 of 0 .. 7")));
}

// One writer per results folder: a merge into a folder another writer holds is refused before it
// reads a shard, naming the folder and the holder; the lock goes with its holder.
TEST(FolderLock, AMergeIntoAFolderBeingWrittenIsRefusedNamingTheHolder) {
  const std::filesystem::path out = std::filesystem::path(testing::TempDir()) / "locked_merge";
  std::filesystem::remove_all(out);
  const std::vector<std::filesystem::path> shards = {out / "no_shard"};
  {
    const durable::FolderLock held(out);
    EXPECT_THAT([&] { mergeShards(out, shards); },
                testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                    out.string() + ": another process is writing there (process " +
                    std::to_string(::getpid()) + ": ")));
  }
  EXPECT_THAT([&] { mergeShards(out, shards); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("no_shard/run.json")));
}

// An attempts file that is a folder is named as what it should be, resumed or not.
TEST(ResultsFile, AFolderInTheFilesPlaceIsNamed) {
  const auto folder = std::filesystem::path(testing::TempDir()) / "folder_run" / "attempts.jsonl";
  std::filesystem::create_directories(folder);
  for (bool resume : {false, true})
    EXPECT_THAT([&] { ResultsFile(folder, "isolation", 1, resume); },
                testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr(
                    "attempts.jsonl: not a file (expected the run's attempts, a JSON line each)")));
}

// A run.json that cannot be a run's: each field named with its value and its rule (a seed below
// zero, which the JSON library would take as 2^64 - 1; a count past int, which it would cut; no
// shards; a shard out of range; a folder).
TEST(RunManifest, ImpossibleValuesAreNamedWithTheField) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "manifests";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ProtocolOptions options;
  options.protocol = "selection";
  options.trials = 4;
  writeManifest(dir / "run.json", manifestOf(options));
  EXPECT_EQ(readManifest(dir / "run.json").trials, 4);
  const nlohmann::json good = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  auto error = [&](const char* field, const nlohmann::json& value) {
    nlohmann::json j = good;
    j[field] = value;
    std::ofstream(dir / "bad.json") << j.dump();
    try {
      readManifest(dir / "bad.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error("seed", -1),
              testing::HasSubstr("bad.json: not a run manifest (seed = -1; must be a whole number "
                                 "from 0 to 2^64 - 1)"));
  EXPECT_THAT(error("trials", 10000000000LL),
              testing::HasSubstr("(trials = 10000000000; must be a whole number)"));
  EXPECT_THAT(error("shard", "zero"), testing::HasSubstr("(shard = \"zero\"; must be"));
  EXPECT_THAT(error("shards", 0), testing::HasSubstr("bad.json: shards = 0; must be >= 1"));
  EXPECT_THAT(error("shard", 1), testing::HasSubstr("bad.json: shard = 1; must be in 0 .. shards"));
  std::filesystem::create_directories(dir / "folder.json");
  EXPECT_THAT(
      [&] { readManifest(dir / "folder.json"); },
      testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("folder.json: not a file")));
}

TEST(ResultsFile, EndsInTrialAndAttemptOrder) {
  const auto file = fileWith(
      "order", {isolationLine(1, 0, true), isolationLine(0, 1, true), isolationLine(0, 0, false)});
  ResultsFile(file, "isolation", 1, true).sortByTrialAndAttempt();
  const auto lines = readAttempts(file);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(std::make_pair(lines[0].trial, lines[0].attempt), std::make_pair(0, 0));
  EXPECT_EQ(std::make_pair(lines[1].trial, lines[1].attempt), std::make_pair(0, 1));
  EXPECT_EQ(std::make_pair(lines[2].trial, lines[2].attempt), std::make_pair(1, 0));
}

// The end's rewrite goes through a temporary; when it cannot be written (here the
// temporary's name is taken by a folder) the run's file is left as it was.
TEST(ResultsFile, AWriteErrorAtTheEndLeavesTheFileAsItWas) {
  const auto file = fileWith("end_error", {isolationLine(1, 0, true), isolationLine(0, 0, true)});
  std::filesystem::create_directories(file.string() + ".tmp");
  std::ifstream before_in(file);
  const std::string before((std::istreambuf_iterator<char>(before_in)), {});
  EXPECT_THAT([&] { ResultsFile(file, "isolation", 1, true).sortByTrialAndAttempt(); },
              testing::ThrowsMessage<durable::WriteError>(
                  testing::AllOf(testing::HasSubstr("attempts.jsonl.tmp: open failed"),
                                 testing::HasSubstr("Is a directory"))));
  std::ifstream after_in(file);
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(after_in)), {}), before);
}

// A write the file system refuses (here a file-size limit, as `ulimit -f` sets; a
// full disk fails the same write with ENOSPC) stops the sink with the file, the reason and what
// is kept, and nothing is written after it.
TEST(AttemptSink, AFailedWriteSaysWhatIsKeptAndWritesNothingAfter) {
  const auto file = fileWith("sink_full", {});
  const std::string line0 = isolationLine(0, 0, false);
  std::signal(SIGXFSZ, SIG_IGN);
  rlimit before{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  rlimit small = before;
  small.rlim_cur = 2 * (line0.size() + 1) + 10;  // two whole lines and a part of the third
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string first, second;
  {
    AttemptSink sink(
        file, [](const std::string&) {}, 3, 0, {}, 0, 0);
    for (int a = 0; a < 2; ++a) sink.write(parseLine(isolationLine(0, a, false), "lines", 1), "x");
    try {
      sink.write(parseLine(isolationLine(0, 2, true), "lines", 1), "x");
    } catch (const durable::WriteError& e) {
      first = e.what();
    }
    try {
      sink.write(parseLine(isolationLine(1, 0, true), "lines", 1), "x");
    } catch (const durable::WriteError& e) {
      second = e.what();
    }
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &before), 0);
  EXPECT_THAT(first, testing::HasSubstr("attempts.jsonl: write failed: File too large"));
  EXPECT_THAT(first, testing::HasSubstr("nothing lost: 2 attempts kept"));
  EXPECT_THAT(first, testing::HasSubstr("--resume"));
  EXPECT_EQ(second, first);  // the same message whichever thread meets it
  EXPECT_EQ(std::filesystem::file_size(file), small.rlim_cur);  // 2 lines and a cut third
  const ResultsFile resumed(file, "isolation", 1, true);        // the cut line is dropped
  EXPECT_EQ(resumed.finishedCount(), 0);
}

// A detail holding bytes that are not UTF-8 (an external detector's message) is
// written with U+FFFD in their place rather than making the line unwritable.
TEST(AttemptLine, BytesThatAreNotUtf8AreWrittenAsReplacementCharacters) {
  AttemptLine line = parseLine(kLines[0], "lines", 1);
  line.detail = "detector said \xff\xfe then stopped";
  std::string text;
  ASSERT_NO_THROW(text = formatLine(line));
  EXPECT_EQ(parseLine(text, "lines", 1).detail,
            "detector said \xEF\xBF\xBD\xEF\xBF\xBD then stopped");
}

TEST(RunTrials, EveryTrialOnceAndTheFirstErrorRethrown) {
  std::vector<int> trials = {0, 1, 2, 3, 4, 5, 6};
  std::mutex mutex;
  std::vector<int> ran;
  runTrials(trials, 3, [&](int t, int thread) {
    EXPECT_GE(thread, 0);
    EXPECT_LT(thread, 3);
    std::lock_guard<std::mutex> lock(mutex);
    ran.push_back(t);
  });
  std::sort(ran.begin(), ran.end());
  EXPECT_EQ(ran, trials);
  EXPECT_THAT(
      [&] {
        runTrials(trials, 2, [](int t, int) {
          if (t == 3) throw std::runtime_error("trial 3 broke");
        });
      },
      testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("trial 3 broke")));
}

}  // namespace
}  // namespace scooter::experiment
