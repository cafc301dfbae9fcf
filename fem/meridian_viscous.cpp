#include "fem/meridian_viscous.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "fem/fe_space.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {
namespace {

// p + 4 Gauss-Jacobi points per direction on every triangle (degree 11 for P2): the integrands
// are rational in r (1/r, 1/r^2 factors), and the curved elements add their Jacobian; the same
// rule as the curved meridian stiffness. Its table stacked by point (one row per point), so that a
// triangle's fields and map at every point are six matrix products.
struct StackedRule {
  Eigen::VectorXd weights;
  Eigen::MatrixXd N, Nu, Nv, Nuu, Nuv, Nvv;  // Q x n: values, first and second reference derivatives
};

const StackedRule& triangle_rule(int order) {
  static const std::array<StackedRule, kMaxTriangleOrder + 1> rules = [] {
    std::array<StackedRule, kMaxTriangleOrder + 1> out;
    for (int p = 2; p <= kMaxTriangleOrder; ++p) {
      const MeridianRule& q = meridian_rule(p, p + 4);
      const Eigen::Index Q = q.rule.weights.size(), n = q.table.N[0].size();
      StackedRule& s = out[std::size_t(p)];
      s.weights = q.rule.weights;
      for (Eigen::MatrixXd* m : {&s.N, &s.Nu, &s.Nv, &s.Nuu, &s.Nuv, &s.Nvv}) m->resize(Q, n);
      for (Eigen::Index k = 0; k < Q; ++k) {
        s.N.row(k) = q.table.N[std::size_t(k)].transpose();
        s.Nu.row(k) = q.table.dN[std::size_t(k)].col(0).transpose();
        s.Nv.row(k) = q.table.dN[std::size_t(k)].col(1).transpose();
        s.Nuu.row(k) = q.table.d2N[std::size_t(k)].col(0).transpose();
        s.Nuv.row(k) = q.table.d2N[std::size_t(k)].col(1).transpose();
        s.Nvv.row(k) = q.table.d2N[std::size_t(k)].col(2).transpose();
      }
    }
    return out;
  }();
  if (order < 2 || order > kMaxTriangleOrder)
    throw std::invalid_argument("meridian damping integrals: triangle order " + std::to_string(order));
  return rules[std::size_t(order)];
}

// Gauss-Legendre on [0, 1] with p + 6 points (8, degree 15, for P2): the boundary integrands
// carry 1/r and the arc length of curved wall edges.
const std::vector<std::pair<double, double>>& edge_rule(int order) {
  static const std::array<std::vector<std::pair<double, double>>, kMaxTriangleOrder + 1> rules = [] {
    std::array<std::vector<std::pair<double, double>>, kMaxTriangleOrder + 1> r;
    for (int p = 1; p <= kMaxTriangleOrder; ++p) r[p] = gauss_legendre_01(p + 6);
    return r;
  }();
  return rules[order];
}

double theta_integral(int m) { return m == 0 ? 2.0 * std::numbers::pi : std::numbers::pi; }

// Adds the volume integrals (energy, hessian) of triangle t to `out`, all columns.
void add_triangle(const MeridianMesh& mesh, Eigen::Index t, const Eigen::MatrixXd& U, const Eigen::VectorXd& m2,
                  MeridianDissipationIntegrals& out) {
  const StackedRule& q = triangle_rule(mesh.order);
  const Eigen::Index n = mesh.triangles.cols(), K = U.cols();
  Eigen::MatrixXd X(n, 2), Ut(n, K);
  for (Eigen::Index i = 0; i < n; ++i) {
    X.row(i) = mesh.nodes.row(mesh.triangles(t, i));
    Ut.row(i) = U.row(mesh.triangles(t, i));
  }
  // The element map and the fields at every point: rows points, columns (r, z) or modes.
  const Eigen::MatrixXd x = q.N * X, xu = q.Nu * X, xv = q.Nv * X, xuu = q.Nuu * X, xuv = q.Nuv * X, xvv = q.Nvv * X;
  const Eigen::MatrixXd f = q.N * Ut, fu = q.Nu * Ut, fv = q.Nv * Ut, fuu = q.Nuu * Ut, fuv = q.Nuv * Ut,
                        fvv = q.Nvv * Ut;
  for (Eigen::Index k = 0; k < q.weights.size(); ++k) {
    Eigen::Matrix2d J;  // J(a, b) = d x_a / d xi_b
    J << xu(k, 0), xv(k, 0), xu(k, 1), xv(k, 1);
    const double detJ = J.determinant();
    if (!(detJ > 0))
      throw NumericalError("meridian damping integrals: triangle " + std::to_string(t) +
                           " has a non-positive Jacobian determinant");
    const Eigen::Matrix2d Jinv = J.inverse();
    const double r = x(k, 0), w = q.weights[k] * detJ * r;
    // Second derivatives of the element map (rows r, z; columns uu, uv, vv).
    const Eigen::Vector3d d2r(xuu(k, 0), xuv(k, 0), xvv(k, 0)), d2z(xuu(k, 1), xuv(k, 1), xvv(k, 1));
    for (Eigen::Index c = 0; c < K; ++c) {
      const Eigen::Vector2d grad = Jinv.transpose() * Eigen::Vector2d(fu(k, c), fv(k, c));  // (u_r, u_z)
      // H_ref = J^T H_x J + sum_a (du/dx_a) D2x_a, hence H_x = J^-T (H_ref - sum_a u_a D2x_a) J^-1.
      const Eigen::Vector3d h = Eigen::Vector3d(fuu(k, c), fuv(k, c), fvv(k, c)) - grad[0] * d2r - grad[1] * d2z;
      Eigen::Matrix2d Hr;
      Hr << h[0], h[1], h[1], h[2];
      const Eigen::Matrix2d H = Jinv.transpose() * Hr * Jinv;
      const double ur = grad[0], uz = grad[1], s = m2[c], u = f(k, c);
      const double hthth = ur / r - s * u / (r * r), hrth2 = s * std::pow(ur / r - u / (r * r), 2);
      out.energy[c] += w * (ur * ur + uz * uz + s * u * u / (r * r));
      out.hessian[c] += w * (H(0, 0) * H(0, 0) + H(1, 1) * H(1, 1) + 2 * H(0, 1) * H(0, 1) + hthth * hthth +
                             2 * hrth2 + 2 * s * uz * uz / (r * r));
    }
  }
}

// Adds int (u_s^2 + m^2 u^2 / r^2) r ds over boundary edge e to `sum`, all columns.
void add_edge(const MeridianMesh& mesh, Eigen::Index e, const Eigen::MatrixXd& U, const Eigen::VectorXd& m2,
              Eigen::VectorXd& sum) {
  const Eigen::Index n = mesh.boundary_edges.cols(), K = U.cols();
  Eigen::MatrixXd X(n, 2), Ue(n, K);
  for (Eigen::Index i = 0; i < n; ++i) {
    X.row(i) = mesh.nodes.row(mesh.boundary_edges(e, i));
    Ue.row(i) = U.row(mesh.boundary_edges(e, i));
  }
  Eigen::VectorXd L, dL;
  for (const auto& [t, w] : edge_rule(mesh.order)) {
    lagrange_edge_basis(mesh.order, t, L, dL);
    const double r = L.dot(X.col(0)), ds = (X.transpose() * dL).norm();
    const Eigen::VectorXd u = Ue.transpose() * L, us = Ue.transpose() * dL / ds;
    sum += (w * ds * r) * (us.array().square() + m2.array() * u.array().square() / (r * r)).matrix();
  }
}

}  // namespace

