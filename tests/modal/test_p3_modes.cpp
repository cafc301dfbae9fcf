// Curved P3 (issue 27) on structured meshes: sloshing eigenvalues of a box (flat walls) converge at
// order 2p = 6, and so do those of an upright cylinder R = h = 1 towards
// lambda = (k/R) tanh(k h/R), J_m'(k) = 0, once the wall nodes are shifted so that the cubic
// wall's mean offset vanishes (fem/fe_space.hpp); the isoparametric wall itself converges like h^4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/fe_space.hpp"
#include "modal/sloshing_modes.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

// Relative errors of the first m = 1 and m = 2 eigenvalues on the structured cylinder mesh with
// `rings` rings (size R / rings) and as many layers.
std::vector<double> cylinder_errors(int order, int rings) {
  const double R = 1.0, h = 1.0;
  const test::ExactCylinder cylinder(R, 2.0 * h);
  const FeSpace space = build_fe_space(test::cylinder_mesh(R, h, rings, rings), order, &cylinder);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space), B = free_surface_mass(space);
  SloshModeOptions options;
  options.count = 4;
  const SloshModes modes = solve_sloshing_modes(A, B, space.surface_nodes, space.nodes, options);
  const double k1 = 1.8411837813406593, k2 = 3.0542369282271404;
  const double l1 = k1 / R * std::tanh(k1 * h / R), l2 = k2 / R * std::tanh(k2 * h / R);
  const std::vector<double> e{std::abs(modes.lambda(0) / l1 - 1.0), std::abs(modes.lambda(2) / l2 - 1.0)};
  std::printf("P%d rings %d: %ld dofs, m=1 error %.3e, m=2 error %.3e\n", order, rings, long(space.nodes.rows()),
              e[0], e[1]);
  return e;
}

// Observed order between consecutive sizes n (error ~ n^-order).
double observed_order(double e_coarse, double e_fine, int n_coarse, int n_fine) {
  return std::log(e_coarse / e_fine) / std::log(double(n_fine) / n_coarse);
}

TEST(P3Modes, BoxEigenvalueConvergesAtOrderSix) {
  const int sizes[3] = {2, 3, 4};
  double error[3];
  for (int i = 0; i < 3; ++i) {
    const int n = sizes[i];
    const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.7, 0.5, n, n, n), 3, nullptr);
    const Eigen::SparseMatrix<double> A = stiffness_matrix(space), B = free_surface_mass(space);
    SloshModeOptions options;
    options.count = 2;
    const SloshModes modes = solve_sloshing_modes(A, B, space.surface_nodes, space.nodes, options);
    const double k = std::numbers::pi;  // the (1, 0) mode of the 1 x 0.7 box, depth 0.5
    error[i] = std::abs(modes.lambda(0) / (k * std::tanh(k * 0.5)) - 1.0);
    std::printf("box P3 n %d: %ld dofs, error %.3e\n", n, long(space.nodes.rows()), error[i]);
  }
  const double order = observed_order(error[1], error[2], sizes[1], sizes[2]);
  std::printf("box: observed order %.2f\n", order);
  RecordProperty("box_observed_order", std::to_string(order));
  EXPECT_GT(order, 5.3);
  EXPECT_LT(order, 7.0);
}

// With the equispaced cubic wall on the wall (no mean-offset shift) the observed orders were 3.92
// (m = 1) and 4.59 (m = 2) between 4 and 6 rings.
TEST(P3Modes, CylinderEigenvaluesConvergeAtOrderSix) {
  const int sizes[3] = {3, 4, 6};
  std::vector<std::vector<double>> errors;
  for (const int rings : sizes) errors.push_back(cylinder_errors(3, rings));
  for (int m = 0; m < 2; ++m) {
    const double first = observed_order(errors[0][m], errors[1][m], sizes[0], sizes[1]);
    const double second = observed_order(errors[1][m], errors[2][m], sizes[1], sizes[2]);
    std::printf("cylinder m = %d: observed orders %.2f, %.2f\n", m + 1, first, second);
    RecordProperty(m == 0 ? "observed_order_m1" : "observed_order_m2", std::to_string(second));
    EXPECT_GT(second, 5.3) << "m = " << m + 1;
    EXPECT_LT(second, 7.0) << "m = " << m + 1;
  }
  // P3 beats P2 on the same mesh by far.
  EXPECT_LT(errors[1][0], 0.01 * cylinder_errors(2, sizes[1])[0]);
}

// Largest distance from the exact side wall (z > 0) of the cubic wall facets, sampled on a grid.
double side_wall_deviation(int rings) {
  const test::ExactCylinder cylinder(1.0, 2.0);
  const FeSpace space = build_fe_space(test::cylinder_mesh(1.0, 1.0, rings, rings), 3, &cylinder);
  double deviation = 0.0;
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  Eigen::MatrixX3d X(10, 3);
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f) {
    if (space.facet_tags(f) != static_cast<int>(BoundaryTag::wall)) continue;
    for (int a = 0; a < 10; ++a) X.row(a) = space.nodes.row(space.boundary_facets(f, a));
    for (int i = 0; i <= 20; ++i)
      for (int j = 0; i + j <= 20; ++j) {
        triangle_basis(3, Eigen::Vector2d(i / 20.0, j / 20.0), N, dN);
        const Eigen::Vector3d x = X.transpose() * N;
        if (x(2) > 1e-9) deviation = std::max(deviation, std::abs(x.head<2>().norm() - 1.0));
      }
  }
  return deviation;
}

// Before the crease nodes started from the parabola through the pushed midpoint, the wall next to
// the bottom rim converged like h^3 (2.6e-4, 3.6e-5, 4.6e-6 at 4, 8, 16 rings).
TEST(P3Modes, CurvedWallConvergesLikeHToTheFourth) {
  const double coarse = side_wall_deviation(4), fine = side_wall_deviation(8);
  std::printf("side wall deviation %.3e (4 rings), %.3e (8 rings)\n", coarse, fine);
  EXPECT_GT(coarse / fine, 12.0);
  EXPECT_LT(fine, 5e-6);
}

}  // namespace
}  // namespace sloshfem
