// Sweeps split across processes or cluster nodes (docs/vehicle.md, "Sweeps on a cluster"): a run
// over L levels (fill levels of `sweep`, points of a burn schedule) is cut into N shards, shard K
// takes the levels i with i mod N = K - 1 (round robin, so cheap and costly levels spread evenly);
// each level's result goes to DIR/levels/level_<iiiii>.json (five digits) as soon as it is done, so a rerun skips the
// levels already complete; DIR/shard.json, written last, says which run and shard DIR holds.
// merge_shard_directories gathers the levels of all N shards after checking that they belong
// together, and the caller tabulates them exactly as an unsharded run does.
#pragma once
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/app/cli_options.hpp"
#include "io/app/shard_files.hpp"

namespace sloshfem {

class OutputDirectory;


// Indices i in [0, levels) with i mod N = K - 1, ascending.
std::vector<std::size_t> shard_levels(std::size_t levels, const Shard& shard);

// FNV-1a 64-bit hash of the parts (each length-prefixed), as 16 hex digits: identifies the input
// of a run (file contents and every option that changes a number).
std::string content_hash(const std::vector<std::string>& parts);

// Computes, on `threads` threads, the levels of run.shard whose file in DIR/levels is missing or
// incomplete (not valid JSON, another input hash or index), writing each file atomically as it is
// done, and returns the payloads of all the shard's levels, ascending index. `progress(done, total)`
// after each level (skipped ones count as done at the start).
std::vector<nlohmann::json> run_shard_levels(const std::string& directory, const ShardRun& run, int threads,
                                             const std::function<nlohmann::json(std::size_t)>& compute,
                                             const std::function<void(std::size_t, std::size_t)>& progress);

// Stages shard.json in `out` (it appears with the run's other files at commit): schema
// sloshfem.shard/1, kind, input_hash, shard, shards, levels, context, and for a computing run the
// resources it found (io/pipeline/machine_resources.hpp) with workers_used. The tables stay free
// of them, so that a merged sweep's tables equal an unsharded one's byte for byte.
void write_shard_manifest(OutputDirectory& out, const ShardRun& run);

struct MergedRun {
  ShardRun run;                       // shard = {1, 1}: the whole run
  std::vector<nlohmann::json> levels;  // payloads of every level, in order
};

// Reads DIR/shard.json and the level files of each directory. InputError (exit 2) when a directory
// has no manifest, the manifests differ in kind, input hash, shard count or level count, a shard
// is given twice or is missing, or one of its level files is missing or incomplete.
MergedRun merge_shard_directories(const std::vector<std::string>& directories);

}  // namespace sloshfem
