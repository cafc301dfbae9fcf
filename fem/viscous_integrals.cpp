#include "fem/viscous_integrals.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/liquid_mesh.hpp"

namespace sloshfem {

namespace {

bool facet_selected(FacetSelection selection, int tag) {
  switch (selection) {
    case FacetSelection::wall: return tag == static_cast<int>(BoundaryTag::wall);
    case FacetSelection::free_surface: return tag == static_cast<int>(BoundaryTag::free_surface);
    case FacetSelection::all: return true;
  }
  return false;
}

}  // namespace

Eigen::VectorXd boundary_gradient_energies(const FeSpace& space, FacetSelection selection, const Eigen::MatrixXd& U) {
  if (U.rows() != space.nodes.rows())
    throw std::invalid_argument("boundary_gradient_energies: fields have " + std::to_string(U.rows()) +
                                " rows, the space has " + std::to_string(space.nodes.rows()) + " nodes");
  const QuadratureRule& rule = facet_rule(space.order);
  const int nf = static_cast<int>(space.boundary_facets.cols());
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(U.cols());
  Eigen::MatrixXd X(nf, 3), Ul(nf, U.cols());
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f) {
    if (!facet_selected(selection, space.facet_tags(f))) continue;
    for (int a = 0; a < nf; ++a) {
      X.row(a) = space.nodes.row(space.boundary_facets(f, a));
      Ul.row(a) = U.row(space.boundary_facets(f, a));
    }
    for (Eigen::Index q = 0; q < rule.weights.size(); ++q) {
      triangle_basis(space.order, rule.points.row(q).transpose(), N, dN);
      // |grad_Gamma u|^2 = g^T G^{-1} g with the tangents T = dx/d(u, v), metric G = T^T T and the
      // reference derivatives g = du/d(u, v); dS = sqrt(det G) du dv.
      const Eigen::Matrix<double, 3, 2> T = X.transpose() * dN;
      const Eigen::Matrix2d G = T.transpose() * T;
      const double detG = G.determinant();
      if (!(detG > 0.0)) continue;  // a degenerate facet carries no area
      const Eigen::Matrix2d Ginv = G.inverse();
      const Eigen::MatrixXd g = dN.transpose() * Ul;  // 2 x K
      const double dS = rule.weights(q) * std::sqrt(detG);
      energy += dS * (g.transpose() * Ginv * g).diagonal();
    }
  }
  return energy;
}

