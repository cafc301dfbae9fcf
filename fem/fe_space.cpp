#include "fem/fe_space.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "fem/errors.hpp"
#include "fem/reference_tables.hpp"
#include "fem/wall_nodes.hpp"

namespace sloshfem {

namespace {

constexpr std::array<std::array<int, 2>, 6> kTetEdges{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};
constexpr std::array<std::array<int, 2>, 3> kTriangleEdges{{{0, 1}, {1, 2}, {2, 0}}};
// Wall facets meeting at more than 45 degrees are taken to meet at a sharp edge of the tank
// (a smooth wall meshed at size h turns by about h / radius of curvature between facets).
constexpr double kCreaseCosine = 0.70710678118654752;

// Gauss-Jacobi rule for int_0^1 f(t) (1 - t)^alpha dt with n points (Golub-Welsch on the
// Jacobi matrix of the weight (1 - x)^alpha on [-1, 1], then mapped to [0, 1]).
void gauss_jacobi_01(int n, double alpha, Eigen::VectorXd& t, Eigen::VectorXd& w) {
  Eigen::VectorXd diagonal(n), subdiagonal(std::max(n - 1, 0));
  diagonal(0) = -alpha / (alpha + 2.0);
  for (int k = 1; k < n; ++k) {
    const double s = 2.0 * k + alpha;
    diagonal(k) = -alpha * alpha / (s * (s + 2.0));
    subdiagonal(k - 1) = std::sqrt(4.0 * k * k * (k + alpha) * (k + alpha) / (s * s * (s + 1.0) * (s - 1.0)));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
  eig.computeFromTridiagonal(diagonal, subdiagonal);
  t = (eig.eigenvalues().array() + 1.0) / 2.0;
  // Golub-Welsch weights mu0 v_0^2 with mu0 = int_{-1}^{1} (1 - x)^alpha dx = 2^(alpha + 1) / (alpha + 1);
  // the map to [0, 1] divides them by 2^(alpha + 1).
  w = eig.eigenvectors().row(0).transpose().array().square() / (alpha + 1.0);
}

// Lagrange basis from barycentric coordinates lambda (d + 1) with constant gradients
// dlambda ((d + 1) x d), for the simplex whose edge table is `edges`.
template <std::size_t E>
void simplex_basis(int order, const Eigen::VectorXd& lambda, const Eigen::MatrixXd& dlambda,
                   const std::array<std::array<int, 2>, E>& edges, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
  const int nv = static_cast<int>(lambda.size());
  if (order == 1) {
    N = lambda;
    dN = dlambda;
    return;
  }
  N.resize(nv + static_cast<int>(E));
  dN.resize(nv + static_cast<int>(E), dlambda.cols());
  for (int i = 0; i < nv; ++i) {
    N(i) = lambda(i) * (2.0 * lambda(i) - 1.0);
    dN.row(i) = (4.0 * lambda(i) - 1.0) * dlambda.row(i);
  }
  for (std::size_t e = 0; e < E; ++e) {
    const int a = edges[e][0], b = edges[e][1], r = nv + static_cast<int>(e);
    N(r) = 4.0 * lambda(a) * lambda(b);
    dN.row(r) = 4.0 * (lambda(a) * dlambda.row(b) + lambda(b) * dlambda.row(a));
  }
}

Eigen::MatrixXd barycentric_gradients(int dim) {
  Eigen::MatrixXd d(dim + 1, dim);
  d.row(0).setConstant(-1.0);
  d.bottomRows(dim).setIdentity();
  return d;
}

std::string vector_string(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v(0) << ", " << v(1) << ", " << v(2) << ")";
  return os.str();
}

void validate_mesh(const LiquidMesh& mesh) {
  const auto nv = mesh.vertices.rows();
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t)
    for (int k = 0; k < 4; ++k)
      if (mesh.tetrahedra(t, k) < 0 || mesh.tetrahedra(t, k) >= nv)
        throw std::invalid_argument("build_fe_space: tetrahedron " + std::to_string(t) + " references vertex " +
                         std::to_string(mesh.tetrahedra(t, k)) + " of a mesh with " + std::to_string(nv) +
                         " vertices");
  if (mesh.facet_tags.size() != mesh.facets.rows())
    throw std::invalid_argument("build_fe_space: " + std::to_string(mesh.facets.rows()) + " boundary facets but " +
                     std::to_string(mesh.facet_tags.size()) + " facet tags");
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    const int tag = mesh.facet_tags(f);
    if (tag != static_cast<int>(BoundaryTag::wall) && tag != static_cast<int>(BoundaryTag::free_surface))
      throw std::invalid_argument("build_fe_space: boundary facet " + std::to_string(f) + " has tag " +
                       std::to_string(tag) + " (expected 1 = wall or 2 = free surface)");
    for (int k = 0; k < 3; ++k)
      if (mesh.facets(f, k) < 0 || mesh.facets(f, k) >= nv)
        throw std::invalid_argument("build_fe_space: boundary facet " + std::to_string(f) + " references vertex " +
                         std::to_string(mesh.facets(f, k)) + " of a mesh with " + std::to_string(nv) +
                         " vertices");
  }
}

// Gradients of the P2 basis at the points of curved_tetrahedron_rule(), where the assembly samples
// the isoparametric map.
const std::vector<Eigen::MatrixXd>& curved_rule_gradients() {
  static const std::vector<Eigen::MatrixXd> gradients = [] {
    const QuadratureRule& rule = curved_tetrahedron_rule();
    std::vector<Eigen::MatrixXd> out;
    Eigen::VectorXd N;
    Eigen::MatrixXd dN;
    for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
      tetrahedron_basis(2, rule.points.row(q).transpose(), N, dN);
      out.push_back(dN);
    }
    return out;
  }();
  return gradients;
}

