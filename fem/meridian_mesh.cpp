// The one CGAL translation unit of the meridian path (Mesh_2).
#include "fem/meridian_mesh.hpp"

#include <Eigen/Dense>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>

#include "fem/errors.hpp"
#include "fem/meridian_holes.hpp"

namespace sloshfem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using Fb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Cdt::Point;

// Size field of the meridian mesh: the depth grading, and near each graded corner the
// power law of MeridianMeshOptions::corner_zone.
struct SizeField {
  struct Graded {
    Eigen::Vector2d point;
    double size = 0, zone = 0, power = 0, floor = 0;
  };
  const MeridianMeshOptions* options = nullptr;
  double level = 0.0;
  std::vector<Graded> corners;
  double operator()(const Eigen::Vector2d& x) const {
    double h = meridian_graded_size(*options, level - x.y());
    for (const Graded& c : corners) {
      const double rho = (x - c.point).norm();
      if (rho < c.zone) h = std::min(h, std::max(c.floor, c.size * std::pow(rho / c.zone, c.power)));
    }
    return h;
  }
};

// Mesh_2 size criterion with a size field: a face is too big when its longest edge exceeds the
// size field at its centroid (CGAL's uniform Delaunay_mesh_size_criteria_2 with the bound
// replaced by the field).
class GradedCriteria : public virtual CGAL::Delaunay_mesh_criteria_2<Cdt> {
 public:
  using Base = CGAL::Delaunay_mesh_criteria_2<Cdt>;
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<Cdt>::Quality;
  GradedCriteria(double aspect_bound, const SizeField& field) : Base(aspect_bound), field_(&field) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double aspect_bound, const SizeField* field) : Base::Is_bad(aspect_bound, Kernel()), field_(field) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const {
      if (q.size() > 1) return CGAL::Mesh_2::IMPERATIVELY_BAD;
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }
    CGAL::Mesh_2::Face_badness operator()(const Cdt::Face_handle& fh, Quality& q) const {
      const Point& pa = fh->vertex(0)->point();
      const Point& pb = fh->vertex(1)->point();
      const Point& pc = fh->vertex(2)->point();
      double e[3] = {CGAL::squared_distance(pb, pc), CGAL::squared_distance(pc, pa), CGAL::squared_distance(pa, pb)};
      std::sort(e, e + 3);
      const Eigen::Vector2d centroid((pa.x() + pb.x() + pc.x()) / 3.0, (pa.y() + pb.y() + pc.y()) / 3.0);
      const double h = (*field_)(centroid);
      q.second = e[2] / (h * h);
      if (q.size() > 1) {
        q.first = 1;
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      const double area = 2 * CGAL::area(pa, pb, pc);
      q.first = area * area / (e[2] * e[1]);
      return q.sine() < this->B ? CGAL::Mesh_2::BAD : CGAL::Mesh_2::NOT_BAD;
    }

   private:
    const SizeField* field_;
  };
  Is_bad is_bad_object() const { return Is_bad(this->bound(), field_); }

 private:
  const SizeField* field_;
};

// (r, z) of a body-frame point in the frame.
Eigen::Vector2d to_meridian(const MeridianFrame& f, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - f.origin;
  const double z = d.dot(f.up);
  return {(d - z * f.up).norm(), z};
}

Eigen::Vector2d project_wall(const TankGeometry& g, const MeridianFrame& f, const Eigen::Vector2d& p) {
  return to_meridian(f, g.project_to_wall(f.point(p.x(), 0.0, p.y())));
}

}  // namespace

double meridian_graded_size(const MeridianMeshOptions& o, double depth) {
  const DepthGrading& g = o.grading;
  const double d = std::max(depth, 0.0);
  // log of (k_max / k) exp(growth k d) is convex in k with its minimum at k = 1 / (growth d).
  const double k = d > 0 ? std::clamp(1.0 / (o.growth * d), g.k_min, g.k_max) : g.k_max;
  return std::min(g.bulk_size, g.surface_size * (g.k_max / k) * std::exp(o.growth * k * d));
}

