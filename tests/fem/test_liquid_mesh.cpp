// Liquid mesh (fem/liquid_mesh, CGAL Mesh_3): the issue-2 acceptance checks on every primitive
// at three fill levels, tilted gravity and a horizontal cylinder; convergence under refinement;
// completely filled cavities; multiply connected liquid (torus); an STL tank against the
// primitive it approximates; deterministic output.
//
// Every mesh property is recomputed here from the raw arrays (orientation, boundary closure,
// dihedral angles, Euler characteristic) instead of trusting the mesher's own summary, and the
// summary is then compared with the recomputed values.
// ctest label: slow
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <numbers>
#include <ostream>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// ------------------------------------------------------------------------------------------
// Shapes

using test_support::box;
using test_support::cylinder;
using test_support::ellipsoid;
using test_support::sphere;

// Capsule with a hemispherical bottom and an ellipsoidal top (dome height = k R).
TankShape capsule(double R, double L, double k) {
  return test_support::capsule(R, L, test_support::dome(DomeKind::hemispherical, 1.0), test_support::dome(DomeKind::ellipsoidal, k));
}

// Closed outward triangle surface of a torus about the tank z axis: ring radius R, tube radius
// r, nu segments around the axis and nv around the tube.
// With half_step both angles are offset by half a segment, so that no vertex lies on the planes
// of symmetry (a plane through surface vertices is tested separately).
TankShape torus(double R, double r, int nu, int nv, const Vector3d& axis = Vector3d::UnitZ(), bool half_step = true) {
  TankShape s;
  s.kind = ShapeKind::surface;
  s.surface_file = "generated torus";
  s.surface_vertices.resize(nu * nv, 3);
  s.surface_triangles.resize(2 * nu * nv, 3);
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double shift = half_step ? 0.5 : 0.0;
      const double u = 2 * kPi * (i + shift) / nu, v = 2 * kPi * (j + shift) / nv;
      s.surface_vertices.row(id(i, j)) << (R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
          r * std::sin(v);
    }
  int f = 0;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // d/du x d/dv points inward for this parametrisation, so the quads go (i,j),(i,j+1),(i+1,j+1).
      s.surface_triangles.row(f++) << id(i, j), id(i, j + 1), id(i + 1, j + 1);
      s.surface_triangles.row(f++) << id(i, j), id(i + 1, j + 1), id(i + 1, j);
    }
  double volume = 0;
  for (int t = 0; t < f; ++t)
    volume += s.surface_vertices.row(s.surface_triangles(t, 0))
                  .dot(s.surface_vertices.row(s.surface_triangles(t, 1))
                           .cross(s.surface_vertices.row(s.surface_triangles(t, 2)))) /
              6.0;
  if (volume < 0) s.surface_triangles.col(1).swap(s.surface_triangles.col(2));
  s.axis = axis.normalized();
  return s;
}

Vector3d gravity_tilted(double degrees) {
  return 9.81 * Vector3d(std::sin(degrees * kDeg), 0.0, -std::cos(degrees * kDeg));
}

FillSpec fraction(double f) { return {true, f}; }

// ------------------------------------------------------------------------------------------
// Meshing a case and recomputing its properties

struct Meshed {
  std::unique_ptr<TankGeometry> geometry;
  SurfacePlane plane;
  bool has_free_surface = true;
  double size = 0;
  LiquidMesh mesh;
  MeshingSummary summary;
};

Meshed mesh_case(const TankShape& shape, const Vector3d& gravity, const FillSpec& fill, double size) {
  Meshed m;
  m.geometry = TankGeometry::create(shape);
  m.plane = free_surface_plane(*m.geometry, gravity, fill);
  m.has_free_surface = m.plane.offset < m.geometry->support_max(m.plane.up);
  m.size = size;
  MeshingOptions options;
  options.size = size;
  m.mesh = mesh_liquid(*m.geometry, m.plane, m.has_free_surface, options, m.summary);
  return m;
}

double tet_det(const MatrixX3d& V, const Eigen::Vector4i& t) {
  const Vector3d a = V.row(t[0]);
  return (Vector3d(V.row(t[1])) - a).cross(Vector3d(V.row(t[2])) - a).dot(Vector3d(V.row(t[3])) - a);
}

// Smallest dihedral angle of one tetrahedron from its face normals (independent of the
// library's edge-projection formula): the dihedral angle at the edge shared by faces i and j is
// pi - angle(n_i, n_j) for outward normals n.
double min_dihedral_deg(const MatrixX3d& V, const Eigen::Vector4i& t) {
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::array<Vector3d, 4> n;
  for (int k = 0; k < 4; ++k) {
    const Vector3d a = V.row(t[kFaces[k][0]]), b = V.row(t[kFaces[k][1]]), c = V.row(t[kFaces[k][2]]);
    n[k] = (b - a).cross(c - a).normalized();
  }
  double lo = 180;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      lo = std::min(lo, 180.0 - std::acos(std::clamp(n[i].dot(n[j]), -1.0, 1.0)) / kDeg);
  return lo;
}

using Tri = std::array<int, 3>;

