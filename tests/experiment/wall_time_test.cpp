// Where a trial's wall time goes: the lines' timing read back, the split summed per trial with
// the parts adding up to the trial, and the ledger that charges each moment to one part.
#include "scooter/experiment/wall_time.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "../common/without_wall_clock.hpp"
#include "scooter/experiment/wall_ledger.hpp"

namespace scooter::experiment {
namespace {

using ::testing::HasSubstr;

/// A line of trial `trial` whose stages took `acquire_s` (of which `capture_s` rendering) and
/// `plan_s`, in an interval of `span_s` with `drive_s` driving and `io_s` writing.
AttemptLine timedLine(int trial, int attempt, double span_s, double acquire_s, double capture_s,
                      double plan_s, double drive_s, double io_s) {
  AttemptLine a;
  a.protocol = "insitu";
  a.seed = 1;
  a.trial = trial;
  a.attempt = attempt;
  a.target = "mug";
  a.failure = "none";
  a.stages = {{"acquire", {true, 3.0, acquire_s}}, {"plan", {true, 0.0, plan_s}}};
  a.compute_s = acquire_s + plan_s;
  TimingPart& t = a.timing.emplace();
  t.span_compute_s = span_s;
  t.capture_compute_s = capture_s;
  t.drive_compute_s = drive_s;
  t.io_compute_s = io_s;
  return a;
}

const WallTimeRow& row(const WallTimeSplit& split, const std::string& part) {
  for (const auto& r : split.rows)
    if (r.part == part) return r;
  throw std::runtime_error("no row " + part);
}

TEST(WallTime, ALinesTimingIsWrittenAndReadBackAsWallClockFields) {
  const AttemptLine line = timedLine(0, 0, 10.0, 2.0, 1.5, 1.0, 4.0, 0.25);
  const std::string text = formatLine(line);
  EXPECT_THAT(text, HasSubstr("\"span_compute_s\":10.0"));
  EXPECT_THAT(text, HasSubstr("\"drive_compute_s\":4.0"));
  const AttemptLine back = parseLine(text, "attempts.jsonl", 1);
  ASSERT_TRUE(back.timing);
  EXPECT_EQ(back.timing->capture_compute_s, 1.5);
  EXPECT_EQ(back.timing->io_compute_s, 0.25);
  EXPECT_EQ(formatLine(back), text);
  // Every timing field is wall clock: without them the line is the line without timing.
  AttemptLine untimed = line;
  untimed.timing.reset();
  EXPECT_EQ(testing_lines::withoutWallClock(text),
            testing_lines::withoutWallClock(formatLine(untimed)));
}

TEST(WallTime, ATimingWithAFieldMissingIsNotAnAttemptLine) {
  std::string text = formatLine(timedLine(0, 0, 10.0, 2.0, 1.5, 1.0, 4.0, 0.25));
  const std::string field = "\"judge_compute_s\":0.0,";
  text.erase(text.find(field), field.size());
  EXPECT_THROW(
      {
        try {
          parseLine(text, "attempts.jsonl", 3);
        } catch (const std::runtime_error& e) {
          EXPECT_THAT(e.what(), HasSubstr("attempts.jsonl:3"));
          EXPECT_THAT(e.what(), HasSubstr("judge_compute_s"));
          throw;
        }
      },
      std::runtime_error);
}

TEST(WallTime, EachTrialsPartsAddUpToItsWallTimeWithTheRestAsOther) {
  // Trial 0: two lines, 10 + 6 s; trial 1: one line, 20 s; trial 2 lacks timing (resumed).
  std::vector<AttemptLine> lines = {timedLine(0, 0, 10.0, 2.0, 1.5, 1.0, 4.0, 0.0),
                                    timedLine(0, 1, 6.0, 2.0, 1.5, 1.0, 0.0, 0.5),
                                    timedLine(1, 2, 20.0, 4.0, 3.0, 2.0, 8.0, 1.0)};
  AttemptLine old = timedLine(2, 3, 99.0, 1.0, 1.0, 1.0, 1.0, 1.0);
  old.timing.reset();
  lines.push_back(old);
  const auto split = wallTimeSplit(lines);
  ASSERT_TRUE(split);
  EXPECT_EQ(split->protocol, "insitu");
  EXPECT_EQ(split->trials, 2);
  EXPECT_DOUBLE_EQ(split->total_s, 36.0);
  EXPECT_DOUBLE_EQ(split->median_trial_s, 18.0);  // of 16 and 20
  // Trial 0: capture 3, acquire's rest 1, plan 2, drive 4, io 0.5: other 16 - 10.5 = 5.5.
  // Trial 1: capture 3, acquire's rest 1, plan 2, drive 8, io 1: other 20 - 15 = 5.
  EXPECT_DOUBLE_EQ(row(*split, "capture (sensor rendering)").median_s, 3.0);
  EXPECT_DOUBLE_EQ(row(*split, "acquire, besides rendering").median_s, 1.0);
  EXPECT_DOUBLE_EQ(row(*split, "drive (parking, physics)").median_s, 6.0);
  EXPECT_DOUBLE_EQ(row(*split, "drive (parking, physics)").share, 12.0 / 36.0);
  EXPECT_DOUBLE_EQ(row(*split, "other (no clock names it)").median_s, 5.25);
  double shares = 0;
  for (const auto& r : split->rows) shares += r.share;
  EXPECT_NEAR(shares, 1.0, 1e-12);
  const std::string md = wallTimeTable(*split);
  EXPECT_THAT(md, HasSubstr("| drive (parking, physics) | 6.00 | 33.3% |"));
  EXPECT_THAT(md, HasSubstr("| trial (2 trials, 36 s in all) | 18.00 | 100% |"));
}

TEST(WallTime, LinesWithoutTimingHaveNoSplit) {
  AttemptLine line = timedLine(0, 0, 10.0, 2.0, 1.5, 1.0, 4.0, 0.0);
  line.timing.reset();
  EXPECT_FALSE(wallTimeSplit({line}));
}

TEST(WallLedger, EachMomentIsChargedToTheInnermostPartAlive) {
  using namespace std::chrono_literals;
  std::thread([] {
    EXPECT_FALSE(WallLedger::running());
    { const ScopedWallPart ignored(WallPart::kDrive); }  // no ledger: nothing to charge
    WallLedger::begin();
    ASSERT_TRUE(WallLedger::running());
    {
      const ScopedWallPart driving(WallPart::kDrive);
      std::this_thread::sleep_for(30ms);
      const ScopedWallPart writing(WallPart::kIo);
      std::this_thread::sleep_for(30ms);
    }
    const TimingPart first = WallLedger::take();
    EXPECT_GE(first.drive_compute_s, 0.03);
    EXPECT_GE(first.io_compute_s, 0.03);
    EXPECT_LE(first.drive_compute_s + first.io_compute_s, first.span_compute_s);
    // The next interval starts at take(): what came before is not charged again.
    const TimingPart second = WallLedger::take();
    EXPECT_EQ(second.drive_compute_s, 0.0);
    EXPECT_LT(second.span_compute_s, first.span_compute_s);
  }).join();
}

}  // namespace
}  // namespace scooter::experiment
