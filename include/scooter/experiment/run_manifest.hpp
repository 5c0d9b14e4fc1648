#pragma once
// What a run is (OUT/run.json), and the merge of a sharded run (`run ... --shard K/N`, `merge`).
// The manifest holds everything that decides a run's attempts but which of its trials ran: the
// protocol, the seed, the trial count, the parameter file and the scene (each by path and content
// hash), the build (the executable's content hash), the oracles and the options that change
// attempts. Shards of one run have the same manifest but for their shard.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "scooter/experiment/protocol.hpp"

namespace scooter::experiment {

struct RunManifest {
  std::string protocol;
  std::uint64_t seed = 0;
  int trials = 0;
  int shard = 0, shards = 1;  // this run's trials: index % shards == shard
  std::string oracle;
  std::string params_file, params_hash;  // FNV-1a 64 of the file's bytes, hex
  std::string scene_file, scene_hash;
  std::string build;                  // the executable's FNV-1a 64, hex
  std::vector<std::string> settings;  // the other options that change attempts, "name=value"
};

/// The manifest of a run with these (validated) options, from the files as they are now.
RunManifest manifestOf(const ProtocolOptions& options);
void writeManifest(const std::filesystem::path& file, const RunManifest& manifest);
/// Throws std::runtime_error naming the file for a missing, malformed or foreign file.
RunManifest readManifest(const std::filesystem::path& file);
/// What differs between two manifests, the shard aside ("seed 1 and 2"), or "" when nothing.
std::string difference(const RunManifest& a, const RunManifest& b);

/// Merges the folders of a sharded run into OUT (attempts.jsonl, and trace.jsonl when every shard
/// has one; run.json as the unsharded run's): the lines the unsharded run writes (clock fields
/// aside), in (trial, attempt) order. Throws std::runtime_error naming the folder for shards that
/// differ in anything but their shard, overlap (the same shard twice, or a trial in two), miss a
/// trial (no shard holds it, or it is not finished), or hold a trial that is not theirs; and for
/// an OUT that already holds attempts. Returns the number of lines written.
int mergeShards(const std::filesystem::path& out, const std::vector<std::filesystem::path>& dirs);

}  // namespace scooter::experiment
