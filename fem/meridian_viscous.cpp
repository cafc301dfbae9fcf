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
// rule as the curved meridian stiffness.
const MeridianRule& triangle_rule(int order) { return meridian_rule(order, order + 4); }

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
  const MeridianRule& q = triangle_rule(mesh.order);
  const Eigen::Index n = mesh.triangles.cols(), K = U.cols();
  Eigen::MatrixXd X(n, 2), Ut(n, K);
  for (Eigen::Index i = 0; i < n; ++i) {
    X.row(i) = mesh.nodes.row(mesh.triangles(t, i));
    Ut.row(i) = U.row(mesh.triangles(t, i));
  }
  for (Eigen::Index k = 0; k < q.rule.weights.size(); ++k) {
    const Eigen::MatrixXd& dN = q.table.dN[k];
    const Eigen::MatrixXd& d2N = q.table.d2N[k];  // n x 3: (uu, uv, vv)
    const Eigen::Matrix2d J = X.transpose() * dN;  // J(a, b) = d x_a / d xi_b
    const double detJ = J.determinant();
    if (!(detJ > 0))
      throw NumericalError("meridian damping integrals: triangle " + std::to_string(t) +
                           " has a non-positive Jacobian determinant");
    const Eigen::Matrix2d Jinv = J.inverse();
    const Eigen::Vector2d x = X.transpose() * q.table.N[k];
    const double r = x.x(), w = q.rule.weights[k] * detJ * r;
    // Second derivatives of the element map (rows r, z; columns uu, uv, vv) and of the fields.
    const Eigen::Matrix<double, 2, 3> D2x = X.transpose() * d2N;
    const Eigen::MatrixXd Href = d2N.transpose() * Ut;  // 3 x K
    const Eigen::VectorXd u = Ut.transpose() * q.table.N[k];
    const Eigen::MatrixXd grad = Jinv.transpose() * (dN.transpose() * Ut);  // 2 x K: (u_r, u_z)
    for (Eigen::Index c = 0; c < K; ++c) {
      // H_ref = J^T H_x J + sum_a (du/dx_a) D2x_a, hence H_x = J^-T (H_ref - sum_a u_a D2x_a) J^-1.
      const Eigen::Vector3d h = Href.col(c) - grad(0, c) * D2x.row(0).transpose() - grad(1, c) * D2x.row(1).transpose();
      Eigen::Matrix2d Hr;
      Hr << h[0], h[1], h[1], h[2];
      const Eigen::Matrix2d H = Jinv.transpose() * Hr * Jinv;
      const double ur = grad(0, c), uz = grad(1, c), s = m2[c];
      const double hthth = ur / r - s * u[c] / (r * r), hrth2 = s * std::pow(ur / r - u[c] / (r * r), 2);
      out.energy[c] += w * (ur * ur + uz * uz + s * u[c] * u[c] / (r * r));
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
