// Assembly: stiffness, free-surface mass, Neumann loads and integrals on straight and curved spaces.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "fem/assembly.hpp"
#include "fem/fe_space.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd interpolate(const FeSpace& space, double (*f)(const Eigen::Vector3d&)) {
  Eigen::VectorXd u(space.nodes.rows());
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = f(space.nodes.row(i).transpose());
  return u;
}

double linear(const Eigen::Vector3d& x) { return x(0) + 2.0 * x(1) - 3.0 * x(2) + 1.0; }

struct Spaces {
  FeSpace box_p1, box_p2, cylinder_p2, box_p3, cylinder_p3;
};

const Spaces& spaces() {
  static const test::ExactCylinder cylinder(1.0, 2.0);
  static const Spaces s{build_fe_space(test::box_mesh(1.0, 0.7, 0.4, 3, 2, 2), 1, nullptr),
                        build_fe_space(test::box_mesh(1.0, 0.7, 0.4, 3, 2, 2), 2, nullptr),
                        build_fe_space(test::cylinder_mesh(1.0, 0.8, 3, 2), 2, &cylinder),
                        build_fe_space(test::box_mesh(1.0, 0.7, 0.4, 3, 2, 2), 3, nullptr),
                        build_fe_space(test::cylinder_mesh(1.0, 0.8, 3, 2), 3, &cylinder)};
  return s;
}

// A_ij = sum_T sum_q w_q det J grad phi_i . grad phi_j at the points of the element's rule, dense,
// element by element: the definition, against which the assembly's affine shortcut and its
// column-wise summation are checked.
Eigen::MatrixXd pointwise_stiffness(const FeSpace& space) {
  const Eigen::Index n = space.nodes.rows(), local = space.elements.cols();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    Eigen::MatrixXd X(local, 3);
    for (Eigen::Index a = 0; a < local; ++a) X.row(a) = space.nodes.row(space.elements(t, a));
    const QuadratureRule& rule = space.element_curved[std::size_t(t)] ? curved_tetrahedron_rule(space.order)
                                                                       : straight_tetrahedron_rule(space.order);
    for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
      tetrahedron_basis(space.order, rule.points.row(q).transpose(), N, dN);
      const Eigen::Matrix3d J = X.transpose() * dN;
      const Eigen::MatrixXd grad = dN * J.inverse();
      const Eigen::MatrixXd K = rule.weights(q) * J.determinant() * grad * grad.transpose();
      for (Eigen::Index a = 0; a < local; ++a)
        for (Eigen::Index b = 0; b < local; ++b) A(space.elements(t, a), space.elements(t, b)) += K(a, b);
    }
  }
  return A;
}

TEST(FemAssembly, StiffnessMatchesThePointwiseSumOnItsElementPattern) {
  for (const FeSpace* space : {&spaces().box_p1, &spaces().box_p2, &spaces().cylinder_p2, &spaces().box_p3,
                               &spaces().cylinder_p3}) {
    const Eigen::SparseMatrix<double> A = stiffness_matrix(*space);
    const Eigen::MatrixXd reference = pointwise_stiffness(*space);
    EXPECT_LT((Eigen::MatrixXd(A) - reference).cwiseAbs().maxCoeff(), 1e-13 * reference.cwiseAbs().maxCoeff())
        << "order " << space->order;
    // The stored pattern is exactly the pairs of nodes sharing an element, rows ascending.
    Eigen::MatrixXi shared = Eigen::MatrixXi::Zero(A.rows(), A.cols());
    for (Eigen::Index t = 0; t < space->elements.rows(); ++t)
      for (Eigen::Index a = 0; a < space->elements.cols(); ++a)
        for (Eigen::Index b = 0; b < space->elements.cols(); ++b) shared(space->elements(t, a), space->elements(t, b)) = 1;
    EXPECT_EQ(A.nonZeros(), shared.sum());
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
      int previous = -1;
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) {
        EXPECT_EQ(shared(it.row(), j), 1);
        EXPECT_GT(it.row(), previous);
        previous = int(it.row());
      }
    }
  }
}

