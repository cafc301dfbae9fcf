// Under `taskset -c 0` a sweep runs one worker and says so (issue 29): the sweep's shard.json
// `resources` and results.json software.resources record the workers and memory the run found, and
// their sources.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli_harness.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

using namespace test_support;

TEST(ResourcesCli, OneCpuInTheAffinityMaskIsOneWorker) {
  const TempDir dir;
  const std::string tank = dir.write("box.yaml",
                                     "tank: {shape: box, size: [1, 0.6, 0.5]}\nfill: {fraction: 0.5}\n"
                                     "liquid: {density: 1000}\nmesh: {size: 0.25}\nanalysis: {modes: 4, method: 3d}\n");
  const std::string sweep = "taskset -c 0 " + shell_quote(binary()) + " sweep " + shell_quote(tank) +
                            " --fill 0.4:0.5:0.1 --quiet --out " + shell_quote(dir.file("sweep"));
  ASSERT_EQ(run_shell(sweep), 0);
  const auto s = nlohmann::json::parse(slurp(dir.file("sweep/shard.json")));
  EXPECT_EQ(s["resources"]["workers"], 1);
  EXPECT_EQ(s["resources"]["workers_used"], 1);
  EXPECT_EQ(s["resources"]["workers_source"], "affinity mask");
  EXPECT_GT(s["resources"]["memory_bytes"].get<double>(), 0);
  const std::string mesh = "taskset -c 0 " + shell_quote(binary()) + " mesh " + shell_quote(tank) + " --quiet --out " +
                           shell_quote(dir.file("mesh"));
  ASSERT_EQ(run_shell(mesh), 0);
  const auto r = nlohmann::json::parse(slurp(dir.file("mesh/results.json")));
  EXPECT_EQ(r["software"]["resources"]["workers"], 1);
  EXPECT_FALSE(r["software"]["resources"]["memory_source"].get<std::string>().empty());
}

}  // namespace
}  // namespace sloshfem
