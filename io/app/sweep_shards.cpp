#include "io/app/sweep_shards.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>

#include "fem/errors.hpp"
#include "io/app/sweep.hpp"
#include "io/formats/input_limits.hpp"
#include "io/pipeline/machine_resources.hpp"
#include "io/results/output_files.hpp"
#include "io/results/results_json.hpp"

namespace sloshfem {
namespace {

namespace fs = std::filesystem;

std::string level_path(const std::string& directory, std::size_t i) {
  char name[32];
  std::snprintf(name, sizeof name, "level_%05zu.json", i);
  return (fs::path(directory) / "levels" / name).string();
}

// Temporary beside the target, renamed over it: a reader never sees a partial file. The temporary
// is created exclusively and never through a link (a link planted under its name is removed, not
// followed), and removed again when writing fails.
void write_atomically(const std::string& path, const std::string& content) {
  const std::string temporary = path + ".tmp." + std::to_string(::getpid());
  int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 && errno == EEXIST && ::unlink(temporary.c_str()) == 0)
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(path + ": cannot create the file (" + std::strerror(errno) + ") (expected a writable output directory)");
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += std::size_t(n);
  }
  const int error = done == content.size() ? 0 : errno;
  if (::close(fd) != 0 || done != content.size()) {
    ::unlink(temporary.c_str());
    throw InputError(path + ": cannot write the file (" + std::strerror(error ? error : EIO) +
                     ") (expected a writable output directory with free space)");
  }
  std::error_code renamed;
  fs::rename(temporary, path, renamed);
  if (renamed) {
    ::unlink(temporary.c_str());
    throw InputError(path + ": cannot move the file into place (" + renamed.message() + ")");
  }
}

// What reading a JSON file of a run's output directory found (read_output_file's rules).
struct OutputRead {
  std::optional<nlohmann::json> json;
  std::string problem;  // empty with json; else "missing", "not a regular file", ...
};

constexpr std::uintmax_t kMaxLevelFileBytes = 64u << 20;

OutputRead read_json(const std::string& path, std::uintmax_t max_bytes = kMaxLevelFileBytes) {
  const OutputFileRead read = read_output_file(path, max_bytes);
  if (!read.problem.empty()) return {std::nullopt, read.problem};
  nlohmann::json j = nlohmann::json::parse(read.text, nullptr, false);
  if (j.is_discarded()) return {std::nullopt, "not JSON"};
  return {std::move(j), ""};
}

// The payload of level i when its file is complete and belongs to this run.
std::optional<nlohmann::json> read_level(const std::string& directory, const std::string& hash, std::size_t i) {
  const OutputRead read = read_json(level_path(directory, i));
  if (!read.json) return std::nullopt;
  return level_payload(*read.json, hash, i);
}

// DIR/levels as a real directory of this run: created when absent, refused when it is a link or
// not a directory (a link would send the level files elsewhere).
void check_levels_directory(const std::string& directory) {
  const fs::path levels = fs::path(directory) / "levels";
  std::error_code error;
  const fs::file_status status = fs::symlink_status(levels, error);
  if (fs::exists(status) && !fs::is_directory(status))
    throw InputError(levels.string() + ": is a link or not a directory (expected the level directory this run "
                                       "writes; remove it)");
  if (!fs::exists(status) && !fs::create_directory(levels, error))
    throw InputError(directory + ": cannot create the level directory (" + error.message() + ")");
}

ShardRun read_manifest(const std::string& directory) {
  const std::string path = (fs::path(directory) / "shard.json").string();
  const OutputRead read = read_json(path, 1u << 20);
  if (!read.json)
    throw InputError(path + ": " + read.problem + " (expected the output directory of a finished sweep or schedule run)");
  return shard_manifest(path, *read.json);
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
  check_levels_directory(directory);
  const std::vector<std::size_t> mine = shard_levels(run.levels, run.shard);
  std::vector<nlohmann::json> payloads(mine.size());
  std::vector<std::size_t> pending;
  for (std::size_t k = 0; k < mine.size(); ++k) {
    if (auto done = read_level(directory, run.input_hash, mine[k]))
      payloads[k] = std::move(*done);
    else
      pending.push_back(k);
  }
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
        write_atomically(level_path(directory, mine[k]), json_text(file, -1));
      },
      progress ? std::function<void(std::size_t)>([&](std::size_t done) { progress(skipped + done, mine.size()); })
               : std::function<void(std::size_t)>());
  return payloads;
}

void write_shard_manifest(OutputDirectory& out, const ShardRun& run) {
  nlohmann::json j = {{"schema", "sloshfem.shard/1"}, {"kind", run.kind},
                      {"input_hash", run.input_hash}, {"shard", run.shard.index},
                      {"shards", run.shard.count},    {"levels", run.levels},
                      {"context", run.context}};
  if (run.workers_used > 0) {
    j["resources"] = resources_json(detect_resources());
    j["resources"]["workers_used"] = run.workers_used;
  }
  out.write("shard.json", json_text(j));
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
  // Every missing shard and every shard with missing levels is named at once: they are what to rerun.
  const int count = merged.run.shard.count;
  std::string missing;
  for (int k = 1; k <= count; ++k)
    if (!by_index.count(k)) missing += (missing.empty() ? "" : ", ") + shard_name({k, count});
  if (!missing.empty())
    throw InputError("merge: shard" + std::string(missing.find(',') != std::string::npos ? "s " : " ") + missing +
                     " missing (expected all " + std::to_string(count) + " shard directories; run the missing shards)");
  merged.levels.resize(merged.run.levels);
  std::string incomplete;
  for (const auto& [k, dir] : by_index) {
    std::size_t absent = 0, first = 0;
    for (std::size_t i : shard_levels(merged.run.levels, {k, count})) {
      auto payload = read_level(dir, merged.run.input_hash, i);
      if (!payload && absent++ == 0) first = i;
      if (payload) merged.levels[i] = std::move(*payload);
    }
    if (absent > 0)
      incomplete += (incomplete.empty() ? "" : "; ") + shard_name({k, count}) + " in " + dir + ": " +
                    std::to_string(absent) + " level files missing or incomplete, the first " + level_path(dir, first);
  }
  if (!incomplete.empty())
    throw InputError("merge: incomplete shards: " + incomplete + " (expected every level of every shard; rerun those "
                     "shards with the same command line, they resume)");
  merged.run.shard = {1, 1};
  return merged;
}

}  // namespace sloshfem
