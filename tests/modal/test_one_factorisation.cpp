// One factorisation per analysis: the sloshing modes through the pinned-Neumann factor (Lanczos
// at sigma = 0 on W, the factor the alpha/beta solves reuse) are the modes of the shifted route
// (its own factorisation of A - sigma B) to 1e-10, and the pipeline factorises once.
#include <gtest/gtest.h>

#include <cmath>

#include "fem/neumann.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {
namespace {

TankAnalysis meshed(ShapeKind kind, double size) {
  TankAnalysis a;
  a.problem.source_file = "one factorisation";
  a.problem.shape.kind = kind;
  a.problem.shape.radius = 1.0;
  a.problem.shape.length = 1.5;
  a.problem.shape.size = Eigen::Vector3d(1.3, 0.7, 1.0);
  a.problem.fill = {false, 0.6};
  a.problem.mesh.size = size;
  a.problem.mesh.graded = false;
  a.problem.modes = 8;
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  return a;
}

// Orthogonal projector onto the M_G-span of columns [begin, end) of zeta.
Eigen::MatrixXd span_projector(const Eigen::MatrixXd& zeta, const Eigen::SparseMatrix<double>& M_G, Eigen::Index begin,
                               Eigen::Index end) {
  const Eigen::MatrixXd Z = zeta.middleCols(begin, end - begin);
  return Z * (Z.transpose() * (M_G * Z)).inverse() * Z.transpose() * M_G;
}

void expect_same_modes(ShapeKind kind) {
  const TankAnalysis a = meshed(kind, 0.15);
  SloshModeOptions options;
  options.count = a.problem.modes;
  options.method = SloshModeOptions::Method::shift_invert;
  const SloshModes shifted = solve_sloshing_modes(a.A, a.B, a.space.surface_nodes, a.space.nodes, options);
  const NeumannSolver solver(a.space, a.A, PinnedStiffnessFactor::Ordering::free);
  SloshModeSummary summary;
  const SloshModes pinned =
      solve_sloshing_modes(solver.factor(), a.A, a.B, a.space.surface_nodes, a.space.nodes, options, &summary);
  ASSERT_EQ(pinned.lambda.size(), shifted.lambda.size());
  EXPECT_LT(summary.max_relative_residual, 1e-8);
  for (Eigen::Index n = 0; n < pinned.lambda.size(); ++n)
    EXPECT_NEAR(pinned.lambda(n) / shifted.lambda(n), 1.0, 1e-10) << "mode " << n + 1;
  EXPECT_EQ(pinned.group, shifted.group);
  // Groups span the same space; members are aligned the same way, so the shapes agree too.
  for (Eigen::Index begin = 0; begin < pinned.lambda.size();) {
    Eigen::Index end = begin + 1;
    while (end < pinned.lambda.size() && pinned.group(end) == pinned.group(begin)) ++end;
    const Eigen::MatrixXd P = span_projector(pinned.zeta, a.M_G, begin, end);
    const Eigen::MatrixXd Q = span_projector(shifted.zeta, a.M_G, begin, end);
    EXPECT_LT((P - Q).cwiseAbs().maxCoeff(), 1e-8) << "group starting at mode " << begin + 1;
    begin = end;
  }
  Eigen::MatrixXd positions(a.space.surface_nodes.size(), 3);
  for (Eigen::Index k = 0; k < positions.rows(); ++k) positions.row(k) = a.space.nodes.row(a.space.surface_nodes[k]);
  const ModalQuantities qp = modal_quantities(pinned, positions, a.M_G, 1000.0, 9.81);
  const ModalQuantities qs = modal_quantities(shifted, positions, a.M_G, 1000.0, 9.81);
  const double liquid_mass = 1000.0 * qs.slosh_mass.sum();
  EXPECT_LT((qp.slosh_mass - qs.slosh_mass).cwiseAbs().maxCoeff(), 1e-10 * liquid_mass);
}

TEST(OneFactorisation, PinnedRouteGivesTheShiftedRouteModesOnACylinder) { expect_same_modes(ShapeKind::cylinder); }

TEST(OneFactorisation, PinnedRouteGivesTheShiftedRouteModesOnABox) { expect_same_modes(ShapeKind::box); }

TEST(OneFactorisation, TheCouplingStageReusesTheModesFactorisation) {
  TankAnalysis a = meshed(ShapeKind::cylinder, 0.2);
  run_modes_stage(a, {});
  ASSERT_TRUE(a.neumann);
  const NeumannSolver* modes_solver = a.neumann.get();
  run_coupling_stage(a, {});
  EXPECT_EQ(a.neumann.get(), modes_solver);
  EXPECT_LT(a.stokes_zhukovsky.residuals.translation_momentum, 1e-10);
  EXPECT_LT(a.stokes_zhukovsky.residuals.rotation_moment, 1e-10);
}

}  // namespace
}  // namespace sloshfem
