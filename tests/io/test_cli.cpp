// The `sloshfem` executable (path in $SLOSHFEM_BIN): `mesh` on the default cylinder writes a
// ParaView mesh and a results.json with the documented blocks, two runs are byte-identical,
// malformed inputs give exit code 2 with one line naming the file and the field and leave no
// output files, and --help / unknown commands behave.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kPi = std::numbers::pi;

const std::string kSourceDir = SLOSHFEM_SOURCE_DIR;

using sloshfem::test_support::binary;
using sloshfem::test_support::slurp;
using TempDir = sloshfem::test_support::TempDir;
using Outcome = sloshfem::test_support::CliOutcome;

Outcome run(const std::vector<std::string>& args, const TempDir& scratch) {
  return sloshfem::test_support::run_sloshfem(args, scratch);
}

bool empty_or_missing(const fs::path& dir) { return !fs::exists(dir) || (fs::is_directory(dir) && fs::is_empty(dir)); }

class Cli : public ::testing::Test {
 protected:
  void SetUp() override { binary(); }
  TempDir tmp;
};

// ------------------------------------------------------------------------------------------
// VTU reading (the writer's ASCII layout: boundary_tag point data, then points)

struct Vtu {
  long points = 0, cells = 0;
  std::vector<int> point_tag;
  std::vector<Eigen::Vector3d> x;
};

Vtu read_vtu(const std::string& text) {
  Vtu v;
  auto attribute = [&](const std::string& name) {
    const auto at = text.find(name + "=\"");
    if (at == std::string::npos) return -1L;
    return std::stol(text.substr(at + name.size() + 2));
  };
  v.points = attribute("NumberOfPoints");
  v.cells = attribute("NumberOfCells");
  auto array_after = [&](const std::string& marker) {
    const auto at = text.find(marker);
    if (at == std::string::npos) return std::string();
    const auto begin = text.find('>', at) + 1, end = text.find("</DataArray>", begin);
    return text.substr(begin, end - begin);
  };
  {
    std::istringstream in(array_after("<DataArray type=\"Int32\" Name=\"boundary_tag\""));
    for (int t; in >> t;) v.point_tag.push_back(t);
  }
  const auto points = text.find("<Points>");
  if (points != std::string::npos) {
    const auto begin = text.find('>', text.find("<DataArray", points)) + 1;
    const auto end = text.find("</DataArray>", begin);
    std::istringstream in(text.substr(begin, end - begin));
    std::string a, b, c;
    while (in >> a >> b >> c) v.x.emplace_back(std::strtod(a.c_str(), nullptr), std::strtod(b.c_str(), nullptr),
                                                std::strtod(c.c_str(), nullptr));
  }
  return v;
}

Eigen::Vector3d vec3(const json& j) { return Eigen::Vector3d(j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()); }

Eigen::Matrix3d mat3(const json& j) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) m.row(i) = vec3(j.at(i)).transpose();
  return m;
}

// ------------------------------------------------------------------------------------------
// mesh on the default cylinder (R = 1, barrel 2 m, 1 m of water)

