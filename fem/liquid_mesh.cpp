#include "fem/liquid_mesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>
#include <stdexcept>

#include "fem/cancellation.hpp"
#include "fem/cgal_mesher.hpp"
#include "fem/contact_line_grading.hpp"
#include "fem/errors.hpp"
#include "fem/liquid_domain.hpp"
#include "fem/liquid_mesh_grading.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/number_format.hpp"
#include "fem/singular_edges.hpp"
#include "fem/thin_layer.hpp"
#include "fem/wall_nodes.hpp"

namespace sloshfem {
namespace {

// Union-find over integer ids, for connected components.
struct DisjointSets {
  std::vector<int> parent;
  explicit DisjointSets(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

double plane_distance(const SurfacePlane& plane, const Eigen::Vector3d& x) { return plane.up.dot(x) - plane.offset; }

Eigen::Vector3d snap_to_plane(const SurfacePlane& plane, const Eigen::Vector3d& x) {
  return x - plane_distance(plane, x) * plane.up;
}

Eigen::Vector3d unit_normal(const Eigen::MatrixX3d& V, const Eigen::Vector3i& t) {
  const Eigen::Vector3d a = V.row(t[0]), b = V.row(t[1]), c = V.row(t[2]);
  return (b - a).cross(c - a).normalized();
}

// A triangle belongs to the free surface when it lies in the plane with the plane's normal.
// Mesh_3 leaves free-surface vertices off the plane by up to about 1e-5 of the local edge
// length (2.9e-7 m at 0.03 m seen on a faceted tank), far above rounding: the test is relative to
// the facet's own size as well. A wall facet meeting the plane has a vertex a fair part of an edge
// away from it, and its normal is not along up.
bool on_free_surface(const Eigen::MatrixX3d& V, const Eigen::Vector3i& t, const SurfacePlane& plane, double tol) {
  double longest = 0.0;
  for (int k = 0; k < 3; ++k) longest = std::max(longest, (V.row(t[k]) - V.row(t[(k + 1) % 3])).norm());
  const double allowed = std::max(tol, 1e-4 * longest);
  for (int k = 0; k < 3; ++k)
    if (std::abs(plane_distance(plane, V.row(t[k]))) > allowed) return false;
  return unit_normal(V, t).dot(plane.up) > 0.99;
}

// Moves tessellation vertices lying within `gap` of the plane to exactly `gap` from it (same
// side). A vertex on the plane up to rounding (e.g. z = 1e-17 instead of 0) makes the clip
// produce edges of length ~1e-17, on which Mesh_3's edge protection asserts. The moved vertices
// only guide Mesh_3: the final wall vertices are projected onto the exact wall.
void keep_vertices_off_plane(TriangleSurface& surface, const SurfacePlane& plane, double gap) {
  for (Eigen::Index v = 0; v < surface.V.rows(); ++v) {
    const double d = plane_distance(plane, surface.V.row(v));
    if (std::abs(d) < gap) surface.V.row(v) += ((d < 0 ? -gap : gap) - d) * plane.up.transpose();
  }
}

// Chains feature edges (vertex pairs) into polylines, splitting at vertices where the number
// of incident feature edges is not 2; loops come back closed (first point repeated).
std::vector<std::vector<Eigen::Vector3d>> chain_polylines(const Eigen::MatrixX3d& V,
                                                          const std::set<std::pair<int, int>>& edges) {
  std::map<int, std::vector<int>> adjacent;
  for (auto [a, b] : edges) {
    adjacent[a].push_back(b);
    adjacent[b].push_back(a);
  }
  std::set<std::pair<int, int>> used;
  auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  std::vector<std::vector<Eigen::Vector3d>> lines;
  auto walk = [&](int start, int next) {
    std::vector<Eigen::Vector3d> line{V.row(start)};
    int previous = start, current = next;
    used.insert(key(start, next));
    while (true) {
      line.emplace_back(V.row(current));
      if (current == start || adjacent[current].size() != 2) break;
      const int following = adjacent[current][0] == previous ? adjacent[current][1] : adjacent[current][0];
      if (used.count(key(current, following))) break;
      used.insert(key(current, following));
      previous = current;
      current = following;
    }
    lines.push_back(std::move(line));
  };
  for (auto& [v, list] : adjacent)
    if (list.size() != 2)
      for (int w : list)
        if (!used.count(key(v, w))) walk(v, w);
  for (auto& [v, list] : adjacent)
    for (int w : list)
      if (!used.count(key(v, w))) walk(v, w);
  return lines;
}

// Rim of the free surface and sharp edges (normals more than 60 degrees apart) of the
// closed liquid boundary: the curves Mesh_3 must keep as mesh edges.
std::vector<std::vector<Eigen::Vector3d>> feature_polylines(const TriangleSurface& s, const SurfacePlane& plane,
                                                            bool has_free_surface, double tol) {
  const Eigen::Index nf = s.F.rows();
  std::vector<Eigen::Vector3d> normal(nf);
  std::vector<bool> cap(nf);
  for (Eigen::Index f = 0; f < nf; ++f) {
    normal[f] = unit_normal(s.V, s.F.row(f));
    cap[f] = has_free_surface && on_free_surface(s.V, s.F.row(f), plane, tol);
  }
  std::map<std::pair<int, int>, std::vector<Eigen::Index>> edge_faces;
  for (Eigen::Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  std::set<std::pair<int, int>> features;
  for (const auto& [edge, faces] : edge_faces) {
    if (faces.size() != 2) throw NumericalError("liquid boundary surface is not a closed 2-manifold");
    const bool rim = cap[faces[0]] != cap[faces[1]];
    const bool sharp = normal[faces[0]].dot(normal[faces[1]]) < 0.5;
    if (rim || sharp) features.insert(edge);
  }
  return chain_polylines(s.V, features);
}

// Length of the rim of the clipped surface (the edges between cap and wall triangles), each edge
// weighted by contact_line_weight of the exact wall's contact angle at its midpoint.
double weighted_rim_length(const TriangleSurface& s, const SurfacePlane& plane, double tol, const TankGeometry& exact) {
  std::map<std::pair<int, int>, int> cap_count, count;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const bool cap = on_free_surface(s.V, s.F.row(f), plane, tol);
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      const auto edge = std::make_pair(std::min(a, b), std::max(a, b));
      ++count[edge];
      cap_count[edge] += cap;
    }
  }
  double length = 0.0;
  for (const auto& [edge, n] : count)
    if (n == 2 && cap_count[edge] == 1) {
      const Eigen::Vector3d a = s.V.row(edge.first), b = s.V.row(edge.second);
      length += contact_line_weight(exact_contact_angle(exact, 0.5 * (a + b), plane.up)) * (a - b).norm();
    }
  return length;
}

// Vertices of the tagged boundary go onto the exact wall and the plane; rim vertices (both)
// alternate between the two projections, ending on the plane so that Gamma0 is exactly flat.
// Size field of a graded mesh. Its wavenumbers need the perimeter of Gamma0, weighted by the contact
// angles: the rim of the bulk-size tessellation `bulk_boundary` when the caller has it, else of a
// tessellation at half the bulk size but no finer than 1/100 of the tank (the estimate must stay
// cheap for any mesh.size).
DepthGrading grading_for(const TankGeometry& geometry, const SurfacePlane& plane, const MeshingOptions& options,
                         const TriangleSurface* bulk_boundary) {
  const double tol = 1e-9 * geometry.size_scale();
  double perimeter = 0.0;
  if (bulk_boundary != nullptr) {
    perimeter = weighted_rim_length(*bulk_boundary, plane, tol, geometry);
  } else {
    const double spacing = std::max(0.5 * options.size, 0.01 * geometry.size_scale());
    TriangleSurface wall;
    geometry.tessellate(spacing, wall.V, wall.F);
    keep_vertices_off_plane(wall, plane, 0.04 * spacing);
    perimeter = weighted_rim_length(clip_below_plane(wall, plane), plane, tol, geometry);
  }
  return depth_grading(options.graded_modes, free_surface_section(geometry, plane).area, perimeter, options.size,
                       options.surface_size, options.accuracy, options.order);
}

// Rim neighbours of every vertex: the other ends of its edges shared by a wall and a
// free-surface facet.
std::vector<std::vector<int>> rim_neighbours(const LiquidMesh& mesh) {
  std::map<std::pair<int, int>, std::array<int, 2>> edge_tags;  // (wall, free-surface) facet counts
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.facets(f, k), b = mesh.facets(f, (k + 1) % 3);
      ++edge_tags[{std::min(a, b), std::max(a, b)}][mesh.facet_tags[f] == int(BoundaryTag::free_surface)];
    }
  std::vector<std::vector<int>> neighbours(mesh.vertices.rows());
  for (const auto& [edge, count] : edge_tags)
    if (count[0] > 0 && count[1] > 0) {
      neighbours[edge.first].push_back(edge.second);
      neighbours[edge.second].push_back(edge.first);
    }
  return neighbours;
}

// Snapping a coarse mesh onto a strongly curved wall can invert a tetrahedron whose vertices
// all lie on the boundary (a nearly full horizontal cylinder meshed at half its radius). The
// snapped wall and rim vertices of every inverted tetrahedron then go halfway back towards their
// Mesh_3 positions (a rim vertex towards that position's projection onto the free-surface plane,
// so the rim stays in the plane), round after round, until none is inverted; a vertex that would
// keep less than 1/64 of its move goes all the way back. Returns the vertices left off the wall.
int pull_back_inverting_snaps(LiquidMesh& mesh, const Eigen::MatrixX3d& unsnapped, const std::vector<bool>& wall,
                              const std::vector<bool>& surface) {
  const Eigen::Index nv = mesh.vertices.rows();
  const Eigen::MatrixX3d snapped = mesh.vertices;
  std::vector<double> fraction(nv, 1.0);
  constexpr double kSmallestFraction = 1.0 / 64.0;
  for (;;) {
    std::vector<char> halve(nv, 0);
    bool inverted = false;
    for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) {
      if (tet_volume6(mesh.vertices, mesh.tetrahedra.row(t)) > 0) continue;
      inverted = true;
      for (int k = 0; k < 4; ++k)
        if (const int v = mesh.tetrahedra(t, k); wall[v] && fraction[v] > 0.0) halve[v] = 1;
    }
    if (!inverted || std::find(halve.begin(), halve.end(), 1) == halve.end()) break;
    for (Eigen::Index v = 0; v < nv; ++v) {
      if (!halve[v]) continue;
      fraction[v] = fraction[v] * 0.5 < kSmallestFraction ? 0.0 : fraction[v] * 0.5;
      const Eigen::Vector3d start = unsnapped.row(v);
      const Eigen::Vector3d base = surface[v] ? snap_to_plane(mesh.plane, start) : start;
      mesh.vertices.row(v) = (base + fraction[v] * (Eigen::Vector3d(snapped.row(v)) - base)).transpose();
    }
  }
  return int(std::count_if(fraction.begin(), fraction.end(), [](double f) { return f < 1.0; }));
}

// Puts wall vertices on the exact wall, rim vertices on the rim and Gamma0 vertices in the plane.
// Returns the wall vertices left short of the wall (pull_back_inverting_snaps).
int snap_boundary(LiquidMesh& mesh, const TankGeometry& geometry) {
  const Eigen::Index nv = mesh.vertices.rows();
  const double tol = 1e-9 * geometry.size_scale();
  std::vector<bool> wall(nv, false), surface(nv, false);
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      (mesh.facet_tags[f] == int(BoundaryTag::free_surface) ? surface : wall)[mesh.facets(f, k)] = true;
  const std::vector<std::vector<int>> rim = rim_neighbours(mesh);
  const Eigen::MatrixX3d unsnapped = mesh.vertices;
  // Farther than any sagitta of an internal's tessellation (at most 2.5 % of twice its thickness).
  for (Eigen::Index v = 0; v < nv; ++v) {
    Eigen::Vector3d x = mesh.vertices.row(v);
    if (wall[v] && surface[v]) {
      // Alternating projections onto wall and plane converge slowly where they meet at a
      // shallow angle: iterate to a fixed point, ending on the plane.
      for (int it = 0; it < 500; ++it) {
        const Eigen::Vector3d next = snap_to_plane(mesh.plane, geometry.project_to_wall(x));
        const double step = (next - x).norm();
        x = next;
        if (step < 1e-15 * geometry.size_scale()) break;
      }
      // They stall short of the rim where the nearest wall point is a cap just across a thin
      // layer, and creep along a wall nearly tangent to the plane: then the rim is searched for
      // in the plane across the mesh's rim polyline at this vertex.
      if (std::abs(geometry.implicit(x)) > tol && !rim[v].empty()) {
        const Eigen::Vector3d start = unsnapped.row(v);
        Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
        double reach = 0.0;
        for (const int w : rim[v]) {
          const Eigen::Vector3d edge = Eigen::Vector3d(unsnapped.row(w)) - start;
          tangent += tangent.dot(edge) < 0.0 ? -edge : edge;
          reach = std::max(reach, edge.norm());
        }
        const std::optional<Eigen::Vector3d> p =
            rim_crossing(geometry, mesh.plane, snap_to_plane(mesh.plane, start), mesh.plane.up.cross(tangent), reach, tol);
        if (p) x = *p;
      }
    } else if (wall[v]) {
      // The tank wall or an internal's exact surface (LiquidDomain::project_to_wall).
      x = geometry.project_to_wall(x);
    } else if (surface[v]) {
      x = snap_to_plane(mesh.plane, x);
    }
    mesh.vertices.row(v) = x;
  }
  return pull_back_inverting_snaps(mesh, unsnapped, wall, surface);
}

void compute_topology(const LiquidMesh& mesh, MeshingSummary& summary) {
  const int nv = int(mesh.vertices.rows());
  DisjointSets volume(nv), boundary(nv);
  std::set<std::pair<int, int>> edges;
  std::set<std::array<int, 3>> faces;
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) {
    std::array<int, 4> v{mesh.tetrahedra(t, 0), mesh.tetrahedra(t, 1), mesh.tetrahedra(t, 2), mesh.tetrahedra(t, 3)};
    std::sort(v.begin(), v.end());
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) {
        edges.insert({v[i], v[j]});
        volume.unite(v[i], v[j]);
      }
    faces.insert({v[0], v[1], v[2]});
    faces.insert({v[0], v[1], v[3]});
    faces.insert({v[0], v[2], v[3]});
    faces.insert({v[1], v[2], v[3]});
  }
  std::set<int> boundary_vertices;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    boundary.unite(mesh.facets(f, 0), mesh.facets(f, 1));
    boundary.unite(mesh.facets(f, 0), mesh.facets(f, 2));
    for (int k = 0; k < 3; ++k) boundary_vertices.insert(mesh.facets(f, k));
  }
  std::set<int> volume_roots, boundary_roots;
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) volume_roots.insert(volume.find(mesh.tetrahedra(t, 0)));
  for (int v : boundary_vertices) boundary_roots.insert(boundary.find(v));
  // Euler characteristic of the tetrahedral complex: chi = b0 - b1 + b2 with b2 = number of
  // boundary components minus b0 (inner cavities), hence b1 = (#boundary components) - chi.
  const long chi = long(nv) - long(edges.size()) + long(faces.size()) - long(mesh.tetrahedra.rows());
  summary.connected_components = int(volume_roots.size());
  summary.boundary_components = int(boundary_roots.size());
  summary.first_betti_number = int(long(boundary_roots.size()) - chi);
  summary.simply_connected = summary.first_betti_number == 0;
}

}  // namespace

