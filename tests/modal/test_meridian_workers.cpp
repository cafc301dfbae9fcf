// ctest label: slow
// The meridian eigen-solves on two workers (two azimuthal numbers at once, each worker with
// factors of its own) give the modes of one worker: the same families, eigenvalues and potentials
// to round-off, the same count of factorisations, for the search and for the order-raised
// families of the estimate. The search keeps the lowest modes although it computes potentials only
// below its running threshold.
#include <gtest/gtest.h>

#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "modal/axisymmetric_modes.hpp"

namespace sloshfem {
namespace {

const MeridianMesh& sphere_section() {
  static const TankAnalysis a = [] {
    TankAnalysis t;
    t.problem.source_file = "workers";
    t.problem.shape.kind = ShapeKind::sphere;
    t.problem.shape.radius = 1.0;
    t.problem.fill = {false, 1.75};
    t.problem.mesh = MeshOptions{0.0, 3, true, true, 0.0, 1e-5};
    t.problem.modes = 24;
    t.problem.method = AnalysisMethod::axisymmetric;
    t.picture_mesh = false;
    run_analysis(t, Stage::mesh);
    return t;
  }();
  return a.meridian->mesh;
}

void expect_same(const MeridianModes& one, const MeridianModes& two) {
  ASSERT_EQ(one.lambda.size(), two.lambda.size());
  EXPECT_EQ(one.m, two.m);
  EXPECT_EQ(one.radial_index, two.radial_index);
  EXPECT_EQ(one.operator_applications, two.operator_applications);
  for (Eigen::Index k = 0; k < one.lambda.size(); ++k) {
    EXPECT_NEAR(two.lambda[k], one.lambda[k], 1e-13 * one.lambda[k]) << k;
    EXPECT_LT((two.u.col(k) - one.u.col(k)).cwiseAbs().maxCoeff(), 1e-10 * one.u.col(k).cwiseAbs().maxCoeff()) << k;
  }
  ASSERT_EQ(one.m1_solutions.cols(), two.m1_solutions.cols());
  if (one.m1_solutions.size() > 0) {
    EXPECT_LT((two.m1_solutions - one.m1_solutions).cwiseAbs().maxCoeff(),
              1e-10 * one.m1_solutions.cwiseAbs().maxCoeff());
  }
}

TEST(MeridianWorkers, TwoWorkersGiveTheModesOfOne) {
  const MeridianMesh& mesh = sphere_section();
  MeridianModeOptions options;
  options.count = 24;
  options.m1_loads = Eigen::MatrixXd::Ones(mesh.nodes.rows(), 2);
  options.threads = 1;
  const MeridianModes one = solve_meridian_modes(mesh, options);
  options.threads = 2;
  const MeridianModes two = solve_meridian_modes(mesh, options);
  expect_same(one, two);
  EXPECT_GE(three_d_mode_count(one), options.count);
  // The search stops at the first m whose lowest eigenvalue is above the count-th 3-D one: one
  // factorisation per azimuthal number up to it (that one included), the m + 1 solved beside it
  // not counted.
  EXPECT_EQ(one.operator_applications, one.m.maxCoeff() + 2);
  EXPECT_LT(one.max_relative_residual, 1e-8);
  // The modes kept are the lowest ones: those of a search for more modes begin with them.
  options.count = 40;
  const MeridianModes more = solve_meridian_modes(mesh, options);
  ASSERT_GT(more.lambda.size(), one.lambda.size());
  EXPECT_EQ(more.m.head(one.m.size()), one.m);
  EXPECT_EQ(more.radial_index.head(one.m.size()), one.radial_index);
  for (Eigen::Index k = 0; k < one.lambda.size(); ++k)
    EXPECT_NEAR(more.lambda[k], one.lambda[k], 1e-13 * one.lambda[k]) << k;

  const MeridianModes families_one = solve_meridian_families(mesh, one, options.m1_loads, 1);
  const MeridianModes families_two = solve_meridian_families(mesh, one, options.m1_loads, 2);
  expect_same(families_one, families_two);
  // The same mesh gives the search's own eigenvalues back.
  for (Eigen::Index k = 0; k < one.lambda.size(); ++k)
    EXPECT_NEAR(families_one.lambda[k], one.lambda[k], 1e-12 * one.lambda[k]) << k;
}

}  // namespace
}  // namespace sloshfem
