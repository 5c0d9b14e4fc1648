#pragma once
// The `scooter-twin` subcommands of the protocols' runs and their results (run, report, regress,
// merge, ladder, sweep): their flags and what each does. main.cpp holds the rest and dispatches.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scooter/experiment/grasp_eval.hpp"
#include "scooter/experiment/hold.hpp"
#include "scooter/experiment/protocol.hpp"

/// The rule of every --seed: a whole number from 0 to 2^64 - 1 in decimal digits ("-1" and
/// numbers past 2^64 are errors, not wrapped or clamped).
CLI::Validator seedRule();

/// `run`'s flags; --shard's text goes to `shard` (parseShard reads it).
void addRun(CLI::App& app, scooter::experiment::ProtocolOptions& o, std::string& shard);
/// --shard K/N into the options; throws CLI::ValidationError naming the flag.
void parseShard(const std::string& text, scooter::experiment::ProtocolOptions& o);
int runProtocolCommand(const scooter::experiment::ProtocolOptions& o);

struct HoldCommand {
  scooter::experiment::HoldOptions options;
  std::vector<std::string> objects, poses;
};
/// `hold`: the hold test (experiment/hold.hpp).
void addHold(CLI::App& app, HoldCommand& c);
int runHoldCommand(HoldCommand c);

struct GraspEvalCommand {
  scooter::experiment::GraspEvalOptions options;
  std::vector<std::string> objects, poses;
};
/// `grasp-eval`: the grasp evaluator (experiment/grasp_eval.hpp).
void addGraspEval(CLI::App& app, GraspEvalCommand& c);
int runGraspEvalCommand(GraspEvalCommand c);

struct SweepCommand {
  std::filesystem::path file, dir;
  int jobs = 1;
  std::int64_t index = 0;  // checked against the plan's jobs once the file is read
};
void addSweep(CLI::App& app, SweepCommand& c);
int runSweepCommand(CLI::App& app, const SweepCommand& c);

struct ReportCommand {
  std::filesystem::path dir, base, now, merge_out;
  std::filesystem::path regress_html;  // regress --html FILE (empty: none)
  std::vector<std::filesystem::path> ladder, shards;
};
/// `report`, `regress`, `merge` and `ladder`.
void addReport(CLI::App& app, ReportCommand& c);
