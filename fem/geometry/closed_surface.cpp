// The closed-surface check shared by the surface reader (io) and the surface shape (fem).
#include "fem/geometry/closed_surface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/number_format.hpp"

namespace sloshfem {
namespace {

[[noreturn]] void fail(const std::string& problem, std::string_view expected) {
  throw GeometryError(GeometryField::surface, problem + " (expected " + std::string(expected) + ")");
}

class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

// Solid angle of triangle abc seen from p (Van Oosterom and Strackee), signed by orientation.
double solid_angle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const Eigen::Vector3d& c) {
  const Eigen::Vector3d x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double numerator = x.dot(y.cross(z));
  const double denominator = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(numerator, denominator);
}

// Half-edges sorted by undirected edge: a closed oriented manifold uses each edge exactly twice,
// once in each direction.
struct HalfEdge {
  std::uint64_t edge;  // lower vertex << 32 | higher vertex
  int triangle;
  int local;     // the half-edge runs from corner `local` to corner `local + 1`
  bool forward;  // runs from the lower to the higher vertex
};

class SurfaceView {
 public:
  SurfaceView(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) : V_(V), F_(F) {}
  int triangles() const { return static_cast<int>(F_.rows()); }
  Eigen::Vector3d corner(int t, int k) const { return V_.row(F_(t, k)).transpose(); }
  std::string edge_text(const HalfEdge& h) const {
    return format_point(corner(h.triangle, h.local)) + "-" + format_point(corner(h.triangle, (h.local + 1) % 3));
  }
  const Eigen::MatrixX3d& V() const { return V_; }
  const Eigen::MatrixX3i& F() const { return F_; }

 private:
  const Eigen::MatrixX3d& V_;
  const Eigen::MatrixX3i& F_;
};

// Zero area up to rounding: height below 1e-12 of the longest edge (welded corners give 0).
void check_triangle_areas(const SurfaceView& s) {
  int degenerate = 0, first_degenerate = -1;
  for (int t = 0; t < s.triangles(); ++t) {
    const Eigen::Vector3d a = s.corner(t, 0), b = s.corner(t, 1), c = s.corner(t, 2);
    const double longest2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if ((b - a).cross(c - a).norm() <= 1e-12 * longest2 && degenerate++ == 0) first_degenerate = t;
  }
  if (degenerate > 0)
    fail("surface has " + std::to_string(degenerate) + " degenerate (zero-area) triangle" +
             (degenerate > 1 ? "s" : "") + ", the first is triangle " + std::to_string(first_degenerate + 1) + " at " +
             format_point(s.corner(first_degenerate, 0)),
         "triangles of non-zero area");
}

std::vector<HalfEdge> sorted_half_edges(const Eigen::MatrixX3i& F) {
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * static_cast<std::size_t>(F.rows()));
  for (int t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(F(t, k)), b = static_cast<std::uint32_t>(F(t, (k + 1) % 3));
      half_edges.push_back({static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b), t, k, a < b});
    }
  std::ranges::sort(half_edges, {}, [](const HalfEdge& h) { return std::pair(h.edge, h.triangle); });
  return half_edges;
}

void check_edge_uses(const SurfaceView& s, const std::vector<HalfEdge>& half_edges) {
  int boundary = 0, crowded = 0, misoriented = 0;
  std::size_t first_boundary = 0, first_crowded = 0, first_misoriented = 0, most = 0;
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i;
    while (j < half_edges.size() && half_edges[j].edge == half_edges[i].edge) ++j;
    const std::size_t uses = j - i;
    if (uses == 1 && boundary++ == 0) first_boundary = i;
    if (uses > 2 && crowded++ == 0) first_crowded = i, most = uses;
    if (uses == 2 && half_edges[i].forward == half_edges[i + 1].forward && misoriented++ == 0) first_misoriented = i;
    i = j;
  }
  if (crowded > 0)
    fail("surface is non-manifold: " + std::to_string(crowded) + " edge" + (crowded > 1 ? "s" : "") +
             " shared by more than two triangles, e.g. " + s.edge_text(half_edges[first_crowded]) + " shared by " +
             std::to_string(most),
         "exactly two triangles per edge");
  if (misoriented > 0)
    fail("surface is non-manifold: inconsistent orientation at " + std::to_string(misoriented) + " edge" +
             (misoriented > 1 ? "s" : "") + ", e.g. " + s.edge_text(half_edges[first_misoriented]) +
             " run the same way by both its triangles",
         "neighbouring triangles to run their common edge in opposite directions");
  if (boundary > 0)
    fail("surface is open: " + std::to_string(boundary) + " boundary edge" + (boundary > 1 ? "s" : "") +
             " (used by one triangle), e.g. " + s.edge_text(half_edges[first_boundary]),
         "a closed surface, every edge shared by two triangles");
}