// The tagged boundary must be a closed, oriented 2-manifold: every edge in two facets with
// opposite directions and the facets around every vertex one connected fan. Mesh_3 breaks this
// (pockets at a vertex) when the liquid is thinner than the mesh size.
void check_boundary_manifold(const LiquidMesh& mesh) {
  const auto fail = [](const std::string& what) {
    throw NumericalError("the liquid boundary mesh is not a closed manifold surface (" + what +
                         "); the liquid is probably thinner than the mesh edges somewhere (a thin layer, or a narrow gap next to "
                         "an internal): set mesh.size below the thinnest part of the liquid");
  };
  std::map<std::pair<int, int>, int> directed;
  std::map<int, std::vector<Eigen::Index>> around;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.facets(f, k), b = mesh.facets(f, (k + 1) % 3);
      if (++directed[{a, b}] > 1) fail("an edge is used twice in the same direction");
      around[a].push_back(f);
    }
  for (const auto& [edge, count] : directed)
    if (!directed.count({edge.second, edge.first})) fail("an open edge");
  for (const auto& [v, facets] : around) {
    DisjointSets fan(int(facets.size()));
    for (std::size_t i = 0; i < facets.size(); ++i)
      for (std::size_t j = i + 1; j < facets.size(); ++j) {
        int shared = 0;
        for (int p = 0; p < 3; ++p)
          for (int q = 0; q < 3; ++q) shared += mesh.facets(facets[i], p) == mesh.facets(facets[j], q);
        if (shared == 2) fan.unite(int(i), int(j));
      }
    for (std::size_t i = 1; i < facets.size(); ++i)
      if (fan.find(int(i)) != fan.find(0)) fail("a non-manifold vertex");
  }
}

