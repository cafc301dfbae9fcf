// The graded sizing law of fem/mesh_sizing.hpp: Weyl wavenumber estimates against exact ones,
// and the size field's shape (surface value, growth, cap, continuity).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "fem/liquid_mesh.hpp"
#include "fem/mesh_error_model.hpp"
#include "fem/mesh_sizing.hpp"
#include "io/formats/geometry_input.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

constexpr double pi = std::numbers::pi;

TEST(MeshSizing, WeylEstimateIsWithinAFewPercent) {
  // Unit disk: 10th mode (1,2)/(4,1) at k = 5.33; Weyl gives 5.71.
  EXPECT_NEAR(weyl_wavenumber(10, pi, 2 * pi), -1 + std::sqrt(45.0), 1e-12);
  EXPECT_NEAR(weyl_wavenumber(10, pi, 2 * pi) / 5.33, 1.0, 0.08);
  // Box 1.2 x 0.8: 6th mode (0,2)/(3,0) at k = 2 pi / 0.8.
  EXPECT_NEAR(weyl_wavenumber(6, 0.96, 4.0) / (2 * pi / 0.8), 1.0, 0.03);
  EXPECT_LT(weyl_wavenumber(1, 0.96, 4.0), weyl_wavenumber(2, 0.96, 4.0));
}

// The graded 3-D sizing's k_N (from its free-surface size, surface_size_times_wavenumber / h_s)
// against the 10th eigenvalue of a unit sphere, lambda ~ k in deep liquid (meridian path at 1e-6:
// 7.5868 at fill 1.6 R, 14.7576 at 1.9 R, 5.2755 at 1.0 R). Above the equator the wall overhangs the
// free surface and the unweighted Weyl law gave 0.94 and 0.887 of them: the 1.9 R mesh at 1e-5 then
// missed the request (1.005e-5). A vertical contact line keeps the unweighted law.
TEST(MeshSizing, OverhangingWallsRaiseTheSizingWavenumber) {
  const std::vector<std::pair<double, double>> fills = {{1.6, 7.5868}, {1.9, 14.7576}, {1.0, 5.2755}};
  for (const auto& [fill, lambda_10] : fills) {
    TankProblem problem;
    problem.shape = test_support::sphere(1.0);
    problem.fill = FillSpec{false, fill};
    const auto geometry = tank_geometry(problem);
    const SurfacePlane plane = tank_free_surface(problem, *geometry);
    MeshingOptions options;
    options.size = 0.1;
    options.graded_modes = kAccuracyModes;
    options.accuracy = 1e-5;
    options.order = 3;
    const MeshEstimate estimate = estimate_mesh(*geometry, plane, true, options, 3);
    const double k_max = surface_size_times_wavenumber(options.accuracy, 3) / estimate.surface_size;
    const double a = std::sqrt(1.0 - (fill - 1.0) * (fill - 1.0));  // free-surface radius
    if (fill > 1.0) {
      EXPECT_GE(k_max / lambda_10, 0.93) << "fill " << fill;
    } else {
      EXPECT_NEAR(k_max, weyl_wavenumber(kAccuracyModes, pi * a * a, 2 * pi * a), 2e-3 * k_max) << "fill " << fill;
    }
  }
  EXPECT_EQ(contact_line_weight(0.5 * pi), 1.0);
  EXPECT_EQ(contact_line_weight(0.3 * pi), 1.0);
  EXPECT_NEAR(contact_line_weight(0.75 * pi), 2.0 / 3.0, 1e-15);
}

TEST(MeshSizing, AutomaticSurfaceSizeMeetsTheErrorModel) {
  for (const double accuracy : {1e-3, kDefaultAccuracy, 1e-6}) {
    const double kh = surface_size_times_wavenumber(accuracy);
    EXPECT_NEAR(kGradedErrorCoefficient * std::pow(kh, kGradedErrorOrder), kAccuracyMargin * accuracy,
                1e-12 * accuracy);
    const DepthGrading g = depth_grading(6, 0.96, 4.0, 0.1, 0.0, accuracy);
    EXPECT_NEAR(g.surface_size, std::min(0.1, kh / g.k_max), 1e-15);
  }
  EXPECT_LT(depth_grading(6, 0.96, 4.0, 0.1, 0.0, 1e-5).surface_size,
            depth_grading(6, 0.96, 4.0, 0.1, 0.0, 1e-4).surface_size);
  EXPECT_EQ(depth_grading(6, 0.96, 4.0, 0.1, 0.03).surface_size, 0.03);
  EXPECT_EQ(depth_grading(6, 0.96, 4.0, 0.01, 0.03).surface_size, 0.01) << "capped by the bulk size";
}

TEST(MeshSizing, SizeGrowsContinuouslyWithDepthUpToTheBulkSize) {
  const DepthGrading g = depth_grading(10, 0.96, 4.0, 0.1, 0.0);
  EXPECT_DOUBLE_EQ(graded_size(g, 0.0), g.surface_size);
  EXPECT_DOUBLE_EQ(graded_size(g, -1.0), g.surface_size) << "above the plane: the surface size";
  // Fastest mode's law near the surface, the slowest deep down.
  const double shallow = 0.5 / g.k_max;
  EXPECT_NEAR(graded_size(g, shallow), g.surface_size * std::exp(0.25 * g.k_max * shallow), 1e-15);
  double previous = graded_size(g, 0.0);
  for (int i = 1; i <= 2000; ++i) {
    const double d = 1e-3 * i, h = graded_size(g, d);
    EXPECT_GE(h, previous);
    EXPECT_LE(h - previous, 0.01 * previous) << "jump at depth " << d;
    EXPECT_LE(h, g.bulk_size);
    previous = h;
  }
  EXPECT_EQ(graded_size(g, 10.0), g.bulk_size);
}

TEST(MeshSizing, AutomaticBulkSize) {
  EXPECT_DOUBLE_EQ(automatic_bulk_size(2.0, 1.0), 0.1);
  EXPECT_DOUBLE_EQ(automatic_bulk_size(2.0, 0.2), 0.05) << "a quarter of a shallow layer";
}

}  // namespace
}  // namespace sloshfem
