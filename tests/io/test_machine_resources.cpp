// Workers and memory this process may use (io/machine_resources.hpp, issue 29): the CPU affinity
// mask and Slurm's variables for workers; MemAvailable, cgroup v1 and v2, RLIMIT_AS and Slurm's job
// memory for memory. Fake /proc and cgroup trees stand in for a cluster node.
#include <gtest/gtest.h>
#include <sched.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <limits>
#include <string>

#include "io/pipeline/machine_resources.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

using test_support::TempDir;

constexpr std::uint64_t kGiB = 1024ull * 1024 * 1024;

void write(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A node with 16 GB available and nothing else set; `variables` are the process's environment.
ResourceProbe fake_node(const TempDir& dir, std::map<std::string, std::string> variables = {}) {
  const std::filesystem::path root = dir.path();
  write(root / "proc/meminfo", "MemTotal: 32000000 kB\nMemAvailable: 16777216 kB\n");
  write(root / "proc/self/status", "VmSize: 1048576 kB\nVmRSS: 102400 kB\n");
  ResourceProbe probe;
  probe.proc = (root / "proc").string();
  probe.cgroup_root = (root / "cgroup").string();
  probe.affinity_cpus = 64;
  probe.address_space_limit = std::numeric_limits<std::uint64_t>::max();
  probe.environment = [variables](const std::string& name) -> std::optional<std::string> {
    const auto it = variables.find(name);
    return it == variables.end() ? std::nullopt : std::optional<std::string>(it->second);
  };
  return probe;
}

TEST(MachineResources, MemAvailableWithoutOtherLimits) {
  const TempDir dir;
  const DetectedResources r = detect_resources(fake_node(dir));
  EXPECT_EQ(r.memory_bytes, 16 * kGiB);
  EXPECT_EQ(r.memory_source, "MemAvailable");
  EXPECT_EQ(r.workers, 64);
  EXPECT_EQ(r.workers_source, "affinity mask");
}

// Slurm under cgroup v1: the job's limit sits on an ancestor of the step's cgroup, whose own
// limit is v1's "unlimited" (2^63 - 1 rounded to a page).
TEST(MachineResources, CgroupV1LimitOfAnAncestorIsUsed) {
  const TempDir dir;
  const ResourceProbe probe = fake_node(dir);
  write(dir.path() / "proc/self/cgroup", "12:cpuset:/slurm/uid_1/job_5/step_0\n4:memory:/slurm/uid_1/job_5/step_0\n");
  const auto job = dir.path() / "cgroup/memory/slurm/uid_1/job_5";
  write(job / "memory.limit_in_bytes", std::to_string(3 * kGiB) + "\n");
  write(job / "memory.usage_in_bytes", std::to_string(kGiB) + "\n");
  write(job / "step_0/memory.limit_in_bytes", "9223372036854771712\n");
  write(job / "step_0/memory.usage_in_bytes", "1000\n");
  const DetectedResources r = detect_resources(probe);
  EXPECT_EQ(r.memory_bytes, 2 * kGiB);
  EXPECT_EQ(r.memory_source, "cgroup v1 memory.limit_in_bytes");
}

TEST(MachineResources, CgroupV2LimitIsUsed) {
  const TempDir dir;
  const ResourceProbe probe = fake_node(dir);
  write(dir.path() / "proc/self/cgroup", "0::/user.slice/job\n");
  write(dir.path() / "cgroup/user.slice/job/memory.max", std::to_string(5 * kGiB) + "\n");
  write(dir.path() / "cgroup/user.slice/job/memory.current", std::to_string(kGiB) + "\n");
  write(dir.path() / "cgroup/user.slice/memory.max", "max\n");
  const DetectedResources r = detect_resources(probe);
  EXPECT_EQ(r.memory_bytes, 4 * kGiB);
  EXPECT_EQ(r.memory_source, "cgroup v2 memory.max");
}

TEST(MachineResources, SlurmJobMemoryAndCpusPerTask) {
  const TempDir dir;
  const DetectedResources node =
      detect_resources(fake_node(dir, {{"SLURM_MEM_PER_NODE", "2048"}, {"SLURM_CPUS_PER_TASK", "2"}}));
  EXPECT_EQ(node.memory_bytes, 2 * kGiB - 102400ull * 1024);  // less the resident size
  EXPECT_EQ(node.memory_source, "SLURM_MEM_PER_NODE");
  EXPECT_EQ(node.workers, 2);
  EXPECT_EQ(node.workers_source, "SLURM_CPUS_PER_TASK");
  const DetectedResources per_cpu =
      detect_resources(fake_node(dir, {{"SLURM_MEM_PER_CPU", "1024"}, {"SLURM_CPUS_PER_TASK", "3"}}));
  EXPECT_EQ(per_cpu.memory_bytes, 3 * kGiB - 102400ull * 1024);
  EXPECT_EQ(per_cpu.memory_source, "SLURM_MEM_PER_CPU");
  // Garbage in a variable is no limit, not a crash.
  const DetectedResources garbage = detect_resources(fake_node(dir, {{"SLURM_MEM_PER_NODE", "12G"}, {"SLURM_CPUS_PER_TASK", "x"}}));
  EXPECT_EQ(garbage.memory_source, "MemAvailable");
  EXPECT_EQ(garbage.workers, 64);
}

// ulimit -v: what is left of the address space is what the run may still map.
TEST(MachineResources, AddressSpaceLimitLessTheMappedSize) {
  const TempDir dir;
  ResourceProbe probe = fake_node(dir);
  probe.address_space_limit = 4 * kGiB;
  const DetectedResources r = detect_resources(probe);
  EXPECT_EQ(r.memory_bytes, 3 * kGiB);  // VmSize 1 GiB
  EXPECT_EQ(r.memory_source, "RLIMIT_AS");
}

// The real probe counts the affinity mask (taskset), not the machine's cores.
TEST(MachineResources, RealProbeCountsTheAffinityMask) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const char* slurm = std::getenv("SLURM_CPUS_PER_TASK");
  const DetectedResources r = detect_resources();
  if (slurm == nullptr) {
    EXPECT_EQ(r.workers, CPU_COUNT(&set));
  }
  EXPECT_GT(r.memory_bytes, 0u);
}

}  // namespace
}  // namespace sloshfem
