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
#include <functional>
#include <cmath>
#include <map>
#include <numbers>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using Fb = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Point = Cdt::Point;

// Mesh_2 size criterion with a size field: a face is too big when its longest edge exceeds the
// graded size at its centroid's depth (CGAL's uniform Delaunay_mesh_size_criteria_2 with the bound
// replaced by the field).
class GradedCriteria : public virtual CGAL::Delaunay_mesh_criteria_2<Cdt> {
 public:
  using Base = CGAL::Delaunay_mesh_criteria_2<Cdt>;
  using Quality = CGAL::Delaunay_mesh_size_criteria_2<Cdt>::Quality;
  GradedCriteria(double aspect_bound, const DepthGrading& grading, double surface_level)
      : Base(aspect_bound), grading_(grading), surface_level_(surface_level) {}

  class Is_bad : public Base::Is_bad {
   public:
    Is_bad(double aspect_bound, const DepthGrading& grading, double surface_level)
        : Base::Is_bad(aspect_bound, Kernel()), grading_(grading), surface_level_(surface_level) {}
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
      const double z = (pa.y() + pb.y() + pc.y()) / 3.0;
      const double h = graded_size(grading_, surface_level_ - z);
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
    DepthGrading grading_;
    double surface_level_;
  };
  Is_bad is_bad_object() const { return Is_bad(this->bound(), grading_, surface_level_); }

 private:
  DepthGrading grading_;
  double surface_level_;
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

// Points of the segment a -> b, b excluded, spaced at most the graded size.
void add_segment(std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const DepthGrading& grading, double level) {
  const double h = graded_size(grading, level - std::max(a.y(), b.y()));
  const int n = std::max(1, int(std::ceil((b - a).norm() / h)));
  for (int k = 0; k < n; ++k) polygon.push_back(a + (b - a) * (double(k) / n));
}

}  // namespace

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
// stops splitting at this fraction of the graded size.
constexpr double kCornerChordFraction = 1.0 / 256.0;

// Wall points from the bottom to the top of the liquid, chords at most the graded size and, with
// a turning bound, turning by at most `turning` (estimated as 8 s / chord from the sagitta s of
// the wall point at mid-height, exact for a circular arc).
std::vector<Eigen::Vector2d> wall_points(const std::function<Eigen::Vector2d(double)>& wall, double z_lo, double z_top,
                                         const DepthGrading& grading, double level, double turning) {
  std::vector<Eigen::Vector2d> points;
  std::function<void(double, const Eigen::Vector2d&, double, const Eigen::Vector2d&, int)> split =
      [&](double za, const Eigen::Vector2d& a, double zb, const Eigen::Vector2d& b, int depth) {
        const double zm = 0.5 * (za + zb), h = graded_size(grading, level - zb);
        const Eigen::Vector2d m = wall(zm), d = b - a, e = m - a;
        const double chord = d.norm();
        const double sagitta = chord > 0 ? std::abs(d.x() * e.y() - d.y() * e.x()) / chord : 0.0;
        const bool bent = turning > 0 && chord > kCornerChordFraction * h && 8 * sagitta > turning * chord;
        if (depth < 48 && (chord > h || bent)) {
          split(za, a, zm, m, depth + 1);
          split(zm, m, zb, b, depth + 1);
          return;
        }
        points.push_back(a);
      };
  constexpr int kInitial = 16;  // catches features finer than the first chord
  Eigen::Vector2d a = wall(z_lo);
  for (int k = 1; k <= kInitial; ++k) {
    const double za = z_lo + (z_top - z_lo) * (k - 1) / kInitial, zb = z_lo + (z_top - z_lo) * k / kInitial;
    const Eigen::Vector2d b = wall(zb);
    split(za, a, zb, b, 0);
    a = b;
  }
  points.push_back(a);
  return points;
}

// The liquid's meridian half-section {r >= 0} as a closed polygon: bottom face, wall, free
// surface (or top face) and axis, with chords at most the graded size.
struct SectionPolygon {
  std::vector<Eigen::Vector2d> corners;
  double level = 0.0;  // height of the free surface (or of the top) above the axis origin
};

SectionPolygon section_polygon(const TankGeometry& g, const MeridianFrame& f, const SurfacePlane& plane,
                               bool has_free_surface, const MeridianMeshOptions& options) {
  const double L = g.size_scale(), axis_height = f.origin.dot(f.up);
  const double z_lo = g.support_min(f.up) - axis_height, z_hi = g.support_max(f.up) - axis_height;
  const double level = has_free_surface ? plane.offset - axis_height : z_hi;
  const DepthGrading& grading = options.grading;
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
  SectionPolygon out{{}, level};
  std::vector<Eigen::Vector2d>& polygon = out.corners;
  if (r_bottom > 0) add_segment(polygon, {0.0, z_lo}, {r_bottom, z_lo}, grading, level);
  std::vector<Eigen::Vector2d> side = wall_points(wall, z_lo, level, grading, level, options.wall_turning);
  polygon.insert(polygon.end(), side.begin(), side.end() - 1);
  if (r_top > 0) add_segment(polygon, side.back(), {0.0, level}, grading, level);
  add_segment(polygon, {0.0, level}, {0.0, z_lo}, grading, level);
  return out;
}

// The P1 triangulation inside the section and its boundary edges {v0, v1, tag}.
struct LinearSection {
  std::vector<Eigen::Vector2d> nodes;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<int, 3>> edges;
};

LinearSection linear_section(const Cdt& cdt, bool has_free_surface, double level, double tol) {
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
      const MeridianEdgeTag tag = on_axis(a) && on_axis(b)           ? MeridianEdgeTag::axis
                                  : on_surface(a) && on_surface(b) ? MeridianEdgeTag::free_surface
                                                                   : MeridianEdgeTag::wall;
      out.edges.push_back({a, b, int(tag)});
    }
    ++t;
  }
  return out;
}

