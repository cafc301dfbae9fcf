// Hardened command line and outputs (issue 14, docs/hardening.md), through the executable: bad
// inputs refused before meshing, --out checked before computing, the output-directory contract
// (staging, no link followed, kill -9, stale files, lock), schema-valid output of a full tank,
// and identical results.json for identical input.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli_harness.hpp"
#include "tests/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sloshfem::test_support::binary;
using sloshfem::test_support::shell_quote;
using sloshfem::test_support::slurp;
using nlohmann::json;
using TempDir = sloshfem::test_support::TempDir;

const std::string kSourceDir = SLOSHFEM_SOURCE_DIR;
const std::string kSphere = kSourceDir + "/data/tanks/sphere.yaml";
const std::string kCylinder = kSourceDir + "/data/tanks/cylinder.yaml";

struct Outcome {
  int code = -1;
  std::string err;
  double seconds = 0;
};

Outcome run(const std::vector<std::string>& args, const TempDir& scratch) {
  std::string command = shell_quote(binary());
  for (const auto& a : args) command += " " + shell_quote(a);
  const std::string err = scratch.file(".stderr");
  command += " >/dev/null 2>" + shell_quote(err) + " </dev/null";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());
  Outcome r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

// Names in `dir` that are not hidden (the files a user sees as results).
std::vector<std::string> visible_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().front() != '.') names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Hardening : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(fs::exists(binary())) << "set SLOSHFEM_BIN to the sloshfem executable"; }

  // A refused input: exit 2, one line on stderr holding every needle, within a second.
  void expect_refused(const std::vector<std::string>& args, const std::vector<std::string>& needles) {
    const Outcome r = run(args, tmp);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    for (const auto& needle : needles) EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_LT(r.seconds, 1.5) << r.err;
  }

  std::string tank(const std::string& name, const std::string& yaml) { return tmp.write(name, yaml); }
  TempDir tmp;
};

TEST_F(Hardening, BadOutputDirectoryIsRefusedBeforeComputing) {
  const std::string file = tmp.write("a_file", "x");
  expect_refused({"mesh", kCylinder, "--out", "", "--quiet"}, {"command line: --out: the directory name is empty"});
  expect_refused({"mesh", kCylinder, "--out", file, "--quiet"}, {file + ": exists and is not a directory"});
  expect_refused({"mesh", kCylinder, "--out", "/proc/x", "--quiet"}, {"/proc/x: cannot create the output directory"});
}

