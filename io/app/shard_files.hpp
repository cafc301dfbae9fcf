// The contents of a sharded run's shard.json and level files (docs/vehicle.md), checked from their
// parsed JSON with no file access and no pipeline, so that tests/fuzz can fuzz them on their own.
#pragma once
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "io/app/cli_options.hpp"

namespace sloshfem {

// Most shards of a run, and most levels of a sharded run (sweep --fill and schedules cap at 1000).
inline constexpr int kMaxShards = 1000;
inline constexpr std::size_t kMaxShardLevels = limits::kMaxLevels;

// The identity of a (possibly sharded) run.
struct ShardRun {
  std::string kind;        // "sweep" or "schedule"
  std::string input_hash;  // content_hash of the inputs
  Shard shard;
  std::size_t levels = 0;  // levels of the whole run, all shards together
  nlohmann::json context;  // what tabulating needs besides the levels (file names, level values, ...)
  int workers_used = 0;    // > 0: the run's worker threads, recorded in shard.json with what was detected
};

// The run a sloshfem.shard/1 manifest describes; `path` names it in messages. Throws InputError
// for another schema, a missing or mistyped field, a shard outside 1 <= K <= N <= kMaxShards, a
// level count outside [1, kMaxShardLevels] or a context that is not an object.
ShardRun shard_manifest(const std::string& path, const nlohmann::json& j);

// The payload of a sloshfem.level/1 file when it is level `index` of the run with input hash
// `hash`; nothing for anything else (another run, another index, a missing field).
std::optional<nlohmann::json> level_payload(const nlohmann::json& j, const std::string& hash, std::size_t index);

}  // namespace sloshfem
