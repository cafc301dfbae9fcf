// The BLAS that CHOLMOD and the eigen-solver call must be OpenBLAS: ATLAS (pulled in by the -dev
// packages) factorises about 3x slower and the reference BLAS slower still. bootstrap installs
// OpenBLAS, so its absence is a failure too.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "tests/temp_dir.hpp"
#include "tests/cli_harness.hpp"

namespace {

const char* kOpenBlas = "/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3";

std::string command_output(const std::string& command) {
  std::string text;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return text;
  std::array<char, 256> buffer{};
  while (fgets(buffer.data(), int(buffer.size()), pipe) != nullptr) text += buffer.data();
  pclose(pipe);
  return text;
}

TEST(Blas, OpenBlasIsInstalled) {
  EXPECT_TRUE(std::filesystem::exists(kOpenBlas)) << kOpenBlas << " is missing: run tools/bootstrap.sh";
}

TEST(Blas, TheExecutableReportsOpenBlas) {
  const std::string bin = sloshfem::test_support::binary();
  const std::string version = command_output("'" + std::string(bin) + "' --version");
  EXPECT_NE(version.find("BLAS: OpenBLAS"), std::string::npos) << version;
  EXPECT_EQ(version.find("atlas"), std::string::npos) << version;
}

// sloshfem runs each analysis's coarse error-estimate solve beside the fine one, so by default
// OpenBLAS gets one thread per two cores; a count fixed in the environment wins.
TEST(Blas, ThreadCountIsHalfTheCoresUnlessTheEnvironmentFixesIt) {
  const std::string bin = sloshfem::test_support::binary();
  const std::string quiet_env = "env -u OPENBLAS_NUM_THREADS -u GOTO_NUM_THREADS -u OMP_NUM_THREADS ";
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const std::string expected = "OpenBLAS, " + std::to_string(std::max(1, cores / 2)) + " threads";
  const std::string by_default = command_output(quiet_env + "'" + bin + "' --version");
  EXPECT_NE(by_default.find(expected), std::string::npos) << by_default;
  const std::string fixed = command_output(quiet_env + "OPENBLAS_NUM_THREADS=2 '" + bin + "' --version");
  EXPECT_NE(fixed.find("OpenBLAS, 2 threads"), std::string::npos) << fixed;
}

// The factorisation of a single-tank command runs alone (after the coarse error-estimate solve), so
// it gets every core; the count goes back afterwards, and a count fixed in the environment wins.
// A tank with internals does not wait for its slow coarse solve and keeps the default count.
TEST(Blas, TheFactorisationUsesEveryCoreUnlessTheEnvironmentFixesTheCount) {
  const std::string bin = sloshfem::test_support::binary();
  const sloshfem::test_support::TempDir dir("blas_factor");
  const std::string tank = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/box.yaml";
  const std::string quiet_env = "env -u OPENBLAS_NUM_THREADS -u GOTO_NUM_THREADS -u OMP_NUM_THREADS ";
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const auto run = [&](const std::string& env, const std::string& out) {
    const std::string command = quiet_env + env + " '" + bin + "' modes '" + tank + "' --size 0.25 --modes 3 --out '" +
                                dir.file(out) + "' --quiet";
    EXPECT_EQ(std::system(command.c_str()), 0) << command;
    std::ifstream file(dir.file(out) + "/results.json");
    return nlohmann::json::parse(file);
  };
  const nlohmann::json by_default = run("", "default");
  EXPECT_EQ(by_default["modal_solver"]["factor_blas_threads"].get<int>(), cores);
  EXPECT_EQ(by_default["software"]["blas"]["threads"].get<int>(), std::max(1, cores / 2));
  const nlohmann::json fixed = run("OPENBLAS_NUM_THREADS=1", "fixed");
  EXPECT_EQ(fixed["modal_solver"]["factor_blas_threads"].get<int>(), 1);
  EXPECT_EQ(fixed["software"]["blas"]["threads"].get<int>(), 1);
  const std::string baffled = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/baffled_cylinder.yaml";
  const std::string command = quiet_env + "'" + bin + "' modes '" + baffled + "' --method 3d --size 0.5 --modes 2 --out '" +
                              dir.file("internals") + "' --quiet";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream file(dir.file("internals") + "/results.json");
  const nlohmann::json internals = nlohmann::json::parse(file);
  EXPECT_EQ(internals["modal_solver"]["factor_blas_threads"].get<int>(), std::max(1, cores / 2));
}

}  // namespace
