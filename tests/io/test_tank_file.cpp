// Tank-file parser and surface-file reader: the example tanks parse, malformed files are
// rejected with one-line messages naming the file and the field, and STL/OFF readers agree.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "io/formats/surface_file.hpp"
#include "io/formats/tank_file.hpp"

#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

namespace fs = std::filesystem;

// The shape names are listed once (io/formats/tank_file.cpp); the results schema's enum of
// input.shape must name the same shapes in the same order.
TEST(TankFile, TheSchemaListsTheShapeNames) {
  std::ifstream in(std::string(SLOSHFEM_SOURCE_DIR) + "/schemas/results.schema.json");
  std::stringstream text;
  text << in.rdbuf();
  const std::string schema = text.str();
  const std::string key = "\"shape\": {\"enum\": [";
  const auto at = schema.find(key);
  ASSERT_NE(at, std::string::npos) << "no shape enum in schemas/results.schema.json";
  const std::string list = schema.substr(at + key.size(), schema.find(']', at) - at - key.size());
  std::string expected;
  for (const std::string& name : shape_names()) expected += (expected.empty() ? "\"" : ", \"") + name + "\"";
  EXPECT_EQ(list, expected);
  EXPECT_EQ(shape_name(ShapeKind::cylinder), "cylinder");
  EXPECT_EQ(shape_name(ShapeKind::torus), "torus");
}

using Triangle = std::array<Eigen::Vector3d, 3>;

using TempDir = sloshfem::test_support::TempDir;

// Asserts that `read` throws an InputError whose single-line message starts with the file name
// and contains every needle.
template <class Read>
void expect_input_error(Read read, const std::string& file, const std::vector<std::string>& needles) {
  try {
    read();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const auto& needle : needles) EXPECT_NE(message.find(needle), std::string::npos) << message;
  }
}

void expect_tank_error(const std::string& file, const std::vector<std::string>& needles) {
  expect_input_error([&] { read_tank_file(file); }, file, needles);
}

void expect_surface_error(const std::string& file, const std::vector<std::string>& needles) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  expect_input_error([&] { read_surface_file(file, V, F); }, file, needles);
}

// Outward tetrahedron on corners a, b, c, d (faces flipped when abcd is left-handed).
std::vector<Triangle> tetrahedron(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const bool right_handed = (b - a).dot((c - a).cross(d - a)) > 0;
  const std::array<Eigen::Vector3d, 4> p = {a, b, c, d};
  const std::array<std::array<int, 3>, 4> faces = {{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}};
  std::vector<Triangle> out;
  for (const auto& f : faces)
    out.push_back(right_handed ? Triangle{p[f[0]], p[f[1]], p[f[2]]} : Triangle{p[f[0]], p[f[2]], p[f[1]]});
  return out;
}

std::vector<Triangle> unit_tetrahedron() { return tetrahedron({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}); }

std::vector<Triangle> open_tetrahedron() {
  auto tris = unit_tetrahedron();
  tris.pop_back();
  return tris;
}

std::vector<Triangle> transformed(std::vector<Triangle> tris, double scale, const Eigen::Vector3d& shift) {
  for (auto& t : tris)
    for (auto& p : t) p = scale * p + shift;
  return tris;
}

std::vector<Triangle> flipped(std::vector<Triangle> tris) {
  for (auto& t : tris) std::swap(t[1], t[2]);
  return tris;
}

std::vector<Triangle> joined(std::vector<Triangle> a, const std::vector<Triangle>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string ascii_stl(const std::vector<Triangle>& tris) {
  std::ostringstream out;
  out.precision(17);
  out << "solid test part\n";
  for (const auto& t : tris) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    out << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
    for (const auto& p : t) out << "      vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid test part\n";
  return out.str();
}

void append_u32(std::string& bytes, std::uint32_t x) {
  for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((x >> (8 * k)) & 0xFF));
}

