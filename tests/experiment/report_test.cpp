#include "scooter/experiment/report.hpp"

#include "scooter/experiment/causes.hpp"
#include "scooter/experiment/ladder.hpp"
#include "scooter/experiment/regression.hpp"
#include "scooter/experiment/run_manifest.hpp"
#include "scooter/experiment/sweep_report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace scooter::experiment {
namespace {

/// An attempt line with the fields every protocol writes.
AttemptLine attemptOf(const char* protocol, int attempt, bool detected, bool grasped) {
  AttemptLine a;
  a.protocol = protocol;
  a.seed = 1;
  a.attempt = attempt;
  a.target = "mug";
  a.laser_detected = true;
  a.detection_success = detected;
  a.grasp_success = grasped;
  a.failure = grasped ? "none" : detected ? "execute" : "wrong_object";
  a.compute_s = 2.0;
  a.twin_s = 30.0;
  a.stages = {{"acquire", {true, 3.0, 1.0}}, {"execute", {detected, 20.0, 1.0}}};
  return a;
}

/// A results directory with `detected` of `n` attempts on target and `grasped` of those in the
/// basket.
std::filesystem::path results(const std::string& name, int n, int detected, int grasped) {
  const auto dir = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "attempts.jsonl");
  for (int i = 0; i < n; ++i)
    out << formatLine(attemptOf("isolation", i, i < detected, i < grasped)) << '\n';
  return dir;
}