TEST_F(Cli, MeshCylinderWritesResults) {
  const fs::path out = tmp.path() / "out";
  // The 3-D mesh (the tank takes the meridian path under auto).
  const Outcome r =
      run({"mesh", kSourceDir + "/data/tanks/cylinder.yaml", "--method", "3d", "--out", out.string(), "--quiet"}, tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "") << "--quiet must silence stderr";
  ASSERT_TRUE(fs::exists(out / "mesh.vtu"));
  ASSERT_TRUE(fs::exists(out / "results.json"));
  // Hidden: the lock file and the manifest of this run's files (docs/hardening.md).
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_TRUE(entry.path().filename() == "mesh.vtu" || entry.path().filename() == "results.json" ||
                entry.path().filename() == ".sloshfem.lock" || entry.path().filename() == ".sloshfem-manifest")
        << "left-over file " << entry.path();

  const json j = json::parse(slurp((out / "results.json").string()));
  EXPECT_EQ(j.at("schema"), "sloshfem.results/1");

  const double volume = kPi, mass = 1000.0 * kPi, scale = std::sqrt(12.0);
  const json& liquid = j.at("liquid");
  EXPECT_NEAR(liquid.at("volume").get<double>(), volume, 0.01 * volume);
  EXPECT_NEAR(liquid.at("mass").get<double>(), mass, 0.01 * mass);
  EXPECT_NEAR(liquid.at("mass").get<double>(), 1000.0 * liquid.at("volume").get<double>(), 1e-9 * mass);
  EXPECT_LT((vec3(liquid.at("cg")) - Eigen::Vector3d(0, 0, 0.5)).norm(), 0.01 * scale);
  // Solid cylinder R = 1, height 1 about its cg: Ixx = Iyy = m (3 R^2 + h^2) / 12, Izz = m R^2 / 2.
  const Eigen::Matrix3d I = mat3(liquid.at("frozen_inertia"));
  const Eigen::Matrix3d I_exact = Eigen::Vector3d(mass / 3, mass / 3, mass / 2).asDiagonal();
  EXPECT_LT((I - I_exact).norm() / I_exact.norm(), 0.02) << I;
  EXPECT_LT((I - I.transpose()).norm(), 1e-9 * I.norm());

  const json& surface = j.at("free_surface");
  EXPECT_NEAR(surface.at("area").get<double>(), kPi, 0.01 * kPi);
  EXPECT_LT((vec3(surface.at("centroid")) - Eigen::Vector3d(0, 0, 1)).norm(), 0.01 * scale);
  EXPECT_LT((vec3(surface.at("normal")) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);

  const json& mesh = j.at("mesh");
  const long tets = mesh.at("tetrahedra").get<long>(), vertices = mesh.at("vertices").get<long>();
  EXPECT_GT(tets, 1000);
  EXPECT_LT(tets, 100000);
  EXPECT_GT(vertices, 100);
  EXPECT_EQ(mesh.at("order").get<int>(), 2);
  // P2: one node per vertex and per edge; Gamma0 nodes are a strict subset.
  EXPECT_GT(mesh.at("dofs").get<long>(), vertices);
  EXPECT_GT(mesh.at("free_surface_dofs").get<long>(), 0);
  EXPECT_LT(mesh.at("free_surface_dofs").get<long>(), mesh.at("dofs").get<long>());
  EXPECT_GE(mesh.at("min_dihedral_deg").get<double>(), 10.0);
  EXPECT_LT(mesh.at("volume_relative_error").get<double>(), 0.01);
  // liquid.volume is the exact (curved) one; the straight-sided mesh's is liquid.mesh.volume.
  EXPECT_NEAR(liquid.at("volume").get<double>(), volume, 1e-9 * volume);
  EXPECT_NEAR(mesh.at("volume_relative_error").get<double>(),
              std::abs(liquid.at("mesh").at("volume").get<double>() - volume) / volume, 1e-9);
  std::printf("cli cylinder: tets %ld vertices %ld dofs %ld free_surface_dofs %ld min dihedral %.2f deg "
              "volume error %.3e area %.6f\n",
              tets, vertices, mesh.at("dofs").get<long>(), mesh.at("free_surface_dofs").get<long>(),
              mesh.at("min_dihedral_deg").get<double>(), mesh.at("volume_relative_error").get<double>(),
              surface.at("area").get<double>());

  // The VTU agrees with the counts, and its free-surface points are on z = 1 to 1e-12.
  const Vtu vtu = read_vtu(slurp((out / "mesh.vtu").string()));
  EXPECT_EQ(vtu.points, vertices);
  EXPECT_GT(vtu.cells, tets);  // tetrahedra plus boundary triangles
  ASSERT_EQ(long(vtu.x.size()), vertices);
  ASSERT_EQ(long(vtu.point_tag.size()), vertices);
  double deviation = 0;
  long on_surface = 0, untagged_outside = 0;
  for (long i = 0; i < vertices; ++i) {
    if (vtu.point_tag[i] & 2) {
      ++on_surface;
      deviation = std::max(deviation, std::abs(vtu.x[i].z() - 1.0));
    }
    if (vtu.point_tag[i] < 0 || vtu.point_tag[i] > 3) ++untagged_outside;
  }
  EXPECT_GT(on_surface, 10);
  EXPECT_LE(deviation, 1e-12 * scale);
  EXPECT_EQ(untagged_outside, 0);
}

TEST_F(Cli, TwoRunsGiveByteIdenticalMesh) {
  const std::string tank = kSourceDir + "/data/tanks/cylinder.yaml";
  const fs::path a = tmp.path() / "a", b = tmp.path() / "b";
  const Outcome ra = run({"mesh", tank, "--out", a.string(), "--quiet"}, tmp);
  const Outcome rb = run({"mesh", tank, "--out", b.string(), "--quiet"}, tmp);
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(rb.code, 0) << rb.err;
  const std::string va = slurp((a / "mesh.vtu").string()), vb = slurp((b / "mesh.vtu").string());
  EXPECT_GT(va.size(), 1000u);
  EXPECT_TRUE(va == vb) << "mesh.vtu differs between two runs";
  // results.json too, except what the run reads off the machine: the timings and the resources
  // (the memory available changes between two runs).
  json ja = json::parse(slurp((a / "results.json").string())), jb = json::parse(slurp((b / "results.json").string()));
  for (json* j : {&ja, &jb}) {
    j->erase("timings");
    j->at("software").erase("resources");
  }
  EXPECT_EQ(ja, jb);
}

// Every bundled tank meshes (coarse sizes to stay fast; the horizontal cylinder, filled to its
// axis, puts the free-surface plane through vertices of the wall tessellation).
TEST_F(Cli, BundledTanksMesh) {
  const std::vector<std::pair<std::string, std::string>> tanks = {
      {"sphere.yaml", "0.25"},  {"box.yaml", "0.2"},  {"capsule.yaml", "0.4"}, {"stl_cylinder.yaml", "0.25"},
      {"horizontal_cylinder.yaml", "0.2"}, {"horizontal_cylinder.yaml", "0.15"}};
  for (const auto& [tank, size] : tanks) {
    SCOPED_TRACE(tank + " --size " + size);
    const fs::path out = tmp.path() / ("out_" + tank + size);
    const Outcome r = run({"mesh", kSourceDir + "/data/tanks/" + tank, "--out", out.string(), "--quiet", "--size", size}, tmp);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) continue;
    const json j = json::parse(slurp((out / "results.json").string()));
    std::printf("%-26s --size %-5s tets %6ld volume error %.2e min dihedral %.2f\n", tank.c_str(), size.c_str(),
                j.at("mesh").at("tetrahedra").get<long>(), j.at("mesh").at("volume_relative_error").get<double>(),
                j.at("mesh").at("min_dihedral_deg").get<double>());
    EXPECT_LT(j.at("mesh").at("volume_relative_error").get<double>(), 0.05);
    EXPECT_GT(j.at("free_surface").at("area").get<double>(), 0.0);
    EXPECT_TRUE(j.at("mesh").at("simply_connected").get<bool>());
  }
}