Eigen::Vector3d MeridianFrame::point(double r, double theta, double z) const {
  return origin + r * (std::cos(theta) * e1 + std::sin(theta) * e2) + z * up;
}

MeridianFrame meridian_frame(const TankGeometry& geometry, const Eigen::Vector3d& up) {
  MeridianFrame f;
  f.up = up.normalized();
  f.origin = geometry.axis_origin();
  int k = 0;
  for (int j = 1; j < 3; ++j)
    if (std::abs(f.up[j]) < std::abs(f.up[k])) k = j;
  f.e1 = (Eigen::Vector3d::Unit(k) - f.up[k] * f.up).normalized();
  f.e2 = f.up.cross(f.e1);
  return f;
}

double meridian_wall_radius(const TankGeometry& g, const MeridianFrame& f, double z) {
  const double L = g.size_scale();
  auto value = [&](double r) { return g.implicit(f.point(r, 0.0, z)); };
  if (!(value(0.0) < 0.0))
    throw DataError("the axis leaves the liquid at height " + std::to_string(z) +
                    " (expected a meridian section bounded by one wall radius per height)");
  double inside = 0.0, outside = L;
  for (int it = 0; it < 200 && outside - inside > 1e-15 * L; ++it) {
    const double mid = 0.5 * (inside + outside);
    (value(mid) < 0.0 ? inside : outside) = mid;
  }
  for (int k = 1; k < 16; ++k)
    if (!(value(inside * k / 16.0) < 0.0))
      throw DataError("the wall crosses the ray from the axis more than once at height " + std::to_string(z) +
                      " (expected a meridian section bounded by one wall radius per height)");
  return inside;
}

namespace {

// A corner of the wall keeps its turning however short the chord across it: the turning bound
// stops splitting at this fraction of the graded size, and the corner is then located exactly.
constexpr double kCornerChordFraction = 1.0 / 256.0;

// Smallest element at a graded corner, as a fraction of its zone: coordinates of order one keep
// about 7 digits of such an element's Jacobian.
constexpr double kSmallestCornerElement = 1e-9;

// Interior angle at a boundary vertex of the counter-clockwise section polygon, from the incoming
// and outgoing directions.
double interior_angle(const Eigen::Vector2d& in, const Eigen::Vector2d& out) {
  return std::numbers::pi - std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out));
}

// 8 s / chord for the wall between heights za and zb (s the sagitta of the wall point at
// mid-height): the turning of the wall across the chord, exact on a circular arc.
double turning_of(const std::function<Eigen::Vector2d(double)>& wall, double za, double zb) {
  const Eigen::Vector2d a = wall(za), b = wall(zb), m = wall(0.5 * (za + zb)), d = b - a, e = m - a;
  const double chord = d.norm();
  return chord > 0 ? 8 * std::abs(d.x() * e.y() - d.y() * e.x()) / (chord * chord) : 0.0;
}

// Height of the corner of the wall between za and zb: the half that keeps turning, halved until
// the interval is at the resolution of doubles (a smooth half's turning falls with its chord).
double locate_corner(const std::function<Eigen::Vector2d(double)>& wall, double za, double zb) {
  for (int it = 0; it < 64 && zb - za > 1e-15 * (std::abs(za) + std::abs(zb) + 1e-300); ++it) {
    const double zm = 0.5 * (za + zb);
    (turning_of(wall, za, zm) >= turning_of(wall, zm, zb) ? zb : za) = zm;
  }
  return 0.5 * (za + zb);
}