TEST(Report, WilsonIntervalsAndThePapersLayout) {
  Rate r{90, 96};
  EXPECT_NEAR(r.value(), 0.9375, 1e-12);
  EXPECT_NEAR(r.low(), 0.8703, 1e-3);
  EXPECT_NEAR(r.high(), 0.9711, 1e-3);
  EXPECT_NEAR((Rate{0, 10}).low(), 0.0, 1e-12);
  EXPECT_LT((Rate{10, 10}).low(), 1.0);
  const auto dir = results("report_a", 104, 96, 90);
  const std::string md = writeReport(dir);
  EXPECT_THAT(md, testing::HasSubstr("| Detect SR | 92.3% (96/104)"));
  EXPECT_THAT(md, testing::HasSubstr("| Grasp SR | 93.8% (90/96)"));
  EXPECT_THAT(md, testing::HasSubstr("| execution | 1.00 | 20.0 | 24.2 |"));
  EXPECT_TRUE(std::filesystem::exists(dir / "table1.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "table2.csv"));
}

TEST(Regress, FlagsOnlyASignificantDrop) {
  const auto base = results("regress_base", 96, 96, 90);
  const auto same = results("regress_same", 96, 96, 88);
  const auto worse = results("regress_worse", 96, 96, 70);
  for (const auto& row : regress(base, same)) EXPECT_FALSE(row.dropped) << row.rate;
  const auto rows = regress(base, worse);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_FALSE(rows[0].dropped);  // detection unchanged
  EXPECT_TRUE(rows[1].dropped);   // grasp 93.8% -> 72.9%
  EXPECT_LT(rows[1].p_value, 0.001);
  EXPECT_THAT(formatRegression(rows), testing::HasSubstr("SIGNIFICANT DROP"));
  // An improvement is never a drop.
  for (const auto& row : regress(worse, base)) EXPECT_FALSE(row.dropped);
}

// regress --html: each rate's base and new as paired bars, the p-value of a drop under them.
TEST(Regress, ThePageShowsBaseAndNewAsPairedBarsWithTheirPValues) {
  const auto rows =
      regress(results("regress_html_base", 96, 96, 90), results("regress_html_worse", 96, 96, 70));
  const std::string html = regressionHtml(rows, "base_dir", "new_<dir>");
  EXPECT_THAT(html, testing::HasSubstr("<title>Grasp SR (base): 93.8% (90/96)"));
  EXPECT_THAT(html, testing::HasSubstr("<title>Grasp SR (new): 72.9% (70/96)"));
  EXPECT_THAT(html, testing::HasSubstr(">p (drop) 0.000 DROP</text>"));
  EXPECT_THAT(html, testing::HasSubstr("SIGNIFICANT DROP"));  // formatRegression's table
  EXPECT_THAT(html, testing::HasSubstr("new_&lt;dir&gt;"));
}

// sweep report writes sweep.html beside sweep.md: each seed's rates and the pooled ones.
TEST(SweepReport, WritesAPageWithEachSeedAndThePool) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "sweep_html";
  std::filesystem::remove_all(dir);
  for (const auto& [seed, grasped] : {std::pair{1, 9}, std::pair{2, 7}}) {
    const auto run = dir / "isolation" / "stack" / ("seed-" + std::to_string(seed));
    std::filesystem::create_directories(run);
    std::filesystem::copy_file(results("sweep_html_src", 10, 10, grasped) / "attempts.jsonl",
                               run / "attempts.jsonl");
    RunManifest m;
    m.protocol = "isolation";
    m.seed = seed;
    m.trials = 1;
    writeManifest(run / "run.json", m);
  }
  sweepReport(dir);
  std::ifstream in(dir / "sweep.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(html, testing::HasSubstr("<title>isolation/stack (seed-1): 90.0% (9/10)"));
  EXPECT_THAT(html, testing::HasSubstr("<title>isolation/stack (seed-2): 70.0% (7/10)"));
  EXPECT_THAT(html, testing::HasSubstr("<title>isolation/stack (pooled): 80.0% (16/20)"));
  EXPECT_THAT(html, testing::HasSubstr("cluster-robust"));
  EXPECT_TRUE(std::filesystem::exists(dir / "sweep.md"));
}

// A file whose later lines carry --oracle (two runs' lines joined) is no run to compare: regress
// refuses it, naming the line, as report does.
TEST(Regress, ARunWhoseLinesMixStageOraclesIsRefused) {
  const auto base = results("regress_oracle_base", 20, 20, 18);
  const auto mixed = std::filesystem::path(testing::TempDir()) / "regress_oracle_mixed";
  std::filesystem::create_directories(mixed);
  {
    std::ofstream out(mixed / "attempts.jsonl");
    for (int i = 0; i < 20; ++i) {
      AttemptLine a = attemptOf("isolation", i, true, i < 18);
      if (i >= 10) a.oracle = "laser";
      out << formatLine(a) << '\n';
    }
  }
  EXPECT_THAT([&] { regress(base, mixed); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempt 10 has --oracle 'laser', the first line ''")));
}

TEST(Regress, NearAHundredPercentCountsFishersExactTestNotTheZTest) {
  // The reference at 86 of 86, a short run at 17 of 18: the z-test's p is 0.014 (0.2 failures
  // expected among the 18); Fisher's exact test's is the chance that the one failure of the 104
  // lands among the 18 new attempts, 18/104 = 0.173.
  const auto base = results("regress_full", 86, 86, 86);
  const auto one = results("regress_one_miss", 18, 18, 17);
  const auto many = results("regress_many_miss", 18, 18, 12);
  const auto rows = regress(base, one);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_TRUE(rows[1].exact);
  EXPECT_NEAR(rows[1].p_value, 1 - 86.0 / 104, 1e-9);
  EXPECT_FALSE(rows[1].dropped);
  EXPECT_THAT(formatRegression(rows), testing::HasSubstr("Fisher's exact test"));
  const auto worse = regress(base, many);
  EXPECT_TRUE(worse[1].exact);
  EXPECT_TRUE(worse[1].dropped) << worse[1].p_value;
  // Large counts keep the z-test.
  EXPECT_FALSE(
      regress(results("regress_half_a", 96, 96, 50), results("regress_half_b", 96, 96, 45))[1]
          .exact);
}

/// An 8.3 results directory (or the same attempts as 8.1 lines, each its own unit): `tasks` tasks
/// of 3 attempts, all detected; the first `held` tasks' attempts all grasped, the others' none.
std::filesystem::path chainedResults(const std::string& name, const char* protocol, int tasks,
                                     int held) {
  const auto dir = std::filesystem::path(testing::TempDir()) / name;
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "attempts.jsonl");
  int attempt = 0;
  for (int t = 0; t < tasks; ++t)
    for (int r = 0; r < 3; ++r, ++attempt) {
      AttemptLine a = attemptOf(protocol, attempt, true, t < held);
      a.retry = r;
      if (std::string(protocol) == "pnp") {
        a.task = TaskPart{};
        a.task->task = t;
        a.pnp = PnpPart{};
        a.pnp->phase = "pick";
      }
      out << formatLine(a) << '\n';
    }
  return dir;
}

TEST(Regress, ChainedAttemptsCountByTaskNotByAttempt) {
  // Grasp SR 70% -> 45% over 60 attempts each, but the attempts of a task go together: as 60
  // independent attempts a drop at p 0.003, over 20 tasks not significant (p ~0.05 by hand).
  const auto base = chainedResults("chained_base", "pnp", 20, 14),
             now = chainedResults("chained_now", "pnp", 20, 9);
  const auto rows = regress(base, now);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2].rate, "Grasp SR");
  EXPECT_TRUE(rows[2].clustered);
  EXPECT_NEAR(rows[2].now.value(), 0.45, 1e-12);
  EXPECT_GT(rows[2].p_value, 0.05);
  EXPECT_LT(rows[2].p_value, 0.08);
  EXPECT_FALSE(rows[2].dropped);
  EXPECT_THAT(formatRegression(rows),
              testing::HasSubstr("Detect SR and Grasp SR over their tasks"));
  const auto iso_base = chainedResults("independent_base", "isolation", 20, 14),
             iso_now = chainedResults("independent_now", "isolation", 20, 9);
  const auto independent = regress(iso_base, iso_now);
  ASSERT_EQ(independent.size(), 2u);
  EXPECT_FALSE(independent[1].clustered);
  EXPECT_LT(independent[1].p_value, 0.005);
  EXPECT_TRUE(independent[1].dropped);
  // A drop large enough over tasks is still one: 70% -> 15%.
  const auto much = regress(base, chainedResults("chained_much", "pnp", 20, 3));
  EXPECT_TRUE(much[2].dropped);
  EXPECT_LT(much[2].p_value, 0.001);
}

TEST(Report, APickThatHeldIsNotATaskDoneUntilThePlace) {
  // 8.3: two tasks whose picks both held; one place failed. Task SR is 1 of 2, not 2 of 2.
  const auto dir = std::filesystem::path(testing::TempDir()) / "report_pnp";
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / "attempts.jsonl");
  int attempt = 0;
  auto line = [&](int task, const char* phase, bool grasped, std::optional<bool> task_success) {
    AttemptLine a = attemptOf("pnp", attempt++, grasped, grasped);
    a.retry = 0;
    a.task = TaskPart{};
    a.task->task = task;
    a.task->task_success = task_success;
    a.pnp = PnpPart{};
    a.pnp->phase = phase;
    if (std::string(phase) == "place") a.pnp->place_success = grasped, a.pnp->place_error_m = 0.01;
    a.trial_done = task == 1 && task_success.has_value();
    out << formatLine(a) << '\n';
  };
  line(0, "pick", true, std::nullopt);
  line(0, "place", false, false);
  line(1, "pick", true, std::nullopt);
  line(1, "place", true, true);
  out.close();
  EXPECT_THAT(writeReport(dir), testing::HasSubstr("| Task SR | 50.0% (1/2)"));
}