// Smallest Jacobian determinant of element t's map over those points, and the point.
std::pair<double, int> smallest_jacobian(const FeSpace& space, Eigen::Index t) {
  const auto& gradients = curved_rule_gradients();
  Eigen::Matrix<double, 10, 3> X;
  for (int a = 0; a < 10; ++a) X.row(a) = space.nodes.row(space.elements(t, a));
  std::pair<double, int> smallest{std::numeric_limits<double>::infinity(), 0};
  for (std::size_t q = 0; q < gradients.size(); ++q) {
    const double det = (X.transpose() * gradients[q]).determinant();
    if (!(det >= smallest.first)) smallest = {det, int(q)};
  }
  return smallest;
}

}  // namespace

QuadratureRule gauss_jacobi_tetrahedron(int n) {
  Eigen::VectorXd ta, wa, tb, wb, tc, wc;
  gauss_jacobi_01(n, 0.0, ta, wa);
  gauss_jacobi_01(n, 1.0, tb, wb);
  gauss_jacobi_01(n, 2.0, tc, wc);
  QuadratureRule rule;
  const Eigen::Index count = Eigen::Index(n) * n * n;
  rule.points.resize(count, 3);
  rule.weights.resize(count);
  rule.degree = 2 * n - 1;
  int q = 0;
  // Duffy map of the unit cube (a, b, c) onto the tetrahedron; its Jacobian (1 - b)(1 - c)^2
  // is the Jacobi weight of the b and c rules.
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k, ++q) {
        const double a = ta(i), b = tb(j), c = tc(k);
        rule.points.row(q) << a * (1.0 - b) * (1.0 - c), b * (1.0 - c), c;
        rule.weights(q) = wa(i) * wb(j) * wc(k);
      }
  return rule;
}

QuadratureRule gauss_jacobi_triangle(int n) {
  Eigen::VectorXd ta, wa, tb, wb;
  gauss_jacobi_01(n, 0.0, ta, wa);
  gauss_jacobi_01(n, 1.0, tb, wb);
  QuadratureRule rule;
  const Eigen::Index count = Eigen::Index(n) * n;
  rule.points.resize(count, 2);
  rule.weights.resize(count);
  rule.degree = 2 * n - 1;
  int q = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j, ++q) {
      rule.points.row(q) << ta(i) * (1.0 - tb(j)), tb(j);
      rule.weights(q) = wa(i) * wb(j);
    }
  return rule;
}

