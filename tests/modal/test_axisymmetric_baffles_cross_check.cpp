// The meridian path against the 3-D path on baffled cylinders (issue 26, point 5): a ring baffle
// R/25 thick, 0.3 R wide, 0.15 R below the surface, and a tube through the free surface (Gamma0 in
// two pieces). The 3-D side runs on a coarse automatic mesh graded towards the internals' rims
// (mesh.singular_edge_ratio), so that its estimate is trusted (ungraded, the route marks it
// untrusted: SingularEdgeEstimate.ABaffledTankGetsNoTooSmallEstimate). The first four distinct
// frequencies agree within that estimate (with the factor 2 of io/app/validate_axisymmetric.cpp);
// the meridian side is the reference (mesh.accuracy 1e-7, its own estimate far below).
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "io/app/validate_axisymmetric.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kThreeDAccuracy = 3e-3;
constexpr double kRimGrading = 0.5;  // singular-edge grading from half a surface size

TankProblem baffled(const Internal& internal) {
  TankProblem p;
  p.source_file = "cross-check";
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = 1.0;
  p.shape.length = 2.0;
  p.fill = {false, 1.0};
  p.mesh = MeshOptions{0.0, 2, true, true, 0.0, kThreeDAccuracy};
  p.mesh.singular_edge_ratio = kRimGrading;
  p.internals.push_back(internal);
  return p;
}

void expect_agreement(const std::string& name, const TankProblem& problem) {
  const CrossCheck c = cross_check_methods(name, problem, 4, 2);
  ASSERT_EQ(c.frequency_difference.size(), 4u) << name;
  for (std::size_t k = 0; k < c.frequency_difference.size(); ++k) {
    EXPECT_TRUE(c.frequency_trusted[k]) << name << ", distinct frequency " << k + 1;
    EXPECT_LE(c.frequency_difference[k], c.frequency_tolerance[k]) << name << ", distinct frequency " << k + 1;
    std::printf("%-24s f%zu = %.6f Hz (3-D): |f_3d / f_ax - 1| %.2e, 3-D estimate (x2, in f) %.2e, ratio %.2f\n",
                name.c_str(), k + 1, c.frequency_3d[k], c.frequency_difference[k], c.frequency_tolerance[k],
                c.frequency_difference[k] / c.frequency_tolerance[k]);
  }
  std::printf("%-24s 3-D %.1f s, meridian %.2f s; slosh mass %.2e, I_l %.2e, D %.2e\n", name.c_str(), c.seconds_3d,
              c.seconds_axisymmetric,
              c.slosh_mass_difference.empty()
                  ? 0.0
                  : *std::max_element(c.slosh_mass_difference.begin(), c.slosh_mass_difference.end()),
              c.inertia_difference, c.dynamic_mass_difference);
}

TEST(AxisymmetricCrossCheck, RingBaffle) {
  Internal ring;
  ring.kind = InternalKind::ring_baffle;
  ring.inner_radius = 0.7;
  ring.outer_radius = kInf;
  ring.bottom = 0.83;
  ring.top = 0.87;
  expect_agreement("ring 0.15 R deep", baffled(ring));
}

TEST(AxisymmetricCrossCheck, TubeThroughTheFreeSurface) {
  Internal tube;
  tube.kind = InternalKind::tube;
  tube.inner_radius = 0.3;
  tube.outer_radius = 0.35;
  tube.bottom = 0.4;
  tube.top = kInf;
  expect_agreement("tube through Gamma0", baffled(tube));
}

}  // namespace
}  // namespace sloshfem