TEST(Report, UnreadableResultsNameTheFileAndLine) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "report_bad";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "attempts.jsonl")
      << formatLine(attemptOf("isolation", 0, true, true)) << "\n{oops\n";
  EXPECT_THAT([&] { writeReport(dir); },
              testing::ThrowsMessage<std::runtime_error>(
                  testing::HasSubstr("attempts.jsonl:2: not a JSON line")));
  EXPECT_THAT([&] { writeReport(std::filesystem::path(testing::TempDir()) / "nothing_here"); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("cannot read")));
}

// Failure causes from trace lines: each rule on a line made for it.
TEST(Causes, EachFailureGetsItsCauseFromTheTrace) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "causes";
  std::filesystem::create_directories(dir);
  std::vector<AttemptLine> attempts;
  std::ofstream trace(dir / "trace.jsonl");
  auto step = [](const char* name, std::vector<int> pads, double moved, double tilted) {
    return "{\"step\":\"" + std::string(name) + "\",\"pads\":[" + std::to_string(pads[0]) + "," +
           std::to_string(pads[1]) + "],\"moved_m\":" + std::to_string(moved) +
           ",\"tilted_deg\":" + std::to_string(tilted) + "}";
  };
  auto add = [&](int n, const char* failure, const std::string& on, const std::string& steps,
                 const std::string& left) {
    AttemptLine a = attemptOf("isolation", n, failure != std::string("wrong_object"), false);
    a.failure = failure;
    attempts.push_back(a);
    trace << "{\"trial\":0,\"attempt\":" << n << ",\"start_on\":\"" << on
          << "\",\"points\":{\"cloud\":9,\"segment\":9},\"grasps\":{\"candidates\":3,"
          << "\"reachable\":0},\"filter_rejections\":{\"no IK\":2,\"collision at the "
          << "grasp: wrist_1_link / octree\":1},\"plan_rejections\":{},\"steps\":[" << steps
          << "],\"left_hand\":" << left << ",\"end_on\":\"floor\"}\n";
  };
  const std::string reach = step("reach", {0, 0}, 0, 0), approach = step("approach", {0, 0}, 0, 0);
  add(0, "execute", "table46", reach + "," + approach + "," + step("close", {2, 2}, 0, 0),
      "{\"step\":\"carry\",\"t_s\":3}");
  add(1, "execute", "table46", step("reach", {0, 0}, 0.1, 80) + "," + step("close", {0, 0}, 0, 0),
      "null");
  add(2, "execute", "table46", reach + "," + approach + "," + step("close", {0, 0}, 0, 0), "null");
  add(3, "ik_planning", "floor", "", "null");  // the same mug, now on the floor
  trace.close();
  const auto rows = failureCauses(attempts, dir / "trace.jsonl");
  auto has = [&](const std::string& failure, const std::string& cause) {
    for (const auto& r : rows)
      if (r.failure == failure && r.cause == cause) return true;
    return false;
  };
  EXPECT_TRUE(has("execute", "lost during the carry"));
  EXPECT_TRUE(has("execute", "pushed over during the reach"));
  EXPECT_TRUE(has("execute", "closed on nothing"));
  EXPECT_TRUE(has("ik_planning", "retry at an object no longer on its surface (on floor)"))
      << causeTable(rows);
  std::ofstream(dir / "trace.jsonl", std::ios::app) << "not json\n";
  EXPECT_THAT([&] { failureCauses(attempts, dir / "trace.jsonl"); },
              testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("trace.jsonl:5")));
}

