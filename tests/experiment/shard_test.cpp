// Shards: `run --shard K/N` runs the trials with index % N == K; `merge` writes the
// attempts the unsharded run writes (the wall clock aside), for every protocol, and refuses
// shards that are not the pieces of one run. Small runs (two trials, few objects or tasks).
// Label: physics.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "../common/without_wall_clock.hpp"
#include "scooter/experiment/protocol.hpp"
#include "scooter/experiment/run_manifest.hpp"

namespace scooter::experiment {
namespace {

using ::testing::HasSubstr;

std::vector<std::string> repeatable(const std::filesystem::path& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  for (std::string text; std::getline(in, text);) {
    out.push_back(testing_lines::withoutWallClock(nlohmann::json::parse(text)).dump());
  }
  return out;
}

ProtocolOptions small(const std::string& protocol, const std::string& dir, int shard = 0,
                      int shards = 1, std::uint64_t seed = 4) {
  ProtocolOptions o;
  o.protocol = protocol;
  o.trials = 2;
  o.seed = seed;
  o.objects_per_trial = 2;
  o.tasks_per_trial = 1;
  o.shard = shard;
  o.shards = shards;
  o.out = std::filesystem::path(testing::TempDir()) /
          ("shard_" + std::to_string(::getpid()) + "_" + protocol + "_" + dir);
  std::filesystem::remove_all(o.out);
  return o;
}

void run(const ProtocolOptions& o) {
  runProtocol(o, [](const std::string&) {});
}

class Shards : public ::testing::TestWithParam<const char*> {};

TEST_P(Shards, MergedShardsAreTheUnshardedRun) {
  const std::string protocol = GetParam();
  const ProtocolOptions whole = small(protocol, "whole");
  run(whole);
  const ProtocolOptions a = small(protocol, "a", 0, 2), b = small(protocol, "b", 1, 2);
  run(b);  // in either order
  run(a);
  const auto out = std::filesystem::path(testing::TempDir()) /
                   ("shard_" + std::to_string(::getpid()) + "_" + protocol + "_merged");
  std::filesystem::remove_all(out);
  const int n = mergeShards(out, {a.out, b.out});
  const auto expected = repeatable(whole.out / "attempts.jsonl");
  ASSERT_GE(expected.size(), 2u);
  EXPECT_EQ(n, static_cast<int>(expected.size()));
  EXPECT_EQ(repeatable(out / "attempts.jsonl"), expected);
  EXPECT_EQ(difference(readManifest(out / "run.json"), readManifest(whole.out / "run.json")), "");
}

INSTANTIATE_TEST_SUITE_P(EveryProtocol, Shards,
                         ::testing::Values("isolation", "selection", "insitu", "pnp"));

TEST(Merge, RefusesWhatIsNotOneRunInPieces) {
  const ProtocolOptions a = small("selection", "ra", 0, 2), b = small("selection", "rb", 1, 2);
  run(a);
  run(b);
  const ProtocolOptions other = small("selection", "rseed", 1, 2, 5);
  run(other);
  const auto out = std::filesystem::path(testing::TempDir()) /
                   ("shard_" + std::to_string(::getpid()) + "_refused");
  auto merging = [&](std::vector<std::filesystem::path> dirs) {
    std::filesystem::remove_all(out);
    return [=] { mergeShards(out, dirs); };
  };
  using Error = std::runtime_error;
  EXPECT_THAT(merging({a.out}), ::testing::ThrowsMessage<Error>(HasSubstr("shard 1/2")));
  EXPECT_THAT(merging({a.out, a.out}), ::testing::ThrowsMessage<Error>(HasSubstr("again")));
  EXPECT_THAT(merging({a.out, other.out}),
              ::testing::ThrowsMessage<Error>(HasSubstr("seed 4 and 5")));
  // A shard whose last trial was cut short: its trial is not finished.
  const auto cut = std::filesystem::path(testing::TempDir()) /
                   ("shard_" + std::to_string(::getpid()) + "_selection_cut");
  std::filesystem::remove_all(cut);
  std::filesystem::copy(b.out, cut);
  {
    std::ifstream in(b.out / "attempts.jsonl");
    std::string first;
    std::getline(in, first);
    std::ofstream(cut / "attempts.jsonl") << first << '\n';
  }
  EXPECT_THAT(merging({a.out, cut}), ::testing::ThrowsMessage<Error>(HasSubstr("not finished")));
  // A shard with an attempt twice, a trace line that is not one, a manifest that cannot be.
  auto copyOf = [&](const char* name) {
    const auto dir = std::filesystem::path(testing::TempDir()) /
                     ("shard_" + std::to_string(::getpid()) + "_selection_" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::copy(b.out, dir);
    return dir;
  };
  std::string b_first;
  std::getline(std::ifstream(b.out / "attempts.jsonl") >> std::ws, b_first);
  const auto twice = copyOf("twice");
  std::ofstream(twice / "attempts.jsonl", std::ios::app) << b_first << '\n';
  EXPECT_THAT(merging({a.out, twice}),
              ::testing::ThrowsMessage<Error>(HasSubstr("again (also line 1)")));
  const auto garbage = copyOf("garbage");
  std::ofstream(garbage / "trace.jsonl") << "{\"trial\":\"zero\",\"attempt\":0}\n";
  EXPECT_THAT(merging({a.out, garbage}),
              ::testing::ThrowsMessage<Error>(HasSubstr(
                  "trace.jsonl:1: not a trace line (\"trial\" = \"zero\"; expected a whole number "
                  ">= 0)")));
  std::ofstream(garbage / "trace.jsonl") << "garbage\n";
  EXPECT_THAT(merging({a.out, garbage}),
              ::testing::ThrowsMessage<Error>(HasSubstr(
                  "trace.jsonl:1: not a trace line (expected a JSON object with whole-number")));
  const auto zero = copyOf("zero");
  {
    nlohmann::json m = nlohmann::json::parse(std::ifstream(zero / "run.json"));
    m["shards"] = 0;
    std::ofstream(zero / "run.json") << m.dump();
  }
  EXPECT_THAT(merging({a.out, zero}),
              ::testing::ThrowsMessage<Error>(HasSubstr("run.json: shards = 0; must be >= 1")));
  // And a resumed shard must be the same run.
  ProtocolOptions resumed = b;
  resumed.resume = true;
  resumed.objects_per_trial = 3;
  EXPECT_THAT([&] { run(resumed); },
              ::testing::ThrowsMessage<Error>(HasSubstr("--resume continues only the same run")));
}

}  // namespace
}  // namespace scooter::experiment
