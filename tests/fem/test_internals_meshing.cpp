// Thin internals mesh robustly (issue 16: "thin baffles down to 1/50 of the tank radius"; docs/geometry.md,
// "Meshing thin internals"): internals of thickness R/50 in an upright cylinder R = 1 at a coarse
// mesh.size all mesh and give finite, positive sloshing eigenvalues. Before the internals' size field,
// the first two rings below ended in "not a closed manifold surface" (exit 3); the two-ring example
// of docs/geometry.md, also a failure then, is left out for time (measured in the docs).
// ctest label: slow
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "fem/liquid_domain.hpp"
#include "fem/liquid_mesh.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/pipeline.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kThickness = 1.0 / 50.0;

Internal annulus(InternalKind kind, double z, double inner, double outer = kInf, double thickness = kThickness) {
  Internal in;
  in.kind = kind;
  in.inner_radius = inner;
  in.outer_radius = outer;
  in.bottom = z - 0.5 * thickness;
  in.top = z + 0.5 * thickness;
  return in;
}

struct Case {
  std::string name;
  double length, fill;
  std::vector<Internal> internals;
};

std::vector<Case> thin_cases() {
  Internal tube = annulus(InternalKind::tube, 0.0, 0.1 - kThickness, 0.1);
  tube.bottom = 0.2;
  tube.top = kInf;
  return {
      {"wide ring 0.15 R below the surface", 1.5, 1.2, {annulus(InternalKind::ring_baffle, 1.05, 0.65)}},
      {"ring 0.79 R above the bottom", 1.5, 1.2, {annulus(InternalKind::ring_baffle, 0.79, 0.8)}},
      {"narrow ring 2.2 R deep", 3.4, 3.0, {annulus(InternalKind::ring_baffle, 0.8, 0.9)}},
      {"ring crossing the free surface", 1.5, 1.005, {annulus(InternalKind::ring_baffle, 1.0, 0.7)}},
      {"solid disc", 1.5, 1.2, {annulus(InternalKind::disc, 0.6, 0.0, 0.5)}},
      {"central tube", 1.5, 1.2, {tube}},
  };
}

TEST(InternalsMeshing, ThinInternalsMeshAndGiveFiniteModes) {
  for (const Case& c : thin_cases()) {
    TankAnalysis a;
    a.problem.source_file = "test";
    a.problem.shape.kind = ShapeKind::cylinder;
    a.problem.shape.radius = 1.0;
    a.problem.shape.length = c.length;
    a.problem.internals = c.internals;
    a.problem.fill = FillSpec{false, c.fill};
    a.problem.mesh.size = 0.3;
    a.problem.mesh.graded = false;
    a.problem.mesh.order = 1;
    a.problem.modes = 3;
    a.problem.method = AnalysisMethod::three_d;  // the 3-D mesher of internals (auto takes rings to the meridian path)
    a.picture_mesh = false;
    try {
      run_analysis(a, Stage::modes);
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.name << ": " << e.what();
      continue;
    }
    std::printf("%-36s %6d tetrahedra, %.1f s meshing, lambda_1 = %.6f\n", c.name.c_str(), a.mesh_summary.tetrahedra,
                a.mesh_summary.seconds, a.quantities.lambda(0));
    ASSERT_EQ(a.quantities.lambda.size(), 3) << c.name;
    for (Eigen::Index k = 0; k < 3; ++k)
      EXPECT_TRUE(std::isfinite(a.quantities.lambda(k)) && a.quantities.lambda(k) > 0.0) << c.name << " mode " << k;
    EXPECT_EQ(a.mesh_summary.connected_components, 1) << c.name;
  }
}