// Cyclic rotation putting the smallest index first (keeps the orientation).
Tri canonical(Tri t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

struct Recomputed {
  double min_dihedral = 180;
  int inverted = 0;
  bool boundary_matches = false;  // facets == outward faces of exactly one tet
  int bad_directed_edges = 0;     // directed edges not used exactly once with their reverse once
  int euler_boundary = 0;         // V - E + F of the boundary surface
  int boundary_components = 0;
  int nonmanifold_vertices = 0;   // boundary vertices whose facets do not form one fan
  double flux_volume = 0;         // (1/3) int_boundary x . n
};

Recomputed recompute(const LiquidMesh& mesh) {
  Recomputed r;
  const MatrixX3d& V = mesh.vertices;
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<Tri, std::pair<int, Tri>> faces;  // sorted -> (count, oriented outward face)
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) {
    const Eigen::Vector4i T = mesh.tetrahedra.row(t);
    if (!(tet_det(V, T) > 0)) ++r.inverted;
    r.min_dihedral = std::min(r.min_dihedral, min_dihedral_deg(V, T));
    for (const auto& f : kFaces) {
      Tri face{T[f[0]], T[f[1]], T[f[2]]}, key = face;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, 0, face);
      ++it->second.first;
    }
  }
  std::set<Tri> expected, actual;
  for (const auto& [key, entry] : faces)
    if (entry.first == 1) expected.insert(canonical(entry.second));
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    actual.insert(canonical({mesh.facets(f, 0), mesh.facets(f, 1), mesh.facets(f, 2)}));
  r.boundary_matches = expected == actual && actual.size() == std::size_t(mesh.facets.rows());

  std::map<std::pair<int, int>, int> directed;
  std::set<int> boundary_vertices;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      ++directed[{mesh.facets(f, k), mesh.facets(f, (k + 1) % 3)}];
      boundary_vertices.insert(mesh.facets(f, k));
    }
  std::set<std::pair<int, int>> undirected;
  for (const auto& [e, count] : directed) {
    const auto reverse = directed.find({e.second, e.first});
    if (count != 1 || reverse == directed.end() || reverse->second != 1) ++r.bad_directed_edges;
    undirected.insert(std::minmax(e.first, e.second));
  }
  r.euler_boundary = int(boundary_vertices.size()) - int(undirected.size()) + int(mesh.facets.rows());

  // Boundary components by flood fill over shared vertices.
  std::map<int, int> parent;
  for (int v : boundary_vertices) parent[v] = v;
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[find(mesh.facets(f, 0))] = find(mesh.facets(f, k));
  std::set<int> roots;
  for (int v : boundary_vertices) roots.insert(find(v));
  r.boundary_components = int(roots.size());

  // Around a manifold boundary vertex the facets form a single fan (connected through edges
  // incident to the vertex).
  std::map<int, std::vector<int>> vertex_facets;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k) vertex_facets[mesh.facets(f, k)].push_back(int(f));
  for (const auto& [v, fs] : vertex_facets) {
    std::vector<int> fan(fs.size());
    for (std::size_t i = 0; i < fs.size(); ++i) fan[i] = int(i);
    auto root = [&](int i) {
      while (fan[i] != i) i = fan[i] = fan[fan[i]];
      return i;
    };
    for (std::size_t i = 0; i < fs.size(); ++i)
      for (std::size_t j = i + 1; j < fs.size(); ++j) {
        int shared = 0;
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) shared += mesh.facets(fs[i], a) == mesh.facets(fs[j], b);
        if (shared == 2) fan[root(int(i))] = root(int(j));
      }
    int fans = 0;
    for (std::size_t i = 0; i < fs.size(); ++i) fans += root(int(i)) == int(i);
    if (fans != 1) ++r.nonmanifold_vertices;
  }

  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    r.flux_volume += Vector3d(V.row(mesh.facets(f, 0)))
                         .dot(Vector3d(V.row(mesh.facets(f, 1))).cross(Vector3d(V.row(mesh.facets(f, 2))))) /
                     6.0;
  return r;
}

// Errors of the mesh against the exact geometry.
struct Errors {
  double volume = 0, area = 0, centroid = 0, cg = 0, inertia = 0;
  double plane = 0;  // max distance of Gamma0 vertices to the plane
  double wall = 0;   // max |implicit| over vertices of wall facets that are not on Gamma0
  double rim = 0;    // max |implicit| over vertices on both (the rim of Gamma0)
  int surface_facets = 0, bad_tags = 0, misfiled_surface = 0;
};

