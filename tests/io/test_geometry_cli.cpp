// Shapes of revolution through the `sloshfem` executable ($SLOSHFEM_BIN): the bundled
// conical-bulkhead and torus tanks run through `analyze` on coarse settings, a spline profile
// read from a file meshes, and every bad revolution, cone or torus input exits with code 2 and a
// one-line message naming the file and the key, without writing outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "tests/cli_harness.hpp"
#include "tests/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using sloshfem::test_support::shell_quote;
using sloshfem::test_support::slurp;
using sloshfem::test_support::TempDir;

const std::string kSourceDir = SLOSHFEM_SOURCE_DIR;

struct Outcome {
  int code = -1;
  std::string err;
};

Outcome run(const std::vector<std::string>& args, const TempDir& scratch) {
  std::string command = shell_quote(sloshfem::test_support::binary());
  for (const auto& a : args) command += " " + shell_quote(a);
  const std::string err = scratch.file(".stderr");
  command += " >/dev/null 2>" + shell_quote(err) + " </dev/null";
  const int status = std::system(command.c_str());
  Outcome r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  r.err = slurp(err);
  fs::remove(err);
  return r;
}

nlohmann::json analyze(const std::string& tank, const std::vector<std::string>& options) {
  TempDir tmp("sloshfem_geometry_cli");
  const fs::path out = tmp.path() / "out";
  std::vector<std::string> args = {"analyze", kSourceDir + "/data/tanks/" + tank, "--out", out.string(), "--quiet"};
  args.insert(args.end(), options.begin(), options.end());
  const Outcome r = run(args, tmp);
  EXPECT_EQ(r.code, 0) << tank << ": " << r.err;
  if (r.code != 0) return {};
  return nlohmann::json::parse(slurp((out / "results.json").string()));
}

TEST(GeometryCli, ConicalBulkheadAnalyzes) {
  // The meridian path: on the 3-D path, curved P2 elements at the cone's apex on the axis fold
  // (a known limitation, docs/geometry.md).
  const nlohmann::json j = analyze("conical_bulkhead.yaml", {"--method", "axisymmetric", "--modes", "3"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["input"]["shape"], "revolution");
  // At least the 3 asked for: a cos/sin pair cut by the count is completed.
  ASSERT_GE(j["modes"].size(), 3u);
  // Axisymmetric: the first lateral modes come as a pair.
  const double l1 = j["modes"][0]["lambda"], l2 = j["modes"][1]["lambda"];
  EXPECT_LT(std::abs(l1 - l2) / l1, 1e-3);
}

TEST(GeometryCli, TorusAnalyzes) {
  const nlohmann::json j = analyze("torus.yaml", {"--size", "0.1", "--modes", "4"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["input"]["shape"], "torus");
  ASSERT_EQ(j["modes"].size(), 4u);
  const double l1 = j["modes"][0]["lambda"], l2 = j["modes"][1]["lambda"];
  EXPECT_LT(std::abs(l1 - l2) / l1, 1e-2) << "the lowest torus modes are a degenerate pair";
}

TEST(GeometryCli, ObjTankAnalyzes) {
  const nlohmann::json j = analyze("obj_tank.yaml", {"--size", "0.15", "--modes", "3"});
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["input"]["shape"], "surface");
  ASSERT_EQ(j["modes"].size(), 3u);
  // A 48-sided prism of radius 0.5, 0.7 m deep: close to the cylinder's first mode.
  const double k = 1.841184, R = 0.5, exact = k / R * std::tanh(k * 0.7 / R);
  EXPECT_LT(std::abs(double(j["modes"][0]["lambda"]) - exact) / exact, 2e-2);
}

TEST(GeometryCli, SplineProfileFromFileMeshes) {
  TempDir tmp("sloshfem_geometry_cli");
  std::string points = "# z r\n";
  for (int k = 0; k <= 12; ++k) {
    const double t = std::numbers::pi * k / 12;
    points += std::to_string(-0.6 * std::cos(t)) + ", " + std::to_string(k == 0 || k == 12 ? 0.0 : std::sin(t)) + "\n";
  }
  tmp.write("dome.txt", points);
  const std::string tank = tmp.write("tank.yaml",
                                     "tank: {shape: revolution, profile: dome.txt, interpolation: spline}\n"
                                     "fill: {fraction: 0.5}\nliquid: {density: 1000}\nmesh: {size: 0.25}\n");
  const Outcome r = run({"mesh", tank, "--out", tmp.file("out"), "--quiet"}, tmp);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(tmp.file("out/mesh.vtu")));
}

