// The graded sizing law of fem/mesh_sizing.hpp: Weyl wavenumber estimates against exact ones,
// and the size field's shape (surface value, growth, cap, continuity).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fem/mesh_error_model.hpp"
#include "fem/mesh_sizing.hpp"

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
