// Quadrature rules, basis functions and FeSpace construction (P1, P2, curved P2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "fem/errors.hpp"
#include "fem/fe_space.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

double factorial(int n) { return std::tgamma(n + 1.0); }

// Max relative error of the rule on all monomials of total degree <= degree.
double tetrahedron_rule_error(const QuadratureRule& rule, int degree) {
  double worst = 0.0;
  for (int i = 0; i <= degree; ++i)
    for (int j = 0; i + j <= degree; ++j)
      for (int k = 0; i + j + k <= degree; ++k) {
        const double exact = factorial(i) * factorial(j) * factorial(k) / factorial(i + j + k + 3);
        double sum = 0.0;
        for (Eigen::Index q = 0; q < rule.points.rows(); ++q)
          sum += rule.weights(q) * std::pow(rule.points(q, 0), i) * std::pow(rule.points(q, 1), j) *
                 std::pow(rule.points(q, 2), k);
        worst = std::max(worst, std::abs(sum - exact) / exact);
      }
  return worst;
}

double triangle_rule_error(const QuadratureRule& rule, int degree) {
  double worst = 0.0;
  for (int i = 0; i <= degree; ++i)
    for (int j = 0; i + j <= degree; ++j) {
      const double exact = factorial(i) * factorial(j) / factorial(i + j + 2);
      double sum = 0.0;
      for (Eigen::Index q = 0; q < rule.points.rows(); ++q)
        sum += rule.weights(q) * std::pow(rule.points(q, 0), i) * std::pow(rule.points(q, 1), j);
      worst = std::max(worst, std::abs(sum - exact) / exact);
    }
  return worst;
}

TEST(FemQuadrature, RulesAreExactToTheirDegree) {
  EXPECT_LT(tetrahedron_rule_error(straight_tetrahedron_rule(), 2), 1e-14);
  EXPECT_EQ(curved_tetrahedron_rule().points.rows(), 64);
  EXPECT_EQ(curved_tetrahedron_rule().degree, 7);
  EXPECT_LT(tetrahedron_rule_error(curved_tetrahedron_rule(), 7), 1e-13);
  EXPECT_GT(tetrahedron_rule_error(curved_tetrahedron_rule(), 8), 1e-8);  // degree 7 is sharp
  EXPECT_EQ(facet_rule().degree, 9);
  EXPECT_LT(triangle_rule_error(facet_rule(), 9), 1e-13);
  EXPECT_LT(triangle_rule_error(gauss_jacobi_triangle(2), 3), 1e-14);
  for (Eigen::Index q = 0; q < curved_tetrahedron_rule().points.rows(); ++q) {
    const Eigen::RowVector3d p = curved_tetrahedron_rule().points.row(q);
    EXPECT_TRUE(p.minCoeff() > 0.0 && p.sum() < 1.0);
  }
}

TEST(FemBasis, P2IsANodalPartitionOfUnityWithConsistentGradients) {
  // Reference nodes in local order: vertices, then edges 01, 12, 20, 03, 13, 23.
  Eigen::Matrix<double, 10, 3> xi;
  xi << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5, 0, 0, 0.5, 0.5, 0, 0, 0.5, 0, 0, 0, 0.5, 0.5, 0, 0.5, 0, 0.5, 0.5;
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (int a = 0; a < 10; ++a) {
    tetrahedron_basis(2, xi.row(a).transpose(), N, dN);
    EXPECT_LT((N - Eigen::VectorXd::Unit(10, a)).norm(), 1e-15);
    EXPECT_LT(dN.colwise().sum().norm(), 1e-14);
  }
  const Eigen::Vector3d p(0.2, 0.3, 0.1), h(1e-6, 0, 0);
  Eigen::VectorXd Np, Nm;
  Eigen::MatrixXd unused;
  tetrahedron_basis(2, p, N, dN);
  tetrahedron_basis(2, p + h, Np, unused);
  tetrahedron_basis(2, p - h, Nm, unused);
  EXPECT_LT(((Np - Nm) / 2e-6 - dN.col(0)).norm(), 1e-8);
  triangle_basis(2, Eigen::Vector2d(0.5, 0.0), N, dN);
  EXPECT_LT((N - Eigen::VectorXd::Unit(6, 3)).norm(), 1e-15);
}

