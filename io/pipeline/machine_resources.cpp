#include "io/pipeline/machine_resources.hpp"

#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

namespace sloshfem {
namespace {

constexpr std::uint64_t kUnlimited = std::numeric_limits<std::uint64_t>::max();
// cgroup v1 writes "no limit" as a page-rounded 2^63 - 1; anything this large is none.
constexpr std::uint64_t kNoLimitAbove = std::uint64_t(1) << 60;

std::optional<std::uint64_t> parse_count(const std::string& text) {
  if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  try {
    return std::stoull(text);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// First word of a small file (cgroup values); nothing when absent or unreadable.
std::optional<std::string> first_word(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word)) return std::nullopt;
  return word;
}

std::optional<std::uint64_t> number_in(const std::string& path) {
  const auto word = first_word(path);
  return word ? parse_count(*word) : std::nullopt;
}

// "key: value kB" lines of /proc/meminfo and /proc/self/status, in bytes.
std::optional<std::uint64_t> kilobytes_field(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream fields(line.substr(key.size() + 1));
    std::string value;
    fields >> value;
    const auto kb = parse_count(value);
    if (kb && *kb < kUnlimited / 1024) return *kb * 1024;
    return std::nullopt;
  }
  return std::nullopt;
}

struct Bound {
  std::uint64_t bytes = kUnlimited;
  std::string source;
  void take(std::uint64_t candidate, const std::string& name) {
    if (candidate < bytes) {
      bytes = candidate;
      source = name;
    }
  }
};

// The cgroup paths of this process from /proc/self/cgroup: v2's "0::/path", v1's "N:...memory...:/path".
struct CgroupPaths {
  std::optional<std::string> v2, v1_memory;
};

CgroupPaths cgroup_paths(const ResourceProbe& probe) {
  CgroupPaths paths;
  std::ifstream in(probe.proc + "/self/cgroup");
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1), path = line.substr(second + 1);
    if (line.substr(0, first) == "0" && controllers.empty()) paths.v2 = path;
    std::istringstream list(controllers);
    std::string name;
    while (std::getline(list, name, ','))
      if (name == "memory") paths.v1_memory = path;
  }
  return paths;
}

// Limit minus usage over the cgroup and its ancestors (a job's limit sits on a parent of the
// step's cgroup under Slurm).
void take_cgroup(Bound& bound, const std::string& root, std::string path, const char* limit_file,
                 const char* usage_file, const std::string& name) {
  if (path.empty() || path[0] != '/') path = "/" + path;
  while (true) {
    const std::string dir = root + (path == "/" ? "" : path);
    const auto limit = number_in(dir + "/" + limit_file);
    if (limit && *limit < kNoLimitAbove) {
      const std::uint64_t used = number_in(dir + "/" + usage_file).value_or(0);
      bound.take(*limit > used ? *limit - used : 0, name);
    }
    if (path == "/") break;
    const auto slash = path.find_last_of('/');
    path = slash == 0 ? "/" : path.substr(0, slash);
  }
}

std::optional<std::string> variable(const ResourceProbe& probe, const std::string& name) {
  if (probe.environment) return probe.environment(name);
  const char* value = std::getenv(name.c_str());
  return value ? std::optional<std::string>(value) : std::nullopt;
}

// Slurm's job memory: SLURM_MEM_PER_NODE, else SLURM_MEM_PER_CPU times the task's CPUs (MB).
void take_slurm_memory(Bound& bound, const ResourceProbe& probe, std::uint64_t resident) {
  const auto per_node = variable(probe, "SLURM_MEM_PER_NODE");
  const auto per_cpu = variable(probe, "SLURM_MEM_PER_CPU");
  std::optional<std::uint64_t> mb;
  std::string name;
  if (per_node && parse_count(*per_node)) {
    mb = parse_count(*per_node);
    name = "SLURM_MEM_PER_NODE";
  } else if (per_cpu && parse_count(*per_cpu)) {
    const auto cpus = variable(probe, "SLURM_CPUS_PER_TASK");
    const std::uint64_t count = cpus && parse_count(*cpus) && *parse_count(*cpus) > 0 ? *parse_count(*cpus) : 1;
    mb = *parse_count(*per_cpu) * count;
    name = "SLURM_MEM_PER_CPU";
  }
  if (!mb || *mb == 0 || *mb >= kNoLimitAbove / (1024 * 1024)) return;
  const std::uint64_t limit = *mb * 1024 * 1024;
  bound.take(limit > resident ? limit - resident : 0, name);
}

void detect_workers(const ResourceProbe& probe, DetectedResources& r) {
  int cpus = 0;
  if (probe.affinity_cpus) {
    cpus = *probe.affinity_cpus;
  } else {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) == 0) cpus = CPU_COUNT(&set);
  }
  r.workers_source = cpus > 0 ? "affinity mask" : "hardware";
  if (cpus <= 0) cpus = int(std::max(1u, std::thread::hardware_concurrency()));
  const auto slurm = variable(probe, "SLURM_CPUS_PER_TASK");
  const auto count = slurm ? parse_count(*slurm) : std::nullopt;
  if (count && *count > 0 && *count < std::uint64_t(cpus)) {
    cpus = int(*count);
    r.workers_source = "SLURM_CPUS_PER_TASK";
  }
  r.workers = std::max(1, cpus);
}

}  // namespace

DetectedResources detect_resources(const ResourceProbe& probe) {
  DetectedResources r;
  detect_workers(probe, r);
  Bound bound;
  if (const auto available = kilobytes_field(probe.proc + "/meminfo", "MemAvailable"))
    bound.take(*available, "MemAvailable");
  const CgroupPaths paths = cgroup_paths(probe);
  if (paths.v2)
    take_cgroup(bound, probe.cgroup_root, *paths.v2, "memory.max", "memory.current", "cgroup v2 memory.max");
  if (paths.v1_memory)
    take_cgroup(bound, probe.cgroup_root + "/memory", *paths.v1_memory, "memory.limit_in_bytes",
                "memory.usage_in_bytes", "cgroup v1 memory.limit_in_bytes");
  const std::string status = probe.proc + "/self/status";
  std::uint64_t address_limit = kUnlimited;
  if (probe.address_space_limit) {
    address_limit = *probe.address_space_limit;
  } else {
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) address_limit = limit.rlim_cur;
  }
  if (address_limit != kUnlimited) {
    const std::uint64_t mapped = kilobytes_field(status, "VmSize").value_or(0);
    bound.take(address_limit > mapped ? address_limit - mapped : 0, "RLIMIT_AS");
  }
  take_slurm_memory(bound, probe, kilobytes_field(status, "VmRSS").value_or(0));
  r.memory_bytes = bound.bytes;
  r.memory_source = bound.source.empty() ? "none found" : bound.source;
  return r;
}

int available_workers() {
  static const int workers = detect_resources().workers;
  return workers;
}

}  // namespace sloshfem