TEST(FemAssembly, StiffnessIsSymmetricWithZeroRowSums) {
  for (const FeSpace* space : {&spaces().box_p1, &spaces().box_p2, &spaces().cylinder_p2, &spaces().box_p3,
                               &spaces().cylinder_p3}) {
    const Eigen::SparseMatrix<double> A = stiffness_matrix(*space);
    const double scale = Eigen::MatrixXd(A).cwiseAbs().maxCoeff();
    const Eigen::VectorXd row_sums = A * Eigen::VectorXd::Ones(A.cols());
    EXPECT_LT(row_sums.cwiseAbs().maxCoeff(), 1e-13 * scale);
    EXPECT_EQ(Eigen::MatrixXd(A - Eigen::SparseMatrix<double>(A.transpose())).norm(), 0.0);
    // The energy of a linear field is |grad u|^2 |Omega|.
    const Eigen::VectorXd u = interpolate(*space, linear);
    EXPECT_NEAR(u.dot(A * u), 14.0 * volume_moments(*space).volume, 1e-12);
  }
}

TEST(FemAssembly, FreeSurfaceMassTotalsTheSurfaceArea) {
  // Gamma0 of the curved cylinder: the 18-gon plus 18 parabolic segments (2/3 chord x sagitta),
  // the rim mid-edge nodes lying on the circle.
  const double theta = 2.0 * kPi / 18, chord = 2.0 * std::sin(theta / 2), sagitta = 1.0 - std::cos(theta / 2);
  const double disc = 0.5 * 18 * std::sin(theta) + 18 * (2.0 / 3.0) * chord * sagitta;
  const double areas[3] = {0.7, 0.7, disc};
  int s = 0;
  for (const FeSpace* space : {&spaces().box_p1, &spaces().box_p2, &spaces().cylinder_p2}) {
    const Eigen::SparseMatrix<double> M = free_surface_mass(*space);
    const Eigen::SparseMatrix<double> MGG = free_surface_mass_restricted(*space);
    EXPECT_NEAR(Eigen::MatrixXd(M).sum(), areas[s], 1e-14);
    EXPECT_NEAR(Eigen::MatrixXd(MGG).sum(), areas[s], 1e-14);
    const Eigen::MatrixXd dense(M);
    EXPECT_LT((dense(space->surface_nodes, space->surface_nodes) - Eigen::MatrixXd(MGG)).norm(), 1e-16);
    EXPECT_NEAR(surface_integral(*space, Eigen::VectorXd::Ones(space->nodes.rows())), areas[s], 1e-14);
    EXPECT_EQ(Eigen::MatrixXd(MGG).llt().info(), Eigen::Success);
    ++s;
  }
  // int_Gamma0 x on the top of [0,1] x [0,0.7]: exact for P2.
  const FeSpace& p2 = spaces().box_p2;
  Eigen::VectorXd x = p2.nodes.col(0);
  EXPECT_NEAR(surface_integral(p2, x), 0.5 * 0.7, 1e-15);
  x = x.cwiseProduct(x);
  EXPECT_NEAR(surface_integral(p2, x), 0.7 / 3.0, 1e-15);
}

TEST(FemAssembly, BoxMomentsAreExact) {
  const double a = 1.0, b = 0.7, c = 0.4, V = a * b * c;
  for (const FeSpace* space : {&spaces().box_p1, &spaces().box_p2}) {
    const Moments m = volume_moments(*space);
    EXPECT_NEAR(m.volume, V, 1e-14);
    EXPECT_LT((m.first - V * Eigen::Vector3d(a / 2, b / 2, c / 2)).norm(), 1e-14);
    Eigen::Matrix3d second;
    second << a * a / 3, a * b / 4, a * c / 4, a * b / 4, b * b / 3, b * c / 4, a * c / 4, b * c / 4, c * c / 3;
    EXPECT_LT((m.second - V * second).norm(), 1e-14);
    EXPECT_NEAR(volume_weights(*space).sum(), V, 1e-14);
  }
}

