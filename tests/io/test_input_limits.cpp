// Hardened parser layer (issue 14): supported physical ranges, the YAML number grammar, bounded
// reading of input files, separate bodies and self-intersections in surfaces, message escaping.
// Built twice: in the main test suite and under ASan + UBSan in tests/fuzz (sanitized_parser_tests).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/surface_file.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

using TempDir = test_support::TempDir;

std::string error_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no InputError";
}

std::string tank_error(const std::string& yaml) {
  const TempDir dir;
  const std::string file = dir.write("t.yaml", yaml);
  return error_of([&] { read_tank_file(file); });
}

std::string surface_error(const std::string& bytes, const std::string& name = "s.off") {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  return error_of([&] { parse_surface(name, bytes, V, F); });
}

const std::string kFill = "fill: {height: 1}\n";
const std::string kLiquid = "liquid: {density: 1000}\n";
const std::string kCylinder = "tank: {shape: cylinder, radius: 1, length: 2}\n";

TEST(InputLimits, YamlFloatGrammar) {
  double x = 0;
  for (const char* good : {"1", "-2.5", "+3.", ".5", "1e5", "1E-3", "0.0", "7.25e+02"})
    EXPECT_TRUE(parse_yaml_float(good, x)) << good;
  EXPECT_TRUE(parse_yaml_float("1e999", x));
  EXPECT_TRUE(std::isinf(x));
  EXPECT_TRUE(parse_yaml_float("-.inf", x));
  EXPECT_TRUE(std::isinf(x) && x < 0);
  for (const char* bad : {"0x10", "0o17", "inf", "nan", "1_000", " 1", "1 ", "", ".", "e5", "1e", "--1", "+.nan",
                          "0x1p3", "1,5", "١"})
    EXPECT_FALSE(parse_yaml_float(bad, x)) << bad;
}

TEST(InputLimits, NumbersAndControlCharactersInMessages) {
  EXPECT_EQ(format_number(1e-300), "1e-300");
  EXPECT_EQ(format_number(0.25), "0.25");
  EXPECT_EQ(escape_for_message("cyl\x1b]0;X\a\x1b[2J\nend\x7f"), "cyl\\x1b]0;X\\x07\\x1b[2J end\\x7f");
}

