#include "fem/thin_layer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "fem/cancellation.hpp"
#include "fem/cgal_plane_mesher.hpp"
#include "fem/errors.hpp"
#include "fem/liquid_domain.hpp"

namespace sloshfem {
namespace {

using Eigen::Vector3d;

double plane_distance(const SurfacePlane& plane, const Vector3d& x) { return plane.up.dot(x) - plane.offset; }
Vector3d onto_plane(const SurfacePlane& plane, const Vector3d& x) { return x - plane_distance(plane, x) * plane.up; }

// The free-surface outline: where the edges of the wall tessellated at spacing h cross the plane
// (one point per crossed edge, one segment per crossed triangle), points closer than h / 4 merged
// so that the outline has no segment much shorter than the mesh's edges. A crossing of a sharp
// edge (a corner of the outline, e.g. a box's vertical edge) wins the merge: the corner stays.
struct Outline {
  std::vector<Vector3d> points;
  std::vector<std::array<int, 2>> segments;
  double length = 0.0;
};

struct PointMerger {
  double cell;
  std::unordered_map<long long, std::vector<int>> grid;
  std::vector<Vector3d>& points;
  std::vector<char> corner = {};
  long long key(long long i, long long j, long long k) const { return (i * 73856093LL) ^ (j * 19349663LL) ^ (k * 83492791LL); }
  // Index of a kept point within `cell` of x (moved to x when x is a corner and it is not), else x added.
  int add(const Vector3d& x, bool is_corner) {
    const Eigen::Array3d c = (x.array() / cell).floor();
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          const auto it = grid.find(key((long long)c[0] + di, (long long)c[1] + dj, (long long)c[2] + dk));
          if (it == grid.end()) continue;
          for (int p : it->second)
            if ((points[p] - x).norm() < cell) {
              if (is_corner && !corner[p]) {
                points[p] = x;
                corner[p] = 1;
              }
              return p;
            }
        }
    points.push_back(x);
    corner.push_back(is_corner);
    grid[key((long long)c[0], (long long)c[1], (long long)c[2])].push_back(int(points.size()) - 1);
    return int(points.size()) - 1;
  }
};

Outline outline_of(const TankGeometry& geometry, const SurfacePlane& plane, double h) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  geometry.tessellate(h, V, F);
  // A vertex on the plane up to rounding would give crossings of zero length: such vertices count as
  // lying a little off it (the points are projected onto the exact rim afterwards).
  const double gap = 0.04 * h;
  std::vector<double> s(V.rows());
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const double d = plane_distance(plane, V.row(v));
    s[v] = std::abs(d) < gap ? (d < 0 ? -gap : gap) : d;
  }
  // Normals of the two triangles of every edge: a sharp edge's crossing is an outline corner.
  std::map<std::pair<int, int>, std::vector<Vector3d>> normals;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Vector3d n = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) normals[std::minmax(F(f, k), F(f, (k + 1) % 3))].push_back(n);
  }
  constexpr double kSharpCosine = 0.866;  // 30 degrees between the normals
  Outline out;
  PointMerger merger{0.25 * h, {}, out.points};
  std::map<std::pair<int, int>, int> crossing;
  const auto point_on = [&](int a, int b) {
    const auto edge = std::minmax(a, b);
    const auto it = crossing.find(edge);
    if (it != crossing.end()) return it->second;
    const double t = s[a] / (s[a] - s[b]);
    const Vector3d x = V.row(a).transpose() + t * (V.row(b) - V.row(a)).transpose();
    const auto& n = normals[edge];
    const bool sharp = n.size() == 2 && n[0].dot(n[1]) < kSharpCosine;
    return crossing[edge] = merger.add(onto_plane(plane, x), sharp);
  };
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::vector<int> ends;
    for (int k = 0; k < 3; ++k) {
      const int a = F(f, k), b = F(f, (k + 1) % 3);
      if ((s[a] < 0) != (s[b] < 0)) ends.push_back(point_on(a, b));
    }
    if (ends.size() == 2 && ends[0] != ends[1]) out.segments.push_back({ends[0], ends[1]});
  }
  for (const auto& [a, b] : out.segments) out.length += (out.points[a] - out.points[b]).norm();
  return out;
}