MeridianDissipationIntegrals meridian_dissipation_integrals(const MeridianMesh& mesh, const Eigen::MatrixXd& U,
                                                            const Eigen::VectorXi& m) {
  if (U.rows() != mesh.nodes.rows() || U.cols() != m.size())
    throw std::invalid_argument("meridian_dissipation_integrals: " + std::to_string(U.rows()) + " x " +
                                std::to_string(U.cols()) + " fields for " + std::to_string(mesh.nodes.rows()) +
                                " nodes and " + std::to_string(m.size()) + " azimuthal numbers");
  const Eigen::Index K = U.cols();
  const Eigen::VectorXd m2 = m.cast<double>().array().square();
  MeridianDissipationIntegrals out;
  out.energy = out.wall = out.surface = out.hessian = Eigen::VectorXd::Zero(K);
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) add_triangle(mesh, t, U, m2, out);
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e) {
    // The internals' faces are wetted walls too (as on the 3-D path, whose internal facets are walls).
    if (mesh.edge_tags[e] == int(MeridianEdgeTag::wall) || mesh.edge_tags[e] == int(MeridianEdgeTag::internal))
      add_edge(mesh, e, U, m2, out.wall);
    if (mesh.edge_tags[e] == int(MeridianEdgeTag::free_surface)) add_edge(mesh, e, U, m2, out.surface);
  }
  for (Eigen::Index c = 0; c < K; ++c) {
    const double theta = theta_integral(m[c]);
    out.energy[c] *= theta;
    out.wall[c] *= theta;
    out.surface[c] *= theta;
    out.hessian[c] *= theta;
  }
  return out;
}

}  // namespace sloshfem
