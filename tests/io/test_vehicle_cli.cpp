// `sloshfem vehicle`, sharded runs and `sloshfem merge` through the executable ($SLOSHFEM_BIN),
// on coarse meshes (issue 17 acceptance):
//  (a) the bundled data/vehicles/upper_stage.yaml (a capsule and a sphere): the nominal run writes
//      the vehicle outputs, and its 5-point burn schedule gives 5 rows with the per-tank columns
//      (damping estimates included), whose MATLAB/Octave lookup tables (sloshfem_model.m, read
//      in octave-cli) equal schedule.csv cell for cell;
//  (b) a sweep cut into 3 shards run as separate processes, then merged, gives the same sweep.csv,
//      sweep.json and sweep_report.html bytes as the unsharded sweep; a missing or duplicated
//      shard and shards of another input are refused with exit 2;
//  (c) restart: a rerun keeps the complete level files and recomputes a truncated one;
//  (d) a sharded burn schedule merged equals the unsharded one.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/export_test_support.hpp"
#include "tests/temp_dir.hpp"
#include "tests/cli_harness.hpp"

namespace {

using TempDir = sloshfem::test_support::TempDir;
using sloshfem::test_support::binary;
namespace fs = std::filesystem;

int run(const std::string& arguments) {
  const std::string command = "'" + binary() + "' " + arguments + " --quiet 2>/dev/null";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string source(const std::string& relative) { return std::string(SLOSHFEM_SOURCE_DIR) + "/" + relative; }

// Runs the three shards of `arguments` at once, as a job array would, into DIR/shard<K>.
void run_shards(const std::string& arguments, const TempDir& dir) {
  std::vector<std::thread> jobs;
  std::vector<int> codes(3, -1);
  for (int k = 1; k <= 3; ++k)
    jobs.emplace_back([&, k] {
      codes[k - 1] = run(arguments + " --shard " + std::to_string(k) + "/3 --out '" + dir.file("shard" + std::to_string(k)) + "'");
    });
  for (auto& j : jobs) j.join();
  for (int k = 0; k < 3; ++k) ASSERT_EQ(codes[k], 0) << "shard " << k + 1;
}

std::string shard_dirs(const TempDir& dir, const std::vector<int>& shards) {
  std::string out;
  for (int k : shards) out += " '" + dir.file("shard" + std::to_string(k)) + "'";
  return out;
}

TEST(VehicleCli, BundledExampleNominalAndSchedule) {
  ASSERT_FALSE(binary().empty()) << "set SLOSHFEM_BIN to the sloshfem executable";
  TempDir dir("vehicle_cli");
  const std::string vehicle = "'" + source("data/vehicles/upper_stage.yaml") + "' --size 0.35 --modes 4";
  ASSERT_EQ(run("vehicle " + vehicle + " --out '" + dir.file("nominal") + "'"), 0);
  std::ifstream in(dir.file("nominal/results.json"));
  const nlohmann::json results = nlohmann::json::parse(in);
  EXPECT_EQ(results["schema"], "sloshfem.vehicle/1");
  ASSERT_EQ(results["tanks"].size(), 2u);
  EXPECT_EQ(results["tanks"][1]["name"], "hydrazine");
  const auto& modes = results["vehicle"]["coupled_modes"];
  EXPECT_EQ(modes.size(), results["vehicle"]["reduced_model"]["dof_names"].size());
  for (const char* f : {"vehicle_report.html", "dynamic_mass.csv", "state_space_A.csv", "coupled_modes.csv",
                        "equivalent_lox_pendulum.csv", "equivalent_hydrazine_spring_mass.csv"})
    EXPECT_TRUE(fs::exists(dir.file(std::string("nominal/") + f))) << f;

  ASSERT_EQ(run("vehicle " + vehicle + " --schedule --out '" + dir.file("schedule") + "'"), 0);
  std::ifstream sin(dir.file("schedule/schedule.json"));
  const nlohmann::json schedule = nlohmann::json::parse(sin);
  const auto& columns = schedule["columns"];
  ASSERT_EQ(columns["time"]["values"].size(), 5u);
  for (const char* c : {"lox.lateral_mode1_frequency", "hydrazine.slosh_mass1", "lox.fill_fraction",
                        "vehicle.coupled_frequency1", "vehicle.liquid_mass"})
    ASSERT_TRUE(columns.contains(c)) << c;
  // The tanks drain along the schedule.
  const auto& mass = columns["vehicle.liquid_mass"]["values"];
  for (std::size_t i = 1; i < mass.size(); ++i) EXPECT_LT(mass[i].get<double>(), mass[i - 1].get<double>());
  for (const auto& f : columns["lox.lateral_mode1_frequency"]["values"]) EXPECT_TRUE(f.is_number());
  EXPECT_TRUE(fs::exists(dir.file("schedule/schedule.csv")));
  EXPECT_NE(bytes(dir.file("schedule/schedule_report.html")).find("<svg"), std::string::npos);

  // The lookup tables of sloshfem_model.m in Octave: every cell of schedule.csv, damping included.
  namespace ex = sloshfem::export_test;
  ASSERT_TRUE(fs::exists(ex::kOctave)) << ex::kOctave << " is missing: tools/bootstrap.sh installs Debian's octave";
  const std::string out = dir.file("schedule");
  for (const std::string tank : {"lox.", "hydrazine."}) ex::expect_damping_columns(out + "/schedule.csv", tank);
  ex::expect_octave_tables_equal_csv(dir, out, "schedule.csv", "schedule");
  int status = 0;
  const std::string octave_log = ex::octave(dir,
                                            "run('" + out + "/sloshfem_model.m');\n"
                                            "fprintf('times %d\\n', numel(schedule.time));\n"
                                            "fprintf('zeta_at_60 %.17g\\n', interp1(schedule.time, "
                                            "schedule.lox.lateral_mode1_zeta_estimate, 60));\n",
                                            status);
  ASSERT_EQ(status, 0) << octave_log;
  EXPECT_NE(octave_log.find("times 5"), std::string::npos) << octave_log;
  const auto table = ex::read_csv_columns(out + "/schedule.csv");
  const std::size_t at = octave_log.find("zeta_at_60 ");
  ASSERT_NE(at, std::string::npos) << octave_log;
  EXPECT_NEAR(std::stod(octave_log.substr(at + 11)), std::stod(table.at("lox.lateral_mode1_zeta_estimate [-]").at(1)),
              1e-12);
}

TEST(VehicleCli, ShardedSweepMergesToTheUnshardedOne) {
  ASSERT_FALSE(binary().empty());
  TempDir dir("sweep_shards");
  const std::string sweep = "sweep '" + source("data/tanks/box.yaml") + "' --fill 0.3:0.6:0.1 --by height --size 0.25 --modes 4";
  ASSERT_EQ(run(sweep + " --out '" + dir.file("whole") + "'"), 0);
  run_shards(sweep, dir);
  EXPECT_FALSE(fs::exists(dir.file("shard1/sweep.csv"))) << "a shard writes level files, not tables";
  ASSERT_EQ(run("merge" + shard_dirs(dir, {2, 3, 1}) + " --out '" + dir.file("merged") + "'"), 0);
  for (const char* f : {"sweep.csv", "sweep.json", "sweep_report.html"})
    EXPECT_EQ(bytes(dir.file(std::string("merged/") + f)), bytes(dir.file(std::string("whole/") + f))) << f;

  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 3}) + " --out '" + dir.file("bad") + "'"), 2) << "shard 2 missing";
  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 2, 2, 3}) + " --out '" + dir.file("bad") + "'"), 2) << "duplicate";
  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 2}) + " '" + dir.file("whole") + "' --out '" + dir.file("bad") + "'"), 2)
      << "a shard of another shard count";
  fs::remove(dir.file("shard3/levels/level_00002.json"));
  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 2, 3}) + " --out '" + dir.file("bad") + "'"), 2) << "level missing";
  EXPECT_FALSE(fs::exists(dir.file("bad/sweep.csv")));
  // Same shard count, other input (another fill range): refused by the input hash.
  const std::string other = "sweep '" + source("data/tanks/box.yaml") + "' --fill 0.3:0.6:0.1 --by height --size 0.25 --modes 3";
  ASSERT_EQ(run(other + " --shard 3/3 --out '" + dir.file("other3") + "'"), 0);
  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 2}) + " '" + dir.file("other3") + "' --out '" + dir.file("bad") + "'"), 2);
}