// Nearest point of the rim (wall and plane) to x in the plane: Newton's method on the implicit
// function restricted to the plane, with a central-difference gradient. Nothing when it does not
// converge (a rim point where the wall is tangent to the plane).
std::optional<Vector3d> onto_rim(const TankGeometry& geometry, const SurfacePlane& plane, Vector3d x,
                                 const Vector3d& e1, const Vector3d& e2, double step_limit) {
  const double scale = geometry.size_scale(), tol = 1e-12 * scale, delta = 1e-7 * scale;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const double f = geometry.implicit(x);
    if (std::abs(f) <= tol) return onto_plane(plane, x);
    const double g1 = (geometry.implicit(x + delta * e1) - geometry.implicit(x - delta * e1)) / (2 * delta);
    const double g2 = (geometry.implicit(x + delta * e2) - geometry.implicit(x - delta * e2)) / (2 * delta);
    const Vector3d g = g1 * e1 + g2 * e2;
    if (!(g.squaredNorm() > 1e-12)) return std::nullopt;
    Vector3d move = -f * g / g.squaredNorm();
    if (move.norm() > step_limit) move *= step_limit / move.norm();
    x = onto_plane(plane, x + move);
  }
  return std::abs(geometry.implicit(x)) <= 1e3 * tol ? std::optional<Vector3d>(x) : std::nullopt;
}

// Depth of the liquid column below the free-surface point p: where the vertical line first leaves
// the tank (implicit above `tol`), by marching and bisection. Nothing when the line enters the tank
// again further down (the liquid is not a vertical graph over its free surface).
std::optional<double> column_depth(const TankGeometry& geometry, const SurfacePlane& plane, const Vector3d& p,
                                   double depth, double tol) {
  constexpr int kSamples = 64;
  const double reach = 1.02 * depth, step = reach / kSamples;
  const auto inside = [&](double t) { return geometry.implicit(p - t * plane.up) <= tol; };
  double in = 0.0, out = -1.0;
  for (int i = 1; i <= kSamples; ++i) {
    if (!inside(i * step)) {
      out = i * step;
      break;
    }
    in = i * step;
  }
  if (out < 0) return std::nullopt;
  for (int i = out / step + 1; i <= kSamples; ++i)
    if (geometry.implicit(p - i * step * plane.up) < -tol) return std::nullopt;
  // The march's tolerance would leave the wall node tol off the wall: the bisection refines against
  // the wall itself.
  for (int i = 0; i < 60; ++i) (geometry.implicit(p - 0.5 * (in + out) * plane.up) <= 0.0 ? in : out) = 0.5 * (in + out);
  return in;
}

double tet_volume6(const std::array<Vector3d, 4>& x) { return (x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]); }

// Free-surface triangulation lifted into the plane: vertices, triangles, rim flags.
// Edge bound of the free surface's 2-D triangulation over the surface size h_s. The sizing behind
// h_s (fem/mesh_sizing.hpp, its error model included) is that of Mesh_3's meshes, whose free
// surface holds about 1.6 triangles per h_s^2 (box 2 x 1 m at fills 0.33, 0.5 and 0.8: 1.62); CGAL's
// 2-D mesher under an edge bound b gives about 5.0 per b^2 (box fills 0.12 and 0.30: 4.97 to 5.0), its
// edges lying between b / 2 and b. At b = h_s the layered meshes had 3.1 times Mesh_3's triangles
// and eigenvalue errors 5 to 10 times below those of the isotropic mesh just past the switch, and
// cost 4.5 times as much (box fill 0.30: 160k tetrahedra, 23 s; fill 0.33: 25k, 5 s): the sweep's
// cost jumped with the fill. sqrt(5.0 / 1.62) gives Mesh_3's density.
constexpr double kPlaneEdgeBoundRatio = 1.75;