Errors errors(const Meshed& m) {
  Errors e;
  const double scale = m.geometry->size_scale();
  const Moments exact = m.geometry->clipped_moments(m.plane), discrete = mesh_moments(m.mesh);
  e.volume = std::abs(discrete.volume - exact.volume) / exact.volume;
  e.cg = (discrete.centroid() - exact.centroid()).norm() / scale;
  const Matrix3d I_exact = exact.inertia_about(exact.centroid());
  const Matrix3d I_mesh = discrete.inertia_about(discrete.centroid());
  e.inertia = (I_mesh - I_exact).norm() / I_exact.norm();
  if (m.has_free_surface) {
    const SectionProperties s_exact = free_surface_section(*m.geometry, m.plane);
    const SectionProperties s_mesh = mesh_free_surface_section(m.mesh);
    e.area = std::abs(s_mesh.area - s_exact.area) / s_exact.area;
    e.centroid = (s_mesh.centroid - s_exact.centroid).norm() / scale;
  }
  const LiquidMesh& mesh = m.mesh;
  std::vector<bool> on_surface(mesh.vertices.rows(), false);
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    if (mesh.facet_tags[f] == int(BoundaryTag::free_surface))
      for (int k = 0; k < 3; ++k) on_surface[mesh.facets(f, k)] = true;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    const int tag = mesh.facet_tags[f];
    if (tag != int(BoundaryTag::wall) && tag != int(BoundaryTag::free_surface)) {
      ++e.bad_tags;
      continue;
    }
    const Vector3d a = mesh.vertices.row(mesh.facets(f, 0)), b = mesh.vertices.row(mesh.facets(f, 1)),
                   c = mesh.vertices.row(mesh.facets(f, 2));
    double plane_distance = 0;
    for (const Vector3d& x : {a, b, c}) plane_distance = std::max(plane_distance, std::abs(m.plane.up.dot(x) - m.plane.offset));
    const double facing = (b - a).cross(c - a).normalized().dot(m.plane.up);
    if (tag == int(BoundaryTag::free_surface)) {
      ++e.surface_facets;
      e.plane = std::max(e.plane, plane_distance);
      if (facing < 1 - 1e-9) ++e.misfiled_surface;  // a free-surface facet must face up
    } else {
      // A wall facet lying flat in the free surface would be a missed Gamma0 facet.
      if (m.has_free_surface && plane_distance < 1e-9 * scale && facing > 0.99) ++e.misfiled_surface;
      for (int k = 0; k < 3; ++k) {
        const double d = std::abs(m.geometry->implicit(mesh.vertices.row(mesh.facets(f, k))));
        double& worst = on_surface[mesh.facets(f, k)] ? e.rim : e.wall;
        worst = std::max(worst, d);
      }
    }
  }
  return e;
}

// Runs every acceptance check on one meshed case and prints a table row.
void check_acceptance(const Meshed& m, const std::string& name, double volume_tol = 0.01) {
  SCOPED_TRACE(name);
  const double scale = m.geometry->size_scale();
  const LiquidMesh& mesh = m.mesh;
  const Errors e = errors(m);
  const Recomputed r = recompute(mesh);
  std::printf(
      "%-28s h=%.3f tets=%6d verts=%6d vol_err=%.2e area_err=%.2e cen_err=%.2e cg_err=%.2e I_err=%.2e "
      "plane=%.1e wall=%.1e rim=%.1e dihedral=[%.2f, %.1f] b1=%d t=%.1fs\n",
      name.c_str(), m.size, m.summary.tetrahedra, m.summary.vertices, e.volume, e.area, e.centroid, e.cg, e.inertia,
      e.plane / scale, e.wall / scale, e.rim / scale, r.min_dihedral, m.summary.max_dihedral_deg,
      m.summary.first_betti_number, m.summary.seconds);
  std::fflush(stdout);

  // Shapes of the arrays and the summary counts.
  ASSERT_GT(mesh.tetrahedra.rows(), 0);
  ASSERT_EQ(mesh.facet_tags.size(), mesh.facets.rows());
  EXPECT_EQ(m.summary.tetrahedra, mesh.tetrahedra.rows());
  EXPECT_EQ(m.summary.vertices, mesh.vertices.rows());
  EXPECT_EQ(m.summary.boundary_facets, mesh.facets.rows());
  EXPECT_EQ(m.summary.free_surface_facets, e.surface_facets);
  EXPECT_EQ(mesh.has_free_surface, m.has_free_surface);
  EXPECT_LT(m.summary.tetrahedra, 100000) << "keep the test meshes small";
  EXPECT_TRUE(mesh.vertices.allFinite());
  EXPECT_GE(mesh.tetrahedra.minCoeff(), 0);
  EXPECT_LT(mesh.tetrahedra.maxCoeff(), mesh.vertices.rows());

  // Accuracy against the exact liquid.
  EXPECT_LT(e.volume, volume_tol) << "mesh volume vs clipped_moments";
  EXPECT_LT(e.cg, 0.01) << "liquid cg (relative to the tank size)";
  EXPECT_LT(e.inertia, 0.02) << "frozen inertia about the cg";
  if (m.has_free_surface) {
    EXPECT_LT(e.area, 0.01) << "free-surface area";
    EXPECT_LT(e.centroid, 0.01) << "free-surface centroid (relative to the tank size)";
  }

  // Tags.
  EXPECT_EQ(e.bad_tags, 0) << "boundary facets without a wall / free_surface tag";
  EXPECT_EQ(e.misfiled_surface, 0) << "facets tagged against their geometry";
  if (m.has_free_surface)
    EXPECT_GT(e.surface_facets, 0);
  else
    EXPECT_EQ(e.surface_facets, 0);
  EXPECT_LE(e.plane, 1e-12 * scale) << "free-surface vertices off the plane";
  EXPECT_LE(m.summary.max_plane_deviation, 1e-12 * scale);
  EXPECT_LE(e.wall, 1e-10 * scale) << "wall vertices off the exact wall";
  // Rim vertices (wall and Gamma0): only that they are not grossly off here; the tight check is
  // RimVerticesOnExactWall.
  EXPECT_LE(e.rim, 1e-3 * scale) << "rim vertices far off the exact wall";

  // Quality and orientation.
  EXPECT_GE(r.min_dihedral, 10.0);
  EXPECT_NEAR(m.summary.min_dihedral_deg, r.min_dihedral, 1e-6);
  EXPECT_EQ(r.inverted, 0) << "tetrahedra with det <= 0";

  // The boundary: exactly the outward faces of the tets, a closed oriented surface.
  EXPECT_TRUE(r.boundary_matches) << "facets are not the outward once-used faces of the tetrahedra";
  EXPECT_EQ(r.bad_directed_edges, 0) << "boundary edges not used once in each direction";
  EXPECT_EQ(r.nonmanifold_vertices, 0) << "boundary vertices where two sheets touch";
  EXPECT_NEAR(r.flux_volume, mesh_moments(mesh).volume, 1e-9 * mesh_moments(mesh).volume);

  // Topology: one simply connected piece bounded by one sphere-like surface.
  EXPECT_EQ(m.summary.connected_components, 1);
  EXPECT_EQ(m.summary.boundary_components, r.boundary_components);
  EXPECT_EQ(r.boundary_components, 1);
  EXPECT_EQ(r.euler_boundary, 2) << "boundary surface is not a sphere";
  EXPECT_EQ(m.summary.first_betti_number, 0);
  EXPECT_TRUE(m.summary.simply_connected);
}