TEST(VehicleCli, RerunSkipsCompleteLevels) {
  ASSERT_FALSE(binary().empty());
  TempDir dir("sweep_restart");
  const std::string sweep = "sweep '" + source("data/tanks/box.yaml") + "' --fill 0.3:0.5:0.1 --by height --size 0.25 --modes 3 --out '" +
                            dir.file("run") + "'";
  ASSERT_EQ(run(sweep), 0);
  const fs::path kept = dir.file("run/levels/level_00000.json"), broken = dir.file("run/levels/level_00001.json");
  const std::string tables = bytes(dir.file("run/sweep.csv")), level1 = bytes(broken);
  const auto kept_time = fs::last_write_time(kept);
  std::ofstream(broken, std::ios::trunc) << level1.substr(0, level1.size() / 2);  // a run killed mid-write
  ASSERT_EQ(run(sweep), 0);
  EXPECT_EQ(fs::last_write_time(kept), kept_time) << "a complete level is not recomputed";
  EXPECT_EQ(bytes(broken), level1) << "an incomplete level is recomputed";
  EXPECT_EQ(bytes(dir.file("run/sweep.csv")), tables);
}

TEST(VehicleCli, ShardedScheduleMergesToTheUnshardedOne) {
  ASSERT_FALSE(binary().empty());
  TempDir dir("schedule_shards");
  const std::string box = "{tank: {shape: box, size: [1.0, 0.6, 0.8]}, liquid: {density: 1000}, mesh: {size: 0.15, order: 1}, "
                          "analysis: {modes: 3}}";
  const std::string vehicle = dir.write(
      "v.yaml", "body: {mass: 50, cg: [0, 0, 0.3], inertia: [[20, 0, 0], [0, 30, 0], [0, 0, 25]]}\n"
                "acceleration: [0, 0, -9.81]\n"
                "tanks:\n"
                "  - {name: a, tank: " + box + ", position: [1, 0, 0], fill: {height: 0.4}}\n"
                "  - {name: b, tank: " + box + ", position: [-2, 0.5, 0], axis: [0, 0, 1], fill: {fraction: 0.5}}\n"
                "schedule:\n"
                "  - {time: 0, fill: {a: {height: 0.5}, b: {fraction: 0.6}}}\n"
                "  - {time: 1, fill: {a: {height: 0.4}, b: {fraction: 0.5}}, acceleration: [0, 0, -12]}\n"
                "  - {time: 2, fill: {a: {height: 0.35}, b: {fraction: 0.4}}, acceleration: [0.5, 0, -14]}\n"
                "  - {time: 3, fill: {a: {height: 0.3}, b: {fraction: 0.3}}, acceleration: [0, 0, -16]}\n");
  const std::string args = "vehicle '" + vehicle + "' --schedule";
  ASSERT_EQ(run(args + " --out '" + dir.file("whole") + "'"), 0);
  run_shards(args, dir);
  ASSERT_EQ(run("merge" + shard_dirs(dir, {1, 2, 3}) + " --out '" + dir.file("merged") + "'"), 0);
  for (const char* f : {"schedule.csv", "schedule.json", "schedule_report.html"})
    EXPECT_EQ(bytes(dir.file(std::string("merged/") + f)), bytes(dir.file(std::string("whole/") + f))) << f;
  EXPECT_EQ(run("merge" + shard_dirs(dir, {1, 2}) + " --out '" + dir.file("bad") + "'"), 2);
}

}  // namespace
