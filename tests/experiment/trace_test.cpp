// --trace and the stage oracles on one 8.1 trial (seed 1: six objects, among them a
// box that falls out of the hand during the carry): the trace changes no attempt; each oracle
// changes the stage it names and leaves the lines saying so. Label: physics.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../common/without_wall_clock.hpp"
#include "scooter/experiment/causes.hpp"
#include "scooter/experiment/ladder.hpp"
#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/regression.hpp"
#include "scooter/experiment/report.hpp"
#include "scooter/wire/paths.hpp"

namespace scooter::experiment {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::vector<json> lines(const std::filesystem::path& file) {
  std::vector<json> out;
  std::ifstream in(file);
  for (std::string text; std::getline(in, text);) out.push_back(json::parse(text));
  return out;
}

/// The attempts with the wall-clock fields dropped.
std::vector<json> repeatable(const std::filesystem::path& file) {
  std::vector<json> out = lines(file);
  for (json& j : out) j = testing_lines::withoutWallClock(j);
  return out;
}

/// One 8.1 trial with seed 1 into a fresh folder, traced.
std::filesystem::path runTrial(const std::string& oracle, bool trace = true) {
  ProtocolOptions o;
  o.trials = 1;
  o.seed = 1;
  o.trace = trace;
  o.oracle = oracle;
  // ctest runs each test as its own process, two at a time: each process its own folders.
  o.out = std::filesystem::path(testing::TempDir()) /
          ("trace_" + std::to_string(::getpid()) + "_" +
           (oracle.empty() ? std::string("none") : oracle) + (trace ? "_t" : ""));
  std::filesystem::remove_all(o.out);
  runProtocol(o, [](const std::string&) {});
  return o.out;
}

int count(const std::vector<CauseRow>& rows, const std::string& prefix) {
  int n = 0;
  for (const auto& r : rows) n += r.cause.rfind(prefix, 0) == 0 ? r.count : 0;
  return n;
}

class TraceAndOracles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { stack_ = new std::filesystem::path(runTrial("")); }
  static void TearDownTestSuite() { delete stack_; }
  static std::filesystem::path* stack_;
};
std::filesystem::path* TraceAndOracles::stack_ = nullptr;

TEST_F(TraceAndOracles, TheTraceChangesNoAttemptAndFollowsEachStep) {
  const auto untraced = runTrial("", false);
  EXPECT_EQ(repeatable(untraced / "attempts.jsonl"), repeatable(*stack_ / "attempts.jsonl"));
  EXPECT_FALSE(std::filesystem::exists(untraced / "trace.jsonl"));
  const auto attempts = lines(*stack_ / "attempts.jsonl");
  const auto traces = lines(*stack_ / "trace.jsonl");
  ASSERT_EQ(traces.size(), attempts.size());
  int executed = 0;
  for (std::size_t i = 0; i < traces.size(); ++i) {
    EXPECT_EQ(traces[i]["attempt"], attempts[i]["attempt"]);
    EXPECT_EQ(traces[i]["target"], attempts[i]["target"]);
    // Every trigger finds its object on the table: standing there at first, and put back by
    // the experimenter after a failure that left it elsewhere.
    EXPECT_EQ(traces[i]["start_on"], "table46") << "attempt " << i;
    if (attempts[i]["stages"].contains("execute")) {
      ++executed;
      const json& steps = traces[i]["steps"];
      ASSERT_GE(steps.size(), 4u);
      EXPECT_EQ(steps[0]["step"], "open");  // to the pre-grasp opening
      EXPECT_EQ(steps[1]["step"], "reach");
      EXPECT_EQ(steps[3]["step"], "close");
      EXPECT_TRUE(traces[i].contains("selected"));
    }
  }
  EXPECT_GE(executed, 4);
  // Every failed attempt has a cause named from its trace, and the report says so. (Before 2f13de6
  // this seed's cracker box was pushed over during the reach, the target's points not yet
  // obstacles; the causes' names are report_test's.)
  const auto run = readRun(*stack_);
  const auto causes = failureCauses(run, *stack_ / "trace.jsonl");
  int failed = 0, named = 0;
  for (const auto& a : run) failed += a.failure != "none";
  for (const auto& row : causes) {
    named += row.count;
    EXPECT_FALSE(row.cause.empty());
    EXPECT_NE(row.cause, "no trace");
  }
  EXPECT_EQ(named, failed);
  EXPECT_EQ(count(causes, "pushed over during the reach"), 0);
  EXPECT_THAT(writeReport(*stack_), HasSubstr("## Failure causes (from trace.jsonl)"));
}