TEST(InputLimits, PhysicalValuesOutsideTheSupportedRange) {
  struct Case {
    std::string yaml, field, needle;
  };
  const std::vector<Case> cases = {
      {"tank: {shape: sphere, radius: 1e308}\n" + kFill + kLiquid, "tank.radius", "1e+308 is out of the supported range"},
      {"tank: {shape: cylinder, radius: 1e-300, length: 1}\n" + kFill + kLiquid, "tank.radius",
       "1e-300 is out of the supported range"},
      {"tank: {shape: box, size: [1, 1e154, 1]}\n" + kFill + kLiquid, "tank.size[1]", "out of the supported range"},
      {"tank: {shape: ellipsoid, semi_axes: [1, 1, 1e100]}\n" + kFill + kLiquid, "tank.semi_axes[2]",
       "out of the supported range"},
      {"tank: {shape: sphere, radius: 1, origin: [1e12, 0, 0]}\n" + kFill + kLiquid, "tank.origin[0]",
       "1e+12 is out of the supported range"},
      {kCylinder + kFill + "liquid: {density: 1e300}\n", "liquid.density", "[0.01, 100000] kg/m^3"},
      {kCylinder + kFill + "liquid: {density: 1e-200}\n", "liquid.density", "out of the supported range"},
      {kCylinder + kFill + kLiquid + "gravity: [0, 0, -1e-9]\n", "gravity", "has length 1e-09 is out of"},
      {kCylinder + kFill + kLiquid + "gravity: [0, 1e300, 0]\n", "gravity", "out of the supported range"},
      {kCylinder + "fill: {height: 1e6}\n" + kLiquid, "fill.height", "out of the supported range"},
      {kCylinder + kFill + kLiquid + "mesh: {size: 1e-6}\n", "mesh.size", "[0.0001, 100000] m"},
      {kCylinder + kFill + kLiquid + "analysis: {modes: 1000000000}\n", "analysis.modes", "[1, 1000]"},
      {kCylinder + kFill + kLiquid + "body: {mass: 1e20, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n",
       "body.mass", "out of the supported range"},
      {kCylinder + kFill + kLiquid + "body: {mass: 1, cg: [0, 0, 1e9], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n",
       "body.cg[2]", "out of the supported range"},
      {kCylinder + kFill + kLiquid + "body: {mass: 1, cg: [0, 0, 0], inertia: [[1e30, 0, 0], [0, 1, 0], [0, 0, 1]]}\n",
       "body.inertia[0][0]", "out of the supported range"},
      {"tank: {shape: capsule, radius: 1, length: 1, domes: {top: {ellipsoidal: 1e-9}}}\n" + kFill + kLiquid,
       "tank.domes.top.ellipsoidal", "out of the supported range"},
      {kCylinder + kFill + kLiquid + "simulation: {time_step: 10, end_time: 1}\n", "simulation.time_step",
       "10 is longer than end_time 1"},
      {kCylinder + kFill + kLiquid + "simulation: {time_step: 1e-9, end_time: 1e9}\n", "simulation",
       "end_time / time_step = 1e+18 steps, over the limit of 10000000"},
      {kCylinder + kFill + kLiquid + "simulation: {time_step: 1e-6, end_time: 5}\n", "simulation.output_every",
       "over the limit of 1000000"},
      {kCylinder + kFill + kLiquid + "excitation: {type: step, point: [0, 0, 0], amplitude: [1e20, 0, 0]}\n",
       "excitation.amplitude[0]", "out of the supported range"},
      {kCylinder + kFill + kLiquid +
           "excitation: {type: sine_sweep, point: [0, 0, 0], amplitude: [1, 0, 0], f0: 0, f1: 1e9, duration: 1}\n",
       "excitation.f1", "out of the supported range"},
      {"tank: {shape: sphere, radius: 0x10}\n" + kFill + kLiquid, "tank.radius", "0x10 is not a number"},
  };
  for (const Case& c : cases) {
    const std::string message = tank_error(c.yaml);
    EXPECT_NE(message.find("t.yaml: " + c.field + ": "), std::string::npos) << c.yaml << "\n" << message;
    EXPECT_NE(message.find(c.needle), std::string::npos) << c.yaml << "\n" << message;
  }
}