const QuadratureRule& straight_tetrahedron_rule() {
  static const QuadratureRule rule = [] {
    const double a = (5.0 - std::sqrt(5.0)) / 20.0, b = (5.0 + 3.0 * std::sqrt(5.0)) / 20.0;
    QuadratureRule r;
    r.points.resize(4, 3);
    r.points << a, a, a, b, a, a, a, b, a, a, a, b;
    r.weights = Eigen::VectorXd::Constant(4, 1.0 / 24.0);
    r.degree = 2;
    return r;
  }();
  return rule;
}

const QuadratureRule& curved_tetrahedron_rule() {
  static const QuadratureRule rule = gauss_jacobi_tetrahedron(4);
  return rule;
}

const QuadratureRule& facet_rule() {
  static const QuadratureRule rule = gauss_jacobi_triangle(5);
  return rule;
}

void tetrahedron_basis(int order, const Eigen::Vector3d& xi, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
  static const Eigen::MatrixXd dlambda = barycentric_gradients(3);
  Eigen::VectorXd lambda(4);
  lambda << 1.0 - xi.sum(), xi(0), xi(1), xi(2);
  simplex_basis(order, lambda, dlambda, kTetEdges, N, dN);
}

void triangle_basis(int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
  static const Eigen::MatrixXd dlambda = barycentric_gradients(2);
  Eigen::VectorXd lambda(3);
  lambda << 1.0 - uv.sum(), uv(0), uv(1);
  simplex_basis(order, lambda, dlambda, kTriangleEdges, N, dN);
}

namespace {

std::int64_t edge_key(int nv, int a, int b) { return static_cast<std::int64_t>(std::min(a, b)) * nv + std::max(a, b); }

// Numbers the mesh edges by sorting (lower, upper) vertex keys (deterministic, no hashing), fills
// the six edge columns of space.elements and puts the mid-edge nodes at the chord midpoints.
// Returns the sorted edge keys; edge e is node nv + e.
std::vector<std::int64_t> add_edge_nodes(const LiquidMesh& mesh, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int nt = static_cast<int>(mesh.tetrahedra.rows());
  std::vector<std::pair<std::int64_t, int>> slots;
  slots.reserve(static_cast<std::size_t>(6) * nt);
  for (int t = 0; t < nt; ++t)
    for (int e = 0; e < 6; ++e)
      slots.emplace_back(edge_key(nv, mesh.tetrahedra(t, kTetEdges[e][0]), mesh.tetrahedra(t, kTetEdges[e][1])),
                         6 * t + e);
  std::sort(slots.begin(), slots.end());
  std::vector<std::int64_t> edge_keys;
  space.elements.resize(nt, 10);
  space.elements.leftCols(4) = mesh.tetrahedra.cast<int>();
  for (const auto& [k, slot] : slots) {
    if (edge_keys.empty() || edge_keys.back() != k) edge_keys.push_back(k);
    space.elements(slot / 6, 4 + slot % 6) = nv + static_cast<int>(edge_keys.size()) - 1;
  }
  const int ne = static_cast<int>(edge_keys.size());
  space.nodes.resize(nv + ne, 3);
  space.nodes.topRows(nv) = mesh.vertices;
  for (int e = 0; e < ne; ++e) {
    const auto a = static_cast<int>(edge_keys[e] / nv), b = static_cast<int>(edge_keys[e] % nv);
    space.nodes.row(nv + e) = 0.5 * (mesh.vertices.row(a) + mesh.vertices.row(b));
  }
  return edge_keys;
}

// Which edges lie on the wall and on the free surface, and the first two wall facets of each.
struct BoundaryEdges {
  std::vector<char> on_wall, on_surface;
  std::vector<std::array<int, 2>> wall_facets;
};

// Fills the edge columns of space.boundary_facets and classifies the boundary edges.
BoundaryEdges add_facet_edges(const LiquidMesh& mesh, const std::vector<std::int64_t>& edge_keys, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int nb = static_cast<int>(mesh.facets.rows());
  const std::size_t ne = edge_keys.size();
  BoundaryEdges edges{std::vector<char>(ne, 0), std::vector<char>(ne, 0),
                      std::vector<std::array<int, 2>>(ne, {-1, -1})};
  space.boundary_facets.resize(nb, 6);
  space.boundary_facets.leftCols(3) = mesh.facets.cast<int>();
  for (int f = 0; f < nb; ++f)
    for (int e = 0; e < 3; ++e) {
      const std::int64_t k = edge_key(nv, mesh.facets(f, kTriangleEdges[e][0]), mesh.facets(f, kTriangleEdges[e][1]));
      const auto it = std::lower_bound(edge_keys.begin(), edge_keys.end(), k);
      if (it == edge_keys.end() || *it != k)
        throw std::invalid_argument("build_fe_space: boundary facet " + std::to_string(f) +
                                    " has an edge that is not an edge of any tetrahedron");
      const auto id = static_cast<std::size_t>(it - edge_keys.begin());
      space.boundary_facets(f, 3 + e) = nv + static_cast<int>(id);
      if (mesh.facet_tags(f) == static_cast<int>(BoundaryTag::wall)) {
        edges.on_wall[id] = 1;
        auto& adjacent = edges.wall_facets[id];
        (adjacent[0] < 0 ? adjacent[0] : adjacent[1]) = f;
      } else {
        edges.on_surface[id] = 1;
      }
    }
  return edges;
}

class WallCurving {
 public:
  WallCurving(const LiquidMesh& mesh, const TankGeometry& geometry) : mesh_(mesh), geometry_(geometry) {
    const double scale =
        mesh.vertices.rows() > 0 ? (mesh.vertices.colwise().maxCoeff() - mesh.vertices.colwise().minCoeff()).norm() : 0.0;
    plane_tolerance_ = 1e-9 * scale;
    move_tolerance_ = 1e-12 * scale;
  }
  double move_tolerance() const { return move_tolerance_; }