// Wall points from the bottom to the top of the liquid, chords at most the graded size and, with
// a turning bound, turning by at most `turning` (turning_of). A chord that keeps its turning
// down to kCornerChordFraction of the size holds a corner of the wall: its height is located and
// the corner becomes a vertex, listed in `corner_heights`.
std::vector<Eigen::Vector2d> wall_points(const std::function<Eigen::Vector2d(double)>& wall, double z_lo, double z_top,
                                         const MeridianMeshOptions& grading, double level, double turning,
                                         const std::vector<double>& forced, std::vector<double>& corner_heights) {
  std::vector<Eigen::Vector2d> points;
  std::function<void(double, const Eigen::Vector2d&, double, const Eigen::Vector2d&, int)> split =
      [&](double za, const Eigen::Vector2d& a, double zb, const Eigen::Vector2d& b, int depth) {
        const double zm = 0.5 * (za + zb), h = meridian_graded_size(grading, level - zb);
        const double chord = (b - a).norm();
        const bool bent = turning > 0 && turning_of(wall, za, zb) > turning;
        const bool splittable = chord > kCornerChordFraction * h;
        if (depth < 48 && (chord > h || (bent && splittable))) {
          const Eigen::Vector2d m = wall(zm);
          split(za, a, zm, m, depth + 1);
          split(zm, m, zb, b, depth + 1);
          return;
        }
        points.push_back(a);
        if (bent && !splittable) {
          const double zc = locate_corner(wall, za, zb);
          const Eigen::Vector2d c = wall(zc);
          if ((c - a).norm() > 1e-6 * chord && (c - b).norm() > 1e-6 * chord) {
            points.push_back(c);
            corner_heights.push_back(zc);
          }
        }
      };
  constexpr int kInitial = 16;  // catches features finer than the first chord
  // Breakpoints: kInitial even ones, each replaced by a forced height (an internal's face meeting
  // the wall) within a quarter of the spacing, and the forced heights themselves.
  const double spacing = (z_top - z_lo) / kInitial;
  std::vector<double> heights;
  for (int k = 0; k <= kInitial; ++k) {
    const double z = z_lo + spacing * k;
    const bool near = std::ranges::any_of(forced, [&](double h) { return std::abs(h - z) < 0.25 * spacing; });
    if (!near || k == 0 || k == kInitial) heights.push_back(z);
  }
  for (double h : forced)
    if (h > z_lo + 1e-9 * spacing && h < z_top - 1e-9 * spacing) heights.push_back(h);
  std::sort(heights.begin(), heights.end());
  Eigen::Vector2d a = wall(z_lo);
  for (std::size_t k = 1; k < heights.size(); ++k) {
    const Eigen::Vector2d b = wall(heights[k]);
    split(heights[k - 1], a, heights[k], b, 0);
    a = b;
  }
  points.push_back(a);
  return points;
}

// The liquid's meridian half-section {r >= 0} as a closed polygon: bottom face, wall, free
// surface (or top face) and axis, with chords at most the graded size, and the section's corners
// off the axis with their interior angles (all of them; mesh_meridian keeps the singular ones).
struct SectionPolygon {
  std::vector<Eigen::Vector2d> corners;
  double level = 0.0;  // height of the free surface (or of the top) above the axis origin
  std::vector<MeridianCorner> vertices;  // corners of the boundary off the axis
  std::vector<ClippedHole> holes;
};

// The corner of the boundary at p with incoming / outgoing directions.
MeridianCorner section_corner(const Eigen::Vector2d& p, const Eigen::Vector2d& in, const Eigen::Vector2d& out,
                              const char* kind) {
  MeridianCorner c;
  c.point = p;
  c.angle = interior_angle(in, out);
  c.exponent = std::numbers::pi / c.angle;
  c.kind = kind;
  return c;
}