namespace {

// The Jacobian determinant det and inverse Jinv of element t's vertex (affine) map; false when the
// map is degenerate or inverted. Both Hessian energies are taken on this map.
bool vertex_map(const FeSpace& space, Eigen::Index t, double& det, Eigen::Matrix3d& Jinv) {
  const Eigen::Vector3d x0 = space.nodes.row(space.elements(t, 0)).transpose();
  Eigen::Matrix3d J;
  for (int k = 0; k < 3; ++k) J.col(k) = space.nodes.row(space.elements(t, k + 1)).transpose() - x0;
  det = J.determinant();
  if (!(det > 0.0)) return false;
  Jinv = J.inverse();
  return true;
}

// Reference Hessians of the P3 basis (fe_space.hpp node order) at barycentric coordinates l, with
// the barycentric gradients g: vertex (27 l_i - 9) g_i g_i^T; edge node nearer a
// 27 l_b g_a g_a^T + 9/2 (6 l_a - 1) sym(g_a g_b^T); face 27 sum l_c sym(g_a g_b^T), sym(M) = M + M^T.
void cubic_hessians(const Eigen::Vector4d& l, const std::array<Eigen::Vector3d, 4>& g,
                    std::array<Eigen::Matrix3d, 20>& H) {
  const auto sym = [&](int a, int b) -> Eigen::Matrix3d { return g[a] * g[b].transpose() + g[b] * g[a].transpose(); };
  for (int i = 0; i < 4; ++i) H[i] = (27.0 * l(i) - 9.0) * g[i] * g[i].transpose();
  for (int e = 0; e < 6; ++e) {
    const int a = kTetEdges[e][0], b = kTetEdges[e][1];
    H[4 + 2 * e] = 27.0 * l(b) * g[a] * g[a].transpose() + 4.5 * (6.0 * l(a) - 1.0) * sym(a, b);
    H[5 + 2 * e] = 27.0 * l(a) * g[b] * g[b].transpose() + 4.5 * (6.0 * l(b) - 1.0) * sym(a, b);
  }
  for (int f = 0; f < 4; ++f) {
    const int a = kTetFaces[f][0], b = kTetFaces[f][1], c = kTetFaces[f][2];
    H[16 + f] = 27.0 * (l(c) * sym(a, b) + l(b) * sym(a, c) + l(a) * sym(b, c));
  }
}

// The Hessian energies of P3 fields: the squared Hessian is quadratic on an affine element, so
// the 4-point degree-2 rule is exact.
Eigen::VectorXd cubic_hessian_energies(const FeSpace& space, const Eigen::MatrixXd& U,
                                       const std::array<Eigen::Vector3d, 4>& gl) {
  const QuadratureRule& rule = straight_tetrahedron_rule(2);
  std::vector<std::array<Eigen::Matrix3d, 20>> H_ref(std::size_t(rule.points.rows()));
  for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
    const Eigen::Vector3d xi = rule.points.row(q).transpose();
    cubic_hessians(Eigen::Vector4d(1.0 - xi.sum(), xi(0), xi(1), xi(2)), gl, H_ref[std::size_t(q)]);
  }
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(U.cols());
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    double det = 0.0;
    Eigen::Matrix3d Jinv;
    if (!vertex_map(space, t, det, Jinv)) continue;  // assembly has already rejected inverted elements
    for (Eigen::Index k = 0; k < U.cols(); ++k)
      for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        for (int a = 0; a < 20; ++a) H += U(space.elements(t, a), k) * H_ref[std::size_t(q)][std::size_t(a)];
        energy(k) += rule.weights(q) * det * (Jinv.transpose() * H * Jinv).squaredNorm();
      }
  }
  return energy;
}

}  // namespace

Eigen::VectorXd hessian_energies(const FeSpace& space, const Eigen::MatrixXd& U) {
  if (space.order < 2) throw std::invalid_argument("hessian_energies: needs a P2 or P3 space");
  if (U.rows() != space.nodes.rows())
    throw std::invalid_argument("hessian_energies: fields have " + std::to_string(U.rows()) + " rows, the space has " +
                                std::to_string(space.nodes.rows()) + " nodes");
  // Reference gradients of the barycentric coordinates l0 = 1 - sum xi, l_k = xi_{k-1}, and the
  // local P2 node order (vertices, then edges 01, 12, 20, 03, 13, 23): vertex basis l_i (2 l_i - 1)
  // has Hessian 4 g_i g_i^T, edge basis 4 l_i l_j has 4 (g_i g_j^T + g_j g_i^T).
  static const std::array<Eigen::Vector3d, 4> gl = {Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 0, 0),
                                                     Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1)};
  if (space.order == 3) return cubic_hessian_energies(space, U, gl);
  static const int edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  std::array<Eigen::Matrix3d, 10> H_ref;
  for (int i = 0; i < 4; ++i) H_ref[i] = 4.0 * gl[i] * gl[i].transpose();
  for (int e = 0; e < 6; ++e) {
    const auto& a = gl[edges[e][0]];
    const auto& b = gl[edges[e][1]];
    H_ref[4 + e] = 4.0 * (a * b.transpose() + b * a.transpose());
  }
  Eigen::VectorXd energy = Eigen::VectorXd::Zero(U.cols());
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    double det = 0.0;
    Eigen::Matrix3d Jinv;
    if (!vertex_map(space, t, det, Jinv)) continue;  // assembly has already rejected inverted elements
    for (Eigen::Index k = 0; k < U.cols(); ++k) {
      Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
      for (int a = 0; a < 10; ++a) H += U(space.elements(t, a), k) * H_ref[a];
      energy(k) += (det / 6.0) * (Jinv.transpose() * H * Jinv).squaredNorm();
    }
  }
  return energy;
}

}  // namespace sloshfem