TEST(FemSpace, P1AndP2OnTheBox) {
  const int n1 = 3, n2 = 2, n3 = 2;
  const LiquidMesh mesh = test::box_mesh(1.0, 0.8, 0.5, n1, n2, n3);
  const FeSpace p1 = build_fe_space(mesh, 1, nullptr);
  EXPECT_EQ(p1.nodes.rows(), mesh.vertices.rows());
  EXPECT_EQ(p1.elements.cols(), 4);
  EXPECT_EQ(p1.surface_nodes.size(), (n1 + 1) * (n2 + 1));
  EXPECT_FALSE(p1.curved);

  // The Kuhn edges (cube edges, one diagonal per face, one per cube) put the P2 nodes on the half grid.
  const FeSpace p2 = build_fe_space(mesh, 2, nullptr);
  EXPECT_EQ(p2.nodes.rows(), (2 * n1 + 1) * (2 * n2 + 1) * (2 * n3 + 1));
  EXPECT_EQ(p2.elements.cols(), 10);
  EXPECT_EQ(p2.boundary_facets.cols(), 6);
  EXPECT_EQ(p2.surface_nodes.size(), (2 * n1 + 1) * (2 * n2 + 1));
  EXPECT_TRUE(std::is_sorted(p2.surface_nodes.data(), p2.surface_nodes.data() + p2.surface_nodes.size()));
  for (Eigen::Index k = 0; k < p2.surface_nodes.size(); ++k) EXPECT_DOUBLE_EQ(p2.nodes(p2.surface_nodes(k), 2), 0.5);
  constexpr int kEdges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  for (Eigen::Index t = 0; t < p2.elements.rows(); ++t)
    for (int e = 0; e < 6; ++e) {
      const Eigen::RowVector3d mid =
          0.5 * (p2.nodes.row(p2.elements(t, kEdges[e][0])) + p2.nodes.row(p2.elements(t, kEdges[e][1])));
      EXPECT_LT((p2.nodes.row(p2.elements(t, 4 + e)) - mid).norm(), 1e-15);
    }
  EXPECT_THROW(build_fe_space(mesh, 4, nullptr), std::invalid_argument);
}

TEST(FemSpace, CurvedCylinderPutsWallMidEdgeNodesOnTheExactWall) {
  const double R = 1.0, H = 0.8;
  const int rings = 3, layers = 2;
  const LiquidMesh mesh = test::cylinder_mesh(R, H, rings, layers);
  const test::ExactCylinder cylinder(R, 2.0 * H);
  const FeSpace space = build_fe_space(mesh, 2, &cylinder);
  EXPECT_TRUE(space.curved);
  const long curved_elements = std::count(space.element_curved.begin(), space.element_curved.end(), 1);
  EXPECT_GT(curved_elements, 0);
  EXPECT_LT(curved_elements, space.elements.rows());

  const int nv = static_cast<int>(mesh.vertices.rows());
  int on_side = 0;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f)
    for (int e = 3; e < 6; ++e) {
      const Eigen::Vector3d x = space.nodes.row(space.boundary_facets(f, e));
      if (space.facet_tags(f) == static_cast<int>(BoundaryTag::free_surface)) {
        EXPECT_DOUBLE_EQ(x(2), H);  // Gamma0 stays flat
      } else if (x(2) > 0.0) {
        EXPECT_NEAR(x.head<2>().norm(), R, 1e-14);  // side wall, top rim included
        ++on_side;
      }
    }
  EXPECT_GT(on_side, 0);
  // The rims (bottom: wall edge on the sharp edge; top: Gamma0 boundary, moved inside the plane)
  // carry 6 * rings mid-edge nodes each; inside Gamma0 and the bottom, edges stay straight.
  int bottom_rim = 0, top_rim = 0;
  for (Eigen::Index i = nv; i < space.nodes.rows(); ++i) {
    const double r = space.nodes.row(i).head<2>().norm(), z = space.nodes(i, 2);
    EXPECT_GE(z, 0.0);
    if (std::abs(r - R) < 1e-14) {
      bottom_rim += z == 0.0;
      top_rim += z == H;
    }
  }
  EXPECT_EQ(bottom_rim, 6 * rings);
  EXPECT_EQ(top_rim, 6 * rings);
  const auto curved_facets = std::count(space.facet_curved.begin(), space.facet_curved.end(), 1);
  EXPECT_GT(curved_facets, 0);
}