// Adds the P2 mid-edge nodes (on the exact wall for wall edges), fills mesh.triangles,
// element_curved and min_angle_deg, and checks that no triangle is degenerate. Returns the
// mid-edge node of every edge.
std::map<std::pair<int, int>, int> add_mid_nodes(const TankGeometry& g, const MeridianFrame& f, LinearSection& s,
                                                 double tol, MeridianMesh& mesh) {
  std::vector<Eigen::Vector2d>& nodes = s.nodes;
  std::map<std::pair<int, int>, int> mid;
  std::map<std::pair<int, int>, int> wall_edge;
  for (const auto& e : s.edges)
    if (e[2] == int(MeridianEdgeTag::wall)) wall_edge[std::minmax(e[0], e[1])] = 1;
  auto mid_node = [&](int a, int b, bool& moved) {
    const auto key = std::minmax(a, b);
    auto [it, fresh] = mid.try_emplace(key, int(nodes.size()));
    const Eigen::Vector2d chord = 0.5 * (nodes[a] + nodes[b]);
    if (fresh) nodes.push_back(wall_edge.count(key) ? project_wall(g, f, chord) : chord);
    moved = moved || (nodes[it->second] - chord).norm() > tol;
    return it->second;
  };
  const int T = int(s.triangles.size());
  mesh.triangles.resize(T, 6);
  mesh.element_curved.assign(T, 0);
  double min_sine = 1.0;
  for (int t = 0; t < T; ++t) {
    const auto& c = s.triangles[t];
    bool moved = false;
    mesh.triangles.row(t) << c[0], c[1], c[2], mid_node(c[0], c[1], moved), mid_node(c[1], c[2], moved),
        mid_node(c[2], c[0], moved);
    mesh.element_curved[t] = moved;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d u = nodes[c[(i + 1) % 3]] - nodes[c[i]], w = nodes[c[(i + 2) % 3]] - nodes[c[i]];
      const double cross = u.x() * w.y() - u.y() * w.x();
      if (!(cross > 0)) throw NumericalError("meridian mesher: triangle " + std::to_string(t) + " is degenerate");
      min_sine = std::min(min_sine, cross / (u.norm() * w.norm()));
    }
  }
  mesh.min_angle_deg = std::asin(min_sine) * 180.0 / std::numbers::pi;
  return mid;
}

}  // namespace

MeridianMesh mesh_meridian(const TankGeometry& g, const MeridianFrame& f, const SurfacePlane& plane,
                           bool has_free_surface, const MeridianMeshOptions& options) {
  const SectionPolygon polygon = section_polygon(g, f, plane, has_free_surface, options);
  const double level = polygon.level;
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> corners;
  for (const Eigen::Vector2d& p : polygon.corners) corners.push_back(cdt.insert(Point(p.x(), p.y())));
  for (std::size_t k = 0; k < corners.size(); ++k) cdt.insert_constraint(corners[k], corners[(k + 1) % corners.size()]);
  CGAL::refine_Delaunay_mesh_2(cdt, GradedCriteria(options.aspect_bound, options.grading, level));

  MeridianMesh mesh;
  mesh.frame = f;
  mesh.surface_level = level;
  mesh.has_free_surface = has_free_surface;
  mesh.surface_size = graded_size(options.grading, 0.0);
  mesh.bulk_size = options.grading.bulk_size;
  const double tol = 1e-12 * g.size_scale();
  LinearSection section = linear_section(cdt, has_free_surface, level, tol);
  std::vector<Eigen::Vector2d>& nodes = section.nodes;
  auto on_axis = [&](int v) { return std::abs(nodes[v].x()) <= tol; };
  auto on_surface = [&](int v) { return has_free_surface && std::abs(nodes[v].y() - level) <= tol; };
  // Steiner points of Mesh_2 on wall chords go onto the exact wall.
  for (const auto& e : section.edges)
    if (e[2] == int(MeridianEdgeTag::wall))
      for (int v : {e[0], e[1]})
        if (!on_axis(v) && !on_surface(v)) nodes[v] = project_wall(g, f, nodes[v]);
  mesh.vertex_count = int(nodes.size());
  const std::map<std::pair<int, int>, int> mid = add_mid_nodes(g, f, section, tol, mesh);

  const auto& edges = section.edges;
  mesh.boundary_edges.resize(Eigen::Index(edges.size()), 3);
  mesh.edge_tags.resize(Eigen::Index(edges.size()));
  for (std::size_t k = 0; k < edges.size(); ++k) {
    mesh.boundary_edges.row(k) << edges[k][0], edges[k][1], mid.at(std::minmax(edges[k][0], edges[k][1]));
    mesh.edge_tags[k] = edges[k][2];
  }
  mesh.nodes.resize(Eigen::Index(nodes.size()), 2);
  for (std::size_t k = 0; k < nodes.size(); ++k) mesh.nodes.row(k) = nodes[k].transpose();
  std::vector<int> surface;
  for (std::size_t k = 0; k < edges.size(); ++k)
    if (edges[k][2] == int(MeridianEdgeTag::free_surface))
      for (int j = 0; j < 3; ++j) surface.push_back(mesh.boundary_edges(k, j));
  std::sort(surface.begin(), surface.end(), [&](int a, int b) { return nodes[a].x() < nodes[b].x(); });
  surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
  mesh.surface_nodes = Eigen::Map<Eigen::VectorXi>(surface.data(), Eigen::Index(surface.size()));
  return mesh;
}

}  // namespace sloshfem