// report.html beside the tables: the same rates, the causes' examples with their steps from the
// trace and the pictures a --dump-images run left, names from the run escaped, nothing fetched.
TEST(Report, WritesAPageWithTheRatesTheCausesExamplesAndTheirPictures) {
  const auto dir = results("report_html", 10, 9, 8);
  {
    std::ofstream trace(dir / "trace.jsonl");
    for (int n = 0; n < 10; ++n)
      trace << "{\"trial\":0,\"attempt\":" << n << ",\"start_on\":\"table46\",\"end_on\":"
            << "\"floor\",\"steps\":[{\"step\":\"close\",\"kind\":\"gripper\",\"status\":"
            << "\"succeeded\",\"t_s\":9.5,\"grip_width_m\":0.0536,\"pads\":[2,2],\"moved_m\":0,"
            << "\"tilted_deg\":0,\"on\":\"table46\"},{\"step\":\"carry\",\"kind\":\"arm\","
            << "\"status\":\"succeeded\",\"t_s\":17.5,\"grip_width_m\":0,\"pads\":[0,0],"
            << "\"moved_m\":0.5,\"tilted_deg\":90,\"on\":\"floor\"}],\"left_hand\":{\"step\":"
            << "\"carry\",\"t_s\":16.25}}\n";
  }
  // The first execute failure is attempt 8 (the 9th detected, not grasped): its pictures.
  std::filesystem::create_directories(dir / "images" / "t00_a008_mug");
  std::ofstream(dir / "images" / "t00_a008_mug" / "lit_scene.png") << "png";
  writeReport(dir);
  std::ifstream in(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(html, testing::HasSubstr("90.0% (9/10) [59.6, 98.2]"));  // Detect SR
  EXPECT_THAT(html, testing::HasSubstr("<td>Detect SR</td><td>90.0% (9/10)"));
  EXPECT_THAT(html, testing::HasSubstr("<svg"));
  EXPECT_THAT(html, testing::HasSubstr("execute: lost during the carry (1)"));
  EXPECT_THAT(html, testing::HasSubstr("trial 0, attempt 8: mug"));
  EXPECT_THAT(html, testing::HasSubstr("<td class=\"num\">53.6</td><td>2, 2</td>"));
  EXPECT_THAT(html, testing::HasSubstr("left the closed hand</strong> at t = 16.25 s"));
  EXPECT_THAT(html, testing::HasSubstr("<img src=\"images/t00_a008_mug/lit_scene.png\""));
  EXPECT_THAT(html, testing::HasSubstr("No run.json beside the attempts"));
  EXPECT_THAT(html, testing::Not(testing::HasSubstr("http")));
}

TEST(Ladder, RungsMustShareTheProtocolAndSeedAndAddOracles) {
  auto run = [](const std::string& name, const char* protocol, std::uint64_t seed,
                const std::string& oracle, int grasped) {
    const auto dir = std::filesystem::path(testing::TempDir()) / name;
    std::filesystem::create_directories(dir);
    std::ofstream out(dir / "attempts.jsonl");
    for (int i = 0; i < 10; ++i) {
      AttemptLine a = attemptOf(protocol, i, true, i < grasped);
      a.seed = seed;
      if (!oracle.empty()) a.oracle = oracle;
      out << formatLine(a) << '\n';
    }
    return dir;
  };
  const auto stack = run("ladder_0", "isolation", 1, "", 5);
  const auto laser = run("ladder_1", "isolation", 1, "laser", 7);
  const std::string md = ladderTable({stack, laser});
  EXPECT_THAT(md, testing::HasSubstr("| 1 | laser | 10 |"));
  EXPECT_THAT(md, testing::HasSubstr("| +20.0 |"));
  EXPECT_THAT(
      [&] {
        ladderTable({stack, run("ladder_s", "isolation", 2, "laser", 7)});
      },
      testing::ThrowsMessage<std::runtime_error>(testing::HasSubstr("seed 2")));
  EXPECT_THAT(
      [&] {
        ladderTable({laser, run("ladder_g", "isolation", 1, "grasps", 7)});
      },
      testing::ThrowsMessage<std::runtime_error>(
          testing::HasSubstr("must include the rung before")));
}

}  // namespace
}  // namespace scooter::experiment