std::string binary_stl(const std::vector<Triangle>& tris, const std::string& header) {
  std::string bytes = header;
  bytes.resize(80, ' ');
  append_u32(bytes, static_cast<std::uint32_t>(tris.size()));
  for (const auto& t : tris) {
    const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    for (int d = 0; d < 3; ++d) append_u32(bytes, std::bit_cast<std::uint32_t>(static_cast<float>(n[d])));
    for (const auto& p : t)
      for (int d = 0; d < 3; ++d) append_u32(bytes, std::bit_cast<std::uint32_t>(static_cast<float>(p[d])));
    bytes.append(2, '\0');
  }
  return bytes;
}

const std::string kMinimal =
    "tank: {shape: cylinder, radius: 1, length: 2}\n"
    "fill: {height: 1}\n"
    "liquid: {density: 1000}\n";

const std::string kExamples = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks";

TEST(TankFile, EveryExampleTankParses) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    ++count;
    TankProblem p;
    ASSERT_NO_THROW(p = read_tank_file(entry.path().string()));
    EXPECT_EQ(p.source_file, entry.path().string());
  }
  EXPECT_GE(count, 6);
}

TEST(TankFile, ExampleValues) {
  const TankProblem cylinder = read_tank_file(kExamples + "/cylinder.yaml");
  EXPECT_EQ(cylinder.shape.kind, ShapeKind::cylinder);
  EXPECT_EQ(cylinder.shape.radius, 1.0);
  EXPECT_EQ(cylinder.shape.length, 2.0);
  EXPECT_FALSE(cylinder.fill.by_fraction);
  EXPECT_EQ(cylinder.fill.value, 1.0);
  EXPECT_EQ(cylinder.density, 1000.0);
  EXPECT_EQ(cylinder.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_TRUE(cylinder.mesh.graded) << "the automatic sizing of mesh.accuracy";
  EXPECT_EQ(cylinder.mesh.size, 0.0);
  EXPECT_EQ(cylinder.mesh.accuracy, 1e-4);
  EXPECT_EQ(cylinder.mesh.order, 0) << "order: auto";
  EXPECT_TRUE(cylinder.mesh.curved);
  EXPECT_EQ(cylinder.modes, 10);
  EXPECT_FALSE(cylinder.body.has_value());

  const TankProblem capsule = read_tank_file(kExamples + "/capsule.yaml");
  EXPECT_EQ(capsule.shape.kind, ShapeKind::capsule);
  EXPECT_EQ(capsule.shape.bottom.kind, DomeKind::ellipsoidal);
  EXPECT_EQ(capsule.shape.top.kind, DomeKind::ellipsoidal);
  EXPECT_EQ(capsule.shape.top.height_ratio, 0.7);
  EXPECT_TRUE(capsule.fill.by_fraction);
  EXPECT_EQ(capsule.fill.value, 0.6);
  EXPECT_EQ(capsule.density, 1141.0);
  EXPECT_EQ(capsule.gravity, Eigen::Vector3d(0, 0, -25));
  ASSERT_TRUE(capsule.body.has_value());
  EXPECT_EQ(capsule.body->mass, 2000.0);
  EXPECT_EQ(capsule.body->cg, Eigen::Vector3d(0, 0, 3));
  EXPECT_EQ(capsule.body->inertia, Eigen::Vector3d(12000, 12000, 4500).asDiagonal().toDenseMatrix());

  const TankProblem sphere = read_tank_file(kExamples + "/sphere.yaml");
  EXPECT_EQ(sphere.shape.kind, ShapeKind::sphere);
  EXPECT_TRUE(sphere.fill.by_fraction);
  EXPECT_EQ(sphere.fill.value, 0.5);

  const TankProblem box = read_tank_file(kExamples + "/box.yaml");
  EXPECT_EQ(box.shape.kind, ShapeKind::box);
  EXPECT_EQ(box.shape.size, Eigen::Vector3d(2, 1, 1));
  EXPECT_EQ(box.fill.value, 0.5);

  const TankProblem horizontal = read_tank_file(kExamples + "/horizontal_cylinder.yaml");
  EXPECT_EQ(horizontal.shape.axis, Eigen::Vector3d::UnitX());
  EXPECT_EQ(horizontal.shape.origin, Eigen::Vector3d(-1, 0, 0));
  EXPECT_EQ(horizontal.shape.radius, 0.5);
}

TEST(TankFile, StlCylinderIsResolvedNextToTheYaml) {
  const TankProblem p = read_tank_file(kExamples + "/stl_cylinder.yaml");
  EXPECT_EQ(p.shape.kind, ShapeKind::surface);
  EXPECT_EQ(fs::path(p.shape.surface_file).filename(), "cylinder.stl");
  EXPECT_TRUE(fs::exists(p.shape.surface_file));
  const auto& V = p.shape.surface_vertices;
  const auto& F = p.shape.surface_triangles;
  EXPECT_EQ(V.rows(), 2 * 128 + 2);
  EXPECT_EQ(F.rows(), 4 * 128);
  double volume = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    volume += V.row(F(t, 0)).dot(V.row(F(t, 1)).cross(V.row(F(t, 2)))) / 6.0;
  // Inscribed 128-gon prism: area (n/2) R^2 sin(2 pi / n), height 2.
  const double expected = 64.0 * std::sin(2.0 * std::numbers::pi / 128.0) * 2.0;
  EXPECT_NEAR(volume, expected, 1e-5);
  EXPECT_NEAR(V.col(2).minCoeff(), 0.0, 0.0);
  EXPECT_NEAR(V.col(2).maxCoeff(), 2.0, 0.0);
}

TEST(TankFile, Defaults) {
  const TempDir dir;
  const TankProblem p = read_tank_file(dir.write("minimal.yaml", kMinimal));
  EXPECT_EQ(p.shape.origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(p.shape.axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(p.gravity, Eigen::Vector3d(0, 0, -9.81));
  // No mesh.size: the automatic graded sizing (sizes chosen when meshing).
  EXPECT_EQ(p.mesh.size, 0.0);
  EXPECT_TRUE(p.mesh.graded);
  EXPECT_EQ(p.mesh.surface_size, 0.0);
  EXPECT_EQ(p.mesh.order, 0) << "mesh.order auto: P2 on the 3-D path, chosen on the meridian path";
  EXPECT_TRUE(p.mesh.curved);
  EXPECT_EQ(p.modes, 10);
  EXPECT_FALSE(p.body.has_value());

  const TankProblem q = read_tank_file(dir.write(
      "partial.yaml",
      "tank: {shape: capsule, radius: 1, length: +2, axis: [0, 3, 4], domes: {top: hemispherical}}\n"
      "fill: {fraction: 1}\nliquid: {density: 1e3}\nmesh: {order: 1, curved: false}\n"));
  EXPECT_TRUE(q.shape.axis.isApprox(Eigen::Vector3d(0, 0.6, 0.8), 1e-15));
  EXPECT_EQ(q.shape.length, 2.0);
  EXPECT_EQ(q.shape.bottom.kind, DomeKind::flat);
  EXPECT_EQ(q.shape.bottom.height_ratio, 0.0);
  EXPECT_EQ(q.shape.top.kind, DomeKind::hemispherical);
  EXPECT_EQ(q.shape.top.height_ratio, 1.0);
  EXPECT_EQ(q.fill.value, 1.0);
  EXPECT_EQ(q.density, 1000.0);
  EXPECT_EQ(q.mesh.size, 0.0);
  EXPECT_TRUE(q.mesh.graded);
  EXPECT_EQ(q.mesh.order, 1);
  EXPECT_FALSE(q.mesh.curved);
}

// mesh.size alone is uniform (its meaning before grading); surface_size, a number or auto, grades.
TEST(TankFile, MeshSizingKeys) {
  const TempDir dir;
  const auto mesh_of = [&](const std::string& name, const std::string& block) {
    return read_tank_file(dir.write(name + ".yaml", kMinimal + block)).mesh;
  };
  const MeshOptions uniform = mesh_of("uniform", "mesh: {size: 0.08}\n");
  EXPECT_EQ(uniform.size, 0.08);
  EXPECT_FALSE(uniform.graded);
  const MeshOptions surface = mesh_of("surface", "mesh: {surface_size: 0.02}\n");
  EXPECT_EQ(surface.size, 0.0);
  EXPECT_TRUE(surface.graded);
  EXPECT_EQ(surface.surface_size, 0.02);
  const MeshOptions both = mesh_of("both", "mesh: {size: 0.1, surface_size: 0.03}\n");
  EXPECT_EQ(both.size, 0.1);
  EXPECT_TRUE(both.graded);
  EXPECT_EQ(both.surface_size, 0.03);
  const MeshOptions automatic = mesh_of("auto", "mesh: {size: 0.1, surface_size: auto}\n");
  EXPECT_EQ(automatic.size, 0.1);
  EXPECT_TRUE(automatic.graded);
  EXPECT_EQ(automatic.surface_size, 0.0);
}

TEST(TankFile, MissingFile) {
  const TempDir dir;
  const std::string file = dir.write("present.yaml", kMinimal) + ".absent";
  expect_tank_error(file, {"cannot read tank file", "no such file"});
}

struct BadTank {
  std::string name;
  std::string yaml;
  std::vector<std::string> needles;
  std::string surface = {};  // contents of an extra file bad.stl next to the YAML, if not empty
};

void PrintTo(const BadTank& c, std::ostream* os) { *os << c.name; }

class MalformedTank : public testing::TestWithParam<BadTank> {};

TEST_P(MalformedTank, IsRejectedWithFileAndField) {
  const TempDir dir;
  const BadTank& c = GetParam();
  if (!c.surface.empty()) dir.write("bad.stl", c.surface);
  expect_tank_error(dir.write(c.name + ".yaml", c.yaml), c.needles);
}

const std::string kTank = "tank: {shape: cylinder, radius: 1, length: 2}\n";
const std::string kFill = "fill: {height: 1}\n";
const std::string kLiquid = "liquid: {density: 1000}\n";

const BadTank kBadTanks[] = {
    {"malformed_yaml", "tank: {shape: cylinder\nfill: [1, 2\n", {"line ", "column ", "expected valid YAML"}},
    {"empty_file", "", {"document: file is empty"}},
    {"two_documents", kMinimal + "---\n" + kMinimal, {"more than one YAML document"}},
    {"root_is_list", "- tank\n- fill\n", {"document: a list of 2 items is not a map", "tank, fill, liquid"}},
    {"excitation_without_type",
     kMinimal + "excitation: {kind: sine}\n",
     {"excitation.type: missing"}},
    {"excitation_bad_type",
     kMinimal + "excitation: {type: impulse, point: [0, 0, 0]}\n",
     {"excitation.type", "step, sine_sweep or table"}},
    {"excitation_sweep_without_duration",
     kMinimal + "excitation: {type: sine_sweep, point: [0, 0, 0], amplitude: [1, 0, 0], f0: 0.1, f1: 1}\n",
     {"excitation.duration: missing"}},
    {"simulation_negative_step",
     kMinimal + "simulation: {time_step: -0.01, end_time: 1}\n",
     {"simulation.time_step", "> 0"}},
    {"unknown_nested_key",
     kMinimal + "mesh: {sise: 0.1}\n",
     {"mesh.sise: unknown key", "size, surface_size, order, curved"}},
    {"duplicate_key", kMinimal + "liquid: {density: 900}\n", {"liquid: duplicate key"}},
    {"tank_not_map", "tank: cylinder\n" + kFill + kLiquid, {"tank: cylinder is not a map"}},
    {"negative_radius",
     "tank: {shape: cylinder, radius: -1, length: 2}\n" + kFill + kLiquid,
     {"tank.radius: -1 is not positive (expected a radius > 0 in m)"}},
    {"radius_not_number",
     "tank: {shape: cylinder, radius: one, length: 2}\n" + kFill + kLiquid,
     {"tank.radius: one is not a number"}},
    {"radius_quoted",
     "tank: {shape: cylinder, radius: \"1.0\", length: 2}\n" + kFill + kLiquid,
     {"tank.radius: \"1.0\" is a string, not a number"}},
    {"radius_nan",
     "tank: {shape: cylinder, radius: .nan, length: 2}\n" + kFill + kLiquid,
     {"tank.radius: .nan is not finite"}},
    {"missing_shape",
     "tank: {radius: 1, length: 2}\n" + kFill + kLiquid,
     {"tank.shape: missing", "cylinder, sphere"}},
    {"unknown_shape",
     "tank: {shape: pyramid, radius: 1}\n" + kFill + kLiquid,
     {"tank.shape: \"pyramid\" is not a known shape"}},
    {"missing_radius",
     "tank: {shape: cylinder, length: 2}\n" + kFill + kLiquid,
     {"tank.radius: missing", "shape cylinder"}},
    {"key_of_other_shape",
     "tank: {shape: cylinder, radius: 1, length: 2, semi_axes: [1, 1, 1]}\n" + kFill + kLiquid,
     {"tank.semi_axes: not used by shape cylinder", "only shape, radius, length, origin, axis"}},
    {"unknown_tank_key",
     "tank: {shape: sphere, radius: 1, colour: red}\n" + kFill + kLiquid,
     {"tank.colour: unknown key"}},
    {"semi_axis_zero",
     "tank: {shape: ellipsoid, semi_axes: [1, 0, 1]}\n" + kFill + kLiquid,
     {"tank.semi_axes[1]: 0 is not positive"}},
    {"box_size_short",
     "tank: {shape: box, size: [1, 1]}\n" + kFill + kLiquid,
     {"tank.size: the list has 2 items, not 3"}},
    {"zero_axis",
     "tank: {shape: cylinder, radius: 1, length: 2, axis: [0, 0, 0]}\n" + kFill + kLiquid,
     {"tank.axis: [0, 0, 0] has zero length"}},
    {"dome_unknown",
     "tank: {shape: capsule, radius: 1, length: 2, domes: {bottom: conical}}\n" + kFill + kLiquid,
     {"tank.domes.bottom: conical is not a dome kind", "flat, hemispherical or {ellipsoidal: k}"}},
    {"dome_ratio_negative",
     "tank: {shape: capsule, radius: 1, length: 2, domes: {top: {ellipsoidal: -0.7}}}\n" + kFill + kLiquid,
     {"tank.domes.top.ellipsoidal: -0.7 is not positive"}},
    {"dome_ratio_missing",
     "tank: {shape: capsule, radius: 1, length: 2, domes: {top: ellipsoidal}}\n" + kFill + kLiquid,
     {"tank.domes.top: ellipsoidal needs its height ratio"}},
    {"domes_unknown_key",
     "tank: {shape: capsule, radius: 1, length: 2, domes: {middle: flat}}\n" + kFill + kLiquid,
     {"tank.domes.middle: unknown key", "bottom, top"}},
    {"missing_fill", kTank + kLiquid, {"fill: missing"}},
    {"both_fills",
     kTank + "fill: {height: 1, fraction: 0.5}\n" + kLiquid,
     {"fill: both height and fraction"}},
    {"no_fill_value", kTank + "fill: {}\n" + kLiquid, {"fill: neither height nor fraction"}},
    {"fraction_above_one",
     kTank + "fill: {fraction: 1.5}\n" + kLiquid,
     {"fill.fraction: 1.5 is outside (0, 1]"}},
    {"fraction_zero", kTank + "fill: {fraction: 0}\n" + kLiquid, {"fill.fraction: 0 is outside (0, 1]"}},
    {"height_zero", kTank + "fill: {height: 0}\n" + kLiquid, {"fill.height: 0 is not positive"}},
    {"missing_density", kTank + kFill + "liquid: {}\n", {"liquid.density: missing"}},
    {"density_zero", kTank + kFill + "liquid: {density: 0}\n", {"liquid.density: 0 is not positive"}},
    {"gravity_short", kMinimal + "gravity: [0, -9.81]\n", {"gravity: the list has 2 items, not 3"}},
    {"gravity_zero", kMinimal + "gravity: [0, 0.0, -0]\n", {"gravity: [0, 0.0, -0] has zero length"}},
    {"gravity_infinite", kMinimal + "gravity: [0, 0, -.inf]\n", {"gravity[2]: -.inf is not finite"}},
    {"gravity_map", kMinimal + "gravity: {z: -9.81}\n", {"gravity: a map is not a list"}},
    {"mesh_size_zero", kMinimal + "mesh: {size: 0}\n", {"mesh.size: 0 is not positive"}},
    {"mesh_surface_size_zero", kMinimal + "mesh: {surface_size: 0}\n", {"mesh.surface_size: 0 is not positive", "or auto"}},
    {"mesh_surface_size_word", kMinimal + "mesh: {surface_size: fine}\n", {"mesh.surface_size: fine is not a number"}},
    {"mesh_surface_size_above_size",
     kMinimal + "mesh: {size: 0.05, surface_size: 0.1}\n",
     {"mesh.surface_size: 0.1 is larger than mesh.size 0.05", "at most mesh.size"}},
    {"mesh_order_five", kMinimal + "mesh: {order: 5}\n", {"mesh.order: 5 is not 1, 2, 3 or 4"}},
    {"mesh_order_fraction", kMinimal + "mesh: {order: 1.5}\n", {"mesh.order: 1.5 is not an integer"}},
    {"mesh_curved_word",
     kMinimal + "mesh: {curved: maybe}\n",
     {"mesh.curved: maybe is not a boolean", "true or false"}},
    {"mesh_empty", kMinimal + "mesh:\n", {"mesh: an empty value is not a map"}},
    {"modes_zero", kMinimal + "analysis: {modes: 0}\n", {"analysis.modes: 0 is out of range", "[1, 1000]"}},
    {"body_mass_negative",
     kMinimal + "body: {mass: -5, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}\n",
     {"body.mass: -5 is not positive"}},
    {"body_missing_inertia", kMinimal + "body: {mass: 5, cg: [0, 0, 0]}\n", {"body.inertia: missing"}},
    {"inertia_not_symmetric",
     kMinimal + "body: {mass: 5, cg: [0, 0, 0], inertia: [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}\n",
     {"body.inertia: the matrix is not symmetric: [0][1] = 0.5 but [1][0] = 0"}},
    {"inertia_indefinite",
     kMinimal + "body: {mass: 5, cg: [0, 0, 0], inertia: [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}\n",
     {"body.inertia: the matrix is not positive definite: smallest eigenvalue -1"}},
    {"inertia_two_rows",
     kMinimal + "body: {mass: 5, cg: [0, 0, 0], inertia: [[1, 0, 0], [0, 1, 0]]}\n",
     {"body.inertia: the matrix has 2 rows, not 3"}},
    {"inertia_short_row",
     kMinimal + "body: {mass: 5, cg: [0, 0, 0], inertia: [[1, 0], [0, 1, 0], [0, 0, 1]]}\n",
     {"body.inertia[0]: the list has 2 items, not 3"}},
    {"surface_file_absent",
     "tank: {shape: surface, file: absent.stl}\n" + kFill + kLiquid,
     {"tank.file: ", "absent.stl: cannot read surface file: no such file"}},
    {"surface_file_open",
     "tank: {shape: surface, file: bad.stl}\n" + kFill + kLiquid,
     {"tank.file: ", "bad.stl: surface is open: 3 boundary edges"},
     ascii_stl(open_tetrahedron())},
};

INSTANTIATE_TEST_SUITE_P(TankFile, MalformedTank, testing::ValuesIn(kBadTanks),
                         [](const testing::TestParamInfo<BadTank>& info) { return info.param.name; });

TEST(SurfaceFile, StlAndOffGiveTheSameMesh) {
  const TempDir dir;
  const auto tris = unit_tetrahedron();
  // Vertex order of first use in unit_tetrahedron(): (0,0,0), (0,1,0), (1,0,0), (0,0,1).
  const std::string off =
      "# tetrahedron\nOFF 4 4 6\n"
      "0 0 0\n0 1 0 0.5 0.5 0.5\n1 0 0\n0 0 1\n"
      "3 0 1 2\n3 0 2 3\n3 0 3 1\n3 2 1 3 255 0 0\n";
  Eigen::MatrixX3d V_ascii, V_binary, V_solid, V_off;
  Eigen::MatrixX3i F_ascii, F_binary, F_solid, F_off;
  read_surface_file(dir.write("t_ascii.stl", ascii_stl(tris)), V_ascii, F_ascii);
  read_surface_file(dir.write("t_binary.stl", binary_stl(tris, "binary tetrahedron")), V_binary, F_binary);
  // A binary header starting with "solid" must still be read as binary (detection by size).
  read_surface_file(dir.write("t_solid.stl", binary_stl(tris, "solid but binary")), V_solid, F_solid);
  read_surface_file(dir.write("t.off", off), V_off, F_off);

  Eigen::MatrixX3d V_expected(4, 3);
  V_expected << 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1;
  Eigen::MatrixX3i F_expected(4, 3);
  F_expected << 0, 1, 2, 0, 2, 3, 0, 3, 1, 2, 1, 3;
  EXPECT_EQ(V_ascii, V_expected);
  EXPECT_EQ(F_ascii, F_expected);
  EXPECT_EQ(V_binary, V_expected);
  EXPECT_EQ(F_binary, F_expected);
  EXPECT_EQ(V_solid, V_expected);
  EXPECT_EQ(F_solid, F_expected);
  EXPECT_EQ(V_off, V_expected);
  EXPECT_EQ(F_off, F_expected);
}

TEST(SurfaceFile, NearlyCoincidentVerticesAreWelded) {
  const TempDir dir;
  auto tris = unit_tetrahedron();
  tris[3][2] += Eigen::Vector3d(1e-12, -1e-12, 0);
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  read_surface_file(dir.write("near.stl", ascii_stl(tris)), V, F);
  EXPECT_EQ(V.rows(), 4);
  EXPECT_EQ(F.rows(), 4);
}

TEST(SurfaceFile, OpenSurfaceIsRejected) {
  const TempDir dir;
  expect_surface_error(dir.write("open.stl", binary_stl(open_tetrahedron(), "open")),
                       {"surface is open: 3 boundary edges", "expected a closed surface"});
}

TEST(SurfaceFile, EdgeSharedByFourTrianglesIsNonManifold) {
  const TempDir dir;
  // The same tetrahedron turned half a turn about the x axis shares the edge (0,0,0)-(1,0,0).
  const auto second = tetrahedron({0, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 0, -1});
  expect_surface_error(dir.write("crowded.stl", ascii_stl(joined(unit_tetrahedron(), second))),
                       {"surface is non-manifold: 1 edge shared by more than two triangles", "shared by 4"});
}

TEST(SurfaceFile, InconsistentOrientationIsNonManifold) {
  const TempDir dir;
  auto tris = unit_tetrahedron();
  std::swap(tris[1][1], tris[1][2]);
  expect_surface_error(dir.write("twisted.stl", ascii_stl(tris)),
                       {"surface is non-manifold: inconsistent orientation at 3 edges"});
}

TEST(SurfaceFile, TouchingAtAVertexIsNonManifold) {
  const TempDir dir;
  const auto mirrored = tetrahedron({0, 0, 0}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1});
  expect_surface_error(dir.write("pinched.stl", ascii_stl(joined(unit_tetrahedron(), mirrored))),
                       {"surface is non-manifold: 1 vertex where separate sheets touch", "(0, 0, 0)"});
}

TEST(SurfaceFile, InvertedSurfaceIsRejected) {
  const TempDir dir;
  expect_surface_error(dir.write("inverted.stl", binary_stl(flipped(unit_tetrahedron()), "inverted")),
                       {"surface is inverted (normals point inwards)", "signed volume -0.166667"});
}

TEST(SurfaceFile, DegenerateTriangleIsRejected) {
  const TempDir dir;
  // The apex in the base plane on the hypotenuse: face (1,0,0), (0,1,0), apex has zero area.
  const auto flat = tetrahedron({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0});
  expect_surface_error(dir.write("flat.stl", ascii_stl(flat)), {"degenerate (zero-area) triangle"});
}

TEST(SurfaceFile, ComponentsMustNestConsistently) {
  const TempDir dir;
  const auto big = transformed(unit_tetrahedron(), 10.0, Eigen::Vector3d::Zero());
  const auto small_inside = transformed(unit_tetrahedron(), 0.5, Eigen::Vector3d(1, 1, 1));
  const auto small_outside = transformed(unit_tetrahedron(), 0.5, Eigen::Vector3d(20, 0, 0));
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;

  expect_surface_error(dir.write("two_tanks.stl", ascii_stl(joined(big, small_outside))),
                       {"surface bounds separate bodies: surface component 1 of 2 and component 2 do not touch",
                        "the liquid would not be connected"});
  read_surface_file(dir.write("cavity.stl", ascii_stl(joined(big, flipped(small_inside)))), V, F);
  EXPECT_EQ(F.rows(), 8);
  expect_surface_error(dir.write("loose_inverted.stl", ascii_stl(joined(big, flipped(small_outside)))),
                       {"surface is inverted (normals point inwards): surface component 2 of 2"});
  expect_surface_error(dir.write("nested.stl", ascii_stl(joined(big, small_inside))),
                       {"surface component 2 of 2 lies inside the region bounded by the others"});
}

TEST(SurfaceFile, BrokenFilesAreRejected) {
  const TempDir dir;
  const auto tris = unit_tetrahedron();
  std::string truncated = binary_stl(tris, "binary");
  truncated.resize(truncated.size() - 10);
  expect_surface_error(dir.write("truncated.stl", truncated),
                       {"truncated or corrupt binary STL", "announces 4 triangles, i.e. 284 bytes", "274"});
  std::string truncated_solid = binary_stl(tris, "solid");
  truncated_solid.resize(truncated_solid.size() - 10);
  expect_surface_error(dir.write("truncated_solid.stl", truncated_solid),
                       {"truncated or corrupt binary STL"});
  expect_surface_error(dir.write("garbage.stl", "hello world\n"), {"unrecognised surface file format"});
  expect_surface_error(dir.write("empty.stl", "solid nothing\nendsolid nothing\n"), {"holds no triangles"});
  expect_surface_error(dir.write("empty_binary.stl", binary_stl({}, "none")), {"holds no triangles"});
  expect_surface_error(
      dir.write("cut.stl", "solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0\n"),
      {"line 5: found end of file (expected a number)"});
  expect_surface_error(dir.write("typo.stl", "solid t\nfacet normal 0 0 1\n outer lop\n"),
                       {"line 3: found 'lop' (expected 'loop')"});
  expect_surface_error(dir.write("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n"),
                       {"line 7: face with '4' vertices (expected triangles only"});
  expect_surface_error(dir.write("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n1 1 0\n3 0 1 3\n"),
                       {"line 6: vertex index '3' out of range"});
  expect_surface_error(dir.write("short.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n" + std::string(60, '#')),
                       {"file ends after 2 of 4 vertices"});
  expect_surface_error(dir.write("counts.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n"),
                       {"OFF header announces 4 vertices and 4 faces, more than a file of 22 bytes can hold"});
  expect_surface_error(dir.write("present.stl", ascii_stl(tris)) + ".absent",
                       {"cannot read surface file: no such file"});
}

}  // namespace
}  // namespace sloshfem