TEST(FemAssembly, CurvedCylinderVolumeIsFourthOrderAccurate) {
  const double R = 1.0, H = 0.8, exact = kPi * R * R * H;
  double errors[2][2];
  for (int rings : {3, 6}) {
    const test::ExactCylinder cylinder(R, 2.0 * H);
    const LiquidMesh mesh = test::cylinder_mesh(R, H, rings, 2);
    for (int curved = 0; curved < 2; ++curved)
      errors[rings / 6][curved] =
          std::abs(volume_moments(build_fe_space(mesh, 2, curved ? &cylinder : nullptr)).volume - exact) / exact;
  }
  EXPECT_NEAR(std::log2(errors[0][0] / errors[1][0]), 2.0, 0.1);  // polygon: O(h^2)
  EXPECT_GT(std::log2(errors[0][1] / errors[1][1]), 3.9);         // isoparametric: O(h^4)
  EXPECT_LT(errors[0][1], 1e-4);
  // Slanted wall: the frustum volume pi H (R0^2 + R0 R1 + R1^2) / 3 is also fourth-order.
  const double R0 = 1.0, slope = 0.4, R1 = R0 + slope * H;
  const double frustum_volume = kPi * H * (R0 * R0 + R0 * R1 + R1 * R1) / 3.0;
  double frustum_errors[2];
  for (int level = 0; level < 2; ++level) {
    const int rings = 3 * (level + 1);
    const test::ExactFrustum frustum(R0, slope, 2.0 * H);
    const FeSpace space = build_fe_space(test::frustum_mesh(R0, slope, H, rings, 2 * (level + 1)), 2, &frustum);
    frustum_errors[level] = std::abs(volume_moments(space).volume - frustum_volume) / frustum_volume;
  }
  EXPECT_GT(std::log2(frustum_errors[0] / frustum_errors[1]), 3.5);
  // Gamma0 is the plane section with a curved rim: its area converges too.
  const double area = surface_integral(spaces().cylinder_p2, Eigen::VectorXd::Ones(spaces().cylinder_p2.nodes.rows()));
  EXPECT_NEAR(area, kPi, 1e-4);
  // int_Omega grad u = |Omega| grad u and the Green identity hold on the discrete curved domain.
  const FeSpace& space = spaces().cylinder_p2;
  const Moments m = volume_moments(space);
  const Eigen::VectorXd u = interpolate(space, linear);
  EXPECT_LT((integrate_gradient(space, u) - m.volume * Eigen::Vector3d(1, 2, -3)).norm(), 1e-12);
  const Eigen::Vector3d xi(0.1, -0.2, 0.3);
  const Eigen::Vector3d cross = (m.first - m.volume * xi).cross(Eigen::Vector3d(1, 2, -3));
  EXPECT_LT((integrate_cross_gradient(space, u, xi) - cross).norm(), 1e-12);
}

TEST(FemAssembly, NeumannLoadsIntegrateNormalDataExactly) {
  for (const FeSpace* space : {&spaces().box_p1, &spaces().box_p2, &spaces().cylinder_p2}) {
    const double volume = volume_moments(*space).volume;
    for (int j = 0; j < 3; ++j) {
      // int_dOmega n_j = 0 on a closed surface; int_dOmega x_j n_j = |Omega| (divergence theorem).
      const Eigen::VectorXd bn =
          neumann_load(*space, FacetSelection::all, [j](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return n(j); });
      EXPECT_NEAR(bn.sum(), 0.0, 1e-13);
      const Eigen::VectorXd bx = neumann_load(
          *space, FacetSelection::all, [j](const Eigen::Vector3d& x, const Eigen::Vector3d& n) { return x(j) * n(j); });
      EXPECT_NEAR(bx.sum(), volume, 1e-13 * volume);
    }
    // The free-surface part of int n_3 is the area of Gamma0, the wall part its opposite.
    const auto up = [](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return n(2); };
    const double area = surface_integral(*space, Eigen::VectorXd::Ones(space->nodes.rows()));
    EXPECT_NEAR(neumann_load(*space, FacetSelection::free_surface, up).sum(), area, 1e-13);
    EXPECT_NEAR(neumann_load(*space, FacetSelection::wall, up).sum(), -area, 1e-13);
  }
}

}  // namespace
}  // namespace sloshfem
