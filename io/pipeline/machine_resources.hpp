// What this process may use on the machine it runs on (issue 29): workers from the CPU affinity
// mask and Slurm's allocation, memory from /proc/meminfo, the cgroup (v1 or v2) the process is in,
// RLIMIT_AS and Slurm's job limits. std::thread::hardware_concurrency() counts the node's cores,
// not this task's: a Slurm task with --cpus-per-task=2 on a 64-core node would start 64 workers.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

namespace sloshfem {

// Where the probes look; tests point them at a fake tree and fake variables.
struct ResourceProbe {
  std::string proc = "/proc";              // meminfo, self/cgroup, self/status
  std::string cgroup_root = "/sys/fs/cgroup";  // v2 unified tree, or v1 controllers under it (memory/...)
  std::function<std::optional<std::string>(const std::string&)> environment;  // empty: getenv
  std::optional<int> affinity_cpus;        // empty: sched_getaffinity
  std::optional<std::uint64_t> address_space_limit;  // empty: getrlimit(RLIMIT_AS); max: unlimited
};

struct DetectedResources {
  int workers = 1;
  // "affinity mask", "SLURM_CPUS_PER_TASK" or "hardware" (no affinity mask could be read).
  std::string workers_source;
  std::uint64_t memory_bytes = 0;  // available now
  // The bound that decided memory_bytes: "MemAvailable", "cgroup v2 memory.max",
  // "cgroup v1 memory.limit_in_bytes", "RLIMIT_AS", "SLURM_MEM_PER_NODE" or "SLURM_MEM_PER_CPU".
  std::string memory_source;
};

DetectedResources detect_resources(const ResourceProbe& probe = {});

// detect_resources().workers, probed once.
int available_workers();

}  // namespace sloshfem