// fill fraction 1: a completely filled cavity, no free surface.
TEST_F(Cli, CompletelyFilledCavity) {
  const fs::path out = tmp.path() / "full";
  const Outcome r = run({"mesh", kSourceDir + "/data/tanks/sphere.yaml", "--out", out.string(), "--quiet",
                         "--fill-fraction", "1", "--size", "0.25"},
                        tmp);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(slurp((out / "results.json").string()));
  EXPECT_NEAR(j.at("liquid").at("volume").get<double>(), 4.0 / 3.0 * kPi, 0.01 * 4.0 / 3.0 * kPi);
  EXPECT_EQ(j.at("mesh").at("free_surface_facets").get<long>(), 0);
  EXPECT_EQ(j.at("mesh").at("free_surface_dofs").get<long>(), 0);
  EXPECT_EQ(j.at("free_surface").at("area").get<double>(), 0.0);
  EXPECT_LT((vec3(j.at("liquid").at("cg"))).norm(), 0.01 * 2 * std::sqrt(3.0));
}

// ------------------------------------------------------------------------------------------
// Malformed inputs

// A valid base tank with a coarse mesh: the control case must succeed.
const std::string kBaseTank =
    "tank:\n  shape: cylinder\n  radius: 1.0\n  length: 2.0\n"
    "fill:\n  height: 1.0\n"
    "liquid: {density: 1000.0}\n"
    "gravity: [0, 0, -9.81]\n"
    "mesh: {size: 0.4, order: 1}\n";