// Found by fuzz_tank_file: yaml-cpp 0.7 loops forever, allocating, on these four bytes.
TEST(InputLimits, ControlCharactersNeverReachYamlCpp) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = error_of([] { parse_tank_text("t.yaml", std::string("\"\",\f", 4)); });
  EXPECT_EQ(message, "t.yaml: line 1, column 4: control character 0x0c (expected printable YAML text)");
  EXPECT_NE(error_of([] { parse_tank_text("t.yaml", "tank:\n  shape: sphere\x1b\n"); }).find("line 2, column 16: control character 0x1b"),
            std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// Found by fuzz_tank_file: a quoted scalar and a comma make YAML::LoadAll of yaml-cpp 0.7 loop.
TEST(InputLimits, QuotedScalarAndCommaDoNotHang) {
  const auto start = std::chrono::steady_clock::now();
  for (const char* text : {"\"\",Y", "'',Y", "\"a\", b", "\"\",\n"})
    EXPECT_NE(error_of([&] { parse_tank_text("t.yaml", text); }).find("t.yaml: "), std::string::npos) << text;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(InputLimits, ValuesAtTheEdgesOfTheRangesParse) {
  const TempDir dir;
  const TankProblem small = read_tank_file(dir.write(
      "small.yaml", "tank: {shape: cylinder, radius: 1e-4, length: 1e5, origin: [1e5, -1e5, 0]}\n"
                    "fill: {height: 1e-4}\nliquid: {density: 0.01}\ngravity: [0, 0, -1e-6]\n"
                    "analysis: {modes: 1000}\n"
                    "simulation: {time_step: 1e-6, end_time: 1, output_every: 1}\n"));
  EXPECT_EQ(small.shape.radius, 1e-4);
  EXPECT_EQ(small.modes, 1000);
}

TEST(InputLimits, OnlyRegularFilesWithinTheSizeLimitAreRead) {
  const TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NE(error_of([] { read_tank_file("/dev/zero"); }).find("/dev/zero: cannot read tank file: not a regular file"),
            std::string::npos);
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  EXPECT_NE(error_of([&] { read_surface_file("/dev/urandom", V, F); }).find("not a regular file"), std::string::npos);
  const std::string fifo = dir.file("fifo.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(error_of([&] { read_tank_file(fifo); }).find("not a regular file"), std::string::npos);
  // A sparse file: the limit is checked on the size, nothing is read or allocated.
  const std::string big = dir.write("big.yaml", "");
  std::filesystem::resize_file(big, 50u << 20);
  EXPECT_NE(error_of([&] { read_tank_file(big); }).find("tank file is 52428800 bytes, over the limit of 1048576"),
            std::string::npos);
  const std::string huge = dir.write("huge.stl", "");
  std::filesystem::resize_file(huge, 1ull << 40);
  EXPECT_NE(error_of([&] { read_surface_file(huge, V, F); }).find("over the limit of 67108864 bytes"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_tank_file(dir.path().string()); }).find("it is a directory"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// OFF text of a vertex list and triangle list.
std::string off(const std::vector<Eigen::Vector3d>& V, const std::vector<std::array<int, 3>>& F) {
  std::ostringstream out;
  out.precision(17);
  out << "OFF\n" << V.size() << ' ' << F.size() << " 0\n";
  for (const auto& v : V) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& f : F) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return out.str();
}

// Unit cube [0, 1]^3, outward, corner k at ((k >> 2) & 1, (k >> 1) & 1, k & 1).
std::vector<Eigen::Vector3d> cube_vertices(double scale = 1.0) {
  std::vector<Eigen::Vector3d> V;
  for (int k = 0; k < 8; ++k) V.emplace_back(scale * ((k >> 2) & 1), scale * ((k >> 1) & 1), scale * (k & 1));
  return V;
}
const std::vector<std::array<int, 3>> kCubeFaces = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5}, {0, 4, 5}, {0, 5, 1},
                                                    {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};

TEST(InputLimits, SurfaceCoordinatesOutsideTheSupportedRange) {
  EXPECT_EQ(surface_error(off(cube_vertices(), kCubeFaces)), "no InputError");
  const std::string message = surface_error(off(cube_vertices(1e38), kCubeFaces));
  EXPECT_NE(message.find("s.off: triangle 1: coordinate 1e+38 is out of the supported range"), std::string::npos)
      << message;
  EXPECT_NE(message.find("[0, 100000] m"), std::string::npos) << message;
}

TEST(InputLimits, SeparateBodiesAreRefused) {
  auto V = cube_vertices();
  auto F = kCubeFaces;
  for (int k = 0; k < 8; ++k) V.push_back(cube_vertices()[k] + Eigen::Vector3d(3, 0, 0));
  for (int t = 0; t < 12; ++t) F.push_back({kCubeFaces[t][0] + 8, kCubeFaces[t][1] + 8, kCubeFaces[t][2] + 8});
  const std::string message = surface_error(off(V, F));
  EXPECT_NE(message.find("s.off: surface bounds separate bodies"), std::string::npos) << message;
}

TEST(InputLimits, SelfIntersectingSurfaceNamesTheFirstPair) {
  // The cube's corner (1, 1, 1) pulled through its bottom face: still closed and manifold, with
  // positive volume, but the top triangles pierce the bottom ones.
  auto V = cube_vertices();
  V[7] = Eigen::Vector3d(0.3, 0.4, -0.5);
  const std::string message = surface_error(off(V, kCubeFaces));
  EXPECT_NE(message.find("s.off: surface intersects itself: triangles 4 and 10 cross"), std::string::npos) << message;
}

TEST(InputLimits, OffCountsAreCheckedAgainstTheFileSize) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = surface_error("OFF\n2000000000 2000000000 0\n0 0 0\n");
  EXPECT_NE(message.find("more than a file of"), std::string::npos) << message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.5);
}

}  // namespace
}  // namespace sloshfem