struct Surface {
  std::vector<Vector3d> top;
  std::vector<std::array<int, 3>> triangles;
  std::vector<char> rim;
};

std::optional<Surface> free_surface_triangulation(const TankGeometry& geometry, const SurfacePlane& plane, double h,
                                                  const Vector3d& e1, const Vector3d& e2) {
  const Outline outline = outline_of(geometry, plane, h);
  if (outline.segments.empty()) return std::nullopt;
  const Vector3d origin = plane.offset * plane.up;
  Eigen::MatrixX2d points(Eigen::Index(outline.points.size()), 2);
  for (std::size_t i = 0; i < outline.points.size(); ++i)
    points.row(Eigen::Index(i)) << (outline.points[i] - origin).dot(e1), (outline.points[i] - origin).dot(e2);
  const PlaneTriangulation flat = mesh_planar_region(points, outline.segments, kPlaneEdgeBoundRatio * h);
  Surface s;
  std::vector<Vector3d> lifted(flat.V.rows());
  for (Eigen::Index v = 0; v < flat.V.rows(); ++v) {
    lifted[v] = origin + flat.V(v, 0) * e1 + flat.V(v, 1) * e2;
    if (!flat.on_constraint[v]) continue;
    const auto rim = onto_rim(geometry, plane, lifted[v], e1, e2, 0.25 * h);
    if (!rim) return std::nullopt;
    lifted[v] = *rim;
  }
  // Triangles of holes in the outline (a section with islands) lie outside the liquid.
  std::vector<int> index(flat.V.rows(), -1);
  for (Eigen::Index f = 0; f < flat.F.rows(); ++f) {
    const Vector3d centroid = (lifted[flat.F(f, 0)] + lifted[flat.F(f, 1)] + lifted[flat.F(f, 2)]) / 3.0;
    if (!(geometry.implicit(centroid) < 0)) continue;
    std::array<int, 3> t{};
    for (int k = 0; k < 3; ++k) {
      int& i = index[flat.F(f, k)];
      if (i < 0) {
        i = int(s.top.size());
        s.top.push_back(lifted[flat.F(f, k)]);
        s.rim.push_back(flat.on_constraint[flat.F(f, k)]);
      }
      t[k] = i;
    }
    s.triangles.push_back(t);
  }
  if (s.triangles.empty()) return std::nullopt;
  return s;
}

}  // namespace

std::optional<ThinLayerPlan> thin_layer_plan(const TankGeometry& geometry, const SurfacePlane& plane,
                                             bool has_free_surface, const MeshingOptions& options) {
  const double depth = plane.offset - geometry.support_min(plane.up);
  // h_s <= mesh.size: a layer that deep is never thin, and costs no tessellation here.
  const bool forced = options.strategy == MeshStrategy::layered;
  if (options.strategy == MeshStrategy::isotropic || !has_free_surface || !(depth > 0) || !(options.size > 0) ||
      (!forced && depth >= kThinLayerDepthRatio * options.size))
    return std::nullopt;
  // Internals can sit in the layer as thin as it (a plate the columns would pass through): those
  // liquids keep the isotropic mesher, refined at the internals.
  if (internals_size_field(geometry, plane, true)) return std::nullopt;
  ThinLayerPlan plan;
  plan.depth = depth;
  plan.area = free_surface_section(geometry, plane).area;
  plan.surface_size = options.size;
  const Outline outline = outline_of(geometry, plane, std::max(0.5 * options.size, 0.01 * geometry.size_scale()));
  if (options.graded_modes > 0) {
    if (options.surface_size > 0) {
      plan.surface_size = std::min(options.surface_size, options.size);
    } else {
      if (!(plan.area > 0) || !(outline.length > 0)) return std::nullopt;
      plan.surface_size = depth_grading(options.graded_modes, plan.area, outline.length, options.size, 0.0,
                                        options.accuracy, options.order)
                              .surface_size;
    }
  }
  const double ratio = depth / plan.surface_size;
  // A uniform mesh of the user's size is left to Mesh_3 wherever Mesh_3 can hold the layer at that
  // size (depth >= mesh.size); thinner layers were refused before the layered mesher existed.
  if (!forced && options.graded_modes == 0 && ratio >= 1.0) return std::nullopt;
  if (!forced && ratio >= kThinLayerDepthRatio) return std::nullopt;
  // An even count: the error estimate's second mesh, at twice the edge length, then gets half the
  // layers, so the layer thickness scales with the edge length as Richardson extrapolation assumes.
  plan.layers = options.thin_layer_layers > 0 ? options.thin_layer_layers
                                              : 2 * std::max(1, int(std::ceil(0.5 * depth / plan.surface_size - 1e-9)));
  return plan;
}

