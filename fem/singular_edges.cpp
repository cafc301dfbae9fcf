#include "fem/singular_edges.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <unordered_map>

#include "fem/geometry.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A contact line this close to a right angle is the faceting of a vertical wall (exponent >= 1.94).
constexpr double kContactLineTurn = 0.05;  // rad, 3 degrees
// Exponents this close to an integer give a potential as smooth as the element needs.
constexpr double kIntegerExponentTolerance = 0.03;

Eigen::Vector3d face_normal(const TriangleSurface& s, Eigen::Index f) {
  const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
  return (b - a).cross(c - a).normalized();
}

bool on_plane(const TriangleSurface& s, Eigen::Index f, const SurfacePlane& plane, double tol) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(plane.up.dot(Eigen::Vector3d(s.V.row(s.F(f, k)))) - plane.offset) > tol) return false;
  return true;
}

// Interior angle of the liquid at the edge shared by faces f (first) and g, from their outward normals.
double interior_angle(const TriangleSurface& s, Eigen::Index f, Eigen::Index g, const Eigen::Vector3d& mid) {
  const Eigen::Vector3d n1 = face_normal(s, f), n2 = face_normal(s, g);
  const double turn = std::acos(std::clamp(n1.dot(n2), -1.0, 1.0));
  const Eigen::Vector3d centre = (s.V.row(s.F(g, 0)) + s.V.row(s.F(g, 1)) + s.V.row(s.F(g, 2))).transpose() / 3.0;
  const bool convex = (centre - mid).dot(n1) < 0.0;  // g lies behind f's plane
  return convex ? kPi - turn : kPi + turn;
}

// Twice the area over the longest edge squared (the height over the base, about 0.87 for an
// equilateral triangle). The normal of a needle or cap face of the tessellation is unreliable: a
// face folded over its neighbour made a plain cylinder's cap edge look like a knife edge (2 pi,
// exponent 0.5), and the estimate then extrapolated with order 1.
double face_shape(const TriangleSurface& s, Eigen::Index f) {
  const Eigen::Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
  const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return longest > 0.0 ? (b - a).cross(c - a).norm() / longest : 0.0;
}
// Faces flatter than this do not decide an edge's angle.
constexpr double kReliableFaceShape = 0.02;

bool near_integer(double x) { return std::abs(x - std::round(x)) < kIntegerExponentTolerance; }

}  // namespace

double exact_contact_angle(const TankGeometry& tank, const Eigen::Vector3d& mid, const Eigen::Vector3d& up) {
  const Eigen::Vector3d p = tank.project_to_wall(mid);
  const double step = 1e-6 * tank.size_scale();
  Eigen::Vector3d gradient;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d = step * Eigen::Vector3d::Unit(i);
    gradient(i) = tank.implicit(p + d) - tank.implicit(p - d);
  }
  if (!(gradient.norm() > 0)) return 0.5 * kPi;
  return kPi - std::acos(std::clamp(gradient.normalized().dot(up), -1.0, 1.0));
}

std::vector<SingularEdge> find_singular_edges(const TriangleSurface& s, const SurfacePlane& plane,
                                              bool has_free_surface, double max_depth, double tol,
                                              const TankGeometry* exact) {
  std::map<std::pair<int, int>, Eigen::Index> first;  // vertex pair, low index first -> first face
  std::vector<SingularEdge> edges;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      const auto [it, inserted] = first.try_emplace({std::min(a, b), std::max(a, b)}, f);
      if (inserted) continue;
      SingularEdge e;
      e.a = s.V.row(a);
      e.b = s.V.row(b);
      const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
      if (plane.offset - plane.up.dot(mid) > max_depth) continue;
      const Eigen::Index g = it->second;
      e.contact_line = has_free_surface && on_plane(s, f, plane, tol) != on_plane(s, g, plane, tol);
      if (e.contact_line && exact) {
        e.angle = exact_contact_angle(*exact, mid, plane.up);
      } else {
        if (face_shape(s, f) < kReliableFaceShape || face_shape(s, g) < kReliableFaceShape) continue;
        e.angle = interior_angle(s, g, f, mid);
      }
      e.exponent = kPi / e.angle;
      const bool faceting = e.contact_line ? e.angle < 0.5 * kPi + kContactLineTurn
                                           : std::abs(e.angle - kPi) < kSmoothWallTurn;
      if (faceting || e.exponent >= 2.0 - kIntegerExponentTolerance || near_integer(e.exponent)) continue;
      edges.push_back(e);
    }
  return edges;
}

double smallest_singular_exponent(const std::vector<SingularEdge>& edges) {
  double smallest = kInf;
  for (const SingularEdge& e : edges) smallest = std::min(smallest, e.exponent);
  return smallest;
}

double singular_eigenvalue_order(int order, double exponent) { return 2.0 * std::min(double(order), exponent); }

