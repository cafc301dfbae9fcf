// Cubic (P3) Lagrange spaces: the reference basis, exact stiffness of cubic fields on straight
// meshes, and the isoparametric P3 cylinder (wall nodes on the exact wall up to the O(h^4)
// mean-offset shift, Gamma0 planar, volume and free-surface area converging like h^6).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "fem/assembly.hpp"
#include "fem/fe_space.hpp"
#include "fem/reference_tables.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

// Reference coordinates of the 20 local P3 nodes in the fe_space.hpp order.
Eigen::MatrixX3d p3_reference_nodes() {
  const Eigen::Vector3d v[4] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                Eigen::Vector3d::UnitZ()};
  Eigen::MatrixX3d X(20, 3);
  for (int i = 0; i < 4; ++i) X.row(i) = v[i].transpose();
  for (int e = 0; e < 6; ++e)
    for (int j = 0; j < 2; ++j) {
      const double s = (j + 1) / 3.0;
      X.row(4 + 2 * e + j) = ((1.0 - s) * v[kTetEdges[e][0]] + s * v[kTetEdges[e][1]]).transpose();
    }
  for (int f = 0; f < 4; ++f)
    X.row(16 + f) = ((v[kTetFaces[f][0]] + v[kTetFaces[f][1]] + v[kTetFaces[f][2]]) / 3.0).transpose();
  return X;
}

double cubic(const Eigen::Vector3d& x) {
  return x(0) * x(0) * x(0) - 2.0 * x(0) * x(1) * x(2) + x(1) * x(1) * x(2) + 0.5 * x(2) * x(2) * x(2) - x(1) + 0.3;
}
Eigen::Vector3d cubic_gradient(const Eigen::Vector3d& x) {
  return {3.0 * x(0) * x(0) - 2.0 * x(1) * x(2), -2.0 * x(0) * x(2) + 2.0 * x(1) * x(2) - 1.0,
          -2.0 * x(0) * x(1) + x(1) * x(1) + 1.5 * x(2) * x(2)};
}

Eigen::VectorXd interpolate(const FeSpace& space, double (*f)(const Eigen::Vector3d&)) {
  Eigen::VectorXd u(space.nodes.rows());
  for (Eigen::Index i = 0; i < u.size(); ++i) u(i) = f(space.nodes.row(i).transpose());
  return u;
}

TEST(FemP3, BasisIsNodalPartitionOfUnityAndReproducesCubics) {
  const Eigen::MatrixX3d X = p3_reference_nodes();
  Eigen::VectorXd N, Np, Nm;
  Eigen::MatrixXd dN, unused;
  for (int a = 0; a < 20; ++a) {
    tetrahedron_basis(3, X.row(a).transpose(), N, dN);
    ASSERT_EQ(N.size(), 20);
    for (int b = 0; b < 20; ++b) EXPECT_NEAR(N(b), a == b ? 1.0 : 0.0, 1e-14) << a << " " << b;
  }
  const Eigen::Vector3d p(0.21, 0.17, 0.33);
  tetrahedron_basis(3, p, N, dN);
  EXPECT_NEAR(N.sum(), 1.0, 1e-14);
  EXPECT_LT(dN.colwise().sum().norm(), 1e-13);
  // Interpolating a cubic at the nodes reproduces it and its gradient anywhere in the element.
  Eigen::VectorXd u(20);
  for (int a = 0; a < 20; ++a) u(a) = cubic(X.row(a).transpose());
  EXPECT_NEAR(N.dot(u), cubic(p), 1e-14);
  EXPECT_LT((dN.transpose() * u - cubic_gradient(p)).norm(), 1e-13);
  // Gradients against central differences.
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d h = 1e-6 * Eigen::Vector3d::Unit(k);
    tetrahedron_basis(3, p + h, Np, unused);
    tetrahedron_basis(3, p - h, Nm, unused);
    EXPECT_LT(((Np - Nm) / 2e-6 - dN.col(k)).cwiseAbs().maxCoeff(), 1e-8);
  }
  // The triangle is the order-3 Lagrange triangle of reference_tables.hpp, node for node.
  const Eigen::MatrixX2d T = lagrange_triangle_points(3);
  Eigen::VectorXd L;
  Eigen::MatrixXd dL;
  const Eigen::Vector2d uv(0.3, 0.45);
  triangle_basis(3, uv, N, dN);
  lagrange_triangle_basis(3, uv, L, dL);
  ASSERT_EQ(N.size(), 10);
  EXPECT_LT((N - L).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((dN - dL).cwiseAbs().maxCoeff(), 1e-12);
  for (int a = 0; a < 10; ++a) {
    triangle_basis(3, T.row(a).transpose(), N, dN);
    EXPECT_NEAR(N(a), 1.0, 1e-14);
    EXPECT_NEAR(N.cwiseAbs().sum(), 1.0, 1e-13);
  }
}