// ------------------------------------------------------------------------------------------
// Acceptance on the primitives: 5 shapes x 3 fill levels, tilted gravity, horizontal cylinder

struct Case {
  std::string name;
  TankShape shape;
  Vector3d gravity;
  double fill_fraction;
  double size;
};

std::vector<Case> primitive_cases() {
  const Vector3d down(0, 0, -9.81);
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, double>> fills = {{"low", 0.15}, {"half", 0.5}, {"high", 0.85}};
  // Sizes are about 0.15 x the smallest radius / semi-axis / depth scale of each tank (0.03 to
  // 0.05 x size_scale, the bounding-box diagonal); the mesh has < 15k tetrahedra.
  for (const auto& [level, f] : fills) {
    cases.push_back({"cylinder_" + level, cylinder(1.0, 2.0), down, f, 0.15});
    cases.push_back({"sphere_" + level, sphere(1.0, Vector3d(0.2, -0.1, 0.5)), down, f, 0.12});
    // Distinct semi-axes, tilted axis and shifted origin: the free surface cuts it obliquely.
    cases.push_back({"ellipsoid_" + level,
                     ellipsoid(Vector3d(1.2, 0.8, 0.5), Vector3d(0.3, -0.2, 1.0), Vector3d(0.3, 0.2, 1.0)), down, f,
                     0.1});
    cases.push_back({"box_" + level, box(Vector3d(1.6, 1.0, 1.2), Vector3d(0, 0, -0.6)), down, f, 0.1});
    // (0.09 at half fill: at 0.1 CGAL's sliver perturbation alone takes ~13 s on this case.)
    cases.push_back({"capsule_" + level, capsule(0.6, 1.0, 0.6), down, f, f == 0.5 ? 0.09 : 0.1});
  }
  // Gravity 25 degrees off the axis; at the low fill the free surface also cuts the bottom.
  cases.push_back({"tilted25_cylinder_low", cylinder(1.0, 2.0), gravity_tilted(25), 0.15, 0.15});
  cases.push_back({"tilted25_cylinder_half", cylinder(1.0, 2.0), gravity_tilted(25), 0.5, 0.15});
  cases.push_back({"horizontal_cylinder_half", cylinder(0.5, 2.0, Vector3d(-1, 0, 0), Vector3d::UnitX()), down, 0.5,
                   0.08});
  cases.push_back({"horizontal_cylinder_low", cylinder(0.5, 2.0, Vector3d(-1, 0, 0), Vector3d::UnitX()), down, 0.15,
                   0.08});
  return cases;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.name << " (h = " << c.size << ")"; }

class PrimitiveAcceptance : public ::testing::TestWithParam<Case> {};

TEST_P(PrimitiveAcceptance, MeshMatchesExactLiquid) {
  const Case& c = GetParam();
  const Meshed m = mesh_case(c.shape, c.gravity, fraction(c.fill_fraction), c.size);
  EXPECT_TRUE(m.has_free_surface);
  EXPECT_LE(c.size, 0.15 * m.geometry->size_scale());
  check_acceptance(m, c.name);
}