SectionPolygon section_polygon(const TankGeometry& g, const MeridianFrame& f, const SurfacePlane& plane,
                               bool has_free_surface, const MeridianMeshOptions& options) {
  const double L = g.size_scale(), axis_height = f.origin.dot(f.up);
  const double z_lo = g.support_min(f.up) - axis_height, z_hi = g.support_max(f.up) - axis_height;
  const double level = has_free_surface ? plane.offset - axis_height : z_hi;
  const MeridianMeshOptions& grading = options;
  // Flat end at height z (pointing inwards by `inward`): radius of the face, 0 for a pointed end.
  auto end_radius = [&](double z, double inward) {
    const double probe = meridian_wall_radius(g, f, z + inward * 1e-6 * L);
    if (std::abs(g.implicit(f.point(0.5 * probe, 0.0, z))) > 1e-9 * L) return 0.0;
    return project_wall(g, f, {meridian_wall_radius(g, f, z + inward * 1e-12 * L), z}).x();
  };
  const double r_bottom = end_radius(z_lo, 1.0);
  const double r_top = has_free_surface ? meridian_wall_radius(g, f, level) : end_radius(z_hi, -1.0);
  auto wall = [&](double z) -> Eigen::Vector2d {
    if (z <= z_lo) return {r_bottom, z_lo};
    if (z >= level) return {r_top, level};
    return {meridian_wall_radius(g, f, z), z};
  };
  SectionPolygon out{{}, level, {}, clip_holes(options, z_lo, level, r_bottom, r_top, has_free_surface, L)};
  std::vector<double> forced;  // heights where a ring's faces meet the wall
  for (ClippedHole& h : out.holes) {
    const double zm = 0.5 * (h.z0 + h.z1);
    h.seed = {0.5 * (h.r0 + (h.outer_side ? h.r1 : wall(zm).x())), zm};
    h.wall0 = wall(h.z0).x();
    h.wall1 = wall(h.z1).x();
    if (!h.outer_side) {
      if (h.bottom_side) forced.push_back(h.z0);
      if (h.top_side) forced.push_back(h.z1);
    }
  }
  const HoleEnds ends = hole_ends(out.holes, z_lo, level);
  const double tol = 1e-9 * L;
  std::vector<Eigen::Vector2d>& polygon = out.corners;
  if (r_bottom > 0) add_segment_through(polygon, {0.0, z_lo}, {r_bottom, z_lo}, ends.bottom, grading, level, tol);
  std::vector<double> corner_heights;
  std::vector<Eigen::Vector2d> side =
      wall_points(wall, z_lo, level, grading, level, options.wall_turning, forced, corner_heights);
  polygon.insert(polygon.end(), side.begin(), side.end() - 1);
  if (r_top > 0) add_segment_through(polygon, side.back(), {0.0, level}, ends.top, grading, level, tol);
  add_segment_through(polygon, {0.0, level}, {0.0, z_lo}, ends.axis, grading, level, tol);
  // Wall tangents one part in 1e7 of the depth either side of a vertex (the wall is smooth between
  // its corners, so this is the one-sided tangent to about 1e-7).
  const double delta = 1e-7 * std::max(level - z_lo, 1e-300);
  auto tangent = [&](double z0, double z1) { return Eigen::Vector2d(wall(z1) - wall(z0)); };
  if (r_bottom > 0)
    out.vertices.push_back(section_corner(wall(z_lo), {1.0, 0.0}, tangent(z_lo, z_lo + delta), "wall"));
  for (double zc : corner_heights)
    out.vertices.push_back(section_corner(wall(zc), tangent(zc - delta, zc), tangent(zc, zc + delta), "wall"));
  if (r_top > 0)
    out.vertices.push_back(section_corner(wall(level), tangent(level - delta, level), {-1.0, 0.0},
                                          has_free_surface ? "contact" : "wall"));
  for (const ClippedHole& h : out.holes) {
    if (!h.outer_side && h.bottom_side)
      out.vertices.push_back(section_corner(wall(h.z0), tangent(h.z0 - delta, h.z0), {-1.0, 0.0}, "wall"));
    if (!h.outer_side && h.top_side)
      out.vertices.push_back(section_corner(wall(h.z1), {1.0, 0.0}, tangent(h.z1, h.z1 + delta), "wall"));
    add_rim_corners(h, options.corner_zone, out.vertices);
  }
  return out;
}

// The P1 triangulation inside the section and its boundary edges {v0, v1, tag}.
struct LinearSection {
  std::vector<Eigen::Vector2d> nodes;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<int, 3>> edges;
};