void mesh_topology(const LiquidMesh& mesh, MeshingSummary& summary) { compute_topology(mesh, summary); }

namespace {

// The mesh of Mesh_3's output with its boundary facets tagged (free surface: all three vertices in
// the plane), its boundary checked to be a closed manifold (NumericalError otherwise); surface_facets
// counts the free-surface facets.
LiquidMesh tagged_mesh(RawTetMesh& raw, const SurfacePlane& plane, bool has_free_surface, double tol, int& surface_facets) {
  LiquidMesh mesh;
  mesh.vertices = std::move(raw.V);
  mesh.tetrahedra = std::move(raw.T);
  mesh.facets = std::move(raw.F);
  mesh.plane = plane;
  mesh.has_free_surface = has_free_surface;
  mesh.facet_tags.resize(mesh.facets.rows());
  surface_facets = 0;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    const bool surface = has_free_surface && on_free_surface(mesh.vertices, mesh.facets.row(f), plane, tol);
    mesh.facet_tags[f] = int(surface ? BoundaryTag::free_surface : BoundaryTag::wall);
    surface_facets += surface;
  }
  if (has_free_surface && surface_facets == 0)
    throw NumericalError("no boundary facet lies on the free-surface plane: classification failed");
  check_boundary_manifold(mesh);
  return mesh;
}