TEST_F(Hardening, InputsDecidedBeforeMeshing) {
  // A layer thinner than the uniform mesh size is meshed in layers of prisms (fem/thin_layer.hpp,
  // issue 29) instead of being refused; a depth below the smallest supported length still is.
  EXPECT_EQ(run({"mesh", kCylinder, "--size", "0.25", "--fill-height", "0.1", "--out", tmp.file("o"), "--quiet"}, tmp).code, 0);
  expect_refused({"mesh", kCylinder, "--fill-fraction", "1e-12", "--out", tmp.file("o"), "--quiet"},
                 {"command line: --fill-fraction: 1e-12 gives a liquid depth of"});
  expect_refused({"mesh", kCylinder, "--fill-height", "3", "--out", tmp.file("o"), "--quiet"}, {"--fill-height"});
  expect_refused({"mesh", kCylinder, "--size", "0x10", "--quiet"}, {"command line: --size: '0x10' is not a number"});
  expect_refused({"mesh", kCylinder, "--modes", "1e300", "--quiet"}, {"command line: --modes: '1e300' is out of range"});
  expect_refused({"sweep", kCylinder, "--fill", "0.5:1.5:0.5", "--out", tmp.file("o"), "--quiet"},
                 {"command line: --fill: level 1.5 is outside (0, 1]", "--by fraction is the default"});
  expect_refused({"mesh",
                  tank("escape.yaml", "tank: {shape: \"cyl\\e]0;X\\a\\e[2J\", radius: 1, length: 1}\n"
                                      "fill: {height: 1}\nliquid: {density: 1000}\n"),
                  "--quiet"},
                 {"cyl\\x1b]0;X\\x07\\x1b[2J"});
  expect_refused({"simulate", tank("dt.yaml", "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n"
                                             "liquid: {density: 1000}\nsimulation: {time_step: 10, end_time: 1}\n"),
                  "--quiet"},
                 {"simulation.time_step: 10 is longer than end_time 1"});
  const Outcome r = run({"mesh", "/dev/zero", "--quiet"}, tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/dev/zero: cannot read tank file: not a regular file"), std::string::npos) << r.err;
}

TEST_F(Hardening, ModeCountBeyondTheMeshIsNamed) {
  // Far beyond the estimate of a 0.5 m mesh (about 43 free-surface dofs): refused before meshing
  // (on the 3-D path; `auto` would take these tanks of revolution to the meridian path).
  expect_refused({"modes", kSphere, "--method", "3d", "--size", "0.5", "--modes", "1000", "--out", tmp.file("o"),
                  "--quiet"},
                 {"command line: --modes: 1000 modes need 1002 free-surface unknowns, but the mesh of mesh.size 0.5 is "
                  "estimated to have about 43", "modes for this mesh"});
  expect_refused({"analyze", tank("many.yaml", "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 1}\n"
                                              "liquid: {density: 1000}\nanalysis: {modes: 900, method: 3d}\nmesh: {size: 0.5}\n"),
                  "--out", tmp.file("o"), "--quiet"},
                 {"many.yaml: analysis.modes: 900 modes need 902 free-surface unknowns"});
  // The mesh command solves no modes: the count is not held against its mesh.
  EXPECT_EQ(run({"mesh", kSphere, "--size", "0.5", "--modes", "1000", "--out", tmp.file("m"), "--quiet"}, tmp).code, 0);
}

// The mode count enters the time prediction before meshing (issue 29: --modes 1000 on the box ran
// for more than 300 s), and a flat ellipsoid is refused by its aspect ratio (1:1000 ones were still
// meshing after 120 s).
TEST_F(Hardening, ModeCountAndAspectRatioAreDecidedBeforeMeshing) {
  const std::string box = kSourceDir + "/data/tanks/box.yaml";
  expect_refused({"modes", box, "--modes", "1000", "--out", tmp.file("o"), "--quiet"},
                 {"command line: --modes: 1000 modes need about", "over the time budget of 600 s", "--time-limit"});
  expect_refused({"analyze", box, "--modes", "100", "--time-limit", "2", "--out", tmp.file("o"), "--quiet"},
                 {"over the time budget of 2 s"});
  expect_refused({"modes", tank("flat.yaml", "tank: {shape: ellipsoid, semi_axes: [1, 1, 0.001]}\n"
                                            "fill: {fraction: 0.5}\nliquid: {density: 1000}\n"),
                  "--out", tmp.file("o"), "--quiet"},
                 {"flat.yaml: tank.semi_axes: (1, 1, 0.001) has an aspect ratio of 1000"});
  // The meridian path predicts its time before meshing too (issue 29, row 49: 900 modes on the
  // sphere ran for 70 to 85 s, and nothing refused them up front under a smaller budget).
  // At P2: the bundled sphere's own order auto runs these 900 modes in about 15 s.
  expect_refused({"modes", kSphere, "--order", "2", "--modes", "900", "--time-limit", "20", "--out", tmp.file("o"), "--quiet"},
                 {"command line: --modes: 900 modes need about", "meridian triangles of order 2",
                  "azimuthal numbers, predicted", "over the time budget of 20 s"});
}

TEST_F(Hardening, FailedFineSolveDoesNotWaitForTheCoarseErrorEstimate) {
  // Above the mesh's free-surface dofs but within the estimate's margin: the exact count after
  // assembly refuses it. The error estimate's coarse analysis, started before meshing, is then
  // still meshing (it falls back to a finer mesh for 106 modes, seconds of work); cancelled, it
  // stops at its next check point, so the refusal follows the fine assembly at once. Progress is
  // on, so that its time stamps tell when the fine analysis reached the assembly.
  const Outcome r =
      run({"modes", kSphere, "--method", "3d", "--size", "0.5", "--modes", "100", "--out", tmp.file("o")}, tmp);
  EXPECT_EQ(r.code, 2) << r.err;
  const std::size_t last = r.err.rfind('\n', r.err.size() - 2);
  const std::string message = r.err.substr(last == std::string::npos ? 0 : last + 1);
  EXPECT_EQ(message.rfind("error: command line: --modes: 100 modes need more free-surface unknowns than this mesh "
                          "has", 0), 0u) << r.err;
  const std::size_t stamp = r.err.rfind("] assembly");
  ASSERT_NE(stamp, std::string::npos) << r.err;
  const double assembly_started = std::stod(r.err.substr(r.err.rfind('[', stamp) + 1));
  EXPECT_LT(r.seconds - assembly_started, 1.5) << "seconds from the fine assembly to the exit\n" << r.err;
  EXPECT_FALSE(fs::exists(tmp.file("o") + "/results.json"));
}

TEST_F(Hardening, MeridianModeCountIsNotLimitedByThePictureMesh) {
  // The revolved picture mesh has 577 free-surface nodes; the meridian solves reach 600 modes.
  const std::string axi = tank("axi.yaml", "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {height: 1}\n"
                                           "liquid: {density: 1000}\nanalysis: {method: axisymmetric}\n");
  const Outcome r = run({"modes", axi, "--modes", "600", "--out", tmp.file("o"), "--quiet"}, tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  // Every one of them carries an error estimate (the coarser meshes were short of families, and
  // their estimates were written as null). Other blocks may hold nulls (flow_regime's Bond number
  // without a surface tension).
  const json results = json::parse(slurp(fs::path(tmp.file("o")) / "results.json"));
  // 600, or 601 when the 600th mode is the first of a cos/sin pair (the last pair is completed).
  ASSERT_GE(results.at("modes").size(), 600u);
  ASSERT_LE(results.at("modes").size(), 601u);
  for (const json& mode : results.at("modes"))
    EXPECT_TRUE(mode.at("relative_error_estimate").is_number()) << "mode " << mode.at("index");
}

TEST_F(Hardening, FreeSurfaceNarrowerThanItsMeshIsRefusedBeforeMeshing) {
  // A nearly full horizontal cylinder: a strip about 0.07 m wide under a 0.5 m mesh.
  const std::string tanker = tank("tanker.yaml", "tank: {shape: cylinder, radius: 1, length: 2, axis: [1, 0, 0]}\n"
                                                 "fill: {fraction: 0.99999}\nliquid: {density: 1000}\n");
  expect_refused({"modes", tanker, "--size", "0.5", "--modes", "4", "--out", tmp.file("o"), "--quiet"},
                 {"tanker.yaml: fill.fraction: 0.99999 leaves a free surface about 0.068", "m wide",
                  "mesh.size 0.5", "of at most 0.27"});
  // A slot-like box 0.05 m wide.
  const std::string slot = tank("slot.yaml", "tank: {shape: box, size: [2, 0.05, 1]}\nfill: {height: 0.5}\n"
                                             "liquid: {density: 1000}\n");
  expect_refused({"modes", slot, "--size", "0.25", "--modes", "4", "--out", tmp.file("o"), "--quiet"},
                 {"slot.yaml: fill.height: 0.5 leaves a free surface about 0.04"});
  // Twice that width per edge length meshes and solves.
  EXPECT_EQ(run({"modes", slot, "--size", "0.1", "--modes", "4", "--out", tmp.file("o"), "--quiet"}, tmp).code, 0);
}

// Coarse meshes on strongly curved walls stopped with exit 3: a curved P2 element folded once its
// wall nodes were on the exact wall (a unit sphere filled to 0.9 at size 0.5; the bundled
// horizontal cylinder, R = 0.5, filled to 0.995, its free surface a strip of about two edges, at
// size 0.25), or a tetrahedron inverted when its vertices were snapped onto the wall, and then a
// wall node found no wetted wall point (the cylinder filled to 0.999 at size 0.5). The offending
// nodes now stop short of the wall, and results.json counts them.
TEST_F(Hardening, CoarseMeshesOnCurvedWallsSolveWithTheirShortfallCounted) {
  const std::string tanker = kSourceDir + "/data/tanks/horizontal_cylinder.yaml";
  const std::string sphere = tank("sphere.yaml", "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.5}\n"
                                                 "liquid: {density: 1000}\n");
  struct Case {
    std::string file, fraction, size, counter;
  };
  for (const Case& c : {Case{sphere, "0.9", "0.5", "partially_curved_wall_edges"},
                        Case{tanker, "0.995", "0.25", "partially_curved_wall_edges"},
                        Case{tanker, "0.999", "0.5", "partially_snapped_wall_vertices"}}) {
    const std::string out = tmp.file("o" + c.fraction + c.size);
    const Outcome r = run({"modes", c.file, "--fill-fraction", c.fraction, "--size", c.size, "--method", "3d",
                           "--modes", "4", "--out", out, "--quiet"},
                          tmp);
    ASSERT_EQ(r.code, 0) << c.file << " " << c.fraction << " " << c.size << ": " << r.err;
    const json results = json::parse(slurp(fs::path(out) / "results.json"));
    EXPECT_GT(results.at("mesh").at(c.counter).get<int>(), 0) << c.fraction << " " << c.size;
    for (const json& mode : results.at("modes")) EXPECT_GT(mode.at("lambda").get<double>(), 0.0);
  }
  // A mesh fine enough for the default accuracy needs neither.
  const std::string out = tmp.file("fine");
  ASSERT_EQ(run({"modes", sphere, "--method", "3d", "--modes", "4", "--out", out, "--quiet"}, tmp).code, 0);
  const json fine = json::parse(slurp(fs::path(out) / "results.json"));
  EXPECT_EQ(fine.at("mesh").at("partially_curved_wall_edges"), 0);
  EXPECT_EQ(fine.at("mesh").at("partially_snapped_wall_vertices"), 0);
}

TEST_F(Hardening, PlantedLinksAreNeverFollowed) {
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  const std::string victim = tmp.write("victim", "precious\n");
  for (const char* name : {"mesh.vtu", "results.json", ".mesh.vtu.tmp1", ".sloshfem-manifest"})
    fs::create_symlink(victim, out / name);
  const Outcome r = run({"mesh", kSphere, "--size", "0.4", "--out", out.string(), "--quiet"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(victim), "precious\n");
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "mesh.vtu")));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(out / "results.json")));
  // A link planted as the lock file is refused, not followed.
  const fs::path locked = tmp.path() / "locked";
  fs::create_directories(locked);
  fs::create_symlink(victim, locked / ".sloshfem.lock");
  expect_refused({"mesh", kSphere, "--size", "0.4", "--out", locked.string(), "--quiet"}, {"cannot open the lock file"});
  EXPECT_EQ(slurp(victim), "precious\n");
}