// The stack's path with the oracle and trace code built in and unused: trial 0 of the committed
// 8.1 reference (results/isolation, made before that code existed, and re-made only by an
// intended change of outcomes) attempt by attempt, every field but the wall clock.
TEST_F(TraceAndOracles, UnusedTheOraclesLeaveTheReferenceAsItWas) {
  std::vector<json> reference;
  for (json& j : repeatable(wire::projectRoot() / "results" / "isolation" / "attempts.jsonl"))
    if (j["trial"] == 0) reference.push_back(std::move(j));
  const std::vector<json> now = repeatable(*stack_ / "attempts.jsonl");
  ASSERT_EQ(now.size(), reference.size());
  for (std::size_t i = 0; i < now.size(); ++i) {
    json line = now[i];
    line.erase("trial_done");
    json ref = reference[i];
    ref.erase("trial_done");  // the reference's trial 0 ends where this one-trial run ends
    EXPECT_EQ(line, ref) << "attempt " << i;
  }
}

TEST_F(TraceAndOracles, TheLaserOracleGivesThePointAimedAt) {
  const auto run = runTrial("laser");
  for (const json& a : lines(run / "attempts.jsonl")) {
    EXPECT_EQ(a["oracle"], "laser");
    EXPECT_NE(a["failure"], "detect_laser");
  }
  for (const json& t : lines(run / "trace.jsonl"))
    EXPECT_LE(t["laser"]["to_target_m"].get<double>(), 0.002) << t.dump();
  EXPECT_THAT([&] { writeReport(run); }, ::testing::Throws<std::runtime_error>());
  EXPECT_THAT([&] { regress(*stack_, run); }, ::testing::Throws<std::runtime_error>());
}

TEST_F(TraceAndOracles, TheSegmentOracleGivesTheTargetsPoints) {
  const auto run = runTrial("segment");
  const auto stack = lines(*stack_ / "trace.jsonl"), oracle = lines(run / "trace.jsonl");
  ASSERT_FALSE(oracle.empty());
  // The first attempt is at the same object from the same view: the two segments differ.
  EXPECT_EQ(stack[0]["target"], oracle[0]["target"]);
  EXPECT_NE(stack[0]["points"]["segment"], oracle[0]["points"]["segment"]);
  EXPECT_GT(oracle[0]["points"]["segment"].get<int>(), 1000);
  // What each segment held, by owner: the points sum to the segment; the oracle's are the
  // target's (a rim point's pixel may show what is behind it), and so are most of the stack's on
  // 8.1's table, its objects 2 cm apart or more.
  for (const json* t : {&stack[0], &oracle[0]}) {
    ASSERT_TRUE(t->contains("segment_owners")) << t->dump();
    int sum = 0;
    for (const auto& [owner, points] : (*t)["segment_owners"].items()) sum += points.get<int>();
    EXPECT_EQ(sum, (*t)["points"]["segment"].get<int>());
    const int on_target = (*t)["segment_owners"].value((*t)["target"].get<std::string>(), 0);
    EXPECT_GE(on_target, 0.9 * sum) << t->dump();
  }
}

TEST_F(TraceAndOracles, TheGraspOracleChecksTheRankedGraspsInPhysics) {
  const auto run = runTrial("grasps");
  int checked = 0;
  for (const json& t : lines(run / "trace.jsonl"))
    if (t["grasps"]["reachable"].get<int>() > 0) {
      ASSERT_TRUE(t.contains("grasp_checks")) << t.dump();
      checked += t["grasp_checks"]["checked"].get<int>();
    }
  EXPECT_GE(checked, 4);
}

TEST_F(TraceAndOracles, TheExecutionOracleLosesNothingItHolds) {
  const auto run = runTrial("execution");
  const auto causes = failureCauses(readRun(run), run / "trace.jsonl");
  EXPECT_EQ(count(causes, "lost during"), 0);
  for (const json& t : lines(run / "trace.jsonl"))
    EXPECT_TRUE(t["left_hand"].is_null()) << t.dump();
  // The ladder of the two runs: the stack, then the stack with its execution handed over.
  const std::string ladder = ladderTable({*stack_, run});
  EXPECT_THAT(ladder, HasSubstr("| 0 | none (the stack) |"));
  EXPECT_THAT(ladder, HasSubstr("| 1 | execution |"));
}

TEST(Oracle, UnknownStagesAndForeignRungsAreErrors) {
  ProtocolOptions o;
  o.oracle = "laser,planner";
  EXPECT_THAT([&] { validated(o); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                         HasSubstr("unknown stage 'planner'")));
  o.oracle = "execution,laser";
  EXPECT_EQ(validated(o).oracle, "laser,execution");
}

}  // namespace
}  // namespace scooter::experiment
