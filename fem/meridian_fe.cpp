#include "fem/meridian_fe.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "fem/errors.hpp"
#include "fem/fe_space.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {
namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

// Gauss-Legendre on the boundary edges with p + 3 points (degree 2p + 5: order-p products times
// r^3 on straight edges; 5 points for P2).
const std::vector<std::pair<double, double>>& edge_rule(int order) {
  static const std::array<std::vector<std::pair<double, double>>, kMaxTriangleOrder + 1> rules = [] {
    std::array<std::vector<std::pair<double, double>>, kMaxTriangleOrder + 1> r;
    for (int p = 1; p <= kMaxTriangleOrder; ++p) r[p] = gauss_legendre_01(p + 3);
    return r;
  }();
  return rules[order];
}

// Straight elements: p + 2 Gauss-Jacobi points per direction (degree 2p + 3 >= the r-weighted
// masses, 2p + 1); curved ones p + 4 for the rational Jacobian terms (4 and 6 for P2).
const MeridianRule& rule_of(const MeridianMesh& mesh, Eigen::Index t) {
  return meridian_rule(mesh.order, mesh.order + (mesh.element_curved[t] ? 4 : 2));
}

// Geometry of quadrature point k of triangle t (rule_of): position, Jacobian determinant and
// physical basis gradients.
struct PointData {
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;  // physical gradients (d/dr, d/dz)
  double r = 0, z = 0, detJ = 0;
};

Eigen::MatrixXd element_nodes(const MeridianMesh& mesh, Eigen::Index t) {
  Eigen::MatrixXd X(mesh.triangles.cols(), 2);
  for (Eigen::Index i = 0; i < X.rows(); ++i) X.row(i) = mesh.nodes.row(mesh.triangles(t, i));
  return X;
}

PointData point_data(const MeridianRule& q, const Eigen::MatrixXd& X, Eigen::Index t, Eigen::Index k) {
  PointData p;
  p.N = q.table.N[k];
  const Eigen::MatrixXd& dRef = q.table.dN[k];
  const Eigen::Matrix2d J = X.transpose() * dRef;  // d(r, z) / d(u, v)
  const Eigen::Vector2d x = X.transpose() * p.N;
  p.detJ = J.determinant();
  if (!(p.detJ > 0))
    throw NumericalError("meridian FE: triangle " + std::to_string(t) + " has a non-positive Jacobian determinant");
  p.dN = dRef * J.inverse();
  p.r = x.x();
  p.z = x.y();
  return p;
}

// Position, outward normal and ds/dt at parameter t of boundary edge e (order-p edge: ends, then
// the inner nodes), with the edge basis L.
void edge_point(const MeridianMesh& mesh, Eigen::Index e, double t, Eigen::VectorXd& L, Eigen::Vector2d& x,
                Eigen::Vector2d& normal, double& ds) {
  Eigen::VectorXd dL;
  lagrange_edge_basis(mesh.order, t, L, dL);
  x.setZero();
  Eigen::Vector2d tangent = Eigen::Vector2d::Zero();
  for (Eigen::Index k = 0; k < L.size(); ++k) {
    const Eigen::Vector2d xk = mesh.nodes.row(mesh.boundary_edges(e, k)).transpose();
    x += L[k] * xk;
    tangent += dL[k] * xk;
  }
  ds = tangent.norm();
  normal = Eigen::Vector2d(tangent.y(), -tangent.x()) / ds;  // domain on the left of the tangent
}

