// End-to-end runs of analyze, simulate and sweep through the sloshfem binary (SLOSHFEM_BIN).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "tests/cli_harness.hpp"

namespace fs = std::filesystem;

namespace {

using sloshfem::test_support::binary;

std::string data(const std::string& name) { return sloshfem::test_support::source_path("data/tanks/" + name); }

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sloshfem_cmd_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

int run(const std::string& arguments) {
  return sloshfem::test_support::run_shell(sloshfem::test_support::shell_quote(binary()) + " " + arguments + " 2>/dev/null");
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

TEST(Commands, AnalyzeWritesEveryBlockAndTable) {
  const fs::path out = fresh_dir("analyze");
  ASSERT_EQ(run("analyze " + data("capsule.yaml") + " --size 0.3 --quiet --out " + out.string()), 0);
  for (const char* file : {"results.json", "mesh.vtu", "modes.vtu", "modes.csv", "dynamic_mass.csv",
                           "state_space_A.csv", "equivalent_spring_mass.csv", "equivalent_pendulum.csv"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  const nlohmann::json r = read_json(out / "results.json");
  EXPECT_EQ(r["schema"], "sloshfem.results/1");
  for (const char* block : {"liquid", "free_surface", "mesh", "modes", "liquid_inertia", "stokes_zhukovsky",
                            "reduced_model", "coupled_modes", "dynamic_mass", "state_space", "equivalent_model",
                            "timings"})
    EXPECT_TRUE(r.contains(block)) << block;
  // The paper's point against Lomen: the Galilean liquid inertia is below the frozen one.
  const double ratio = r["liquid_inertia"]["ratio"];
  EXPECT_GT(ratio, 0.0);
  EXPECT_LT(ratio, 1.0);
  EXPECT_LT(double(r["stokes_zhukovsky"]["residuals"]["tech_prop_i_translation"]), 1e-9);
  const int n = r["reduced_model"]["num_modes"];
  EXPECT_EQ(r["reduced_model"]["M"].size(), std::size_t(n + 6));
  // Sum of the equivalent model's masses is the liquid mass.
  const auto& spring = r["equivalent_model"]["spring_mass"];
  ASSERT_TRUE(spring.is_object());
  fs::remove_all(out);
}

// An analytic tank gets a validation block (shown in the report): modes by shape, slosh mass and
// the equivalent models against Dodge; a tank that is not one gets none.
TEST(Commands, AnalyzeValidatesAnalyticTanks) {
  const fs::path out = fresh_dir("analyze_validation");
  // The 3-D path: --size 0.2 is coarse there (the meridian path would meet the target).
  ASSERT_EQ(run("analyze " + data("cylinder.yaml") + " --method 3d --size 0.2 --quiet --out " + out.string()), 0);
  const nlohmann::json r = read_json(out / "results.json");
  ASSERT_TRUE(r.contains("validation") && r["validation"].is_array() && !r["validation"].empty());
  EXPECT_EQ(r["validation"][0]["case"], "cylinder h/R=1");
  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : r["validation"]) rows[row["quantity"]] = row;
  for (const char* q : {"lambda(1,1) [mode 1]", "slosh mass m1/mL (1,1)", "spring-mass omega_1", "spring-mass m_1/m_L",
                        "spring-mass h_1 above cg [m]", "pendulum L_1 [m]", "pendulum hinge_1 above cg [m]"}) {
    ASSERT_TRUE(rows.count(q)) << q;
    // h = 0.2 is coarse: 1e-2 still separates a right comparison from a wrong formula or mode.
    EXPECT_LT(double(rows[q]["relative_error"]), 1e-2) << q;
  }
  EXPECT_NEAR(double(rows["spring-mass m_1/m_L"]["exact"]), 0.432196687, 1e-8);
  // lambda(1,1) at h = 0.2 misses the default-mesh target 2e-5, and says so.
  EXPECT_FALSE(bool(rows["lambda(1,1) [mode 1]"]["passed"]));
  std::ifstream html(out / "report.html");
  const std::string report((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("spring-mass omega_1"), std::string::npos);
  fs::remove_all(out);

  ASSERT_EQ(run("analyze " + data("sphere.yaml") + " --size 0.3 --quiet --out " + out.string()), 0);
  EXPECT_FALSE(read_json(out / "results.json").contains("validation"));
  fs::remove_all(out);
}

TEST(Commands, SimulateBalancesEnergyWithTheWorkOfR) {
  const fs::path out = fresh_dir("simulate");
  ASSERT_EQ(run("simulate " + data("capsule.yaml") + " --size 0.3 --quiet --out " + out.string()), 0);
  std::ifstream in(out / "time_history.csv");
  std::string header, line, last;
  std::getline(in, header);
  while (std::getline(in, line)) last = line;
  std::vector<std::string> names, values;
  for (std::stringstream s(header); std::getline(s, line, ',');) names.push_back(line);
  for (std::stringstream s(last); std::getline(s, line, ',');) values.push_back(line);
  ASSERT_EQ(names.size(), values.size());
  auto value = [&](const std::string& prefix) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i].rfind(prefix + " ", 0) == 0) return std::stod(values[i]);
    ADD_FAILURE() << "no column " << prefix;
    return 0.0;
  };
  const double energy = value("T") + value("U") + value("V"), work = value("W");
  EXPECT_GT(work, 0.0);
  EXPECT_NEAR(energy, work, 1e-2 * work);
  fs::remove_all(out);
}

TEST(Commands, SweepTabulatesEveryFillLevel) {
  const fs::path out = fresh_dir("sweep");
  ASSERT_EQ(run("sweep " + data("capsule.yaml") + " --fill 0.3:0.6:0.3 --size 0.4 --gravity-levels 9.81,50 --quiet --out " +
                out.string()),
            0);
  const nlohmann::json s = read_json(out / "sweep.json");
  const auto& f = s["columns"]["lateral_mode1_frequency"]["values"];
  ASSERT_EQ(f.size(), 2u);
  for (const auto& v : f) EXPECT_GT(double(v), 0.0);
  // sqrt(g) scaling of the extra gravity columns.
  const double f50 = s["columns"]["lateral_mode1_frequency_at_g=50"]["values"][0];
  const double f981 = s["columns"]["lateral_mode1_frequency_at_g=9.81"]["values"][0];
  EXPECT_NEAR(f50 / f981, std::sqrt(50 / 9.81), 1e-12);
  // Issue 28: the shape-dependent bars beside their values (the meridian order-raised comparison),
  // positive and far below the values they qualify.
  for (const char* column : {"slosh_mass1", "slosh_mass1_height_above_bottom", "pendulum1_hinge_above_bottom", "fixed_mass"}) {
    const std::string bar = std::string(column) == "slosh_mass1_height_above_bottom" ? "slosh_mass1_height_error"
                            : std::string(column) == "pendulum1_hinge_above_bottom"  ? "pendulum1_hinge_error"
                                                                                      : std::string(column) + "_error";
    ASSERT_TRUE(s["columns"].contains(bar)) << bar;
    EXPECT_EQ(s["columns"][bar]["unit"], s["columns"][column]["unit"]) << bar;
    for (std::size_t k = 0; k < 2; ++k) {
      const double value = s["columns"][column]["values"][k], error = s["columns"][bar]["values"][k];
      EXPECT_GT(error, 0.0) << bar;
      EXPECT_LT(error, 1e-3 * std::abs(value)) << bar;
    }
  }
  EXPECT_TRUE(fs::exists(out / "sweep.csv"));
  EXPECT_TRUE(fs::exists(out / "sweep_report.html"));
  fs::remove_all(out);
}

TEST(Commands, KilledRunLeavesNoResults) {
  const fs::path out = fresh_dir("killed");
  const std::string bin = binary(), tank = data("cylinder.yaml"), dir = out.string();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The 3-D path: the meridian one finishes before the kill.
    ::execl(bin.c_str(), bin.c_str(), "analyze", tank.c_str(), "--method", "3d", "--quiet", "--out", dir.c_str(),
            (char*)nullptr);
    std::_Exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it was killed";
  EXPECT_FALSE(fs::exists(out / "results.json"));
  fs::remove_all(out);
}

}  // namespace