LinearSection linear_section(const Cdt& cdt, bool has_free_surface, double level, const std::vector<ClippedHole>& holes,
                             double tol) {
  LinearSection out;
  std::map<Cdt::Vertex_handle, int> index;
  for (auto fit = cdt.finite_faces_begin(); fit != cdt.finite_faces_end(); ++fit) {
    if (!fit->is_in_domain()) continue;
    std::array<int, 3> t;
    for (int i = 0; i < 3; ++i) {
      auto [it, fresh] = index.try_emplace(fit->vertex(i), int(out.nodes.size()));
      if (fresh) out.nodes.emplace_back(fit->vertex(i)->point().x(), fit->vertex(i)->point().y());
      t[i] = it->second;
    }
    out.triangles.push_back(t);
  }
  if (out.triangles.empty()) throw NumericalError("meridian mesher: no triangle inside the liquid section");
  auto on_axis = [&](int v) { return std::abs(out.nodes[v].x()) <= tol; };
  auto on_surface = [&](int v) { return has_free_surface && std::abs(out.nodes[v].y() - level) <= tol; };
  // Boundary edges: sides of inside faces whose neighbour is outside.
  int t = 0;
  for (auto fit = cdt.finite_faces_begin(); fit != cdt.finite_faces_end(); ++fit) {
    if (!fit->is_in_domain()) continue;
    for (int i = 0; i < 3; ++i) {
      const auto n = fit->neighbor(i);
      if (!cdt.is_infinite(n) && n->is_in_domain()) continue;
      const int a = out.triangles[t][Cdt::ccw(i)], b = out.triangles[t][Cdt::cw(i)];
      const Eigen::Vector2d mid = 0.5 * (out.nodes[a] + out.nodes[b]);
      const bool internal = std::ranges::any_of(holes, [&](const ClippedHole& h) { return h.on_face(mid, tol); });
      const MeridianEdgeTag tag = on_axis(a) && on_axis(b)           ? MeridianEdgeTag::axis
                                  : on_surface(a) && on_surface(b) ? MeridianEdgeTag::free_surface
                                  : internal                       ? MeridianEdgeTag::internal
                                                                   : MeridianEdgeTag::wall;
      out.edges.push_back({a, b, int(tag)});
    }
    ++t;
  }
  return out;
}

// Nodes of an order-p edge from vertex a to vertex b at t = k / p, k = 1 .. p - 1: on the chord,
// or on the exact wall for a wall edge.
std::vector<Eigen::Vector2d> edge_nodes(const TankGeometry& g, const MeridianFrame& f, const Eigen::Vector2d& a,
                                        const Eigen::Vector2d& b, int order, bool wall) {
  std::vector<Eigen::Vector2d> out;
  for (int k = 1; k < order; ++k) {
    const Eigen::Vector2d chord = a + (b - a) * (double(k) / order);
    out.push_back(wall ? project_wall(g, f, chord) : chord);
  }
  return out;
}