std::string surface_tank(const std::string& file) {
  return "tank:\n  shape: surface\n  file: " + file +
         "\nfill:\n  fraction: 0.5\nliquid: {density: 1000.0}\nmesh: {size: 0.3, order: 1}\n";
}

// The 12 outward triangles of the unit cube [0, 1]^3, counter-clockwise seen from outside.
std::vector<std::array<Eigen::Vector3d, 3>> cube_triangles() {
  std::vector<std::array<Eigen::Vector3d, 3>> tris;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto corner = [&](int a, int b) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        p[axis] = side;
        p[u] = a;
        p[v] = b;
        return p;
      };
      // (u, v, axis) is right-handed, so (0,0) (1,0) (1,1) faces +axis.
      std::array<Eigen::Vector3d, 4> q = {corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1)};
      if (side == 0) std::swap(q[1], q[3]);
      tris.push_back({q[0], q[1], q[2]});
      tris.push_back({q[0], q[2], q[3]});
    }
  return tris;
}

std::string ascii_stl(const std::vector<std::array<Eigen::Vector3d, 3>>& tris) {
  std::ostringstream o;
  o.precision(17);
  o << "solid cube\n";
  for (const auto& t : tris) {
    o << "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& p : t) o << "      vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    o << "    endloop\n  endfacet\n";
  }
  o << "endsolid cube\n";
  return o.str();
}

struct BadInput {
  std::string name;
  std::string yaml;                  // tank file text (written as <name>.yaml)
  std::vector<std::string> extra;    // extra command-line arguments
  std::vector<std::string> needles;  // substrings the message must contain ("@" = the yaml path)
  std::string surface_name, surface; // optional surface file written next to the yaml
};

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test setup: '" + from + "' not in the base tank");
  return text.replace(at, from.size(), to);
}