double automatic_liquid_size(const TankGeometry& geometry, const SurfacePlane& plane, int graded_modes,
                             double accuracy) {
  const double depth = plane.offset - geometry.support_min(plane.up);
  const double uncapped = automatic_bulk_size(geometry.size_scale(), std::numeric_limits<double>::infinity());
  const double capped = automatic_bulk_size(geometry.size_scale(), depth);
  if (capped >= uncapped) return capped;
  MeshingOptions options;
  options.size = uncapped;
  options.graded_modes = graded_modes;
  options.accuracy = accuracy;
  const bool has_free_surface = plane.offset < geometry.support_max(plane.up);
  return thin_layer_plan(geometry, plane, has_free_surface, options) ? uncapped : capped;
}

namespace {

// Tetrahedra of the columns: vertex (i, k) is free-surface vertex i lowered by k / N of its depth;
// a column of zero depth is one vertex. Each prism (a < b < c, layer k) is split into
// [a b c c'] [a b b' c'] [a a' b' c'] (primes: layer k + 1), which puts the diagonal of every
// side quad from its smaller index above to its larger one below, so neighbours agree.
void build_columns(const Surface& s, const std::vector<double>& depth, int layers, const Vector3d& up,
                   LiquidMesh& mesh, std::vector<int>& layer_of) {
  std::vector<int> first(s.top.size());
  std::vector<Vector3d> x;
  for (std::size_t i = 0; i < s.top.size(); ++i) {
    first[i] = int(x.size());
    const int count = depth[i] > 0 ? layers + 1 : 1;
    for (int k = 0; k < count; ++k) {
      x.push_back(s.top[i] - (double(k) / layers) * depth[i] * up);
      layer_of.push_back(k);
    }
  }
  const auto id = [&](int i, int k) { return depth[i] > 0 ? first[i] + k : first[i]; };
  std::vector<std::array<int, 4>> tets;
  for (auto t : s.triangles) {
    std::sort(t.begin(), t.end());
    const auto [a, b, c] = t;
    for (int k = 0; k < layers; ++k) {
      const std::array<std::array<int, 4>, 3> split{{{id(a, k), id(b, k), id(c, k), id(c, k + 1)},
                                                     {id(a, k), id(b, k), id(b, k + 1), id(c, k + 1)},
                                                     {id(a, k), id(a, k + 1), id(b, k + 1), id(c, k + 1)}}};
      const std::array<std::array<double, 4>, 3> level{{{0, 0, 0, 1}, {0, 0, 1, 1}, {0, 1, 1, 1}}};
      const std::array<std::array<int, 4>, 3> owner{{{a, b, c, c}, {a, b, b, c}, {a, a, b, c}}};
      for (int p = 0; p < 3; ++p) {
        std::array<int, 4> tet = split[p];
        std::array<int, 4> sorted = tet;
        std::sort(sorted.begin(), sorted.end());
        if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) continue;  // collapsed column
        // Orientation of the same split in a prism of unit depth: the sign the tetrahedron must have.
        std::array<Vector3d, 4> reference, actual;
        for (int q = 0; q < 4; ++q) {
          reference[q] = s.top[owner[p][q]] - level[p][q] * up;
          actual[q] = x[tet[q]];
        }
        if (tet_volume6(reference) < 0) {
          std::swap(tet[0], tet[1]);
          std::swap(actual[0], actual[1]);
        }
        if (!(tet_volume6(actual) > 0)) throw NumericalError("thin-layer mesh: a tetrahedron of a column is inverted");
        tets.push_back(tet);
      }
    }
  }
  mesh.vertices.resize(Eigen::Index(x.size()), 3);
  for (std::size_t v = 0; v < x.size(); ++v) mesh.vertices.row(Eigen::Index(v)) = x[v];
  mesh.tetrahedra.resize(Eigen::Index(tets.size()), 4);
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int q = 0; q < 4; ++q) mesh.tetrahedra(Eigen::Index(t), q) = tets[t][q];
}