// The nodes of order p on the P1 section (vertices kept, then edge nodes, then interior nodes):
// fills mesh.triangles, element_curved and min_angle_deg, checks that no triangle is degenerate
// and returns the nodes of every edge, keyed by (lower, upper) vertex and ordered from the lower.
std::map<std::pair<int, int>, std::vector<int>> add_order_nodes(const TankGeometry& g, const MeridianFrame& f,
                                                                LinearSection& s, int order, double tol,
                                                                MeridianMesh& mesh) {
  std::vector<Eigen::Vector2d>& nodes = s.nodes;
  std::map<std::pair<int, int>, int> wall_edge;
  for (const auto& e : s.edges)
    if (e[2] == int(MeridianEdgeTag::wall)) wall_edge[std::minmax(e[0], e[1])] = 1;
  std::map<std::pair<int, int>, std::vector<int>> edge;
  // Nodes of edge a -> b in that direction; `moved` when one is off the chord.
  auto nodes_of = [&](int a, int b, bool& moved) {
    const auto key = std::minmax(a, b);
    auto [it, fresh] = edge.try_emplace(key);
    if (fresh)
      for (const Eigen::Vector2d& x : edge_nodes(g, f, nodes[key.first], nodes[key.second], order, wall_edge.count(key))) {
        it->second.push_back(int(nodes.size()));
        nodes.push_back(x);
      }
    std::vector<int> list = it->second;
    if (a > b) std::reverse(list.begin(), list.end());
    for (std::size_t k = 0; k < list.size(); ++k) {
      const Eigen::Vector2d chord = nodes[a] + (nodes[b] - nodes[a]) * (double(k + 1) / order);
      moved = moved || (nodes[list[k]] - chord).norm() > tol;
    }
    return list;
  };
  const Eigen::MatrixX2d ref = lagrange_triangle_points(order);
  const int T = int(s.triangles.size()), n_local = triangle_node_count(order);
  mesh.triangles.resize(T, n_local);
  mesh.element_curved.assign(T, 0);
  double min_sine = 1.0;
  for (int t = 0; t < T; ++t) {
    const auto& c = s.triangles[t];
    bool moved = false;
    int n = 0;
    for (int i = 0; i < 3; ++i) mesh.triangles(t, n++) = c[i];
    std::array<bool, 3> curved_edge{};
    for (int e = 0; e < 3; ++e) {
      bool edge_moved = false;
      for (int v : nodes_of(c[e], c[(e + 1) % 3], edge_moved)) mesh.triangles(t, n++) = v;
      curved_edge[e] = edge_moved;
      moved = moved || edge_moved;
    }
    // Interior nodes: the affine position plus, for each curved edge i -> j, (l_i + l_j) times the
    // edge's displacement from its chord at t = l_j / (l_i + l_j).
    for (; n < n_local; ++n) {
      const double u = ref(n, 0), v = ref(n, 1);
      const std::array<double, 3> l = {1.0 - u - v, u, v};
      Eigen::Vector2d x = l[0] * nodes[c[0]] + l[1] * nodes[c[1]] + l[2] * nodes[c[2]];
      for (int e = 0; e < 3; ++e) {
        const int i = e, j = (e + 1) % 3;
        const double sum = l[i] + l[j];
        if (!curved_edge[e] || !(sum > 0)) continue;
        const Eigen::Vector2d chord = nodes[c[i]] + (nodes[c[j]] - nodes[c[i]]) * (l[j] / sum);
        x += sum * (project_wall(g, f, chord) - chord);
      }
      mesh.triangles(t, n) = int(nodes.size());
      nodes.push_back(x);
    }
    mesh.element_curved[t] = moved;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d a = nodes[c[(i + 1) % 3]] - nodes[c[i]], w = nodes[c[(i + 2) % 3]] - nodes[c[i]];
      const double cross = a.x() * w.y() - a.y() * w.x();
      if (!(cross > 0)) throw NumericalError("meridian mesher: triangle " + std::to_string(t) + " is degenerate");
      min_sine = std::min(min_sine, cross / (a.norm() * w.norm()));
    }
  }
  mesh.min_angle_deg = std::asin(min_sine) * 180.0 / std::numbers::pi;
  return edge;
}