LiquidMesh mesh_with_mesh3(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                           const MeshingOptions& options, MeshingSummary& summary) {
  const auto start = std::chrono::steady_clock::now();
  auto report = [&](const std::string& message) {
    check_cancelled(options.cancel, "meshing");
    if (options.progress) options.progress(message);
  };
  // Preconditions: the io layer refuses these inputs first, naming the tank file's fields.
  if (!(options.size > 0)) throw std::invalid_argument("mesh_liquid: size must be positive");
  if (options.size > 0.5 * geometry.size_scale())
    throw std::invalid_argument("mesh_liquid: size " + format_number(options.size) +
                                " is more than half the tank's bounding-box diagonal " +
                                format_number(geometry.size_scale()));
  if (options.graded_modes > 0 && options.surface_size > options.size)
    throw std::invalid_argument("mesh_liquid: surface size " + format_number(options.surface_size) +
                                " is larger than the size " + format_number(options.size));
  const double tol = 1e-9 * geometry.size_scale();
  const bool graded = has_free_surface && options.graded_modes > 0;

  // Wall tessellated at `spacing` and cut by the plane.
  const auto liquid_boundary_at = [&](double spacing) {
    report("tessellating the tank wall");
    TriangleSurface wall;
    geometry.tessellate(spacing, wall.V, wall.F);
    report("clipping by the free-surface plane");
    if (has_free_surface) keep_vertices_off_plane(wall, plane, 0.04 * spacing);
    return has_free_surface ? clip_below_plane(wall, plane) : wall;
  };
  TriangleSurface liquid_boundary = liquid_boundary_at(0.5 * options.size);
  SizeField size;
  summary.surface_size = summary.bulk_size = options.size;
  double felt_depth = std::numeric_limits<double>::infinity();
  double k_max = 0.0;
  if (graded) {
    // Where the mesh is finer than the bulk-size tessellation, the wall is tessellated again at
    // the surface size so that the rim and the wall are as fine as the mesh there.
    const DepthGrading grading = grading_for(geometry, plane, options, &liquid_boundary);
    // Rims graded finer than the surface size asks (the estimate's third mesh, singular_edge_ratio
    // between -1 and 0) get the tessellation of the mesh whose rims they copy: a grading finer than
    // the internal's tessellation can leave Mesh_3's boundary non-manifold there.
    const double rims = options.singular_edge_ratio < 0 ? -options.singular_edge_ratio : 1.0;
    const double spacing = std::min(1.0, rims) * grading.surface_size;
    if (spacing < 0.5 * options.size) liquid_boundary = liquid_boundary_at(spacing);
    summary.surface_size = grading.surface_size;
    felt_depth = kFeltDepthWavelengths / grading.k_min;
    k_max = grading.k_max;
    size = [grading, plane](const Eigen::Vector3d& x) { return graded_size(grading, -plane_distance(plane, x)); };
  }
  // Thin internals: Mesh_3's restricted Delaunay surface is a faithful copy of a plate only where it
  // samples the plate on the scale of its thickness (docs/geometry.md, "Meshing thin internals").
  const SizeField near = internals_size_field(geometry, plane, has_free_surface);
  if (near) {
    size = [outer = std::move(size), near, bulk = options.size, scale = options.internal_size_scale](
               const Eigen::Vector3d& x) { return std::min(outer ? outer(x) : bulk, scale * near(x)); };
  }
  const std::vector<SingularEdge> singular =
      find_singular_edges(liquid_boundary, plane, has_free_surface, felt_depth, tol, &geometry);
  record_singular_edges(geometry, singular, summary);
  summary.ungraded_singular_exponent = summary.smallest_singular_exponent;
  const SizeField ungraded = size;
  if (graded && options.singular_edge_ratio != 0) {
    const GradedEdges g = graded_edges(geometry, singular, options, summary.surface_size, near);
    summary.internal_edges_graded = g.internal_headroom > 0;
    summary.internal_grading_headroom = g.internal_headroom;
    summary.internal_rim_exponent = g.rim_exponent;
    summary.internal_rim_edge_size = summary.internal_edges_graded ? g.floor * g.edge_size : 0.0;
    summary.ungraded_singular_exponent = g.ungraded_exponent;
    if (const SizeField edge = singular_edge_size_field(g.edges, g.edge_size, options.order, g.floor))
      size = [outer = std::move(size), edge, bulk = options.size](const Eigen::Vector3d& x) {
        return std::min(outer ? outer(x) : bulk, edge(x));
      };
    if (options.singular_edge_ratio < 0) grade_contact_lines(geometry, plane, singular, k_max, options, size, summary);
  }
  const auto features = feature_polylines(liquid_boundary, plane, has_free_surface, tol);

  report("meshing the liquid volume (CGAL Mesh_3)");
  RawTetMesh raw;
  LiquidMesh mesh;
  int surface_facets = 0;
  try {
    raw = mesh_polyhedral_volume(liquid_boundary, features, options, size);
    mesh = tagged_mesh(raw, plane, has_free_surface, tol, surface_facets);
  } catch (const NumericalError&) {
    // A rim graded finer than the internal's tessellation there can leave Mesh_3's boundary
    // non-manifold (docs/performance.md): the mesh without the grading, whose estimate then says
    // "not trusted".
    if (!summary.internal_edges_graded) throw;
    summary.internal_edges_graded = false;
    summary.internal_grading_headroom = 0.0;
    summary.internal_rim_exponent = std::numeric_limits<double>::infinity();
    summary.internal_rim_edge_size = 0.0;
    summary.ungraded_singular_exponent = summary.smallest_singular_exponent;
    report("meshing the liquid volume again without the rims' grading (CGAL Mesh_3)");
    raw = mesh_polyhedral_volume(liquid_boundary, features, options, ungraded);
    mesh = tagged_mesh(raw, plane, has_free_surface, tol, surface_facets);
  }
  report("snapping the boundary");
  summary.partially_snapped_wall_vertices = snap_boundary(mesh, geometry);
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t)
    if (!(tet_volume6(mesh.vertices, mesh.tetrahedra.row(t)) > 0))
      throw NumericalError("tetrahedron " + std::to_string(t) + " is inverted after projection onto the wall");

  summary.failed_random_perturbations = raw.failed_random_perturbations;
  summary.random_perturbation_budget = raw.random_perturbation_budget;
  summary.tetrahedra = int(mesh.tetrahedra.rows());
  summary.vertices = int(mesh.vertices.rows());
  summary.boundary_facets = int(mesh.facets.rows());
  summary.free_surface_facets = surface_facets;
  std::tie(summary.min_dihedral_deg, summary.max_dihedral_deg) = dihedral_angle_range(mesh);
  summary.max_plane_deviation = 0.0;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    if (mesh.facet_tags[f] == int(BoundaryTag::free_surface))
      for (int k = 0; k < 3; ++k)
        summary.max_plane_deviation =
            std::max(summary.max_plane_deviation, std::abs(plane_distance(plane, mesh.vertices.row(mesh.facets(f, k)))));
  compute_topology(mesh, summary);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mesh;
}

}  // namespace