  bool in_plane(int v) const {
    return mesh_.has_free_surface &&
           std::abs(mesh_.plane.up.dot(mesh_.vertices.row(v).transpose()) - mesh_.plane.offset) <= plane_tolerance_;
  }

  // The wall point that replaces the chord midpoint `mid` of wall edge ab (wall facets f1, f2).
  Eigen::Vector3d wall_node(int a, int b, const Eigen::Vector3d& mid, std::array<int, 2> facets, bool rim) const {
    const Eigen::Vector3d va = mesh_.vertices.row(a), vb = mesh_.vertices.row(b);
    const auto [f1, f2] = facets;
    if (rim) {
      // Rim chords must follow the tank too: with them straight and the wall below curved, the
      // top layer of wall facets leans outwards, and the first sloshing eigenvalue of a
      // cylinder came out twice as far off as with no curving at all (O(h^2), not O(h^4)).
      return rim_node(geometry_, mesh_.plane, va, vb, plane_tolerance_);
    }
    const Eigen::Vector3d n1 = facet_normal(f1), n2 = f2 >= 0 ? facet_normal(f2) : n1;
    if (f2 >= 0 && n1.dot(n2) < kCreaseCosine && (n1 + n2).norm() > 1e-3) {
      // A chord of a sharp wall edge (flat bottom rim) lies on one of the faces, so its nearest
      // wall point is itself; pushed out along the bisector of the two facet normals it lies
      // in the normal cone of the (convex) edge and projects onto the edge. A re-entrant edge
      // (a baffle's inner rim) has no such cone outside: its chord is projected as it is.
      const double length = (va - vb).norm();
      const bool convex = (facet_centroid(f2) - mid).dot(n1) < 0.0;
      const Eigen::Vector3d p =
          geometry_.project_to_wall(convex ? Eigen::Vector3d(mid + 0.5 * length * (n1 + n2).normalized()) : mid);
      // The edge is a quarter of the chord away at most (its sagitta); farther, the push crossed
      // a solid thinner than the chord (a thin baffle) and reached the wall beyond it.
      return (p - mid).norm() > 0.25 * length ? geometry_.project_to_wall(mid) : p;
    }
    return smooth_wall_node(geometry_, mesh_.has_free_surface ? &mesh_.plane : nullptr, va, vb, n1, n2,
                            plane_tolerance_);
  }