struct BadCase {
  std::string name, tank;
  std::vector<std::string> expected;  // substrings of the message
};

TEST(GeometryCli, BadRevolutionInputsExitTwo) {
  const std::string tail = "fill: {fraction: 0.5}\nliquid: {density: 1000}\nmesh: {size: 0.3}\n";
  const std::vector<BadCase> cases = {
      {"one_point", "tank: {shape: revolution, profile: [[0, 0]]}\n", {"tank.profile: has 1 point"}},
      {"crosses_axis",
       "tank: {shape: revolution, profile: [[0, 0], [1, -0.5], [2, 0]]}\n",
       {"tank.profile: point 2", "crosses the axis"}},
      {"self_intersecting",
       "tank: {shape: revolution, profile: [[0, 0], [0, 1], [2, 0.5], [0, 0.5], [2, 1], [2, 0]]}\n",
       {"tank.profile: the profile intersects itself"}},
      {"one_pole",
       "tank: {shape: revolution, profile: [[0, 0], [0, 1], [1, 1]]}\n",
       {"tank.profile: one end is on the axis"}},
      {"touches_axis",
       "tank: {shape: revolution, profile: [[0, 0], [0, 1], [1, 0], [2, 1], [2, 0]]}\n",
       {"tank.profile: point 3", "touches the axis"}},
      {"not_a_point", "tank: {shape: revolution, profile: [[0, 0], [1], [2, 0]]}\n", {"tank.profile[1]"}},
      {"missing_file",
       "tank: {shape: revolution, profile: nowhere.txt}\n",
       {"tank.profile:", "nowhere.txt", "no such file"}},
      {"bad_file_line", "tank: {shape: revolution, profile: bad.txt}\n", {"tank.profile:", "bad.txt: line 2"}},
      {"bad_interpolation",
       "tank: {shape: revolution, profile: [[0, 0], [0, 1], [1, 0]], interpolation: cubic}\n",
       {"tank.interpolation", "linear or spline"}},
      {"torus_reaches_axis",
       "tank: {shape: torus, major_radius: 1.0, minor_radius: 1.2}\n",
       {"tank.minor_radius", "reaches the axis"}},
      {"torus_bad_section", "tank: {shape: torus, major_radius: 1.0, minor_radius: [0.2]}\n", {"tank.minor_radius"}},
      {"cone_dome_on_apex",
       "tank: {shape: cone, radius: 0, top_radius: 1, length: 1, domes: {bottom: hemispherical}}\n",
       {"tank.domes.bottom", "apex"}},
      {"cone_no_radius", "tank: {shape: cone, radius: 0, top_radius: 0, length: 1}\n", {"tank.top_radius"}},
      {"cone_negative_radius",
       "tank: {shape: cone, radius: -1, top_radius: 1, length: 1}\n",
       {"tank.radius", "negative"}},
  };
  for (const BadCase& c : cases) {
    TempDir tmp("sloshfem_geometry_cli");
    tmp.write("bad.txt", "0 0\n1 one\n2 0\n");
    const std::string tank = tmp.write("tank.yaml", c.tank + tail);
    const Outcome r = run({"mesh", tank, "--out", tmp.file("out"), "--quiet"}, tmp);
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(r.err.rfind("error: " + tank + ": ", 0), 0u) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    for (const std::string& s : c.expected) EXPECT_NE(r.err.find(s), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(tmp.file("out"))) << c.name;
  }
}

}  // namespace
