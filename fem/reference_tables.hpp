// Reference tables of the meridian (2-D) integrals, one place for every order: Gauss-Legendre
// rules on [0, 1], the Gauss-Jacobi triangle rule of each meridian integrand, and the Lagrange
// triangle of any order 1..6 on equispaced nodes (values, gradients and Hessians tabulated at the
// points of a rule, so the element loops never evaluate a basis).
#pragma once
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "fem/fe_space.hpp"

namespace sloshfem {

// n-point Gauss-Legendre rule for int_0^1 f(t) dt (degree 2n - 1): (point, weight) pairs.
std::vector<std::pair<double, double>> gauss_legendre_01(int n);

// Largest Lagrange order of the tables (the meridian path uses 2..4 and order + 1 for its error
// estimate).
constexpr int kMaxTriangleOrder = 6;

// Number of nodes (p + 1)(p + 2) / 2 of the order-p triangle.
constexpr int triangle_node_count(int order) { return (order + 1) * (order + 2) / 2; }

// Reference coordinates (u, v) of the order-p nodes, #n x 2, in the local node order of the
// meridian meshes: vertices (0, 0), (1, 0), (0, 1); then the p - 1 nodes of the edges 01, 12, 20,
// each from its first vertex to its second at k / p; then the interior nodes (i / p, j / p),
// i, j >= 1, i + j < p, j slowest. For p = 2 this is fe_space.hpp's triangle order.
Eigen::MatrixX2d lagrange_triangle_points(int order);

// Basis of the order-p triangle at a reference point: N (#n), dN (#n x 2: d/du, d/dv) and, when
// d2N is non-null, the Hessians (#n x 3: d2/du2, d2/dudv, d2/dv2). Throws std::invalid_argument
// for an order outside 1..kMaxTriangleOrder.
void lagrange_triangle_basis(int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN,
                             Eigen::MatrixXd* d2N = nullptr);

// The basis tabulated at each point of a rule.
struct LagrangeTriangleTable {
  int order = 0;
  std::vector<Eigen::VectorXd> N;
  std::vector<Eigen::MatrixXd> dN, d2N;
};
LagrangeTriangleTable tabulate_lagrange_triangle(int order, const QuadratureRule& rule);

// The Gauss-Jacobi rule of `points` points per direction (degree 2 points - 1) and the order-p
// table on it, built once per (order, points) and kept for the life of the program.
struct MeridianRule {
  QuadratureRule rule;
  LagrangeTriangleTable table;
};
const MeridianRule& meridian_rule(int order, int points);

// The 1-D Lagrange basis of an order-p edge on its equispaced nodes in the meridian edge order
// (ends t = 0 and t = 1 first, then t = k / p, k = 1 .. p - 1) at t: values L and derivatives dL
// (each p + 1).
void lagrange_edge_basis(int order, double t, Eigen::VectorXd& L, Eigen::VectorXd& dL);

}  // namespace sloshfem