LiquidMesh mesh_liquid(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                       const MeshingOptions& options, MeshingSummary& summary) {
  const auto plan = thin_layer_plan(geometry, plane, has_free_surface, options);
  if (!plan) return mesh_with_mesh3(geometry, plane, has_free_surface, options, summary);
  if (auto layered = mesh_thin_layer(geometry, plane, *plan, options, summary)) return std::move(*layered);
  // Not a vertical graph over its free surface: Mesh_3 meshes it. An automatic graded mesh (whose bulk
  // size was left uncapped for the layered mesher, automatic_liquid_size) gets back the size the
  // layer holds several cells deep; a size the user gave is kept.
  MeshingOptions isotropic = options;
  if (options.graded_modes > 0 && options.surface_size == 0)
    isotropic.size = std::min(options.size, automatic_bulk_size(geometry.size_scale(), plan->depth));
  return mesh_with_mesh3(geometry, plane, has_free_surface, isotropic, summary);
}

MeshEstimate estimate_mesh(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                           const MeshingOptions& options, int order) {
  if (const auto plan = thin_layer_plan(geometry, plane, has_free_surface, options))
    return estimate_thin_layer(*plan, order);
  // Densities of Mesh_3 meshes with this mesher's criteria (uniform cylinder and box meshes, edge
  // length h): 4.47 tetrahedra per h^3 of volume, 3.43 P2 nodes per h^2 of free surface; P2 nodes
  // are 1.40 per tetrahedron, vertices 0.19 per tetrahedron. P3 adds a second node per edge
  // (1.21 per tetrahedron) and one per face (2 per tetrahedron): 4.61; on Gamma0 it has 2.25 times
  // P2's nodes (vertices a quarter of them, edges three quarters, triangles twice the vertices).
  constexpr double kTetrahedraPerCube = 4.47, kSurfaceNodesPerSquare = 3.43;
  constexpr double kNodesPerTetrahedronP2 = 1.40, kVerticesPerTetrahedron = 0.19, kNodesPerTetrahedronP3 = 4.61;
  constexpr double kSurfaceNodesRatio[4] = {0.0, 0.25, 1.0, 2.25};
  MeshEstimate e;
  e.bulk_size = e.surface_size = options.size;
  const double bottom = geometry.support_min(plane.up);
  const double depth = std::max(plane.offset - bottom, 0.0);
  const bool graded = has_free_surface && options.graded_modes > 0;
  double cells = 0.0, felt_depth = std::numeric_limits<double>::infinity(), k_max = 0.0;
  SizeField outer = [&options](const Eigen::Vector3d&) { return options.size; };
  if (!graded) {
    cells = kTetrahedraPerCube * geometry.clipped_moments(plane).volume / std::pow(options.size, 3);
  } else {
    const DepthGrading grading = grading_for(geometry, plane, options, nullptr);
    e.surface_size = grading.surface_size;
    felt_depth = kFeltDepthWavelengths / grading.k_min;
    k_max = grading.k_max;
    outer = [grading, plane](const Eigen::Vector3d& x) { return graded_size(grading, -plane_distance(plane, x)); };
    // Slices in depth, each at its mean size; volumes from exact clipped moments.
    constexpr int kSlices = 40;
    double above = 0.0;
    for (int i = 1; i <= kSlices; ++i) {
      const double d = depth * double(i) / kSlices, mid = depth * (double(i) - 0.5) / kSlices;
      SurfacePlane cut = plane;
      cut.offset = plane.offset - d;
      const double below = i == kSlices ? 0.0 : geometry.clipped_moments(cut).volume;
      const double total = i == 1 ? geometry.clipped_moments(plane).volume : above;
      cells += kTetrahedraPerCube * (total - below) / std::pow(graded_size(grading, mid), 3);
      above = below;
    }
  }
  // Near internals Mesh_3 puts 5.5 times the density 4.47 / h^3 of the size field (docs/geometry.md,
  // "Mesh estimate with internals"): it samples a thin plate's faces at about the plate's thickness
  // rather than at the bound, and grades away from it more slowly than the bound allows. Fitted on
  // ten configurations: estimate / actual 0.54 to 1.8.
  constexpr double kNearInternalsDensityRatio = 5.5;
  // Fitted on the bundled baffled cylinder's three meshes at 1e-3 (fine, coarse, third: 0.74, 0.61,
  // 0.78 of the graded field's density): the largest.
  constexpr double kRimDensityRatio = 0.78;
  cells += kNearInternalsDensityRatio * kTetrahedraPerCube *
           internals_refinement_integral(geometry, plane, has_free_surface, outer);
  // The rims' grading, which the near-internals term does not see (it under-read graded runs 1.3 to 2.7
  // times): Mesh_3 fills it at kRimDensityRatio times the field's density (docs/geometry.md, "Mesh
  // estimate with internals").
  const SizeField near = graded && options.singular_edge_ratio != 0 ? internals_size_field(geometry, plane, has_free_surface)
                                                                     : SizeField();
  if (near) {
    const SizeField bounded = [&](const Eigen::Vector3d& x) {
      return std::min(outer(x), options.internal_size_scale * near(x));
    };
    cells += kRimDensityRatio * rim_grading_cells(geometry, plane, has_free_surface, options, e.surface_size, felt_depth, bounded);
  }
  // The contact lines' grading (grade_contact_lines), at the field's density.
  if (graded && options.singular_edge_ratio < 0)
    cells += kTetrahedraPerCube * contact_grading_integral(geometry, plane, std::max(0.5 * options.size, 0.01 * geometry.size_scale()),
                                                           k_max, order, e.surface_size, outer);
  e.tetrahedra = cells;
  e.dofs = cells * (order == 3 ? kNodesPerTetrahedronP3 : order == 2 ? kNodesPerTetrahedronP2 : kVerticesPerTetrahedron);
  if (has_free_surface) {
    const double area = free_surface_section(geometry, plane).area;
    e.surface_dofs = kSurfaceNodesPerSquare * area / std::pow(e.surface_size, 2) * kSurfaceNodesRatio[std::clamp(order, 1, 3)];
  }
  return e;
}

}  // namespace sloshfem