std::vector<BadInput> bad_inputs() {
  std::vector<BadInput> cases;
  const std::string& b = kBaseTank;
  auto add = [&](std::string name, std::string yaml, std::vector<std::string> needles,
                 std::vector<std::string> extra = {}) {
    cases.push_back({std::move(name), std::move(yaml), std::move(extra), std::move(needles), "", ""});
  };
  add("unknown_key", replace(b, "  length: 2.0\n", "  length: 2.0\n  colour: red\n"), {"@", "tank.colour"});
  add("unknown_top_key", b + "solver: {tolerance: 1e-8}\n", {"@", "solver"});
  add("wrong_type", replace(b, "radius: 1.0", "radius: [1.0, 2.0]"), {"@", "tank.radius"});
  add("string_number", replace(b, "radius: 1.0", "radius: \"1.0\""), {"@", "tank.radius"});
  add("missing_shape", replace(b, "  shape: cylinder\n", ""), {"@", "tank.shape"});
  add("unknown_shape", replace(b, "shape: cylinder", "shape: pyramid"), {"@", "tank.shape"});
  add("negative_radius", replace(b, "radius: 1.0", "radius: -1.0"), {"@", "tank.radius"});
  add("zero_gravity", replace(b, "gravity: [0, 0, -9.81]", "gravity: [0, 0, 0]"), {"@", "gravity"});
  add("gravity_two_items", replace(b, "gravity: [0, 0, -9.81]", "gravity: [0, -9.81]"), {"@", "gravity"});
  add("both_fill", replace(b, "  height: 1.0\n", "  height: 1.0\n  fraction: 0.5\n"), {"@", "fill"});
  add("no_fill", replace(b, "  height: 1.0\n", "  {}\n"), {"@", "fill"});
  add("fill_above_top", replace(b, "height: 1.0", "height: 2.5"), {"@", "fill.height"});
  add("fraction_1_5", replace(b, "height: 1.0", "fraction: 1.5"), {"@", "fill.fraction"});
  add("density_negative", replace(b, "density: 1000.0", "density: -1"), {"@", "liquid.density"});
  add("mesh_order_5", replace(b, "order: 1", "order: 5"), {"@", "mesh.order"});
  add("mesh_size_zero", replace(b, "size: 0.4", "size: 0"), {"@", "mesh.size"});
  add("yaml_syntax", replace(b, "radius: 1.0", "radius: [1.0"), {"@"});
  add("empty_file", "", {"@"});
  add("bad_size_option", b, {"command line", "--size"}, {"--size", "-0.1"});
  add("size_option_not_number", b, {"command line", "--size"}, {"--size", "fine"});
  add("bad_surface_size_option", b, {"command line", "--surface-size"}, {"--surface-size", "0"});
  add("surface_size_above_size", b, {"command line", "--surface-size", "at most mesh.size"}, {"--surface-size", "0.5"});
  add("bad_order_option", b, {"command line", "--order"}, {"--order", "5"});
  add("bad_fraction_option", b, {"fill"}, {"--fill-fraction", "1.5"});
  add("fill_height_option_above_top", b, {"fill"}, {"--fill-height", "5"});
  add("unknown_option", b, {"command line", "--colour"}, {"--colour", "red"});

  auto tris = cube_triangles();
  auto surface_case = [&](std::string name, std::string surface_name, std::string surface,
                          std::vector<std::string> needles) {
    cases.push_back({std::move(name), surface_tank(surface_name), {}, std::move(needles), surface_name,
                     std::move(surface)});
  };
  {
    auto open = tris;
    open.pop_back();
    surface_case("open_stl", "open.stl", ascii_stl(open), {"@", "tank.file", "open.stl"});
  }
  {
    auto inverted = tris;
    for (auto& t : inverted) std::swap(t[1], t[2]);
    surface_case("inverted_stl", "inverted.stl", ascii_stl(inverted), {"@", "tank.file", "inverted.stl"});
  }
  surface_case("garbage_stl", "garbage.stl", "solid junk\n  facet normal banana\n  this is not an STL file\n",
               {"@", "tank.file", "garbage.stl"});
  surface_case("binary_garbage_stl", "noise.stl", std::string("\x01\x02\x03\xff\xfe\x00garbage", 14),
               {"@", "tank.file", "noise.stl"});
  {
    // Truncated binary STL: header announces 12 triangles, file holds 3.
    std::string bytes(80, ' ');
    const std::uint32_t n = 12;
    bytes.append(reinterpret_cast<const char*>(&n), 4);
    bytes.append(3 * 50, '\0');
    surface_case("truncated_binary_stl", "short.stl", bytes, {"@", "tank.file", "short.stl"});
  }
  {
    // Non-manifold: the cube plus a second copy of one face.
    auto doubled = tris;
    doubled.push_back(tris[0]);
    surface_case("nonmanifold_stl", "doubled.stl", ascii_stl(doubled), {"@", "tank.file", "doubled.stl"});
  }
  surface_case("bad_off", "bad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 7\n",
               {"@", "tank.file", "bad.off"});
  cases.push_back({"missing_stl", surface_tank("nowhere.stl"), {}, {"@", "tank.file", "nowhere.stl"}, "", ""});
  return cases;
}