TEST_F(Hardening, FailedRunKeepsTheOlderResultsAndAnotherRunReplacesThemWhole) {
  const fs::path out = tmp.path() / "out";
  Outcome r = run({"modes", kSphere, "--size", "0.4", "--modes", "3", "--out", out.string(), "--quiet"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(visible_files(out), (std::vector<std::string>{"mesh.vtu", "modes.vtu", "results.json"}));
  const std::string before = slurp(out / "results.json");
  expect_refused({"mesh", kSphere, "--fill-height", "5", "--out", out.string(), "--quiet"}, {"--fill-height"});
  EXPECT_EQ(slurp(out / "results.json"), before);
  // A `mesh` run writes no modes.vtu: the one of the `modes` run must not stay beside its results.
  r = run({"mesh", kSphere, "--size", "0.4", "--out", out.string(), "--quiet"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(visible_files(out), (std::vector<std::string>{"mesh.vtu", "results.json"}));
}

TEST_F(Hardening, SecondRunIntoALockedDirectoryIsRefused) {
  const fs::path out = tmp.path() / "out";
  fs::create_directories(out);
  const int fd = ::open((out / ".sloshfem.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX), 0);
  expect_refused({"mesh", kSphere, "--size", "0.4", "--out", out.string(), "--quiet"},
                 {"another sloshfem run is writing into this directory"});
  ::close(fd);
  EXPECT_EQ(run({"mesh", kSphere, "--size", "0.4", "--out", out.string(), "--quiet"}, tmp).code, 0);
}

TEST_F(Hardening, KilledRunLeavesNoResultsAndItsLeftoversAreCleanedUp) {
  const fs::path out = tmp.path() / "out";
  const std::string pid_file = tmp.file("pid");
  // Killed at several moments of a run, from input reading to the output files.
  for (const int delay_ms : {50, 300, 900, 1800}) {
    const std::string command = shell_quote(binary()) + " modes " + shell_quote(kSphere) + " --size 0.3 --modes 3 --quiet --out " +
                                shell_quote(out.string()) + " >/dev/null 2>&1 & echo $! > " + shell_quote(pid_file);
    ASSERT_EQ(std::system(command.c_str()), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    const pid_t pid = std::stoi(slurp(pid_file));
    ::kill(pid, SIGKILL);
    // Gone, or a zombie nobody reaps (the shell that started it has exited).
    for (int k = 0; k < 500 && ::kill(pid, 0) == 0; ++k) {
      const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
      if (stat.find(") Z ") != std::string::npos) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!fs::exists(out)) continue;
    const auto files = visible_files(out);
    // Either the run had finished (all three files) or nothing is visible under a final name.
    if (!files.empty()) {
      EXPECT_EQ(files, (std::vector<std::string>{"mesh.vtu", "modes.vtu", "results.json"}));
    }
    fs::remove_all(out);
  }
  // Leftovers of killed runs (a staging directory, a temporary of the first version) go away.
  fs::create_directories(out / ".sloshfem-staging-abc123");
  std::ofstream(out / ".sloshfem-staging-abc123" / "mesh.vtu") << "partial";
  std::ofstream(out / ".mesh.vtu.tmp4242") << "partial";
  ASSERT_EQ(run({"mesh", kSphere, "--size", "0.4", "--out", out.string(), "--quiet"}, tmp).code, 0);
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "mesh.vtu" || name == "results.json" || name == ".sloshfem.lock" || name == ".sloshfem-manifest")
        << "left-over " << name;
  }
}

TEST_F(Hardening, CompletelyFilledTankResultsMatchTheSchema) {
  const fs::path out = tmp.path() / "full";
  const Outcome r =
      run({"analyze", kSphere, "--fill-fraction", "1", "--size", "0.4", "--out", out.string(), "--quiet"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string command = "/usr/bin/python3 -m jsonschema -i " + shell_quote((out / "results.json").string()) + " " +
                              shell_quote(kSourceDir + "/schemas/results.schema.json") + " > " + shell_quote(tmp.file("v.log")) +
                              " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << slurp(tmp.file("v.log"));
}

TEST_F(Hardening, SameInputTwiceGivesIdenticalModalResults) {
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b";
  for (const auto& out : {a, b})
    ASSERT_EQ(run({"modes", kCylinder, "--size", "0.3", "--modes", "4", "--out", out.string(), "--quiet"}, tmp).code, 0);
  json ja = json::parse(slurp(a / "results.json")), jb = json::parse(slurp(b / "results.json"));
  for (json* j : {&ja, &jb}) {
    j->erase("timings");
    j->at("software").erase("resources");  // the memory available at the time, like the timings
    for (const char* seconds : {"eigen_seconds", "factor_seconds", "post_seconds"}) j->at("modal_solver").erase(seconds);
  }
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_EQ(slurp(a / "modes.vtu"), slurp(b / "modes.vtu"));
}

}  // namespace