// Fills `mesh` (order, nodes, triangles, boundary edges, surface nodes) from the P1 section.
void build_order(const TankGeometry& g, LinearSection section, int order, double tol, MeridianMesh& mesh) {
  if (order < 1 || order > kMaxTriangleOrder)
    throw std::invalid_argument("meridian mesh: order " + std::to_string(order) + " outside 1.." +
                                std::to_string(kMaxTriangleOrder));
  mesh.order = order;
  mesh.vertex_count = int(section.nodes.size());
  const auto edge = add_order_nodes(g, mesh.frame, section, order, tol, mesh);
  const std::vector<Eigen::Vector2d>& nodes = section.nodes;
  const auto& edges = section.edges;
  mesh.boundary_edges.resize(Eigen::Index(edges.size()), order + 1);
  mesh.edge_tags.resize(Eigen::Index(edges.size()));
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const int a = edges[k][0], b = edges[k][1];
    std::vector<int> inner = edge.at(std::minmax(a, b));
    if (a > b) std::reverse(inner.begin(), inner.end());
    mesh.boundary_edges(Eigen::Index(k), 0) = a;
    mesh.boundary_edges(Eigen::Index(k), 1) = b;
    for (std::size_t j = 0; j < inner.size(); ++j) mesh.boundary_edges(Eigen::Index(k), Eigen::Index(j + 2)) = inner[j];
    mesh.edge_tags[Eigen::Index(k)] = edges[k][2];
  }
  mesh.nodes.resize(Eigen::Index(nodes.size()), 2);
  for (std::size_t k = 0; k < nodes.size(); ++k) mesh.nodes.row(Eigen::Index(k)) = nodes[k].transpose();
  std::vector<int> surface;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (edges[k][2] == int(MeridianEdgeTag::free_surface))
      for (int j = 0; j <= order; ++j) surface.push_back(mesh.boundary_edges(Eigen::Index(k), j));
  std::sort(surface.begin(), surface.end(), [&](int a, int b) { return nodes[a].x() < nodes[b].x(); });
  surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
  mesh.surface_nodes = Eigen::Map<Eigen::VectorXi>(surface.data(), Eigen::Index(surface.size()));
}

// Grading zone of a corner of exponent mu with the size h_c there (MeridianMeshOptions::
// corner_request_size has the law): the zone 3 / k_N was measured where h_c is the request's size
// (the contact corner of a sphere filled to 1.75 R at 1e-8); where the bulk size caps h_c below it
// the same singular error beyond the zone is left by a smaller zone. The caller keeps it >= h_c.
double reduced_corner_zone(const MeridianMeshOptions& options, double h_c, double mu) {
  const double p = options.order;
  if (!(options.corner_request_size > h_c) || !(mu < p)) return options.corner_zone;
  return options.corner_zone * std::pow(h_c / options.corner_request_size, p / (p - mu));
}

// The singular corners of the section for the grading (exponent below the grading order and not
// an integer: an integer exponent is a smooth corner, 90 degrees between Gamma0 and a vertical
// wall or the flat bottom of a cylinder) and their size laws.
void grade_corners(const SectionPolygon& polygon, const MeridianMeshOptions& options, SizeField& field,
                   std::vector<MeridianCorner>& corners) {
  constexpr double kIntegerTolerance = 1e-6;
  const int order = options.corner_order > 0 ? options.corner_order : options.order;
  for (const MeridianCorner& c : polygon.vertices) {
    if (!(c.exponent < kMaxTriangleOrder + 1) || std::abs(c.exponent - std::round(c.exponent)) < kIntegerTolerance)
      continue;
    corners.push_back(c);
    const double mu = c.grading_exponent > 0 ? c.grading_exponent : c.exponent;
    if (!(options.corner_zone > 0) || !(mu < order)) continue;
    SizeField::Graded law;
    law.point = c.point;
    law.size = meridian_graded_size(options, field.level - c.point.y());
    law.zone = std::max(reduced_corner_zone(options, law.size, mu), law.size);
    law.power = 1.0 - mu / order;
    law.floor = law.size * std::pow(law.size / law.zone, order / mu - 1.0);
    // At a re-entrant corner the element touching it holds a singular energy of about
    // (its size / zone)^(2 mu) of the mode's, whatever its order: that is held to corner_accuracy
    // (with the power law's floor a ring baffle's rim kept 1.2e-7 at every request, and the raised
    // solve gained only (p / (p + 1))^(4 mu) on it).
    if (mu < 1 && options.corner_accuracy > 0)
      law.floor = std::max(std::min(law.floor, law.zone * std::pow(options.corner_accuracy, 0.5 / mu)),
                           kSmallestCornerElement * law.zone);
    field.corners.push_back(law);
  }
}