// Around each vertex the triangles must form one fan: corners of a vertex are joined across the
// edges they share; two separate groups mean sheets touching at a point. Needs exactly two
// half-edges per edge (check_edge_uses). Returns the connected component of each triangle,
// numbered in file order.
std::vector<int> check_vertex_fans(const SurfaceView& s, const std::vector<HalfEdge>& half_edges) {
  const int nf = s.triangles();
  DisjointSets fans(3 * static_cast<std::size_t>(nf));
  DisjointSets components(static_cast<std::size_t>(nf));
  const auto lower_corner = [](const HalfEdge& h) {
    return 3 * h.triangle + (h.forward ? h.local : (h.local + 1) % 3);
  };
  const auto upper_corner = [](const HalfEdge& h) {
    return 3 * h.triangle + (h.forward ? (h.local + 1) % 3 : h.local);
  };
  for (std::size_t i = 0; i < half_edges.size(); i += 2) {
    const HalfEdge& h0 = half_edges[i];
    const HalfEdge& h1 = half_edges[i + 1];
    fans.unite(lower_corner(h0), lower_corner(h1));
    fans.unite(upper_corner(h0), upper_corner(h1));
    components.unite(h0.triangle, h1.triangle);
  }
  const auto vertices = static_cast<std::size_t>(s.V().rows());
  std::vector<int> fan_of_vertex(vertices, -1);
  std::vector<bool> is_pinched(vertices, false);
  int pinched = 0, first_pinched = -1;
  for (int c = 0; c < 3 * nf; ++c) {
    const int v = s.F()(c / 3, c % 3);
    const int fan = fans.find(c);
    if (fan_of_vertex[v] < 0) {
      fan_of_vertex[v] = fan;
    } else if (fan_of_vertex[v] != fan && !is_pinched[v]) {
      is_pinched[v] = true;
      if (pinched++ == 0) first_pinched = v;
    }
  }
  if (pinched > 0)
    fail("surface is non-manifold: " + std::to_string(pinched) + " vertex" + (pinched > 1 ? "es" : "") +
             " where separate sheets touch, e.g. " + format_point(s.V().row(first_pinched).transpose()),
         "a single fan of triangles around every vertex");

  std::vector<int> component_of(static_cast<std::size_t>(nf));
  std::vector<int> label(static_cast<std::size_t>(nf), -1);
  int count = 0;
  for (int t = 0; t < nf; ++t) {
    const int root = components.find(t);
    if (label[root] < 0) label[root] = count++;
    component_of[t] = label[root];
  }
  return component_of;
}

struct Component {
  int first_triangle = -1;
  double volume = 0.0;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
};

std::vector<Component> components_of(const SurfaceView& s, const std::vector<int>& component_of) {
  const int count = component_of.empty() ? 0 : *std::ranges::max_element(component_of) + 1;
  std::vector<Component> out(static_cast<std::size_t>(count));
  const Eigen::Vector3d centre = 0.5 * (s.V().colwise().minCoeff() + s.V().colwise().maxCoeff()).transpose();
  for (int t = 0; t < s.triangles(); ++t) {
    Component& c = out[component_of[t]];
    if (c.first_triangle < 0) c.first_triangle = t;
    const Eigen::Vector3d a = s.corner(t, 0) - centre, b = s.corner(t, 1) - centre, d = s.corner(t, 2) - centre;
    c.volume += a.dot(b.cross(d)) / 6.0;
    for (int k = 0; k < 3; ++k) {
      c.low = c.low.cwiseMin(s.corner(t, k));
      c.high = c.high.cwiseMax(s.corner(t, k));
    }
  }
  return out;
}