// Faces of one tetrahedron only, outward; on the free surface when all three vertices are on layer 0.
int tag_boundary(LiquidMesh& mesh, const std::vector<int>& layer_of) {
  std::map<std::array<int, 3>, std::array<int, 4>> seen;  // sorted face -> (face, opposite vertex)
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t)
    for (int o = 0; o < 4; ++o) {
      std::array<int, 3> face{}, key{};
      for (int q = 0, n = 0; q < 4; ++q)
        if (q != o) face[n++] = mesh.tetrahedra(t, q);
      key = face;
      std::sort(key.begin(), key.end());
      const auto [it, fresh] = seen.try_emplace(key, std::array<int, 4>{face[0], face[1], face[2], mesh.tetrahedra(t, o)});
      if (!fresh) it->second[3] = -1;
    }
  std::vector<std::array<int, 3>> faces;
  std::vector<int> tags;
  int surface = 0;
  for (const auto& [key, f] : seen) {
    if (f[3] < 0) continue;
    std::array<int, 3> face{f[0], f[1], f[2]};
    const Vector3d p = mesh.vertices.row(face[0]), q = mesh.vertices.row(face[1]), r = mesh.vertices.row(face[2]);
    if ((q - p).cross(r - p).dot(Vector3d(mesh.vertices.row(f[3])) - p) > 0) std::swap(face[1], face[2]);
    const bool top = layer_of[face[0]] == 0 && layer_of[face[1]] == 0 && layer_of[face[2]] == 0;
    faces.push_back(face);
    tags.push_back(int(top ? BoundaryTag::free_surface : BoundaryTag::wall));
    surface += top;
  }
  mesh.facets.resize(Eigen::Index(faces.size()), 3);
  mesh.facet_tags.resize(Eigen::Index(faces.size()));
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) mesh.facets(Eigen::Index(f), k) = faces[f][k];
    mesh.facet_tags(Eigen::Index(f)) = tags[f];
  }
  return surface;
}

// Depths of the free-surface vertices' columns, and a column below every triangle's centroid: nothing
// when a column re-enters the tank (not a vertical graph) or an inner vertex has no depth.
std::optional<std::vector<double>> column_depths(const TankGeometry& geometry, const SurfacePlane& plane,
                                                 const Surface& s, double depth) {
  const double tol = 1e-9 * geometry.size_scale();
  std::vector<double> d(s.top.size());
  for (std::size_t i = 0; i < s.top.size(); ++i) {
    const auto column = column_depth(geometry, plane, s.top[i], depth, tol);
    if (!column) return std::nullopt;
    // A rim vertex where the wall slopes (not vertical) has no column: only rounding is left.
    d[i] = s.rim[i] && *column < 1e-6 * depth ? 0.0 : *column;
    if (!(d[i] > 0) && !s.rim[i]) return std::nullopt;
  }
  for (const auto& t : s.triangles)
    if (!column_depth(geometry, plane, (s.top[t[0]] + s.top[t[1]] + s.top[t[2]]) / 3.0, depth, tol))
      return std::nullopt;
  return d;
}

}  // namespace