 private:
  Eigen::Vector3d facet_centroid(int f) const {
    return (mesh_.vertices.row(mesh_.facets(f, 0)) + mesh_.vertices.row(mesh_.facets(f, 1)) +
            mesh_.vertices.row(mesh_.facets(f, 2))).transpose() / 3.0;
  }
  Eigen::Vector3d facet_normal(int f) const {
    const Eigen::Vector3d a = mesh_.vertices.row(mesh_.facets(f, 0)), b = mesh_.vertices.row(mesh_.facets(f, 1)),
                          c = mesh_.vertices.row(mesh_.facets(f, 2));
    return (b - a).cross(c - a).normalized();
  }

  const LiquidMesh& mesh_;
  const TankGeometry& geometry_;
  double plane_tolerance_ = 0.0, move_tolerance_ = 0.0;
};

// A wall node moved onto the exact wall can fold its element where the mesh is coarse next to
// strong wall curvature (a sphere meshed at half its radius, a cone apex): the map then has a
// non-positive Jacobian somewhere. The moved nodes of every such element go back halfway towards
// their chord midpoints, round after round, until no element folds; a node that would move less
// than 1/64 of its displacement returns to the chord (straight-sided elements never fold, so this
// ends). Rim nodes and their chord midpoints both lie in the free-surface plane, and so do the
// points between them: Gamma0 stays flat. Edges left off the wall are counted in
// space.partially_curved_edges; moved[e] is cleared for edges back on their chord.
void pull_back_folded_elements(FeSpace& space, int nv, std::vector<char>& moved,
                               const std::vector<Eigen::Vector3d>& chord_midpoint,
                               const std::vector<Eigen::Vector3d>& wall_point) {
  const auto ne = static_cast<int>(moved.size());
  std::vector<double> fraction(ne, 1.0);
  auto folded = [&](Eigen::Index t) { return !(smallest_jacobian(space, t).first > 0.0); };
  std::vector<Eigen::Index> suspects;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t)
    for (int k = 4; k < 10; ++k)
      if (moved[space.elements(t, k) - nv]) {
        suspects.push_back(t);
        break;
      }
  constexpr double kSmallestFraction = 1.0 / 64.0;
  for (;;) {
    std::vector<Eigen::Index> bad;
    for (Eigen::Index t : suspects)
      if (folded(t)) bad.push_back(t);
    if (bad.empty()) break;
    std::vector<char> halve(ne, 0);
    bool any = false;
    for (Eigen::Index t : bad)
      for (int k = 4; k < 10; ++k) {
        const int e = space.elements(t, k) - nv;
        if (moved[e]) halve[e] = 1, any = true;
      }
    if (!any) {
      const auto [det, q] = smallest_jacobian(space, bad.front());
      throw NumericalError("build_fe_space: element " + std::to_string(bad.front()) +
                           " has a non-positive Jacobian determinant (" + std::to_string(det) +
                           ") at reference point " + vector_string(curved_tetrahedron_rule().points.row(q).transpose()) +
                           " with all its edges straight (a folded tetrahedron)");
    }
    for (int e = 0; e < ne; ++e) {
      if (!halve[e]) continue;
      fraction[e] *= 0.5;
      if (fraction[e] < kSmallestFraction) {
        fraction[e] = 0.0;
        moved[e] = 0;
      }
      space.nodes.row(nv + e) = (chord_midpoint[e] + fraction[e] * (wall_point[e] - chord_midpoint[e])).transpose();
    }
  }
  space.partially_curved_edges = 0;
  for (int e = 0; e < ne; ++e) space.partially_curved_edges += fraction[e] < 1.0 ? 1 : 0;
}