// Runs one malformed case in its own directory; returns the yaml path for messages.
void expect_rejected(const BadInput& c, const TempDir& tmp) {
  SCOPED_TRACE(c.name);
  const fs::path dir = tmp.path() / c.name;
  fs::create_directories(dir);
  const std::string yaml = (dir / (c.name + ".yaml")).string();
  std::ofstream(yaml, std::ios::binary) << c.yaml;
  if (!c.surface_name.empty()) std::ofstream(dir / c.surface_name, std::ios::binary) << c.surface;
  const fs::path out = dir / "out";
  std::vector<std::string> args = {"mesh", yaml, "--out", out.string(), "--quiet"};
  args.insert(args.end(), c.extra.begin(), c.extra.end());
  const Outcome r = run(args, tmp);
  std::printf("%-24s exit %d: %s", c.name.c_str(), r.code, r.err.c_str());
  EXPECT_EQ(r.code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.back(), '\n');
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "message is not one line:\n" << r.err;
  for (const auto& needle : c.needles) {
    const std::string n = needle == "@" ? yaml : needle;
    EXPECT_NE(r.err.find(n), std::string::npos) << "message does not name '" << n << "':\n" << r.err;
  }
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(empty_or_missing(out)) << "output files left in " << out;
}

TEST_F(Cli, ControlInputsSucceed) {
  // The malformed cases are small edits of these: the unedited inputs must mesh.
  {
    const fs::path out = tmp.path() / "base_out";
    const std::string yaml = tmp.write("base.yaml", kBaseTank);
    const Outcome r = run({"mesh", yaml, "--out", out.string(), "--quiet"}, tmp);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out / "results.json"));
  }
  {
    const fs::path out = tmp.path() / "cube_out";
    tmp.write("cube.stl", ascii_stl(cube_triangles()));
    const std::string yaml = tmp.write("cube.yaml", surface_tank("cube.stl"));
    const Outcome r = run({"mesh", yaml, "--out", out.string(), "--quiet", "--size", "0.25"}, tmp);
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(slurp((out / "results.json").string()));
    EXPECT_NEAR(j.at("liquid").at("volume").get<double>(), 0.5, 0.005);
    EXPECT_NEAR(j.at("free_surface").at("area").get<double>(), 1.0, 0.01);
  }
}

TEST_F(Cli, MalformedInputsExitTwoWithOneLine) {
  const auto cases = bad_inputs();
  EXPECT_GE(cases.size(), 12u);
  for (const auto& c : cases) expect_rejected(c, tmp);
}

// A bad value given on the command line must be blamed on the command line option, not on the
// tank file (which may not even have that key).
TEST_F(Cli, FillOverridesBlameTheCommandLine) {
  const std::vector<BadInput> cases = {
      {"fraction_override", kBaseTank, {"--fill-fraction", "1.5"}, {"command line", "--fill-fraction"}, "", ""},
      {"height_override", kBaseTank, {"--fill-height", "5"}, {"command line", "--fill-height"}, "", ""},
  };
  for (const auto& c : cases) expect_rejected(c, tmp);
}

TEST_F(Cli, MissingTankFile) {
  const fs::path out = tmp.path() / "out";
  const std::string yaml = tmp.file("does_not_exist.yaml");
  const Outcome r = run({"mesh", yaml, "--out", out.string()}, tmp);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(yaml), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  EXPECT_TRUE(empty_or_missing(out));
}

// ------------------------------------------------------------------------------------------
// Help and commands

TEST_F(Cli, HelpAndUnknownCommand) {
  {
    const Outcome r = run({"--help"}, tmp);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("mesh"), std::string::npos) << r.out;
  }
  {
    const Outcome r = run({"mesh", "--help"}, tmp);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("mesh"), std::string::npos) << r.out;
  }
  {
    const Outcome r = run({"frobnicate", kSourceDir + "/data/tanks/cylinder.yaml"}, tmp);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("frobnicate"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  }
  {
    const Outcome r = run({}, tmp);
    EXPECT_EQ(r.code, 2) << "no command";
  }
  {
    const Outcome r = run({"mesh"}, tmp);
    EXPECT_EQ(r.code, 2) << "mesh without a tank file";
    EXPECT_NE(r.err.find("command line"), std::string::npos) << r.err;
  }
}

}  // namespace
