// Interior damping on the 3-D path at re-entrant edges: int |grad grad u|^2 diverges at a baffle's
// rim (u ~ rho^mu, mu < 1), so there the interior term is Lamb's deep-water estimate, as on the
// meridian path; a tank without re-entrant edges keeps the FE Hessian integral.
// ctest label: slow
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem {
namespace {

// Upright cylinder R = 1, 1.5 long, filled to 1.2, water viscosity, P2 on a uniform mesh; with a
// ring baffle 0.15 below the surface, 0.2 wide and 0.06 thick when `baffle`.
TankAnalysis baffled_cylinder(bool baffle) {
  TankAnalysis a;
  a.problem.source_file = "test";
  a.problem.method = AnalysisMethod::three_d;
  a.problem.shape.kind = ShapeKind::cylinder;
  a.problem.shape.radius = 1.0;
  a.problem.shape.length = 1.5;
  a.problem.fill = FillSpec{false, 1.2};
  a.problem.kinematic_viscosity = 1e-6;
  a.problem.mesh.size = 0.4;
  a.problem.mesh.graded = false;
  a.problem.modes = 2;
  if (baffle) {
    Internal ring;
    ring.kind = InternalKind::ring_baffle;
    ring.inner_radius = 0.8;
    ring.outer_radius = std::numeric_limits<double>::infinity();
    ring.bottom = 1.02;
    ring.top = 1.08;
    a.problem.internals.push_back(ring);
  }
  a.estimate_errors = false;
  run_analysis(a, Stage::modes);
  return a;
}

// Before the fallback the baffled tank's interior term was the FE Hessian integral, which grows
// without bound as the mesh is refined towards the rim.
TEST(Damping3d, ReentrantBaffleRimFallsBackToLambsInteriorTerm) {
  const TankAnalysis a = baffled_cylinder(true);
  ASSERT_GT(a.mesh_summary.singular_edges, 0);
  EXPECT_LT(a.mesh_summary.smallest_singular_exponent, 1.0);
  ASSERT_TRUE(a.damping.has_value());
  ASSERT_FALSE(a.damping->modes.empty());
  for (const auto& d : a.damping->modes) {
    EXPECT_EQ(d.interior_method, "lamb_deep_water");
    EXPECT_GT(d.zeta_interior, 0.0);
    EXPECT_TRUE(std::isfinite(d.zeta));
  }
}

TEST(Damping3d, SmoothCylinderKeepsTheFeHessian) {
  const TankAnalysis a = baffled_cylinder(false);
  // The bottom rim (90 degrees, exponent 2) may be felt, but no edge is re-entrant.
  EXPECT_GE(a.mesh_summary.smallest_singular_exponent, 1.0);
  ASSERT_TRUE(a.damping.has_value());
  for (const auto& d : a.damping->modes) EXPECT_EQ(d.interior_method, "fe_hessian");
}

}  // namespace
}  // namespace sloshfem
