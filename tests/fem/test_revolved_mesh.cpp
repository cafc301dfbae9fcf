// The revolved meridian mesh as a 3-D FE space (fem/revolved_mesh.hpp): a ring-baffled cylinder's
// graded meridian mesh revolved into curved P3 tetrahedra is conforming (the patch test: the
// stiffness of a linear field vanishes at every node off the boundary), positive (Jacobians),
// encloses the exact volume and Gamma0 area (the third nodes' radius factor makes each sector's
// cubic arc enclose the exact sector; without it the volume errs by about 1e-5 at 8 sectors, and
// the eigenvalues converge like dtheta^4), and keeps Gamma0 planar.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "fem/assembly.hpp"
#include "fem/revolved_mesh.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "modal/sloshing_modes.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

namespace {

constexpr double kFill = 1.2, kDepth = 0.15, kWidth = 0.3, kThickness = 0.02;

// The meridian analysis of the ring-baffled cylinder R = 1 up to its mesh stage (order 3).
TankAnalysis meridian_of_ring(double accuracy, int modes) {
  TankAnalysis a;
  a.problem.source_file = "test:ring";
  a.problem.shape = test_support::cylinder(1.0, 2.0);
  a.problem.fill = {false, kFill};
  a.problem.internals.push_back(test_support::ring_baffle(kFill, kDepth, kWidth, kThickness));
  a.problem.method = AnalysisMethod::axisymmetric;
  a.problem.mesh = MeshOptions{};
  a.problem.mesh.order = 3;
  a.problem.mesh.accuracy = accuracy;
  a.problem.modes = modes;
  a.picture_mesh = false;
  return a;
}

// Volume of the curved elements and area of the free-surface facets.
std::pair<double, double> volume_and_surface_area(const FeSpace& space) {
  const QuadratureRule& rule = curved_tetrahedron_rule(space.order);
  Eigen::VectorXd N;
  Eigen::MatrixXd dN, X(space.elements.cols(), 3);
  double volume = 0.0;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    for (Eigen::Index k = 0; k < space.elements.cols(); ++k) X.row(k) = space.nodes.row(space.elements(t, k));
    for (Eigen::Index q = 0; q < rule.points.rows(); ++q) {
      tetrahedron_basis(space.order, rule.points.row(q).transpose(), N, dN);
      volume += rule.weights[q] * (X.transpose() * dN).determinant();
    }
  }
  const QuadratureRule& facets = facet_rule(space.order);
  double area = 0.0;
  Eigen::MatrixXd Y(space.boundary_facets.cols(), 3);
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f) {
    if (space.facet_tags[f] != int(BoundaryTag::free_surface)) continue;
    for (Eigen::Index k = 0; k < space.boundary_facets.cols(); ++k) Y.row(k) = space.nodes.row(space.boundary_facets(f, k));
    for (Eigen::Index q = 0; q < facets.points.rows(); ++q) {
      triangle_basis(space.order, facets.points.row(q).transpose(), N, dN);
      const Eigen::Matrix<double, 3, 2> J = Y.transpose() * dN;
      area += facets.weights[q] * J.col(0).cross(J.col(1)).norm();
    }
  }
  return {volume, area};
}

}  // namespace

TEST(RevolvedMesh, ARingTankIsConformingPositiveAndEnclosesTheExactVolume) {
  TankAnalysis a = meridian_of_ring(1e-2, 4);
  run_analysis(a, Stage::mesh);
  const double exact_volume = std::numbers::pi * (kFill - kThickness * (1.0 - std::pow(1.0 - kWidth, 2)));
  for (const int sectors : {6, 9}) {
    const RevolvedSpace r = revolved_fe_space(a.meridian->mesh, a.plane, sectors, 3);
    const FeSpace& s = r.space;
    EXPECT_GT(r.min_jacobian_ratio, 0.1) << sectors;
    // Patch test: a linear field is in the space, so its stiffness rows vanish off the boundary.
    std::set<int> boundary;
    for (Eigen::Index f = 0; f < s.boundary_facets.rows(); ++f)
      for (Eigen::Index k = 0; k < s.boundary_facets.cols(); ++k) boundary.insert(s.boundary_facets(f, k));
    const Eigen::SparseMatrix<double> A = stiffness_matrix(s);
    const Eigen::MatrixXd AX = A * s.nodes;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < s.nodes.rows(); ++i)
      if (!boundary.count(int(i))) worst = std::max(worst, AX.row(i).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-11) << sectors << " sectors: linear fields do not pass the patch test";
    for (Eigen::Index k = 0; k < s.surface_nodes.size(); ++k)
      EXPECT_NEAR(s.nodes(s.surface_nodes[k], 2), kFill, 1e-14);
    const auto [volume, area] = volume_and_surface_area(s);
    const double error = std::abs(volume / exact_volume - 1.0);
    std::printf("%d sectors: %ld dofs, volume error %.2e, Gamma0 area error %.2e, min det ratio %.3f\n", sectors,
                long(s.nodes.rows()), error, std::abs(area / std::numbers::pi - 1.0), r.min_jacobian_ratio);
    EXPECT_LT(std::abs(area / std::numbers::pi - 1.0), 1e-11) << sectors;
    EXPECT_LT(error, 1e-11) << sectors;
  }
}