// The element pattern on all nodes: column j holds every node that shares a triangle with j
// (ascending, values zero), the pattern that assembling every triangle gives.
Eigen::SparseMatrix<double> element_pattern(const MeridianMesh& mesh) {
  const Eigen::Index N = mesh.nodes.rows(), T = mesh.triangles.rows(), n_local = mesh.triangles.cols();
  std::vector<int> start(std::size_t(N) + 1, 0), triangles(std::size_t(T * n_local));
  for (Eigen::Index t = 0; t < T; ++t)
    for (Eigen::Index i = 0; i < n_local; ++i) ++start[std::size_t(mesh.triangles(t, i)) + 1];
  for (Eigen::Index v = 0; v < N; ++v) start[std::size_t(v) + 1] += start[std::size_t(v)];
  std::vector<int> next(start.begin(), start.end() - 1);
  for (Eigen::Index t = 0; t < T; ++t)
    for (Eigen::Index i = 0; i < n_local; ++i) {
      int& slot = next[std::size_t(mesh.triangles(t, i))];
      triangles[std::size_t(slot++)] = int(t);
    }
  std::vector<int> outer(std::size_t(N) + 1, 0), inner, column;
  for (Eigen::Index j = 0; j < N; ++j) {
    column.clear();
    for (int k = start[std::size_t(j)]; k < start[std::size_t(j) + 1]; ++k)
      for (Eigen::Index i = 0; i < n_local; ++i) column.push_back(mesh.triangles(triangles[std::size_t(k)], i));
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    inner.insert(inner.end(), column.begin(), column.end());
    outer[std::size_t(j) + 1] = int(inner.size());
  }
  Eigen::SparseMatrix<double> P(N, N);
  P.resizeNonZeros(Eigen::Index(inner.size()));
  std::copy(outer.begin(), outer.end(), P.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), P.innerIndexPtr());
  std::fill(P.valuePtr(), P.valuePtr() + inner.size(), 0.0);
  return P;
}

// Adds the local matrix of triangle t into A, whose pattern holds the element pattern.
void add_local(Eigen::SparseMatrix<double>& A, const MeridianMesh& mesh, Eigen::Index t, const Eigen::MatrixXd& local) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  for (Eigen::Index j = 0; j < local.cols(); ++j) {
    const int c = mesh.triangles(t, j);
    for (Eigen::Index i = 0; i < local.rows(); ++i) {
      const int* at = std::lower_bound(inner + outer[c], inner + outer[c + 1], mesh.triangles(t, i));
      A.valuePtr()[at - inner] += local(i, j);
    }
  }
}

}  // namespace

MeridianStiffnessParts meridian_stiffness_parts(const MeridianMesh& mesh) {
  // Straight into the element pattern (no triplets): the two triplet lists and their sort were a
  // third of this assembly.
  MeridianStiffnessParts out;
  out.gradient = element_pattern(mesh);
  out.azimuthal = out.gradient;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const MeridianRule& q = rule_of(mesh, t);
    const Eigen::MatrixXd X = element_nodes(mesh, t);
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(X.rows(), X.rows()), a = g;
    // int (u_r v_r + u_z v_z) r dr dz and int u v / r dr dz
    for (Eigen::Index k = 0; k < q.rule.weights.size(); ++k) {
      const PointData p = point_data(q, X, t, k);
      const double w = q.rule.weights[k] * p.detJ;
      g.noalias() += (w * p.r) * (p.dN * p.dN.transpose());
      a.noalias() += (w / p.r) * (p.N * p.N.transpose());
    }
    add_local(out.gradient, mesh, t, g);
    add_local(out.azimuthal, mesh, t, a);
  }
  return out;
}

Eigen::SparseMatrix<double> meridian_stiffness(const MeridianMesh& mesh, int m) {
  const MeridianStiffnessParts parts = meridian_stiffness_parts(mesh);
  return parts.of(m);
}

Eigen::SparseMatrix<double> meridian_surface_mass(const MeridianMesh& mesh) {
  Triplets triplets;
  const Eigen::Index n = mesh.boundary_edges.cols();
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e) {
    if (mesh.edge_tags[e] != int(MeridianEdgeTag::free_surface)) continue;
    // int_Gamma0 u v r dr
    for (const auto& [t, w] : edge_rule(mesh.order)) {
      Eigen::VectorXd L;
      double ds;
      Eigen::Vector2d x, normal;
      edge_point(mesh, e, t, L, x, normal, ds);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
          triplets.emplace_back(mesh.boundary_edges(e, i), mesh.boundary_edges(e, j), w * ds * x.x() * L[i] * L[j]);
    }
  }
  Eigen::SparseMatrix<double> B(mesh.nodes.rows(), mesh.nodes.rows());
  B.setFromTriplets(triplets.begin(), triplets.end());
  return B;
}