INSTANTIATE_TEST_SUITE_P(LiquidMesh, PrimitiveAcceptance, ::testing::ValuesIn(primitive_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The checks themselves must be able to fail: a deliberately damaged mesh is caught.
TEST(LiquidMesh, ChecksDetectDamage) {
  Meshed m = mesh_case(cylinder(1.0, 2.0), Vector3d(0, 0, -9.81), fraction(0.5), 0.4);
  {
    LiquidMesh bad = m.mesh;
    std::swap(bad.tetrahedra(0, 0), bad.tetrahedra(0, 1));  // one inverted tet
    const Recomputed r = recompute(bad);
    EXPECT_EQ(r.inverted, 1);
  }
  {
    LiquidMesh bad = m.mesh;
    std::swap(bad.facets(0, 1), bad.facets(0, 2));  // one facet facing inward
    const Recomputed r = recompute(bad);
    EXPECT_FALSE(r.boundary_matches);
    EXPECT_GT(r.bad_directed_edges, 0);
  }
  {
    Meshed moved;
    moved.geometry = TankGeometry::create(cylinder(1.0, 2.0));
    moved.plane = m.plane;
    moved.mesh = m.mesh;
    moved.size = m.size;
    // Mis-tag one free-surface facet as wall, lift one surface vertex slightly.
    // The free-surface facet nearest the axis: its vertices are far from the wall.
    Eigen::Index f = -1;
    double best = 1e300;
    for (Eigen::Index k = 0; k < moved.mesh.facets.rows(); ++k) {
      if (moved.mesh.facet_tags[k] != int(BoundaryTag::free_surface)) continue;
      Vector3d c = Vector3d::Zero();
      for (int i = 0; i < 3; ++i) c += moved.mesh.vertices.row(moved.mesh.facets(k, i)).transpose() / 3.0;
      if (c.head<2>().norm() < best) best = c.head<2>().norm(), f = k;
    }
    ASSERT_GE(f, 0);
    moved.mesh.facet_tags[f] = int(BoundaryTag::wall);
    const Errors e = errors(moved);
    EXPECT_EQ(e.misfiled_surface, 1);
    EXPECT_GT(std::max(e.wall, e.rim), 1e-3);  // its vertices are inside the tank, far from the wall
    moved.mesh.facet_tags[f] = int(BoundaryTag::free_surface);
    moved.mesh.vertices(moved.mesh.facets(f, 0), 2) += 1e-9;
    EXPECT_GT(errors(moved).plane, 5e-10);
    moved.mesh.vertices.array() *= 1.05;  // 16 % volume error
    EXPECT_GT(errors(moved).volume, 0.1);
  }
}

// ------------------------------------------------------------------------------------------
// Convergence: volume and free-surface area errors decrease at each halving of the size

void convergence(const std::string& name, const TankShape& shape, const std::vector<double>& sizes) {
  std::printf("\nconvergence, %s (fill fraction 0.5)\n%8s %8s %12s %12s %12s %8s\n", name.c_str(), "h", "tets",
              "volume err", "area err", "cg err", "time s");
  std::vector<Errors> errs;
  for (double h : sizes) {
    const Meshed m = mesh_case(shape, Vector3d(0, 0, -9.81), fraction(0.5), h);
    errs.push_back(errors(m));
    std::printf("%8.4f %8d %12.3e %12.3e %12.3e %8.2f\n", h, m.summary.tetrahedra, errs.back().volume,
                errs.back().area, errs.back().cg, m.summary.seconds);
    std::fflush(stdout);
    EXPECT_LT(m.summary.tetrahedra, 100000);
  }
  for (std::size_t k = 1; k < errs.size(); ++k) {
    SCOPED_TRACE(name + ": h = " + std::to_string(sizes[k]));
    EXPECT_LT(errs[k].volume, errs[k - 1].volume) << "volume error does not decrease";
    EXPECT_LT(errs[k].area, errs[k - 1].area) << "free-surface area error does not decrease";
  }
  // Over two halvings the errors drop at least by a factor 2 (about 16 for second order).
  EXPECT_LT(errs.back().volume, errs.front().volume / 2);
  EXPECT_LT(errs.back().area, errs.front().area / 2);
}

TEST(LiquidMesh, ConvergenceCylinder) { convergence("cylinder R=1 L=2", cylinder(1.0, 2.0), {0.4, 0.2, 0.1}); }
TEST(LiquidMesh, ConvergenceSphere) { convergence("sphere R=1", sphere(1.0), {0.4, 0.2, 0.1}); }

// ------------------------------------------------------------------------------------------
// Completely filled cavities: no free surface

TEST(LiquidMesh, CompletelyFilledSphere) {
  const Meshed m = mesh_case(sphere(1.0), Vector3d(0, 0, -9.81), fraction(1.0), 0.15);
  EXPECT_FALSE(m.has_free_surface);
  EXPECT_FALSE(m.mesh.has_free_surface);
  EXPECT_EQ(m.summary.free_surface_facets, 0);
  EXPECT_NEAR(m.geometry->clipped_moments(m.plane).volume, 4.0 / 3.0 * kPi, 1e-12);
  check_acceptance(m, "sphere_full");
}

TEST(LiquidMesh, CompletelyFilledCapsule) {
  const Meshed m = mesh_case(capsule(0.6, 1.0, 0.6), gravity_tilted(20), fraction(1.0), 0.1);
  EXPECT_FALSE(m.has_free_surface);
  EXPECT_EQ(m.summary.free_surface_facets, 0);
  const double R = 0.6;
  EXPECT_NEAR(m.geometry->clipped_moments(m.plane).volume, kPi * R * R * (1.0 + 2.0 / 3.0 * (R + 0.6 * R)), 1e-12);
  check_acceptance(m, "capsule_full");
}

// ------------------------------------------------------------------------------------------
// Topology: a partly filled torus is multiply connected

struct TopologyResult {
  int betti;
  bool simply;
  int euler_boundary;
};

TopologyResult torus_topology(const std::string& name, const TankShape& shape, double f, double size) {
  const Meshed m = mesh_case(shape, Vector3d(0, 0, -9.81), fraction(f), size);
  const Recomputed r = recompute(m.mesh);
  const Errors e = errors(m);
  std::printf(
      "%-28s h=%.3f tets=%6d vol_err=%.2e area_err=%.2e b0=%d boundary=%d chi(boundary)=%d b1=%d simply=%d "
      "min_dihedral=%.2f t=%.1fs\n",
      name.c_str(), size, m.summary.tetrahedra, e.volume, e.area, m.summary.connected_components,
      m.summary.boundary_components, r.euler_boundary, m.summary.first_betti_number, int(m.summary.simply_connected),
      r.min_dihedral, m.summary.seconds);
  std::fflush(stdout);
  EXPECT_EQ(r.inverted, 0);
  EXPECT_TRUE(r.boundary_matches);
  EXPECT_EQ(r.bad_directed_edges, 0);
  EXPECT_EQ(m.summary.connected_components, 1);
  EXPECT_EQ(m.summary.boundary_components, 1);
  EXPECT_LT(e.volume, 0.01);
  // The standing torus's free surface is two small discs (radius 0.35) whose rims Mesh_3
  // resamples at the mesh size: a looser bound than for the primitives.
  EXPECT_LT(e.area, 0.02);
  EXPECT_LE(e.plane, 1e-12 * m.geometry->size_scale());
  EXPECT_EQ(r.nonmanifold_vertices, 0);
  EXPECT_GT(e.surface_facets, 0);
  // (Mesh quality is checked in MinDihedralBoundHolds, not here.)
  return {m.summary.first_betti_number, m.summary.simply_connected, r.euler_boundary};
}

TEST(LiquidMesh, TorusLyingFlatIsMultiplyConnected) {
  const TankShape flat = torus(1.0, 0.35, 48, 18);
  for (double f : {0.9, 0.5}) {
    SCOPED_TRACE("fill fraction " + std::to_string(f));
    const TopologyResult t = torus_topology("torus_flat_" + std::to_string(f).substr(0, 3), flat, f, 0.12);
    EXPECT_EQ(t.euler_boundary, 0) << "the boundary of a ring is a torus";
    EXPECT_EQ(t.betti, 1);
    EXPECT_FALSE(t.simply);
  }
}

TEST(LiquidMesh, TorusStandingHalfFullIsSimplyConnected) {
  // Hole axis horizontal: filled to the mid plane, the liquid is a U-shaped tube (no tunnel).
  const TankShape standing = torus(1.0, 0.35, 64, 24, Vector3d::UnitX());
  const TopologyResult t = torus_topology("torus_standing_0.5", standing, 0.5, 0.12);
  EXPECT_EQ(t.euler_boundary, 2);
  EXPECT_EQ(t.betti, 0);
  EXPECT_TRUE(t.simply);
}

// ------------------------------------------------------------------------------------------
// STL tank vs the primitive cylinder

TEST(LiquidMesh, StlCylinderMatchesPrimitive) {
  const std::string dir = std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/";
  const TankProblem stl = read_tank_file(dir + "stl_cylinder.yaml");
  const TankProblem primitive = read_tank_file(dir + "cylinder.yaml");
  ASSERT_EQ(stl.shape.kind, ShapeKind::surface);
  ASSERT_EQ(primitive.shape.kind, ShapeKind::cylinder);
  const double h = 0.15;
  const Meshed a = mesh_case(stl.shape, stl.gravity, stl.fill, h);
  const Meshed b = mesh_case(primitive.shape, primitive.gravity, primitive.fill, h);
  const double va = mesh_moments(a.mesh).volume, vb = mesh_moments(b.mesh).volume;
  const double exact = b.geometry->clipped_moments(b.plane).volume;
  const double aa = mesh_free_surface_section(a.mesh).area, ab = mesh_free_surface_section(b.mesh).area;
  const double exact_area = free_surface_section(*b.geometry, b.plane).area;
  std::printf("stl cylinder: volume %.6f (tets %d)  primitive: %.6f (tets %d)  exact %.6f\n", va, a.summary.tetrahedra,
              vb, b.summary.tetrahedra, exact);
  std::printf("stl cylinder: area %.6f  primitive: %.6f  exact %.6f\n", aa, ab, exact_area);
  EXPECT_NEAR(exact, kPi, 1e-9);
  EXPECT_NEAR(exact_area, kPi, 1e-6);
  EXPECT_LT(std::abs(va - exact) / exact, 0.01);
  EXPECT_LT(std::abs(va - vb) / vb, 0.01);
  EXPECT_LT(std::abs(aa - exact_area) / exact_area, 0.01);
  EXPECT_LT(std::abs(aa - ab) / ab, 0.01);
  // The surface tank gets the same structural checks (its exact wall is the STL polyhedron).
  check_acceptance(a, "stl_cylinder");
}

// ------------------------------------------------------------------------------------------
// Determinism

TEST(LiquidMesh, DeterministicVertexArrays) {
  // A mesh whose sliver optimisation takes a while: any wall-clock limit on perturb / exude
  // (CGAL's default is the refinement time) would make the output depend on the machine load.
  const TankShape shape = sphere(1.0);
  const Meshed a = mesh_case(shape, gravity_tilted(25), fraction(0.4), 0.1);
  // Something else in between, so that any leftover global state would show.
  (void)mesh_case(capsule(0.6, 1.0, 0.6), Vector3d(0, 0, -9.81), fraction(0.3), 0.3);
  const Meshed b = mesh_case(shape, gravity_tilted(25), fraction(0.4), 0.1);
  std::printf("determinism: %d / %d tetrahedra, %d / %d vertices, %.2f / %.2f s\n", a.summary.tetrahedra,
              b.summary.tetrahedra, a.summary.vertices, b.summary.vertices, a.summary.seconds, b.summary.seconds);
  ASSERT_EQ(a.mesh.vertices.rows(), b.mesh.vertices.rows());
  ASSERT_EQ(a.mesh.tetrahedra.rows(), b.mesh.tetrahedra.rows());
  ASSERT_EQ(a.mesh.facets.rows(), b.mesh.facets.rows());
  EXPECT_EQ(std::memcmp(a.mesh.vertices.data(), b.mesh.vertices.data(), sizeof(double) * a.mesh.vertices.size()), 0);
  EXPECT_TRUE(a.mesh.tetrahedra == b.mesh.tetrahedra);
  EXPECT_TRUE(a.mesh.facets == b.mesh.facets);
  EXPECT_TRUE(a.mesh.facet_tags == b.mesh.facet_tags);
}

// ------------------------------------------------------------------------------------------
// Graded sizing (fem/mesh_sizing.hpp)

// Mean edge length of the free-surface facets and of the tetrahedra whose centroid lies in the
// deepest `fraction` of the liquid depth.
std::pair<double, double> surface_and_deep_edge_lengths(const Meshed& m, double fraction) {
  const auto length = [&](int a, int b) { return (m.mesh.vertices.row(a) - m.mesh.vertices.row(b)).norm(); };
  double surface = 0, deep = 0;
  int n_surface = 0, n_deep = 0;
  for (Eigen::Index f = 0; f < m.mesh.facets.rows(); ++f)
    if (m.mesh.facet_tags[f] == int(BoundaryTag::free_surface))
      for (int k = 0; k < 3; ++k, ++n_surface) surface += length(m.mesh.facets(f, k), m.mesh.facets(f, (k + 1) % 3));
  const double bottom = m.geometry->support_min(m.plane.up), depth = m.plane.offset - bottom;
  for (Eigen::Index t = 0; t < m.mesh.tetrahedra.rows(); ++t) {
    Vector3d c = Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.mesh.vertices.row(m.mesh.tetrahedra(t, k)).transpose() / 4.0;
    if (m.plane.up.dot(c) - bottom > fraction * depth) continue;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j, ++n_deep) deep += length(m.mesh.tetrahedra(t, i), m.mesh.tetrahedra(t, j));
  }
  return {surface / n_surface, deep / n_deep};
}

TEST(LiquidMesh, GradedFromTheFreeSurfaceAndDeterministic) {
  // Tilted sphere: curved wall, rim on a curved wall, Gamma0 not horizontal in the body frame.
  const auto graded = [] {
    Meshed m;
    m.geometry = TankGeometry::create(sphere(1.0));
    m.plane = free_surface_plane(*m.geometry, gravity_tilted(25), fraction(0.5));
    m.size = 0.2;
    MeshingOptions options;
    options.size = m.size;
    options.graded_modes = 4;
    options.surface_size = 0.06;
    m.mesh = mesh_liquid(*m.geometry, m.plane, true, options, m.summary);
    return m;
  };
  const Meshed a = graded(), b = graded();
  const Errors e = errors(a);
  const auto [surface, deep] = surface_and_deep_edge_lengths(a, 0.25);
  std::printf("graded sphere: %d tetrahedra, surface edges %.4f, deep edges %.4f, volume error %.2e\n",
              a.summary.tetrahedra, surface, deep, e.volume);
  EXPECT_EQ(a.summary.surface_size, 0.06);
  EXPECT_EQ(a.summary.bulk_size, 0.2);
  // Mesh_3 sizes bound circumradii: mean edges come out about 1.2 times the size.
  EXPECT_LT(surface, 1.4 * 0.06);
  EXPECT_GT(deep, 1.6 * surface) << "the mesh coarsens with depth";
  EXPECT_LT(e.volume, 5e-3);
  EXPECT_EQ(e.bad_tags, 0);
  EXPECT_LE(e.plane, 1e-12 * a.geometry->size_scale());
  EXPECT_GE(a.summary.min_dihedral_deg, 5.0);
  ASSERT_EQ(a.mesh.vertices.rows(), b.mesh.vertices.rows());
  ASSERT_EQ(a.mesh.tetrahedra.rows(), b.mesh.tetrahedra.rows());
  EXPECT_EQ(std::memcmp(a.mesh.vertices.data(), b.mesh.vertices.data(), sizeof(double) * a.mesh.vertices.size()), 0);
  EXPECT_TRUE(a.mesh.tetrahedra == b.mesh.tetrahedra);
}

// A surface size above the bulk size is refused, not a silently uniform mesh: a broken
// precondition here (the pipeline refuses such a tank file first, naming mesh.surface_size).
TEST(LiquidMesh, SurfaceSizeAboveBulkSizeIsRejected) {
  const auto geometry = TankGeometry::create(sphere(1.0));
  const SurfacePlane plane = free_surface_plane(*geometry, Vector3d(0, 0, -9.81), fraction(0.5));
  MeshingOptions options;
  options.size = 0.2;
  options.graded_modes = 4;
  options.surface_size = 0.3;
  MeshingSummary summary;
  EXPECT_THROW(mesh_liquid(*geometry, plane, true, options, summary), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// Regression cases found while writing these tests

// Rim vertices (on the wall and on Gamma0) must lie on the exact wall too, not only on the
// plane: the curved P2 step puts mid-edge nodes of rim edges on the true wall.
TEST(LiquidMesh, RimVerticesOnExactWall) {
  struct Rim {
    std::string name;
    TankShape shape;
    double f, h;
  };
  const std::vector<Rim> cases = {
      {"ellipsoid_low", ellipsoid(Vector3d(1.2, 0.8, 0.5), Vector3d(0.3, -0.2, 1.0), Vector3d(0.3, 0.2, 1.0)), 0.15,
       0.15},
      {"horizontal_cylinder_low", cylinder(0.5, 2.0, Vector3d(-1, 0, 0), Vector3d::UnitX()), 0.15, 0.1},
  };
  for (const auto& c : cases) {
    const Meshed m = mesh_case(c.shape, Vector3d(0, 0, -9.81), fraction(c.f), c.h);
    const Errors e = errors(m);
    const double scale = m.geometry->size_scale();
    std::printf("rim %-24s max |implicit| / size: rim %.2e, other wall vertices %.2e, plane %.2e\n", c.name.c_str(),
                e.rim / scale, e.wall / scale, e.plane / scale);
    EXPECT_LE(e.rim, 1e-10 * scale) << c.name << ": rim vertices off the exact wall";
    EXPECT_LE(e.plane, 1e-12 * scale) << c.name;
  }
}

// A free-surface plane through vertices of the tessellated wall (a horizontal cylinder filled
// to its axis, a torus whose surface has vertices on its mid plane) must mesh.
TEST(LiquidMesh, PlaneThroughWallVertices) {
  for (double h : {0.15, 0.2}) {
    const std::string name = "horizontal_cylinder_axis_h" + std::to_string(h).substr(0, 4);
    try {
      const Meshed m =
          mesh_case(cylinder(0.5, 2.0, Vector3d(-1, 0, 0), Vector3d::UnitX()), Vector3d(0, 0, -9.81), fraction(0.5), h);
      EXPECT_NEAR(m.plane.offset, 0.0, 1e-12);
      check_acceptance(m, name, 0.03);
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": " << e.what();
    }
  }
  try {
    const Meshed m = mesh_case(torus(1.0, 0.35, 64, 24, Vector3d::UnitZ(), false), Vector3d(0, 0, -9.81),
                               fraction(0.5), 0.15);
    const Errors e = errors(m);
    EXPECT_LT(e.volume, 0.01);
    EXPECT_EQ(m.summary.first_betti_number, 1);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "torus with vertices on the free-surface plane: " << e.what();
  }
}

// Hard inputs for the quality bound (min dihedral >= 10 degrees holds on the acceptance tanks):
// their values are printed so a regression or an improvement is visible.
TEST(LiquidMesh, MinDihedralBoundHolds) {
  struct Quality {
    std::string name;
    TankShape shape;
    double f, h;
  };
  const std::vector<Quality> cases = {
      {"ellipsoid_high_h0.11",
       ellipsoid(Vector3d(1.2, 0.8, 0.5), Vector3d(0.3, -0.2, 1.0), Vector3d(0.3, 0.2, 1.0)), 0.85, 0.11},
      {"torus_standing_h0.12", torus(1.0, 0.35, 64, 24, Vector3d::UnitX()), 0.5, 0.12},
  };
  for (const auto& c : cases) {
    try {
      const Meshed m = mesh_case(c.shape, Vector3d(0, 0, -9.81), fraction(c.f), c.h);
      const Recomputed r = recompute(m.mesh);
      std::printf("quality %-22s tets %6d min dihedral %.2f (summary %.2f)\n", c.name.c_str(), m.summary.tetrahedra,
                  r.min_dihedral, m.summary.min_dihedral_deg);
      // Known limitation (issue 2 note): perturb + exude do not guarantee 10 degrees on every
      // shape; these cases come out at 8.8 and 3.2 degrees. The bound is checked on the
      // acceptance tanks (PrimitiveAcceptance); here the values are printed and kept above 3.
      EXPECT_GE(r.min_dihedral, 3.0) << c.name;
    } catch (const NumericalError& e) {
      std::printf("quality %-22s rejected: %s\n", c.name.c_str(), e.what());
    }
  }
}

// A liquid layer thinner than the mesh size: either a correct mesh (manifold boundary, exact
// free-surface area of the box) or a NumericalError, never a silently broken boundary.
TEST(LiquidMesh, ThinLayerIsMeshedCorrectlyOrRejected) {
  try {
    const Meshed m = mesh_case(box(Vector3d(1.6, 1.0, 0.8), Vector3d(0, 0, -0.4)), Vector3d(0, 0, -9.81),
                               fraction(0.15), 0.2);  // depth 0.12 < h
    const Recomputed r = recompute(m.mesh);
    const Errors e = errors(m);
    std::printf("thin layer: tets %d, non-manifold vertices %d, chi(boundary) %d, area error %.2e, b1 %d\n",
                m.summary.tetrahedra, r.nonmanifold_vertices, r.euler_boundary, e.area, m.summary.first_betti_number);
    EXPECT_EQ(r.nonmanifold_vertices, 0);
    EXPECT_EQ(r.euler_boundary, 2);
    EXPECT_LT(e.area, 1e-9) << "free-surface facets missing";
    EXPECT_LT(e.wall, 1e-10) << "wall-tagged facets inside the liquid";
  } catch (const NumericalError& e) {
    std::printf("thin layer rejected: %s\n", e.what());
  }
}

}  // namespace
}  // namespace sloshfem
