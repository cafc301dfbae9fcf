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
#include <vector>

#include "fem/errors.hpp"
#include "fem/reference_tables.hpp"
#include "fem/wall_nodes.hpp"

namespace sloshfem {

namespace {

constexpr std::array<std::array<int, 2>, 3> kTriangleEdges{{{0, 1}, {1, 2}, {2, 0}}};
// Wall facets meeting at more than 45 degrees are taken to meet at a sharp edge of the tank
// (a smooth wall meshed at size h turns by about h / radius of curvature between facets).
constexpr double kCreaseCosine = 0.70710678118654752;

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

// Gradients of the order-p basis at the points of curved_tetrahedron_rule(p), where the
// assembly samples the isoparametric map.
const std::vector<Eigen::MatrixXd>& curved_rule_gradients(int order) {
  const auto tabulate = [](int p) {
    const QuadratureRule& rule = curved_tetrahedron_rule(p);
    std::vector<Eigen::MatrixXd> out;
    Eigen::VectorXd N;
    Eigen::MatrixXd dN;
    for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
      tetrahedron_basis(p, rule.points.row(q).transpose(), N, dN);
      out.push_back(dN);
    }
    return out;
  };
  static const std::vector<Eigen::MatrixXd> p2 = tabulate(2), p3 = tabulate(3);
  return order == 3 ? p3 : p2;
}

// Smallest Jacobian determinant of element t's map over those points, and the point.
std::pair<double, int> smallest_jacobian(const FeSpace& space, Eigen::Index t) {
  const auto& gradients = curved_rule_gradients(space.order);
  const auto nl = space.elements.cols();
  Eigen::MatrixX3d X(nl, 3);
  for (Eigen::Index a = 0; a < nl; ++a) X.row(a) = space.nodes.row(space.elements(t, a));
  std::pair<double, int> smallest{std::numeric_limits<double>::infinity(), 0};
  for (std::size_t q = 0; q < gradients.size(); ++q) {
    const double det = (X.transpose() * gradients[q]).determinant();
    if (!(det >= smallest.first)) smallest = {det, int(q)};
  }
  return smallest;
}

std::int64_t edge_key(int nv, int a, int b) { return static_cast<std::int64_t>(std::min(a, b)) * nv + std::max(a, b); }

using FaceKey = std::array<int, 3>;
FaceKey face_key(int a, int b, int c) {
  FaceKey k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

// Column of local edge e's j-th node (from local vertex a to b) and the global node it is:
// edge nodes are numbered from the edge's lower-index vertex.
int edge_node(int nv, int per_edge, std::size_t edge_id, int ga, int gb, int j) {
  const int k = ga < gb ? j : per_edge - 1 - j;
  return nv + per_edge * static_cast<int>(edge_id) + k;
}

// Numbers the mesh edges by sorting (lower, upper) vertex keys (deterministic, no hashing), fills
// the edge columns of space.elements and puts the edge nodes on their chords (P2: midpoints; P3:
// thirds from the lower-index vertex). Returns the sorted edge keys; edge e has nodes
// nv + (order - 1) e + k.
std::vector<std::int64_t> add_edge_nodes(const LiquidMesh& mesh, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int nt = static_cast<int>(mesh.tetrahedra.rows());
  const int per = space.order - 1;
  std::vector<std::pair<std::int64_t, int>> slots;
  slots.reserve(static_cast<std::size_t>(6) * nt);
  for (int t = 0; t < nt; ++t)
    for (int e = 0; e < 6; ++e)
      slots.emplace_back(edge_key(nv, mesh.tetrahedra(t, kTetEdges[e][0]), mesh.tetrahedra(t, kTetEdges[e][1])),
                         6 * t + e);
  std::sort(slots.begin(), slots.end());
  std::vector<std::int64_t> edge_keys;
  space.elements.resize(nt, tetrahedron_node_count(space.order));
  space.elements.leftCols(4) = mesh.tetrahedra.cast<int>();
  for (const auto& [k, slot] : slots) {
    if (edge_keys.empty() || edge_keys.back() != k) edge_keys.push_back(k);
    const int t = slot / 6, e = slot % 6;
    const int ga = mesh.tetrahedra(t, kTetEdges[e][0]), gb = mesh.tetrahedra(t, kTetEdges[e][1]);
    for (int j = 0; j < per; ++j)
      space.elements(t, 4 + per * e + j) = edge_node(nv, per, edge_keys.size() - 1, ga, gb, j);
  }
  const int ne = static_cast<int>(edge_keys.size());
  space.nodes.resize(nv + per * ne, 3);
  space.nodes.topRows(nv) = mesh.vertices;
  for (int e = 0; e < ne; ++e) {
    const auto a = static_cast<int>(edge_keys[e] / nv), b = static_cast<int>(edge_keys[e] % nv);
    if (per == 1) {
      space.nodes.row(nv + e) = 0.5 * (mesh.vertices.row(a) + mesh.vertices.row(b));
      continue;
    }
    for (int k = 0; k < per; ++k) {
      const double s = double(k + 1) / space.order;
      space.nodes.row(nv + per * e + k) = (1.0 - s) * mesh.vertices.row(a) + s * mesh.vertices.row(b);
    }
  }
  return edge_keys;
}

// P3: numbers the faces by sorted vertex triples, fills the face columns 16..19 of
// space.elements and appends one node per face at its centroid. Returns the sorted face keys;
// face f is node `first_face_node` + f.
std::vector<FaceKey> add_face_nodes(const LiquidMesh& mesh, FeSpace& space) {
  const int nt = static_cast<int>(mesh.tetrahedra.rows());
  std::vector<std::pair<FaceKey, int>> slots;
  slots.reserve(static_cast<std::size_t>(4) * nt);
  for (int t = 0; t < nt; ++t)
    for (int i = 0; i < 4; ++i) {
      const auto& f = kTetFaces[i];
      slots.emplace_back(face_key(mesh.tetrahedra(t, f[0]), mesh.tetrahedra(t, f[1]), mesh.tetrahedra(t, f[2])), 4 * t + i);
    }
  std::sort(slots.begin(), slots.end());
  std::vector<FaceKey> face_keys;
  const int first = static_cast<int>(space.nodes.rows());
  for (const auto& [k, slot] : slots) {
    if (face_keys.empty() || face_keys.back() != k) face_keys.push_back(k);
    space.elements(slot / 4, 16 + slot % 4) = first + static_cast<int>(face_keys.size()) - 1;
  }
  space.nodes.conservativeResize(first + static_cast<Eigen::Index>(face_keys.size()), 3);
  for (std::size_t f = 0; f < face_keys.size(); ++f)
    space.nodes.row(first + static_cast<Eigen::Index>(f)) =
        (mesh.vertices.row(face_keys[f][0]) + mesh.vertices.row(face_keys[f][1]) + mesh.vertices.row(face_keys[f][2])) / 3.0;
  return face_keys;
}

// Which edges lie on the wall and on the free surface, the first two wall facets of each, and
// (P3) the boundary facet of each face (-1 inside).
struct BoundaryEdges {
  std::vector<char> on_wall, on_surface;
  std::vector<std::array<int, 2>> wall_facets;
  std::vector<int> face_facet;
};

std::size_t edge_index(const std::vector<std::int64_t>& edge_keys, std::int64_t k, int f) {
  const auto it = std::lower_bound(edge_keys.begin(), edge_keys.end(), k);
  if (it == edge_keys.end() || *it != k)
    throw std::invalid_argument("build_fe_space: boundary facet " + std::to_string(f) +
                                " has an edge that is not an edge of any tetrahedron");
  return static_cast<std::size_t>(it - edge_keys.begin());
}

// Fills the edge (and P3 face) columns of space.boundary_facets and classifies the boundary edges.
BoundaryEdges add_facet_nodes(const LiquidMesh& mesh, const std::vector<std::int64_t>& edge_keys,
                              const std::vector<FaceKey>& face_keys, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int nb = static_cast<int>(mesh.facets.rows());
  const int per = space.order - 1;
  const std::size_t ne = edge_keys.size();
  BoundaryEdges edges{std::vector<char>(ne, 0), std::vector<char>(ne, 0),
                      std::vector<std::array<int, 2>>(ne, {-1, -1}), std::vector<int>(face_keys.size(), -1)};
  space.boundary_facets.resize(nb, facet_node_count(space.order));
  space.boundary_facets.leftCols(3) = mesh.facets.cast<int>();
  const int first_face_node = nv + per * static_cast<int>(ne);
  for (int f = 0; f < nb; ++f) {
    for (int e = 0; e < 3; ++e) {
      const int ga = mesh.facets(f, kTriangleEdges[e][0]), gb = mesh.facets(f, kTriangleEdges[e][1]);
      const std::size_t id = edge_index(edge_keys, edge_key(nv, ga, gb), f);
      for (int j = 0; j < per; ++j) space.boundary_facets(f, 3 + per * e + j) = edge_node(nv, per, id, ga, gb, j);
      if (mesh.facet_tags(f) == static_cast<int>(BoundaryTag::wall)) {
        edges.on_wall[id] = 1;
        auto& adjacent = edges.wall_facets[id];
        (adjacent[0] < 0 ? adjacent[0] : adjacent[1]) = f;
      } else {
        edges.on_surface[id] = 1;
      }
    }
    if (face_keys.empty()) continue;
    const FaceKey k = face_key(mesh.facets(f, 0), mesh.facets(f, 1), mesh.facets(f, 2));
    const auto it = std::lower_bound(face_keys.begin(), face_keys.end(), k);
    if (it == face_keys.end() || *it != k)
      throw std::invalid_argument("build_fe_space: boundary facet " + std::to_string(f) +
                                  " is not a face of any tetrahedron");
    const auto id = static_cast<std::size_t>(it - face_keys.begin());
    space.boundary_facets(f, 9) = first_face_node + static_cast<int>(id);
    edges.face_facet[id] = f;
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

  // The wall point that replaces the chord point `mid` (midpoint for P2, a third for P3) of wall
  // edge ab (wall facets f1, f2).
  Eigen::Vector3d wall_node(int a, int b, const Eigen::Vector3d& mid, std::array<int, 2> facets, bool rim) const {
    const Eigen::Vector3d va = mesh_.vertices.row(a), vb = mesh_.vertices.row(b);
    const auto [f1, f2] = facets;
    if (rim) {
      // Rim chords must follow the tank too: with them straight and the wall below curved, the
      // top layer of wall facets leans outwards, and the first sloshing eigenvalue of a
      // cylinder came out twice as far off as with no curving at all (O(h^2), not O(h^4)).
      return rim_node(geometry_, mesh_.plane, va, vb, mid, plane_tolerance_);
    }
    const Eigen::Vector3d n1 = facet_normal(f1), n2 = f2 >= 0 ? facet_normal(f2) : n1;
    if (f2 >= 0 && n1.dot(n2) < kCreaseCosine && (n1 + n2).norm() > 1e-3) return crease_node(va, vb, mid, n1, n2, f2);
    return smooth_wall_node(geometry_, mesh_.has_free_surface ? &mesh_.plane : nullptr, va, vb, mid, n1, n2,
                            plane_tolerance_);
  }

  // A chord of a sharp wall edge (flat bottom rim) lies on one of the faces, so its nearest wall
  // point is itself; pushed out along the bisector of the two facet normals it lies in the normal
  // cone of the (convex) edge and projects onto the edge. A re-entrant edge (a baffle's inner rim)
  // has no such cone outside: its chord is projected as it is.
  // The push of half a chord is along the facets' bisector, not the edge's local normal plane, so
  // off the midpoint it slides the node along the edge by O(h^2), which on a cubic facet costs a
  // power of h (the wall next to a cylinder's bottom rim converged like h^3). A P3 node therefore
  // starts from the parabola through the ends and the pushed midpoint node (O(h^4) off a smooth
  // edge, the chord's even part) and is pushed only by the midpoint's sagitta.
  Eigen::Vector3d crease_node(const Eigen::Vector3d& va, const Eigen::Vector3d& vb, const Eigen::Vector3d& x,
                              const Eigen::Vector3d& n1, const Eigen::Vector3d& n2, int f2) const {
    const double length = (va - vb).norm();
    const Eigen::Vector3d mid = 0.5 * (va + vb);
    const Eigen::Vector3d bisector = (n1 + n2).normalized();
    const bool convex = (facet_centroid(f2) - mid).dot(n1) < 0.0;
    const auto pushed = [&](const Eigen::Vector3d& from, double push) {
      const Eigen::Vector3d p = geometry_.project_to_wall(convex ? Eigen::Vector3d(from + push * bisector) : from);
      // The edge is a quarter of the chord away at most (its sagitta); farther, the push crossed
      // a solid thinner than the chord (a thin baffle) and reached the wall beyond it.
      return (p - from).norm() > 0.25 * length ? geometry_.project_to_wall(from) : p;
    };
    const Eigen::Vector3d p_mid = pushed(mid, 0.5 * length);
    if ((x - mid).norm() <= move_tolerance_) return p_mid;
    const double t = (x - va).dot(vb - va) / (length * length);
    const Eigen::Vector3d q = (1.0 - t) * (1.0 - 2.0 * t) * va + 4.0 * t * (1.0 - t) * p_mid + t * (2.0 * t - 1.0) * vb;
    return pushed(q, std::max((p_mid - mid).norm(), move_tolerance_));
  }

  // The wall point for the blended face node `x` of wall facet f: its nearest wall point when that
  // is wetted and within a quarter of the facet's longest edge (the sagitta bound), else x itself.
  Eigen::Vector3d facet_node(int f, const Eigen::Vector3d& x) const {
    const Eigen::Vector3d p = geometry_.project_to_wall(x);
    double longest = 0.0;
    for (const auto& e : kTriangleEdges)
      longest = std::max(longest, (mesh_.vertices.row(mesh_.facets(f, e[0])) - mesh_.vertices.row(mesh_.facets(f, e[1]))).norm());
    const bool wetted = !mesh_.has_free_surface || mesh_.plane.up.dot(p) - mesh_.plane.offset <= plane_tolerance_;
    return wetted && (p - x).norm() <= 0.25 * longest ? p : x;
  }

  // P3: the common shift of the two nodes p of edge ab (at 1/3 and 2/3 from a, the lower-index
  // vertex) that makes the mean offset of the edge's cubic from the exact wall vanish. The cubic
  // through equispaced wall points is off the wall by t (t - 1/3) (t - 2/3) (t - 1) h^4 f''''/24,
  // whose mean does not vanish (the error of the 3/8 rule), and the eigenvalue follows the
  // enclosed volume: order 4, not 6. The mean E of (wall point - cubic point) over the edge, by a
  // 5-point Gauss rule against the wall points of the chord (the placement of the nodes
  // themselves), is removed by shifting both nodes by E / int(phi_1 + phi_2) = 4/3 E. The error
  // stays symmetric about the midpoint, so its first moment vanishes too. Rim shifts stay in the
  // plane. Zero when a sample has no wall point (the edge is then left as placed).
  Eigen::Vector3d mean_offset_shift(int a, int b, const std::array<Eigen::Vector3d, 2>& p, std::array<int, 2> facets,
                                    bool rim) const {
    static const std::vector<std::pair<double, double>> rule = gauss_legendre_01(5);
    const Eigen::Vector3d va = mesh_.vertices.row(a), vb = mesh_.vertices.row(b);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::VectorXd L, dL;
    try {
      for (const auto& [t, w] : rule) {
        lagrange_edge_basis(3, t, L, dL);  // nodes t = 0, 1, 1/3, 2/3
        const Eigen::Vector3d cubic = L(0) * va + L(1) * vb + L(2) * p[0] + L(3) * p[1];
        const Eigen::Vector3d chord = (1.0 - t) * va + t * vb;
        mean += w * (wall_node(a, b, chord, facets, rim) - cubic);
      }
    } catch (const NumericalError&) {
      return Eigen::Vector3d::Zero();
    }
    if (rim) mean -= mesh_.plane.up.dot(mean) * mesh_.plane.up;
    return (4.0 / 3.0) * mean;
  }

  // P3: the shift of the face node of a wall facet (nodes X, face node last) that makes the mean
  // offset of the cubic facet from the exact wall vanish, int (P(x) - x) dS = 0 with P the
  // nearest wall point, by the degree-7 Gauss-Jacobi rule: the facet's counterpart of
  // mean_offset_shift, whose edges have already been corrected. Zero when a sample's wall point
  // is dry or farther than the sagitta bound (the face node is not projected there either).
  Eigen::Vector3d facet_mean_offset_shift(const Eigen::Matrix<double, 10, 3>& X) const {
    static const QuadratureRule rule = gauss_jacobi_triangle(4);
    double longest = 0.0;
    for (const auto& e : kTriangleEdges) longest = std::max(longest, (X.row(e[0]) - X.row(e[1])).norm());
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    double bubble = 0.0;
    Eigen::VectorXd N;
    Eigen::MatrixXd dN;
    for (Eigen::Index q = 0; q < rule.weights.size(); ++q) {
      triangle_basis(3, rule.points.row(q).transpose(), N, dN);
      const Eigen::Vector3d x = X.transpose() * N;
      const Eigen::Matrix<double, 3, 2> T = X.transpose() * dN;
      const double dS = rule.weights(q) * T.col(0).cross(T.col(1)).norm();
      const Eigen::Vector3d w = geometry_.project_to_wall(x);
      const bool wetted = !mesh_.has_free_surface || mesh_.plane.up.dot(w) - mesh_.plane.offset <= plane_tolerance_;
      if (!wetted || (w - x).norm() > 0.25 * longest) return Eigen::Vector3d::Zero();
      offset += dS * (w - x);
      bubble += dS * N(9);
    }
    return bubble > 0.0 ? Eigen::Vector3d(offset / bubble) : Eigen::Vector3d::Zero();
  }

  // x moved along the plane normal into the free-surface plane.
  Eigen::Vector3d into_plane(const Eigen::Vector3d& x) const {
    return x - (mesh_.plane.up.dot(x) - mesh_.plane.offset) * mesh_.plane.up;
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

// The nodes moved off their straight positions: node n >= nv moved when moved[n - nv], from
// straight[n - nv] to target[n - nv].
struct MovedNodes {
  int nv = 0;
  std::vector<char> moved;
  std::vector<Eigen::Vector3d> straight, target;
};

// A wall node moved onto the exact wall can fold its element where the mesh is coarse next to
// strong wall curvature (a sphere meshed at half its radius, a cone apex): the map then has a
// non-positive Jacobian somewhere. The moved nodes of every such element go back halfway towards
// their straight positions, round after round, until no element folds; a node that would move
// less than 1/64 of its displacement returns there (straight-sided elements never fold, so this
// ends). Rim nodes and their straight positions both lie in the free-surface plane, and so do the
// points between them: Gamma0 stays flat. Edges with a node left off the wall are counted in
// space.partially_curved_edges; m.moved is cleared for nodes back on their chord.
void pull_back_folded_elements(FeSpace& space, int ne, MovedNodes& m) {
  const int nv = m.nv;
  const int per = space.order - 1;
  const auto count = static_cast<int>(m.moved.size());
  std::vector<double> fraction(count, 1.0);
  auto folded = [&](Eigen::Index t) { return !(smallest_jacobian(space, t).first > 0.0); };
  const auto nl = space.elements.cols();
  std::vector<Eigen::Index> suspects;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t)
    for (Eigen::Index k = 4; k < nl; ++k)
      if (m.moved[space.elements(t, k) - nv]) {
        suspects.push_back(t);
        break;
      }
  constexpr double kSmallestFraction = 1.0 / 64.0;
  for (;;) {
    std::vector<Eigen::Index> bad;
    for (Eigen::Index t : suspects)
      if (folded(t)) bad.push_back(t);
    if (bad.empty()) break;
    std::vector<char> halve(count, 0);
    bool any = false;
    for (Eigen::Index t : bad)
      for (Eigen::Index k = 4; k < nl; ++k) {
        const int n = space.elements(t, k) - nv;
        if (m.moved[n]) halve[n] = 1, any = true;
      }
    if (!any) {
      const auto [det, q] = smallest_jacobian(space, bad.front());
      throw NumericalError("build_fe_space: element " + std::to_string(bad.front()) +
                           " has a non-positive Jacobian determinant (" + std::to_string(det) +
                           ") at reference point " +
                           vector_string(curved_tetrahedron_rule(space.order).points.row(q).transpose()) +
                           " with all its edges straight (a folded tetrahedron)");
    }
    for (int n = 0; n < count; ++n) {
      if (!halve[n]) continue;
      fraction[n] *= 0.5;
      if (fraction[n] < kSmallestFraction) {
        fraction[n] = 0.0;
        m.moved[n] = 0;
      }
      space.nodes.row(nv + n) = (m.straight[n] + fraction[n] * (m.target[n] - m.straight[n])).transpose();
    }
  }
  space.partially_curved_edges = 0;
  for (int e = 0; e < ne; ++e) {
    bool partial = false;
    for (int k = 0; k < per; ++k) partial = partial || fraction[per * e + k] < 1.0;
    space.partially_curved_edges += partial ? 1 : 0;
  }
}

// P3: the face nodes follow their faces' curved edges (the blend of build_fe_space's comment);
// wall facets' then go onto the wall, free-surface facets' into the plane.
void curve_face_nodes(const LiquidMesh& mesh, const WallCurving& curving, const std::vector<std::int64_t>& edge_keys,
                      const std::vector<FaceKey>& face_keys, const BoundaryEdges& edges, FeSpace& space,
                      MovedNodes& m) {
  const int nv = m.nv;
  const int first = nv + 2 * static_cast<int>(edge_keys.size());
  const auto displacement = [&](int node) {
    const int n = node - nv;
    return m.moved[n] ? Eigen::Vector3d(m.target[n] - m.straight[n]) : Eigen::Vector3d::Zero();
  };
  for (std::size_t f = 0; f < face_keys.size(); ++f) {
    const FaceKey& k = face_keys[f];
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const auto& e : kTriangleEdges) {
      const std::int64_t key = edge_key(nv, k[e[0]], k[e[1]]);
      const auto id = static_cast<int>(std::lower_bound(edge_keys.begin(), edge_keys.end(), key) - edge_keys.begin());
      d += 0.25 * (displacement(nv + 2 * id) + displacement(nv + 2 * id + 1));
    }
    const int node = first + static_cast<int>(f);
    const Eigen::Vector3d straight = space.nodes.row(node).transpose();
    Eigen::Vector3d p = straight + d;
    const int facet = edges.face_facet[f];
    if (facet >= 0 && mesh.facet_tags(facet) == static_cast<int>(BoundaryTag::wall)) {
      p = curving.facet_node(facet, p);
      Eigen::Matrix<double, 10, 3> X;
      for (int a = 0; a < 9; ++a) X.row(a) = space.nodes.row(space.boundary_facets(facet, a));
      X.row(9) = p.transpose();
      p += curving.facet_mean_offset_shift(X);
    } else if (facet >= 0)
      p = curving.into_plane(p);
    if ((p - straight).norm() <= curving.move_tolerance()) continue;
    space.nodes.row(node) = p.transpose();
    m.moved[node - nv] = 1;
    m.straight[node - nv] = straight;
    m.target[node - nv] = p;
  }
}

// Moves the edge nodes of wall edges (and, P3, the face nodes) onto the exact wall
// (isoparametric P2 / P3) and marks the elements and facets that became curved.
void curve_wall_nodes(const LiquidMesh& mesh, const TankGeometry& geometry, const std::vector<std::int64_t>& edge_keys,
                      const std::vector<FaceKey>& face_keys, const BoundaryEdges& edges, FeSpace& space) {
  const int nv = static_cast<int>(mesh.vertices.rows());
  const int ne = static_cast<int>(edge_keys.size());
  const int per = space.order - 1;
  const WallCurving curving(mesh, geometry);
  const auto count = static_cast<std::size_t>(space.nodes.rows() - nv);
  MovedNodes m{nv, std::vector<char>(count, 0), std::vector<Eigen::Vector3d>(count), std::vector<Eigen::Vector3d>(count)};
  int unplaced = 0;
  for (int e = 0; e < ne; ++e) {
    const auto a = static_cast<int>(edge_keys[e] / nv), b = static_cast<int>(edge_keys[e] % nv);
    const bool rim = edges.on_wall[e] && edges.on_surface[e];
    if (!edges.on_wall[e] || (!rim && curving.in_plane(a) && curving.in_plane(b))) continue;
    std::array<Eigen::Vector3d, 2> chord, p;
    try {
      for (int k = 0; k < per; ++k) {
        chord[k] = space.nodes.row(nv + per * e + k).transpose();
        p[k] = curving.wall_node(a, b, chord[k], edges.wall_facets[e], rim);
      }
    } catch (const NumericalError&) {
      // No wall point belongs to this chord (a coarse edge across a thin layer whose nearest wall
      // point is above the free surface): the edge stays straight, short of the wall like a
      // pulled-back one.
      ++unplaced;
      continue;
    }
    if (per == 2) {
      const Eigen::Vector3d shift = curving.mean_offset_shift(a, b, p, edges.wall_facets[e], rim);
      for (auto& x : p) x += shift;
    }
    // Keep affine elements exactly affine when the wall is flat there.
    for (int k = 0; k < per; ++k) {
      if (!((p[k] - chord[k]).norm() > curving.move_tolerance())) continue;
      const int n = per * e + k;
      space.nodes.row(nv + n) = p[k].transpose();
      m.moved[n] = 1;
      m.straight[n] = chord[k];
      m.target[n] = p[k];
    }
  }
  if (space.order == 3) curve_face_nodes(mesh, curving, edge_keys, face_keys, edges, space, m);
  pull_back_folded_elements(space, ne, m);
  space.partially_curved_edges += unplaced;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t)
    for (Eigen::Index k = 4; k < space.elements.cols(); ++k)
      if (m.moved[space.elements(t, k) - nv]) space.element_curved[t] = 1;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f)
    for (Eigen::Index k = 3; k < space.boundary_facets.cols(); ++k)
      if (m.moved[space.boundary_facets(f, k) - nv]) space.facet_curved[f] = 1;
  space.curved = std::find(m.moved.begin(), m.moved.end(), 1) != m.moved.end();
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
  if (order < 1 || order > 3)
    throw std::invalid_argument("build_fe_space: order must be 1, 2 or 3, got " + std::to_string(order));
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
    const std::vector<FaceKey> face_keys = order == 3 ? add_face_nodes(mesh, space) : std::vector<FaceKey>{};
    const BoundaryEdges edges = add_facet_nodes(mesh, edge_keys, face_keys, space);
    if (geometry_for_curving) curve_wall_nodes(mesh, *geometry_for_curving, edge_keys, face_keys, edges, space);
  }
  space.surface_nodes = free_surface_nodes(space);
  return space;
}

}  // namespace sloshfem