// The faces of the holes as constraints, split at the graded size; returns a seed point inside
// each hole (Mesh_2 leaves the regions holding seeds out of the domain).
std::vector<Point> insert_holes(Cdt& cdt, const std::vector<ClippedHole>& holes, const MeridianMeshOptions& options,
                                double level) {
  std::vector<Point> seeds;
  auto face = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    std::vector<Eigen::Vector2d> points;
    add_segment(points, a, b, options, level);
    points.push_back(b);
    for (std::size_t k = 1; k < points.size(); ++k)
      cdt.insert_constraint(Point(points[k - 1].x(), points[k - 1].y()), Point(points[k].x(), points[k].y()));
  };
  for (const ClippedHole& h : holes) {
    if (h.bottom_side) face({h.r0, h.z0}, {h.outer0(), h.z0});
    if (h.top_side) face({h.r0, h.z1}, {h.outer1(), h.z1});
    if (h.inner_side) face({h.r0, h.z0}, {h.r0, h.z1});
    if (h.outer_side) face({h.r1, h.z0}, {h.r1, h.z1});
    seeds.emplace_back(h.seed.x(), h.seed.y());
  }
  return seeds;
}

}  // namespace

MeridianMesh mesh_meridian(const TankGeometry& g, const MeridianFrame& f, const SurfacePlane& plane,
                           bool has_free_surface, const MeridianMeshOptions& options) {
  const SectionPolygon polygon = section_polygon(g, f, plane, has_free_surface, options);
  const double level = polygon.level;
  MeridianMesh mesh;
  mesh.frame = f;
  SizeField field{&options, level, {}};
  grade_corners(polygon, options, field, mesh.corners);
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> corners;
  for (const Eigen::Vector2d& p : polygon.corners) corners.push_back(cdt.insert(Point(p.x(), p.y())));
  for (std::size_t k = 0; k < corners.size(); ++k) cdt.insert_constraint(corners[k], corners[(k + 1) % corners.size()]);
  const std::vector<Point> seeds = insert_holes(cdt, polygon.holes, options, level);
  CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), GradedCriteria(options.aspect_bound, field), false);

  mesh.surface_level = level;
  mesh.has_free_surface = has_free_surface;
  mesh.surface_size = meridian_graded_size(options, 0.0);
  mesh.bulk_size = options.grading.bulk_size;
  const double tol = 1e-12 * g.size_scale();
  LinearSection section = linear_section(cdt, has_free_surface, level, polygon.holes, tol);
  std::vector<Eigen::Vector2d>& nodes = section.nodes;
  auto on_axis = [&](int v) { return std::abs(nodes[v].x()) <= tol; };
  auto on_surface = [&](int v) { return has_free_surface && std::abs(nodes[v].y() - level) <= tol; };
  // Steiner points of Mesh_2 on wall chords go onto the exact wall.
  for (const auto& e : section.edges)
    if (e[2] == int(MeridianEdgeTag::wall))
      for (int v : {e[0], e[1]})
        if (!on_axis(v) && !on_surface(v)) nodes[v] = project_wall(g, f, nodes[v]);
  build_order(g, std::move(section), options.order, tol, mesh);
  return mesh;
}

MeridianMesh meridian_mesh_of_order(const TankGeometry& g, const MeridianMesh& mesh, int order) {
  LinearSection section;
  for (int v = 0; v < mesh.vertex_count; ++v) section.nodes.emplace_back(mesh.nodes(v, 0), mesh.nodes(v, 1));
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
    section.triangles.push_back({mesh.triangles(t, 0), mesh.triangles(t, 1), mesh.triangles(t, 2)});
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e)
    section.edges.push_back({mesh.boundary_edges(e, 0), mesh.boundary_edges(e, 1), mesh.edge_tags[e]});
  MeridianMesh out;
  out.frame = mesh.frame;
  out.corners = mesh.corners;
  out.surface_level = mesh.surface_level;
  out.has_free_surface = mesh.has_free_surface;
  out.surface_size = mesh.surface_size;
  out.bulk_size = mesh.bulk_size;
  build_order(g, std::move(section), order, 1e-12 * g.size_scale(), out);
  return out;
}

}  // namespace sloshfem
