// Runs that cannot fit in memory are refused before any work, with exit 2 and one line naming the
// setting that drives the need (issue: memory guard), instead of being killed by the OOM killer.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "io/pipeline/memory_guard.hpp"
#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string output;
};

// Runs sloshfem with `arguments`, stderr captured; exit status.
Outcome run(const std::string& arguments) {
  const std::string bin = sloshfem::test_support::binary();
  Outcome r;
  FILE* pipe = popen(("'" + bin + "' " + arguments + " 2>&1").c_str(), "r");
  std::array<char, 512> buffer{};
  while (fgets(buffer.data(), int(buffer.size()), pipe) != nullptr) r.output += buffer.data();
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// The guard estimates the 3-D mesh: runs that must reach it pass --method 3d (the cylinder takes
// the meridian path under auto).
const std::string kTank = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/cylinder.yaml";

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sloshfem_memory_" + name + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TEST(MemoryGuard, ATinyMeshSizeIsRefusedBeforeMeshing) {
  // --size 0.004 on a 1 m cylinder: about 2e8 tetrahedra, far more than 24 GB.
  const fs::path out = fresh("size");
  const Outcome r = run("modes '" + kTank + "' --method 3d --size 0.004 --out '" + out.string() + "' --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("mesh.size: 0.004 needs about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("before meshing"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(out / "results.json"));
}

// The meridian path has its own guard: before it, --size 0.0002 on the cylinder (about 6e7
// triangles) ran into bad_alloc after minutes, and --size 0.004 meshed 313k triangles past any
// --max-memory.
TEST(MemoryGuard, AMeridianMeshThatCannotFitIsRefusedBeforeMeshing) {
  const fs::path out = fresh("meridian");
  for (const std::string& arguments : {std::string("--size 0.0002"), std::string("--size 0.004 --max-memory 200M")}) {
    const Outcome r = run("modes '" + kTank + "' " + arguments + " --out '" + out.string() + "' --quiet");
    EXPECT_EQ(r.status, 2) << arguments << ": " << r.output;
    EXPECT_NE(r.output.find("meridian triangles"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("before meshing"), std::string::npos) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out / "results.json"));
  }
  const Outcome fits = run("modes '" + kTank + "' --max-memory 100M --out '" + out.string() + "' --quiet");
  EXPECT_EQ(fits.status, 0) << fits.output;
  fs::remove_all(out);
}

// The mode shapes on the meridian path's picture mesh count: 900 modes on the half-full sphere
// peaked at 1.38 GB, and the guard, which counted the section only (about 60 MB), let them run
// past --max-memory 400M for over a minute.
TEST(MemoryGuard, ManyMeridianModesAreRefusedBeforeTheEigenSolves) {
  const std::string sphere = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/sphere.yaml";
  const fs::path out = fresh("meridian_modes");
  const Outcome r = run("modes '" + sphere + "' --modes 900 --max-memory 400M --time-limit 100000 --out '" +
                        out.string() + "' --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--modes: 900 modes need about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("picture mesh"), std::string::npos) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
  EXPECT_FALSE(fs::exists(out / "results.json"));
  const Outcome fits = run("modes '" + sphere + "' --modes 20 --max-memory 400M --out '" + out.string() + "' --quiet");
  EXPECT_EQ(fits.status, 0) << fits.output;
  fs::remove_all(out);
}

TEST(MemoryGuard, MaxMemoryNamesTheAccuracy) {
  const Outcome r = run("modes '" + kTank + "' --method 3d --accuracy 1e-6 --max-memory 64M --out '" +
                        fresh("acc").string() + "' --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("mesh.accuracy: 1e-06"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of --max-memory"), std::string::npos) << r.output;
}

TEST(MemoryGuard, AModeCountThatDrivesTheNeedNamesAnalysisModes) {
  // 1000 modes of the default mesh: about 1.4 GB of dense mode blocks, where 10 modes need 0.3 GB.
  const Outcome r = run("modes '" + kTank + "' --method 3d --modes 1000 --max-memory 1G --out '" +
                        fresh("modes").string() + "' --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.modes: 1000 needs about"), std::string::npos) << r.output;
}

TEST(MemoryGuard, ABaffledTankIsRefusedBeforeMeshing) {
  // The refinement near the rings makes about 49 000 tetrahedra (74 000 P2 dofs, 413 MB predicted);
  // without it the estimate was 7 000 tetrahedra and the tank meshed in 12 s under this limit.
  const std::string tank = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/baffled_cylinder.yaml";
  const fs::path out = fresh("baffled");
  const Outcome r = run("mesh '" + tank + "' --method 3d --max-memory 200M --out '" + out.string() + "' --quiet");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("mesh.accuracy: 0.001 needs about"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("before meshing"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("of --max-memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "mesh.vtu"));
}

TEST(MemoryGuard, BadMaxMemoryValuesAreRefused) {
  for (const char* value : {"abc", "-4G", "0", "4X", ""}) {
    const Outcome r = run("mesh '" + kTank + "' --max-memory '" + std::string(value) + "' --quiet");
    EXPECT_EQ(r.status, 2) << value << ": " << r.output;
    EXPECT_NE(r.output.find("--max-memory"), std::string::npos) << r.output;
  }
}

TEST(MemoryGuard, MemorySizesParse) {
  EXPECT_EQ(sloshfem::parse_memory_size("m", "512M"), 512ull << 20);
  EXPECT_EQ(sloshfem::parse_memory_size("m", "4G"), 4ull << 30);
  EXPECT_EQ(sloshfem::parse_memory_size("m", "1.5k"), 1536ull);
  EXPECT_EQ(sloshfem::parse_memory_size("m", "1000"), 1000ull);
  EXPECT_GT(sloshfem::available_memory_bytes(), 0ull);
}

}  // namespace