// Moves the mid-edge nodes of wall edges onto the exact wall (isoparametric P2) and marks the
// elements and facets that became curved.
void curve_wall_edges(const LiquidMesh& mesh, const TankGeometry& geometry, const std::vector<std::int64_t>& edge_keys,
                      const BoundaryEdges& edges, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int ne = static_cast<int>(edge_keys.size());
  const WallCurving curving(mesh, geometry);
  std::vector<char> moved(ne, 0);
  std::vector<Eigen::Vector3d> chord_midpoint(ne), wall_point(ne);
  int unplaced = 0;
  for (int e = 0; e < ne; ++e) {
    const auto a = static_cast<int>(edge_keys[e] / nv), b = static_cast<int>(edge_keys[e] % nv);
    const bool rim = edges.on_wall[e] && edges.on_surface[e];
    if (!edges.on_wall[e] || (!rim && curving.in_plane(a) && curving.in_plane(b))) continue;
    const Eigen::Vector3d mid = space.nodes.row(nv + e).transpose();
    Eigen::Vector3d p;
    try {
      p = curving.wall_node(a, b, mid, edges.wall_facets[e], rim);
    } catch (const NumericalError&) {
      // No wall point belongs to this chord (a coarse edge across a thin layer whose nearest wall
      // point is above the free surface): the edge stays straight, short of the wall like a
      // pulled-back one.
      ++unplaced;
      continue;
    }
    // Keep affine elements exactly affine when the wall is flat there.
    if ((p - mid).norm() > curving.move_tolerance()) {
      space.nodes.row(nv + e) = p.transpose();
      moved[e] = 1;
      chord_midpoint[e] = mid;
      wall_point[e] = p;
    }
  }
  pull_back_folded_elements(space, nv, moved, chord_midpoint, wall_point);
  space.partially_curved_edges += unplaced;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t)
    for (int e = 0; e < 6; ++e)
      if (moved[space.elements(t, 4 + e) - nv]) space.element_curved[t] = 1;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f)
    for (int e = 0; e < 3; ++e)
      if (moved[space.boundary_facets(f, 3 + e) - nv]) space.facet_curved[f] = 1;
  space.curved = std::find(moved.begin(), moved.end(), 1) != moved.end();
}

Eigen::VectorXi free_surface_nodes(const FeSpace& space) {
  std::vector<int> surface;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f)
    if (space.facet_tags(f) == static_cast<int>(BoundaryTag::free_surface))
      for (Eigen::Index k = 0; k < space.boundary_facets.cols(); ++k) surface.push_back(space.boundary_facets(f, k));
  std::sort(surface.begin(), surface.end());
  surface.erase(std::unique(surface.begin(), surface.end()), surface.end());
  return Eigen::Map<const Eigen::VectorXi>(surface.data(), static_cast<Eigen::Index>(surface.size()));
}

}  // namespace

FeSpace build_fe_space(const LiquidMesh& mesh, int order, const TankGeometry* geometry_for_curving) {
  if (order != 1 && order != 2)
    throw std::invalid_argument("build_fe_space: order must be 1 or 2, got " + std::to_string(order));
  validate_mesh(mesh);
  FeSpace space;
  space.order = order;
  space.facet_tags = mesh.facet_tags;
  space.element_curved.assign(mesh.tetrahedra.rows(), 0);
  space.facet_curved.assign(mesh.facets.rows(), 0);
  if (order == 1) {
    space.nodes = mesh.vertices;
    space.elements = mesh.tetrahedra.cast<int>();
    space.boundary_facets = mesh.facets.cast<int>();
  } else {
    const std::vector<std::int64_t> edge_keys = add_edge_nodes(mesh, space);
    const BoundaryEdges edges = add_facet_edges(mesh, edge_keys, space);
    if (geometry_for_curving) curve_wall_edges(mesh, *geometry_for_curving, edge_keys, edges, space);
  }
  space.surface_nodes = free_surface_nodes(space);
  return space;
}

std::vector<std::pair<double, double>> gauss_legendre_01(int n) {
  Eigen::VectorXd t, w;
  gauss_jacobi_01(n, 0.0, t, w);
  std::vector<std::pair<double, double>> rule;
  rule.reserve(std::size_t(n));
  for (int k = 0; k < n; ++k) rule.emplace_back(t(k), w(k));
  return rule;
}

}  // namespace sloshfem
