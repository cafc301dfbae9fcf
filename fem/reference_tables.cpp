#include "fem/reference_tables.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace sloshfem {
namespace {

void check_order(int order) {
  if (order < 1 || order > kMaxTriangleOrder)
    throw std::invalid_argument("Lagrange triangle: order " + std::to_string(order) + " outside 1.." +
                                std::to_string(kMaxTriangleOrder));
}

// Exponents (a, b) of the monomials u^a v^b of total degree <= p.
std::vector<std::array<int, 2>> monomials(int order) {
  std::vector<std::array<int, 2>> out;
  for (int d = 0; d <= order; ++d)
    for (int b = 0; b <= d; ++b) out.push_back({d - b, b});
  return out;
}

double power(double x, int n) { return n <= 0 ? 1.0 : std::pow(x, n); }

// Monomial values and derivatives at (u, v): columns value, d/du, d/dv, d2/du2, d2/dudv, d2/dv2.
Eigen::MatrixXd monomial_table(int order, const Eigen::Vector2d& uv) {
  const auto mono = monomials(order);
  Eigen::MatrixXd M(Eigen::Index(mono.size()), 6);
  const double u = uv.x(), v = uv.y();
  for (std::size_t k = 0; k < mono.size(); ++k) {
    const int a = mono[k][0], b = mono[k][1];
    M(Eigen::Index(k), 0) = power(u, a) * power(v, b);
    M(Eigen::Index(k), 1) = a * power(u, a - 1) * power(v, b);
    M(Eigen::Index(k), 2) = b * power(u, a) * power(v, b - 1);
    M(Eigen::Index(k), 3) = a * (a - 1) * power(u, a - 2) * power(v, b);
    M(Eigen::Index(k), 4) = a * b * power(u, a - 1) * power(v, b - 1);
    M(Eigen::Index(k), 5) = b * (b - 1) * power(u, a) * power(v, b - 2);
  }
  return M;
}

// Coefficients C (#monomials x #nodes) of the nodal basis: N_i = sum_k C(k, i) monomial_k.
const Eigen::MatrixXd& basis_coefficients(int order) {
  static const std::array<Eigen::MatrixXd, kMaxTriangleOrder + 1> table = [] {
    std::array<Eigen::MatrixXd, kMaxTriangleOrder + 1> t;
    for (int p = 1; p <= kMaxTriangleOrder; ++p) {
      const Eigen::MatrixX2d X = lagrange_triangle_points(p);
      const int n = triangle_node_count(p);
      Eigen::MatrixXd V(n, n);  // V(i, k) = monomial_k(node_i)
      for (int i = 0; i < n; ++i) V.row(i) = monomial_table(p, X.row(i).transpose()).col(0).transpose();
      t[p] = V.fullPivLu().inverse();
    }
    return t;
  }();
  return table[order];
}

}  // namespace

Eigen::MatrixX2d lagrange_triangle_points(int order) {
  check_order(order);
  const int p = order;
  Eigen::MatrixX2d X(triangle_node_count(p), 2);
  const Eigen::Vector2d v[3] = {{0.0, 0.0}, {1.0, 0.0}, {0.0, 1.0}};
  int n = 0;
  for (int i = 0; i < 3; ++i) X.row(n++) = v[i].transpose();
  for (int e = 0; e < 3; ++e)
    for (int k = 1; k < p; ++k) X.row(n++) = (v[e] + (v[(e + 1) % 3] - v[e]) * (double(k) / p)).transpose();
  for (int j = 1; j < p; ++j)
    for (int i = 1; i + j < p; ++i) X.row(n++) << double(i) / p, double(j) / p;
  return X;
}

void lagrange_triangle_basis(int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN,
                             Eigen::MatrixXd* d2N) {
  check_order(order);
  const Eigen::MatrixXd& C = basis_coefficients(order);
  const Eigen::MatrixXd M = monomial_table(order, uv);
  const Eigen::MatrixXd B = C.transpose() * M;  // #n x 6
  N = B.col(0);
  dN = B.middleCols(1, 2);
  if (d2N) *d2N = B.rightCols(3);
}

LagrangeTriangleTable tabulate_lagrange_triangle(int order, const QuadratureRule& rule) {
  LagrangeTriangleTable table;
  table.order = order;
  for (Eigen::Index k = 0; k < rule.weights.size(); ++k) {
    Eigen::VectorXd N;
    Eigen::MatrixXd dN, d2N;
    lagrange_triangle_basis(order, rule.points.row(k).transpose(), N, dN, &d2N);
    table.N.push_back(std::move(N));
    table.dN.push_back(std::move(dN));
    table.d2N.push_back(std::move(d2N));
  }
  return table;
}

const MeridianRule& meridian_rule(int order, int points) {
  static std::mutex lock;
  static std::map<std::pair<int, int>, MeridianRule> cache;  // node-based: references stay valid
  const std::lock_guard<std::mutex> guard(lock);
  auto it = cache.find({order, points});
  if (it == cache.end()) {
    MeridianRule r;
    r.rule = gauss_jacobi_triangle(points);
    r.table = tabulate_lagrange_triangle(order, r.rule);
    it = cache.emplace(std::make_pair(order, points), std::move(r)).first;
  }
  return it->second;
}

void lagrange_edge_basis(int order, double t, Eigen::VectorXd& L, Eigen::VectorXd& dL) {
  check_order(order);
  const int p = order;
  Eigen::VectorXd nodes(p + 1);
  nodes[0] = 0.0;
  nodes[1] = 1.0;
  for (int k = 1; k < p; ++k) nodes[k + 1] = double(k) / p;
  L.resize(p + 1);
  dL.resize(p + 1);
  for (int i = 0; i <= p; ++i) {
    double value = 1.0, derivative = 0.0;
    for (int j = 0; j <= p; ++j) {
      if (j == i) continue;
      const double d = nodes[i] - nodes[j];
      derivative = derivative * (t - nodes[j]) / d + value / d;
      value *= (t - nodes[j]) / d;
    }
    L[i] = value;
    dL[i] = derivative;
  }
}

}  // namespace sloshfem