// Winding number about `probe` of all components but `own`. A closed component winds 0 about
// every point outside its bounding box, so only the components whose box holds the probe are
// summed: a surface of many small cavities costs about one pass over its triangles per cavity
// box that holds the probe, not one pass over all triangles per component.
long winding_about(const SurfaceView& s, const std::vector<Component>& components,
                   const std::vector<std::vector<int>>& triangles_of, std::size_t own, const Eigen::Vector3d& probe) {
  double angle = 0.0;
  for (std::size_t j = 0; j < components.size(); ++j) {
    const Component& c = components[j];
    if (j == own || (probe.array() < c.low.array()).any() || (probe.array() > c.high.array()).any()) continue;
    for (int t : triangles_of[j]) angle += solid_angle(probe, s.corner(t, 0), s.corner(t, 1), s.corner(t, 2));
  }
  return std::lround(angle / (4.0 * std::numbers::pi));
}

// Components are allowed because every one of them is closed (checked before); each must bound
// a volume, and the nesting must be consistent: an outward component lies outside all others
// (winding number 0), an inward one is a cavity inside the liquid region (winding number 1).
// Outward components are checked first: a second one is refused before any cavity is looked at.
void check_components(const SurfaceView& s, const std::vector<int>& component_of) {
  const std::vector<Component> components = components_of(s, component_of);
  const std::size_t count = components.size();
  const auto name = [&](std::size_t c) {
    return count == 1 ? std::string("surface")
                      : "surface component " + std::to_string(c + 1) + " of " + std::to_string(count);
  };
  for (std::size_t c = 0; c < count; ++c)
    if (std::abs(components[c].volume) <= 1e-12 * std::pow((components[c].high - components[c].low).norm(), 3))
      fail(name(c) + " encloses no volume", "a closed surface around a solid region");
  if (count == 1) {
    if (components[0].volume < 0)
      fail("surface is inverted (normals point inwards): signed volume " + format_number(components[0].volume),
           "triangles counter-clockwise seen from outside");
    return;
  }
  std::vector<std::vector<int>> triangles_of(count);
  for (int t = 0; t < s.triangles(); ++t) triangles_of[component_of[t]].push_back(t);
  const auto winding = [&](std::size_t c) {
    return winding_about(s, components, triangles_of, c, s.corner(components[c].first_triangle, 0));
  };
  std::optional<std::size_t> first_body;
  for (std::size_t c = 0; c < count; ++c) {
    if (components[c].volume < 0) continue;
    if (winding(c) != 0)
      fail(name(c) + " lies inside the region bounded by the others",
           "one body, with inward-oriented cavities inside it");
    // Two bodies hold two separate liquids: the Neumann problem would have two constant modes.
    if (first_body)
      fail("surface bounds separate bodies: " + name(*first_body) + " and component " + std::to_string(c + 1) +
               " do not touch, so the liquid would not be connected",
           "one closed body (cavities inside it allowed)");
    first_body = c;
  }
  for (std::size_t c = 0; c < count; ++c)
    if (components[c].volume < 0 && winding(c) != 1)
      fail("surface is inverted (normals point inwards): " + name(c) + " has signed volume " +
               format_number(components[c].volume) + " and is not a cavity inside another component",
           "triangles counter-clockwise seen from outside");
}

}  // namespace

void check_closed_surface(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  const SurfaceView surface(V, F);
  check_triangle_areas(surface);
  const std::vector<HalfEdge> half_edges = sorted_half_edges(F);
  check_edge_uses(surface, half_edges);
  check_components(surface, check_vertex_fans(surface, half_edges));
}

}  // namespace sloshfem