Eigen::VectorXi meridian_free_nodes(const MeridianMesh& mesh, int m) {
  std::vector<char> axis(mesh.nodes.rows(), 0);
  if (m != 0)
    for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e)
      if (mesh.edge_tags[e] == int(MeridianEdgeTag::axis))
        for (Eigen::Index k = 0; k < mesh.boundary_edges.cols(); ++k) axis[mesh.boundary_edges(e, k)] = 1;
  std::vector<int> free;
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i)
    if (!axis[i]) free.push_back(int(i));
  return Eigen::Map<Eigen::VectorXi>(free.data(), Eigen::Index(free.size()));
}

Eigen::VectorXd meridian_neumann_load(const MeridianMesh& mesh,
                                      const std::function<double(double, double, double, double)>& g) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(mesh.nodes.rows());
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e) {
    if (mesh.edge_tags[e] == int(MeridianEdgeTag::axis)) continue;
    // int g v r ds
    for (const auto& [t, w] : edge_rule(mesh.order)) {
      Eigen::VectorXd L;
      double ds;
      Eigen::Vector2d x, n;
      edge_point(mesh, e, t, L, x, n, ds);
      const double value = w * ds * x.x() * g(x.x(), x.y(), n.x(), n.y());
      for (Eigen::Index i = 0; i < L.size(); ++i) b[mesh.boundary_edges(e, i)] += value * L[i];
    }
  }
  return b;
}

Eigen::Vector3d meridian_gradient_integrals(const MeridianMesh& mesh, const Eigen::VectorXd& u) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const MeridianRule& q = rule_of(mesh, t);
    const Eigen::MatrixXd X = element_nodes(mesh, t);
    Eigen::VectorXd ut(X.rows());
    for (Eigen::Index k = 0; k < X.rows(); ++k) ut[k] = u[mesh.triangles(t, k)];
    for (Eigen::Index k = 0; k < q.rule.weights.size(); ++k) {
      const PointData p = point_data(q, X, t, k);
      const double w = q.rule.weights[k] * p.detJ;
      const Eigen::Vector2d grad = p.dN.transpose() * ut;
      total += w * Eigen::Vector3d(grad.x() * p.r, grad.y() * p.r, p.N.dot(ut));
    }
  }
  return total;
}

Eigen::Vector4d meridian_moments(const MeridianMesh& mesh) {
  Eigen::Vector4d total = Eigen::Vector4d::Zero();
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const MeridianRule& q = rule_of(mesh, t);
    const Eigen::MatrixXd X = element_nodes(mesh, t);
    for (Eigen::Index k = 0; k < q.rule.weights.size(); ++k) {
      const PointData p = point_data(q, X, t, k);
      const double w = q.rule.weights[k] * p.detJ * p.r;
      total += w * Eigen::Vector4d(1.0, p.z, p.z * p.z, p.r * p.r);
    }
  }
  return total;
}

double meridian_surface_moment(const MeridianMesh& mesh, const Eigen::VectorXd& u, int p) {
  double total = 0.0;
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e) {
    if (mesh.edge_tags[e] != int(MeridianEdgeTag::free_surface)) continue;
    for (const auto& [t, w] : edge_rule(mesh.order)) {
      Eigen::VectorXd L;
      double ds;
      Eigen::Vector2d x, n;
      edge_point(mesh, e, t, L, x, n, ds);
      double value = 0.0;
      for (Eigen::Index i = 0; i < L.size(); ++i) value += L[i] * u[mesh.boundary_edges(e, i)];
      total += w * ds * std::pow(x.x(), p) * value;
    }
  }
  return total;
}

}  // namespace sloshfem
