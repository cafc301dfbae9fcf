// Reference elements of fem/fe_space.hpp: the Gauss-Jacobi quadrature rules and the Lagrange
// P1 / P2 / P3 bases of the tetrahedron and the triangle in the local node order documented there.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fem/fe_space.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {

namespace {

constexpr std::array<std::array<int, 2>, 3> kTriangleEdges{{{0, 1}, {1, 2}, {2, 0}}};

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

// The cubic Lagrange basis from barycentric coordinates: vertex i  l_i (3 l_i - 1)(3 l_i - 2) / 2;
// edge (a, b), node nearer a  9/2 l_a l_b (3 l_a - 1), nearer b  9/2 l_a l_b (3 l_b - 1); face
// (a, b, c)  27 l_a l_b l_c. `faces` lists the face vertex triples after the edges.
template <std::size_t E, std::size_t F>
void cubic_basis(const Eigen::VectorXd& l, const Eigen::MatrixXd& dl, const std::array<std::array<int, 2>, E>& edges,
                 const std::array<std::array<int, 3>, F>& faces, Eigen::VectorXd& N, Eigen::MatrixXd& dN) {
  const int nv = static_cast<int>(l.size());
  const int count = nv + 2 * static_cast<int>(E) + static_cast<int>(F);
  N.resize(count);
  dN.resize(count, dl.cols());
  for (int i = 0; i < nv; ++i) {
    const double x = l(i);
    N(i) = 0.5 * x * (3.0 * x - 1.0) * (3.0 * x - 2.0);
    dN.row(i) = (13.5 * x * x - 9.0 * x + 1.0) * dl.row(i);
  }
  for (std::size_t e = 0; e < E; ++e) {
    const int a = edges[e][0], b = edges[e][1], r = nv + 2 * static_cast<int>(e);
    const double la = l(a), lb = l(b);
    N(r) = 4.5 * la * lb * (3.0 * la - 1.0);
    dN.row(r) = 4.5 * ((6.0 * la * lb - lb) * dl.row(a) + (3.0 * la * la - la) * dl.row(b));
    N(r + 1) = 4.5 * la * lb * (3.0 * lb - 1.0);
    dN.row(r + 1) = 4.5 * ((6.0 * la * lb - la) * dl.row(b) + (3.0 * lb * lb - lb) * dl.row(a));
  }
  for (std::size_t f = 0; f < F; ++f) {
    const int a = faces[f][0], b = faces[f][1], c = faces[f][2], r = nv + 2 * static_cast<int>(E) + int(f);
    N(r) = 27.0 * l(a) * l(b) * l(c);
    dN.row(r) = 27.0 * (l(b) * l(c) * dl.row(a) + l(a) * l(c) * dl.row(b) + l(a) * l(b) * dl.row(c));
  }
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
  if (order == 3) {
    if (nv == 4)
      cubic_basis(lambda, dlambda, edges, kTetFaces, N, dN);
    else
      cubic_basis(lambda, dlambda, edges, std::array<std::array<int, 3>, 1>{{{0, 1, 2}}}, N, dN);
    return;
  }
  if (order != 2) throw std::invalid_argument("Lagrange simplex basis: order " + std::to_string(order) + " is not 1, 2 or 3");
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

const QuadratureRule& straight_tetrahedron_rule(int order) {
  static const QuadratureRule p2 = [] {
    const double a = (5.0 - std::sqrt(5.0)) / 20.0, b = (5.0 + 3.0 * std::sqrt(5.0)) / 20.0;
    QuadratureRule r;
    r.points.resize(4, 3);
    r.points << a, a, a, b, a, a, a, b, a, a, a, b;
    r.weights = Eigen::VectorXd::Constant(4, 1.0 / 24.0);
    r.degree = 2;
    return r;
  }();
  // P3 gradients are quadratic: the stiffness integrand has degree 4, the volume weights 3.
  static const QuadratureRule p3 = gauss_jacobi_tetrahedron(3);
  return order == 3 ? p3 : p2;
}

const QuadratureRule& curved_tetrahedron_rule(int order) {
  static const QuadratureRule p2 = gauss_jacobi_tetrahedron(4);
  // A cubic map has det J of degree 6 and cofactors of degree 4: degree 9 (5^3 points).
  static const QuadratureRule p3 = gauss_jacobi_tetrahedron(5);
  return order == 3 ? p3 : p2;
}

const QuadratureRule& facet_rule(int order) {
  static const QuadratureRule p2 = gauss_jacobi_triangle(5);
  // A cubic facet has x of degree 3 and n dS of degree 4: Neumann data quadratic in x times a
  // cubic basis function reach degree 13 (7^2 points).
  static const QuadratureRule p3 = gauss_jacobi_triangle(7);
  return order == 3 ? p3 : p2;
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

std::vector<std::pair<double, double>> gauss_legendre_01(int n) {
  Eigen::VectorXd t, w;
  gauss_jacobi_01(n, 0.0, t, w);
  std::vector<std::pair<double, double>> rule;
  rule.reserve(std::size_t(n));
  for (int k = 0; k < n; ++k) rule.emplace_back(t(k), w(k));
  return rule;
}

}  // namespace sloshfem