namespace {

// Segments hashed into cubes of side `cell`, for the distance queries of the size field.
class SegmentGrid {
 public:
  SegmentGrid(std::vector<SingularEdge> edges, double cell) : edges_(std::move(edges)), cell_(cell) {
    for (std::size_t i = 0; i < edges_.size(); ++i) {
      const Eigen::Vector3d lo = edges_[i].a.cwiseMin(edges_[i].b), hi = edges_[i].a.cwiseMax(edges_[i].b);
      const Eigen::Vector3i l = index(lo), h = index(hi);
      for (int x = l.x(); x <= h.x(); ++x)
        for (int y = l.y(); y <= h.y(); ++y)
          for (int z = l.z(); z <= h.z(); ++z) cells_[key(x, y, z)].push_back(int(i));
    }
  }
  // Calls visit(edge, distance) for every edge that may lie within one cell of x (each once per cell).
  template <class Visit>
  void near(const Eigen::Vector3d& x, Visit&& visit) const {
    const Eigen::Vector3i c = index(x);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = cells_.find(key(c.x() + dx, c.y() + dy, c.z() + dz));
          if (it == cells_.end()) continue;
          for (const int i : it->second) visit(edges_[std::size_t(i)], distance(edges_[std::size_t(i)], x));
        }
  }

 private:
  Eigen::Vector3i index(const Eigen::Vector3d& x) const { return (x / cell_).array().floor().cast<int>(); }
  static std::int64_t key(int x, int y, int z) {
    constexpr std::int64_t kBias = 1 << 20;
    return ((std::int64_t(x) + kBias) << 42) | ((std::int64_t(y) + kBias) << 21) | (std::int64_t(z) + kBias);
  }
  static double distance(const SingularEdge& e, const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = e.b - e.a;
    const double t = std::clamp((x - e.a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
    return (e.a + t * d - x).norm();
  }

  std::vector<SingularEdge> edges_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

}  // namespace

SizeField singular_edge_size_field(const std::vector<SingularEdge>& edges, double edge_size, int order, double floor) {
  std::vector<SingularEdge> graded;
  for (const SingularEdge& e : edges)
    if (e.exponent < double(order)) graded.push_back(e);
  if (graded.empty() || !(edge_size > 0)) return {};
  const double reach = kGradingReach * edge_size;
  auto grid = std::make_shared<const SegmentGrid>(std::move(graded), reach);
  return [grid, reach, edge_size, order, floor](const Eigen::Vector3d& x) {
    double size = kInf;
    grid->near(x, [&](const SingularEdge& e, double r) {
      if (r >= reach) return;
      const double h = edge_size * std::max(floor, std::pow(r / reach, 1.0 - e.exponent / order));
      size = std::min(size, h);
    });
    return size;
  };
}

bool contact_lines_graded(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order) {
  if (!(corner_size > 0) || !(zone > corner_size)) return false;
  for (const SingularEdge& e : edges)
    if (e.contact_line && e.exponent < double(order)) return true;
  return false;
}

double contact_line_grading_integral(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order,
                                     const SizeField& outer) {
  const SizeField graded = contact_line_size_field(edges, corner_size, zone, order);
  if (!graded) return 0.0;
  double integral = 0.0;
  for (const SingularEdge& e : edges) {
    if (!(e.contact_line && e.exponent < double(order))) continue;
    const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
    const double h_out = outer ? outer(mid) : kInf;
    const double ratio = e.exponent / order;
    const double smallest = corner_size * std::pow(corner_size / zone, 1.0 / ratio - 1.0);
    // Midpoint rule on 64 shells in r; the innermost ones lie inside the floor's core.
    constexpr int kShells = 64;
    double excess = 0.0;
    for (int i = 0; i < kShells; ++i) {
      const double r = zone * (i + 0.5) / kShells;
      const double h = std::min(h_out, std::max(smallest, corner_size * std::pow(r / zone, 1.0 - ratio)));
      excess += r * (std::pow(h, -3.0) - std::pow(h_out, -3.0));
    }
    integral += e.angle * (e.b - e.a).norm() * excess * zone / kShells;
  }
  return integral;
}

SizeField contact_line_size_field(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order) {
  if (!contact_lines_graded(edges, corner_size, zone, order)) return {};
  std::vector<SingularEdge> contact;
  for (const SingularEdge& e : edges)
    if (e.contact_line && e.exponent < double(order)) contact.push_back(e);
  auto grid = std::make_shared<const SegmentGrid>(std::move(contact), zone);
  return [grid, corner_size, zone, order](const Eigen::Vector3d& x) {
    double size = kInf;
    grid->near(x, [&](const SingularEdge& e, double r) {
      if (r >= zone) return;
      const double ratio = e.exponent / order;
      const double smallest = corner_size * std::pow(corner_size / zone, 1.0 / ratio - 1.0);
      size = std::min(size, std::max(smallest, corner_size * std::pow(r / zone, 1.0 - ratio)));
    });
    return size;
  };
}

}  // namespace sloshfem