TEST(FemSpace, SlantedWallRimNodesStayInThePlaneOnTheExactWall) {
  // Frustum widening upwards: the nearest wall point of a rim chord midpoint lies above the
  // plane, so the rim node needs the in-plane Newton steps.
  const double R0 = 1.0, slope = 0.4, H = 0.8;
  const int rings = 3;
  const test::ExactFrustum frustum(R0, slope, 2.0 * H);
  const FeSpace space = build_fe_space(test::frustum_mesh(R0, slope, H, rings, 2), 2, &frustum);
  int rim = 0;
  for (Eigen::Index k = 0; k < space.surface_nodes.size(); ++k) {
    const Eigen::Vector3d x = space.nodes.row(space.surface_nodes(k));
    EXPECT_DOUBLE_EQ(x(2), H);
    if (std::abs(x.head<2>().norm() - frustum.radius(H)) < 1e-9) ++rim;
  }
  EXPECT_EQ(rim, 2 * 6 * rings);  // rim vertices and rim mid-edge nodes
  for (Eigen::Index i = 0; i < space.nodes.rows(); ++i) EXPECT_LT(frustum.implicit(space.nodes.row(i).transpose()), 1e-9);
}

// A wall (radius 3) far outside the mesh (radius 1): moving mid-edge nodes there folds the elements.
class InflatedCylinder : public test::ExactCylinder {
 public:
  using test::ExactCylinder::ExactCylinder;
  Eigen::Vector3d project_to_wall(const Eigen::Vector3d& x) const override {
    const Eigen::Vector2d radial = x.head<2>().normalized();
    return {3.0 * radial(0), 3.0 * radial(1), x(2)};
  }
};

// Wall nodes pushed out to radius 3 from a coarse radius-1 mesh folded its elements, and
// build_fe_space threw "curved element ... has a non-positive Jacobian determinant" (so did
// `modes data/tanks/sphere.yaml --fill-fraction 0.9 --size 0.5 --method 3d`, exit 3). The
// moved nodes of folded elements are now pulled back towards their chords until none folds.
TEST(FemSpace, FoldingWallNodesArePulledBackUntilNoElementFolds) {
  const LiquidMesh mesh = test::cylinder_mesh(1.0, 1.0, 2, 2);
  const InflatedCylinder wall(1.0, 2.0);
  const FeSpace space = build_fe_space(mesh, 2, &wall);
  EXPECT_GT(space.partially_curved_edges, 0);
  EXPECT_TRUE(space.curved);
  const QuadratureRule& rule = curved_tetrahedron_rule();
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  double smallest = 1e300;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    Eigen::Matrix<double, 10, 3> X;
    for (int a = 0; a < 10; ++a) X.row(a) = space.nodes.row(space.elements(t, a));
    for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
      tetrahedron_basis(2, rule.points.row(q).transpose(), N, dN);
      smallest = std::min(smallest, (X.transpose() * dN).determinant());
    }
  }
  EXPECT_GT(smallest, 0.0);
  // Gamma0 stays in its plane z = 1.
  for (Eigen::Index i = 0; i < space.surface_nodes.size(); ++i)
    EXPECT_NEAR(space.nodes(space.surface_nodes(i), 2), 1.0, 1e-12);
  // The exact-wall cylinder needs no pulling back.
  const test::ExactCylinder exact(1.0, 2.0);
  EXPECT_EQ(build_fe_space(mesh, 2, &exact).partially_curved_edges, 0);
}

TEST(FemSpace, InconsistentMeshIsAnArgumentError) {
  LiquidMesh mesh = test::box_mesh(1.0, 1.0, 1.0, 1, 1, 1);
  mesh.facet_tags(0) = 7;
  EXPECT_THROW(build_fe_space(mesh, 1, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace sloshfem