std::optional<LiquidMesh> mesh_thin_layer(const TankGeometry& geometry, const SurfacePlane& plane,
                                          const ThinLayerPlan& plan, const MeshingOptions& options,
                                          MeshingSummary& summary) {
  const auto start = std::chrono::steady_clock::now();
  check_cancelled(options.cancel, "meshing");
  if (options.progress) options.progress("triangulating the free surface of the thin layer");
  const Vector3d e1 = plane.up.unitOrthogonal(), e2 = plane.up.cross(e1);
  const auto surface = free_surface_triangulation(geometry, plane, plan.surface_size, e1, e2);
  if (!surface) return std::nullopt;
  check_cancelled(options.cancel, "meshing");
  const auto depth = column_depths(geometry, plane, *surface, plan.depth);
  if (!depth) return std::nullopt;
  if (options.progress) options.progress("extruding the thin layer's columns");
  LiquidMesh mesh;
  mesh.plane = plane;
  mesh.has_free_surface = true;
  std::vector<int> layer_of;
  build_columns(*surface, *depth, plan.layers, plane.up, mesh, layer_of);
  const int surface_facets = tag_boundary(mesh, layer_of);
  // A liquid whose columns miss part of it (a wall overhanging the free surface's outline) is not a
  // vertical graph either: the straight columns' volume is within a fraction of a % of the exact one
  // on the bundled shapes.
  const double exact = geometry.clipped_moments(plane).volume;
  if (!(std::abs(mesh_moments(mesh).volume - exact) <= 0.03 * exact) || surface_facets == 0) return std::nullopt;

  summary = MeshingSummary{};
  summary.surface_size = summary.bulk_size = plan.surface_size;
  summary.thin_layer_layers = plan.layers;
  summary.tetrahedra = int(mesh.tetrahedra.rows());
  summary.vertices = int(mesh.vertices.rows());
  summary.boundary_facets = int(mesh.facets.rows());
  summary.free_surface_facets = surface_facets;
  std::tie(summary.min_dihedral_deg, summary.max_dihedral_deg) = dihedral_angle_range(mesh);
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    if (mesh.facet_tags[f] == int(BoundaryTag::free_surface))
      for (int k = 0; k < 3; ++k)
        summary.max_plane_deviation =
            std::max(summary.max_plane_deviation, std::abs(plane_distance(plane, mesh.vertices.row(mesh.facets(f, k)))));
  mesh_topology(mesh, summary);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return mesh;
}

MeshEstimate estimate_thin_layer(const ThinLayerPlan& plan, int order) {
  // Triangles of fem/cgal_plane_mesher.cpp per h^2 of free surface (edge bound kPlaneEdgeBoundRatio h,
  // shape bound 0.125: Mesh_3's density, see kPlaneEdgeBoundRatio),
  // and the counts of a prism column mesh: V2 ~ T2 / 2 vertices per layer, T2 N prisms of three
  // tetrahedra; P2 nodes (N + 1) V2 vertices + (N + 1) E2 horizontal + N V2 vertical + N E2 side
  // diagonals + N T2 inner diagonals = (10 N + 4) V2 with E2 ~ 3 V2.
  constexpr double kTrianglesPerSquare = 5.0 / (kPlaneEdgeBoundRatio * kPlaneEdgeBoundRatio);
  const double triangles = kTrianglesPerSquare * plan.area / (plan.surface_size * plan.surface_size);
  const double vertices = 0.5 * triangles;
  const int n = plan.layers;
  MeshEstimate e;
  e.surface_size = e.bulk_size = plan.surface_size;
  e.thin_layer = true;
  e.thin_layer_layers = plan.layers;
  e.tetrahedra = 3.0 * n * triangles;
  // P3: the vertices, two nodes per edge (twice P2's edge nodes) and one per face (about two per
  // tetrahedron); on Gamma0 V2 vertices, 2 E2 = 6 V2 edge nodes and T2 = 2 V2 face nodes.
  const double p2 = (10.0 * n + 4.0) * vertices;
  e.dofs = order == 3 ? 2.0 * p2 - (n + 1.0) * vertices + 2.0 * e.tetrahedra : order == 2 ? p2 : (n + 1.0) * vertices;
  e.surface_dofs = order == 3 ? 9.0 * vertices : order == 2 ? 4.0 * vertices : vertices;
  return e;
}

}  // namespace sloshfem