// estimate_mesh counts the refinement near internals (docs/geometry.md, "Mesh estimate with
// internals"): within a factor 2 of the tetrahedra Mesh_3 makes, where it predicted 30 to 60 times too
// few before (622 against 19 696 for the disc, 620 against 6 235 for the ring).
TEST(InternalsMeshing, EstimateCountsTheRefinementNearInternals) {
  const std::vector<Case> cases = {
      {"solid disc R/50", 1.5, 1.2, {annulus(InternalKind::disc, 0.6, 0.0, 0.5)}},
      {"ring 0.08 R thick", 1.5, 1.2, {annulus(InternalKind::ring_baffle, 1.05, 0.8, kInf, 0.08)}},
  };
  for (const Case& c : cases) {
    TankProblem problem;
    problem.shape.kind = ShapeKind::cylinder;
    problem.shape.radius = 1.0;
    problem.shape.length = c.length;
    problem.internals = c.internals;
    problem.fill = FillSpec{false, c.fill};
    const auto geometry = tank_geometry(problem);
    const SurfacePlane plane = tank_free_surface(problem, *geometry);
    MeshingOptions options;
    options.size = 0.3;
    const MeshEstimate estimate = estimate_mesh(*geometry, plane, true, options, 1);
    MeshingSummary summary;
    mesh_liquid(*geometry, plane, true, options, summary);
    const double ratio = estimate.tetrahedra / summary.tetrahedra;
    std::printf("%-20s estimate %.0f, actual %d tetrahedra, ratio %.2f\n", c.name.c_str(), estimate.tetrahedra,
                summary.tetrahedra, ratio);
    EXPECT_GE(ratio, 0.5) << c.name;
    EXPECT_LE(ratio, 2.0) << c.name;
  }
}

// The input surface is fine only near the internals (docs/geometry.md, "Meshing thin internals"): the
// wall next to an R/50 ring follows the exact wall to 2.5 % of the local bound 2 t + distance, and
// the whole surface has a fraction of the triangles of the uniform tessellation at 2 t it replaced.
TEST(InternalsMeshing, WallIsTessellatedFinelyOnlyNearTheInternals) {
  TankShape shape = test_support::cylinder(1.0, 1.5);
  const auto tank = TankGeometry::create(shape);
  const auto g = make_liquid_domain(TankGeometry::create(shape), shape, {annulus(InternalKind::ring_baffle, 1.05, 0.8)});
  constexpr double h = 0.15, fine = kInternalSizeFraction * kThickness;
  Eigen::MatrixX3d V, uniform_V;
  Eigen::MatrixX3i F, uniform_F;
  g->tessellate(h, V, F);
  tank->tessellate(fine, uniform_V, uniform_F);
  std::printf("%ld triangles, %ld for the wall alone at 2 t\n", long(F.rows()), long(uniform_F.rows()));
  EXPECT_LT(F.rows(), uniform_F.rows() / 4);
  double worst = 0.0;  // deviation of wall chords from the wall over the local bound
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = V.row(F(f, k)), b = V.row(F(f, (k + 1) % 3)), mid = 0.5 * (a + b);
      const double radius = std::hypot(mid.x(), mid.y());
      const double distance = std::abs(mid.z() - 1.05) - 0.5 * kThickness;
      if (radius < 0.95 || std::abs(mid.z() - 1.05) < 0.5 * kThickness + 1e-9 || fine + distance >= h) continue;
      worst = std::max(worst, (tank->project_to_wall(mid) - mid).norm() / (fine + distance));
    }
  EXPECT_GT(worst, 0.0);
  EXPECT_LE(worst, 0.025 * (1.0 + 1e-6));
}

// The size field: on a thin ring it is a fraction of the ring's thickness, and it grows with the
// distance from the ring; without internals there is none.
TEST(InternalsMeshing, SizeFieldFollowsTheThickness) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const SurfacePlane plane{Eigen::Vector3d::UnitZ(), 1.5};
  EXPECT_FALSE(internals_size_field(*TankGeometry::create(shape), plane, true));
  for (const double t : {0.02, 0.05}) {
    const auto g = make_liquid_domain(TankGeometry::create(shape), shape,
                                      {annulus(InternalKind::ring_baffle, 1.0, 0.8, kInf, t)});
    const SizeField size = internals_size_field(*g, plane, true);
    ASSERT_TRUE(size);
    const double on = size(Eigen::Vector3d(0.9, 0.0, 1.0 + 0.5 * t));
    EXPECT_NEAR(on, kInternalSizeFraction * t, 0.05 * t) << "thickness " << t;
    EXPECT_NEAR(size(Eigen::Vector3d(0.9, 0.0, 1.3 + 0.5 * t)), on + kInternalSizeGrowth * 0.3, 1e-6 * t);
  }
}

}  // namespace
}  // namespace sloshfem
