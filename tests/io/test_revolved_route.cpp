// The 3-D route on a ring-baffled cylinder (io/pipeline/route_3d_revolved.hpp): with order auto it
// revolves the meridian mesh into P3 tetrahedra, and its eigenvalues are within the request of the
// meridian path's. On CGAL's isotropic mesh (main 99372b7, `sloshfem modes --method 3d`, the same
// ring, 4 modes at 1e-3) the first pair erred by 1.05e-3 with 172,549 dofs (65.7 s CPU); revolved
// over 8 sectors: 1.6e-5 and 2.1e-4 with 75,524 dofs (6.2 s CPU). Its estimate holds (estimate /
// true error in [1/3, 3]) and is trusted: the section's part is found on the section alone and the
// sectors' part against the partner. Before (acc74d5) the partner was 1.5 times coarser in
// sectors and in sizes that left the rims' error nearly unchanged; the estimates read 0.03 of the
// section-dominated errors and were flagged not trusted.
// ctest label: slow
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "io/pipeline/pipeline.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

TEST(RevolvedRoute, ARingBaffleOnThe3dPathIsWithinTheRequestAndItsEstimateHolds) {
  constexpr double kAccuracy = 1e-3;
  TankProblem problem;
  problem.source_file = "test:ring";
  problem.shape = test_support::cylinder(1.0, 2.0);
  problem.fill = {false, 1.2};
  problem.internals.push_back(test_support::ring_baffle(1.2, 0.15, 0.3, 0.02));
  problem.mesh = MeshOptions{};
  problem.mesh.size = 0.0;
  problem.mesh.graded = true;
  problem.mesh.order = 0;
  problem.mesh.accuracy = kAccuracy;
  problem.modes = 4;
  problem.method = AnalysisMethod::three_d;
  TankAnalysis a;
  a.problem = problem;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  EXPECT_GT(a.revolved_sectors, 0) << "the ring's 3-D mesh is not the revolved meridian mesh";
  EXPECT_EQ(a.space.order, 3);
  TankAnalysis reference;
  reference.problem = problem;
  reference.problem.method = AnalysisMethod::axisymmetric;
  reference.problem.mesh.accuracy = 1e-8;
  reference.picture_mesh = false;
  run_analysis(reference, Stage::modes);
  ASSERT_GE(a.modes.lambda.size(), problem.modes);
  ASSERT_GE(reference.modes.lambda.size(), problem.modes);
  ASSERT_EQ(a.lambda_error_estimate.size(), a.modes.lambda.size());
  for (int n = 0; n < problem.modes; ++n) {
    const double error = a.modes.lambda[n] / reference.modes.lambda[n] - 1.0;
    std::printf("mode %d: %d sectors, %ld dofs, error %+.2e, estimate %.2e\n", n + 1, a.revolved_sectors,
                long(a.space.nodes.rows()), error, a.lambda_error_estimate[n]);
    EXPECT_LT(std::abs(error), kAccuracy) << "mode " << n + 1;
    EXPECT_TRUE(a.lambda_error_trusted[std::size_t(n)]) << "mode " << n + 1 << ": " << a.lambda_error_note;
    // Errors at the reference's level have no effectivity to check.
    if (std::abs(error) > 1e-7) {
      EXPECT_GT(a.lambda_error_estimate[n] / std::abs(error), 1.0 / 3.0) << "mode " << n + 1;
      EXPECT_LT(a.lambda_error_estimate[n] / std::abs(error), 3.0) << "mode " << n + 1;
    }
  }
  EXPECT_EQ(a.lambda_error_note.find("not trusted"), std::string::npos) << a.lambda_error_note;
}