TEST(FemP3, StraightSpaceSharesNodesAndIntegratesCubicsExactly) {
  const double a = 1.0, b = 0.7, c = 0.4;
  const LiquidMesh mesh = test::box_mesh(a, b, c, 3, 2, 2);
  const FeSpace space = build_fe_space(mesh, 3, nullptr);
  ASSERT_EQ(space.elements.cols(), 20);
  ASSERT_EQ(space.boundary_facets.cols(), 10);
  // Every local node sits where the reference map puts it: shared edge and face nodes agree.
  const Eigen::MatrixX3d X = p3_reference_nodes();
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    const Eigen::RowVector3d x0 = space.nodes.row(space.elements(t, 0));
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = (space.nodes.row(space.elements(t, k + 1)) - x0).transpose();
    for (int n = 4; n < 20; ++n)
      EXPECT_LT((space.nodes.row(space.elements(t, n)) - x0 - (J * X.row(n).transpose()).transpose()).norm(), 1e-14);
  }
  // Exact integrals by a tensor Gauss-Legendre rule (degree 7 per direction).
  const auto rule = gauss_legendre_01(4);
  double energy = 0.0, integral = 0.0, top = 0.0;
  for (const auto& [x, wx] : rule)
    for (const auto& [y, wy] : rule) {
      top += wx * wy * a * b * cubic(Eigen::Vector3d(a * x, b * y, c));
      for (const auto& [z, wz] : rule) {
        const Eigen::Vector3d p(a * x, b * y, c * z);
        energy += wx * wy * wz * a * b * c * cubic_gradient(p).squaredNorm();
        integral += wx * wy * wz * a * b * c * cubic(p);
      }
    }
  const Eigen::VectorXd u = interpolate(space, cubic);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  EXPECT_NEAR(u.dot(A * u), energy, 1e-12 * energy);
  EXPECT_LT((A * Eigen::VectorXd::Ones(A.cols())).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(volume_weights(space).dot(u), integral, 1e-13);
  EXPECT_NEAR(surface_integral(space, u), top, 1e-13);
  EXPECT_NEAR(Eigen::MatrixXd(free_surface_mass(space)).sum(), a * b, 1e-13);
}

TEST(FemP3, CurvedCylinderHasWallNodesOnTheWallAndAPlanarFreeSurface) {
  const double R = 1.0, H = 0.8;
  const LiquidMesh mesh = test::cylinder_mesh(R, H, 3, 2);
  const test::ExactCylinder cylinder(R, 2.0 * H);
  const FeSpace space = build_fe_space(mesh, 3, &cylinder);
  EXPECT_TRUE(space.curved);
  EXPECT_EQ(space.partially_curved_edges, 0);
  // The wall nodes sit on the wall up to the shift that cancels the cubic's mean offset, O(h^4):
  // 1.2e-4 at 3 rings (h about 0.35).
  const double shift = 5e-4;
  int on_side = 0, rim = 0, face_nodes_on_side = 0;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f)
    for (int k = 3; k < 10; ++k) {
      const Eigen::Vector3d x = space.nodes.row(space.boundary_facets(f, k));
      const double r = x.head<2>().norm();
      if (space.facet_tags(f) == static_cast<int>(BoundaryTag::free_surface)) {
        EXPECT_NEAR(x(2), H, 1e-15);  // Gamma0 stays planar, face nodes included
        EXPECT_LE(r, R + shift);
        rim += std::abs(r - R) < shift;
      } else if (x(2) > 0.0) {
        EXPECT_NEAR(r, R, shift);  // side wall: edge and face nodes on the exact wall
        ++on_side;
        face_nodes_on_side += k == 9;
      } else {
        EXPECT_LE(r, R + shift);  // flat bottom
      }
    }
  EXPECT_GT(on_side, 0);
  EXPECT_GT(face_nodes_on_side, 0);
  EXPECT_EQ(rim, 2 * 6 * 3);  // two nodes on each of the 18 rim edges, each edge in one Gamma0 facet
  // The discrete volume approaches pi R^2 H far better than the polygonal one.
  const double exact = std::numbers::pi * R * R * H;
  const double polygon = 0.5 * 18 * std::sin(2.0 * std::numbers::pi / 18) * H;
  const double volume = volume_moments(space).volume;
  EXPECT_LT(std::abs(volume - exact), 0.02 * (exact - polygon));
  // Every curved element keeps a positive Jacobian (the assembly would throw otherwise).
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  EXPECT_LT((A * Eigen::VectorXd::Ones(A.cols())).cwiseAbs().maxCoeff(), 1e-11);
}

// Relative errors of the discrete volume and free-surface area of the P3 cylinder R = H = 1 with
// `rings` rings and layers.
std::pair<double, double> cylinder_volume_and_area_errors(int rings) {
  const test::ExactCylinder cylinder(1.0, 2.0);
  const FeSpace space = build_fe_space(test::cylinder_mesh(1.0, 1.0, rings, rings), 3, &cylinder);
  const double volume = volume_moments(space).volume;
  const double area = free_surface_mass(space).sum();
  return {std::abs(volume / std::numbers::pi - 1.0), std::abs(area / std::numbers::pi - 1.0)};
}

// The eigenvalue follows the enclosed volume, so the cubic wall's mean offset must vanish to
// higher order than its pointwise O(h^4) error. Before the mean-offset shift of the wall nodes
// the volume converged like h^4 (relative errors 1.0e-5, 7.2e-7 at 4 and 8 rings, ratio 14) and
// so did the free-surface area (4.4e-6, 2.7e-7).
TEST(FemP3, CurvedCylinderVolumeAndFreeSurfaceAreaConvergeLikeHToTheSixth) {
  const auto [v4, a4] = cylinder_volume_and_area_errors(4);
  const auto [v8, a8] = cylinder_volume_and_area_errors(8);
  std::printf("volume errors %.3e, %.3e; area errors %.3e, %.3e (4, 8 rings)\n", v4, v8, a4, a8);
  EXPECT_GT(v4 / v8, 40.0);
  EXPECT_LT(std::max(a4, a8), 1e-10);
}

}  // namespace
}  // namespace sloshfem
