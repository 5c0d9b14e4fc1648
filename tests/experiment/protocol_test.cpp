// The protocol runner's promises (issue 6): the same seed gives the same attempts (every field
// but the wall-clock compute_s ones), and a run killed mid-way and resumed ends with the same
// file as an uninterrupted one. Small trials (3 objects) to keep it quick. Label: physics.

#include "scooter/experiment/protocol.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace scooter::experiment {
namespace {

/// The file's lines with the wall-clock fields dropped.
std::vector<std::string> repeatable(const std::filesystem::path& file) {
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("compute_s");
    for (auto& [name, stage] : j["stages"].items()) stage.erase("compute_s");
    out.push_back(j.dump());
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

  const ProtocolOptions b = small("protocol_b");
  runProtocol(b, quiet);
  EXPECT_EQ(repeatable(b.out / "attempts.jsonl"), lines_a);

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
  c.resume = true;
  const ProtocolSummary sc = runProtocol(c, quiet);
  EXPECT_EQ(sc.trials_kept, 1);
  EXPECT_EQ(sc.trials_run, 1);
  EXPECT_EQ(repeatable(c.out / "attempts.jsonl"), lines_a);
}

// An external detector that fails (here: a command that exits 1) fails each attempt's grasp
// detection, not the run.
TEST(Protocol, AFailingExternalDetectorIsAGraspDetectionFailure) {
  ProtocolOptions o = small("protocol_external");
  o.trials = 1;
  o.objects_per_trial = 1;
  o.attempts_per_object = 1;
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

TEST(Protocol, BadOptionsAreClearErrors) {
  using testing::HasSubstr;
  using testing::ThrowsMessage;
  const auto quiet = [](const std::string&) {};
  ProtocolOptions o = small("protocol_bad");
  o.protocol = "kitchen";
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("unknown protocol 'kitchen'")));
  o = small("protocol_bad");
  o.trials = -1;
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("--trials")));
  o = small("protocol_bad");
  o.grasp_detector = "gpd";
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("ours or external")));
  o.grasp_detector = "external";
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("--grasp-command")));
  o.grasp_command = "my_detector {full} {segment}";
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("must name {out}")));
  // Resuming a different seed's file is refused, naming the file and line.
  o = small("protocol_bad");
  std::filesystem::create_directories(o.out);
  std::ofstream(o.out / "attempts.jsonl") << R"({"protocol":"isolation","seed":1,"trial":0,"trial_done":true})" << '\n';
  o.resume = true;
  EXPECT_THAT([&] { runProtocol(o, quiet); },
              ThrowsMessage<std::runtime_error>(HasSubstr("attempts.jsonl:1: a isolation run with seed 1")));
  // Not resuming over an existing file is refused too: nothing is lost.
  o.resume = false;
  EXPECT_THAT([&] { runProtocol(o, quiet); }, ThrowsMessage<std::invalid_argument>(HasSubstr("--resume")));
}

}  // namespace
}  // namespace scooter::experiment
