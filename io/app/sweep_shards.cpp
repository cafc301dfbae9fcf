#include "io/app/sweep_shards.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "fem/errors.hpp"
#include "io/app/sweep.hpp"

namespace sloshfem {
namespace {

namespace fs = std::filesystem;

std::string level_path(const std::string& directory, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "level_%05zu.json", i);
  return (fs::path(directory) / "levels" / name).string();
}

// Temporary beside the target, renamed over it: a reader never sees a partial file.
void write_atomically(const std::string& path, const std::string& content) {
  fs::create_directories(fs::path(path).parent_path());
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary);
    out << content;
    if (!out.flush()) throw InputError(path + ": cannot write (expected a writable output directory)");
  }
  fs::rename(temporary, path);
}

std::optional<nlohmann::json> read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

// The payload of level i when its file is complete and belongs to this run.
std::optional<nlohmann::json> read_level(const std::string& directory, const std::string& hash, std::size_t i) {
  const auto j = read_json(level_path(directory, i));
  if (!j || !j->is_object() || j->value("schema", "") != "sloshfem.level/1" || j->value("input_hash", "") != hash ||
      !(*j)["index"].is_number_unsigned() || (*j)["index"].get<std::size_t>() != i || !j->contains("payload"))
    return std::nullopt;
  return (*j)["payload"];
}

ShardRun read_manifest(const std::string& directory) {
  const std::string path = (fs::path(directory) / "shard.json").string();
  const auto j = read_json(path);
  const std::string expected = " (expected the output directory of a finished sweep or schedule run)";
  if (!j) throw InputError(path + ": missing or not JSON" + expected);
  try {
    if (j->at("schema").get<std::string>() != "sloshfem.shard/1") throw InputError(path + ": schema: not sloshfem.shard/1");
    ShardRun run;
    run.kind = j->at("kind").get<std::string>();
    run.input_hash = j->at("input_hash").get<std::string>();
    run.shard = {j->at("shard").get<int>(), j->at("shards").get<int>()};
    run.levels = j->at("levels").get<std::size_t>();
    run.context = j->at("context");
    if (run.shard.count < 1 || run.shard.index < 1 || run.shard.index > run.shard.count)
      throw InputError(path + ": shard: " + std::to_string(run.shard.index) + "/" + std::to_string(run.shard.count) +
                       " is not K/N with 1 <= K <= N");
    return run;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what() + expected);
  }
}

std::string shard_name(const Shard& s) { return std::to_string(s.index) + "/" + std::to_string(s.count); }

}  // namespace

std::vector<std::size_t> shard_levels(std::size_t levels, const Shard& shard) {
  std::vector<std::size_t> out;
  for (std::size_t i = std::size_t(shard.index - 1); i < levels; i += std::size_t(shard.count)) out.push_back(i);
  return out;
}

std::string content_hash(const std::vector<std::string>& parts) {
  std::uint64_t h = 14695981039346656037ull;
  auto add = [&h](const std::string& bytes) {
    for (unsigned char c : bytes) {
      h ^= c;
      h *= 1099511628211ull;
    }
  };
  for (const std::string& part : parts) {
    add(std::to_string(part.size()) + ":");
    add(part);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::vector<nlohmann::json> run_shard_levels(const std::string& directory, const ShardRun& run, int threads,
                                             const std::function<nlohmann::json(std::size_t)>& compute,
                                             const std::function<void(std::size_t, std::size_t)>& progress) {
  const std::vector<std::size_t> mine = shard_levels(run.levels, run.shard);
  std::vector<nlohmann::json> payloads(mine.size());
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (auto done = read_level(directory, run.input_hash, mine[k]))
      payloads[k] = std::move(*done);
    else
      pending.push_back(k);
  }
  std::error_code error;
  fs::create_directories(fs::path(directory) / "levels", error);
  if (error) throw InputError(directory + ": cannot create the output directory (" + error.message() + ")");
  const std::size_t skipped = mine.size() - pending.size();
  if (progress) progress(skipped, mine.size());
  run_in_parallel(
      pending, threads,
      [&](std::size_t k) {
        payloads[k] = compute(mine[k]);
        const nlohmann::json file = {{"schema", "sloshfem.level/1"},
                                     {"kind", run.kind},
                                     {"input_hash", run.input_hash},
                                     {"index", mine[k]},
                                     {"payload", payloads[k]}};
        write_atomically(level_path(directory, mine[k]), file.dump() + "\n");
      },
      progress ? std::function<void(std::size_t)>([&](std::size_t done) { progress(skipped + done, mine.size()); })
               : std::function<void(std::size_t)>());
  return payloads;
}

void write_shard_manifest(const std::string& directory, const ShardRun& run) {
  const nlohmann::json j = {{"schema", "sloshfem.shard/1"}, {"kind", run.kind},
                            {"input_hash", run.input_hash}, {"shard", run.shard.index},
                            {"shards", run.shard.count},    {"levels", run.levels},
                            {"context", run.context}};
  write_atomically((fs::path(directory) / "shard.json").string(), j.dump(2) + "\n");
}

MergedRun merge_shard_directories(const std::vector<std::string>& directories) {
  if (directories.empty()) throw InputError("command line: merge expects one or more shard directories");
  std::map<int, std::string> by_index;
  MergedRun merged;
  for (const std::string& dir : directories) {
    const ShardRun run = read_manifest(dir);
    if (by_index.empty()) {
      merged.run = run;
    } else {
      const ShardRun& first = merged.run;
      const std::string against = " (expected shards of the same run as " + directories.front() + ")";
      if (run.kind != first.kind) throw InputError(dir + ": holds a " + run.kind + " run, not a " + first.kind + against);
      if (run.input_hash != first.input_hash)
        throw InputError(dir + ": input hash " + run.input_hash + ", not " + first.input_hash + against);
      if (run.shard.count != first.shard.count)
        throw InputError(dir + ": shard " + shard_name(run.shard) + ", not one of " + std::to_string(first.shard.count) +
                         " shards" + against);
      if (run.levels != first.levels)
        throw InputError(dir + ": " + std::to_string(run.levels) + " levels, not " + std::to_string(first.levels) + against);
    }
    if (const auto it = by_index.find(run.shard.index); it != by_index.end())
      throw InputError(dir + ": shard " + shard_name(run.shard) + " given twice (also " + it->second +
                       ") (expected each shard once)");
    by_index[run.shard.index] = dir;
  }
  const int count = merged.run.shard.count;
  for (int k = 1; k <= count; ++k)
    if (!by_index.count(k))
      throw InputError("merge: shard " + std::to_string(k) + "/" + std::to_string(count) +
                       " is missing (expected all " + std::to_string(count) + " shard directories)");
  merged.levels.resize(merged.run.levels);
  for (const auto& [k, dir] : by_index)
    for (std::size_t i : shard_levels(merged.run.levels, {k, count})) {
      auto payload = read_level(dir, merged.run.input_hash, i);
      if (!payload)
        throw InputError(level_path(dir, i) + ": missing or incomplete (expected the level results of shard " +
                         std::to_string(k) + "/" + std::to_string(count) + "; rerun that shard)");
      merged.levels[i] = std::move(*payload);
    }
  merged.run.shard = {1, 1};
  return merged;
}

}  // namespace sloshfem
