// The meridian path against the 3-D path on baffled cylinders (issue 26, point 5): a ring baffle
// R/25 thick, 0.3 R wide, 0.15 R below the surface. The 3-D side runs on a coarse automatic mesh (mesh.accuracy 3e-3) graded towards
// the internals' rims (mesh.singular_edge_ratio); the meridian side is the reference
// (mesh.accuracy 1e-7, order auto; its section has the liquid's exact volume,
// MeridianInternals.RingFacesRimsAndVolume). For the first four distinct frequencies the two agree
// within the 3-D run's request, 3e-3 in lambda (1.5e-3 in frequency); m = 1 slosh masses and I_l
// within 1e-3.
// The 3-D frequencies must lie above the meridian ones (a conforming solve on the exact domain lies
// above the truth), and a trusted 3-D estimate must read at least a third of the difference (on the
// ring also at most 3 times it). Measured on the ring with the internals' exact surfaces in the 3-D
// mesh: 4.0e-4 to 6.3e-4 above, estimates 0.95 to 1.05 of the differences, slosh masses 7.0e-4 and
// I_l 1.0e-3 apart. Before, the mesh's vertices and curved nodes stayed on the internals' facets:
// the frequencies lay 1.3e-4 to 3.6e-4 BELOW (the faceted rim made the ring wider), and the
// estimates read 0.29 to 1.16 of those differences (docs/geometry.md, "Curved P2"). A tube through
// the free surface (Gamma0 a disc and an annulus) is checked the same way, without the upper bound:
// its estimates, extrapolated with the order of a slit's end at the tube's rims, read 1.1 to 5.0 of
// the differences (the rims carry less of the error there). With the third mesh that separates the
// rims' error from the bulk's (io/pipeline/route_3d.cpp, issue 27g) the ring reads 0.99 to 1.68, the
// tube 0.34 to 1.88.
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "io/app/validate_axisymmetric.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kThreeDAccuracy = 3e-3;
constexpr double kRimGrading = 0.5;  // singular-edge grading from half a surface size

TankProblem baffled(const Internal& internal) {
  TankProblem p;
  p.source_file = "cross-check";
  p.shape = test_support::cylinder(1.0, 2.0);
  p.fill = {false, 1.0};
  p.mesh = MeshOptions{0.0, 2, true, true, 0.0, kThreeDAccuracy};
  p.mesh.singular_edge_ratio = kRimGrading;
  p.internals.push_back(internal);
  return p;
}

// bounded_above: also assert effectivity <= 3. The rims' order bounds the error from above
// (docs/performance.md), so the estimate may read more than the difference, never less than a third.
void expect_agreement(const std::string& name, const TankProblem& problem, bool bounded_above = true) {
  const CrossCheck c = cross_check_methods(name, problem, 4, 2);
  ASSERT_EQ(c.frequency_difference.size(), 4u) << name;
  const double request = 0.5 * problem.mesh.accuracy;  // in frequency terms
  for (std::size_t k = 0; k < c.frequency_change.size(); ++k) {
    EXPECT_LE(c.frequency_difference[k], request) << name << ", distinct frequency " << k + 1;
    EXPECT_GT(c.frequency_change[k], 0.0) << name << ", distinct frequency " << k + 1 << " below the exact domain's";
    const double estimate = 0.5 * c.frequency_tolerance[k];
    if (c.frequency_trusted[k]) {
      EXPECT_GE(estimate / c.frequency_difference[k], 1.0 / 3.0) << name << ", distinct frequency " << k + 1;
      if (bounded_above) {
        EXPECT_LE(estimate / c.frequency_difference[k], 3.0) << name << ", distinct frequency " << k + 1;
      }
    }
    std::printf("%-24s f%zu = %.6f Hz (3-D): f_3d / f_ax - 1 = %.2e, 3-D estimate (in f) %.2e (%s), effectivity %.2f\n",
                name.c_str(), k + 1, c.frequency_3d[k], c.frequency_change[k], estimate,
                c.frequency_trusted[k] ? "trusted" : "not trusted", estimate / c.frequency_difference[k]);
  }
  // The m = 1 slosh masses and I_l within 1e-3 as on the bare tanks (3.9e-4 and 3.7e-4 measured on the
  // ring); D(omega) is printed only (8.4e-3 there).
  for (double d : c.slosh_mass_difference) EXPECT_LT(d, 1e-3) << name;
  EXPECT_LT(c.inertia_difference, 1e-3) << name;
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

TEST(AxisymmetricCrossCheck, FreeSurfaceThroughATube) {
  // Measured: 0.99e-4 to 5.0e-4 above the meridian frequencies, estimates 1.1 to 5.0 of the
  // differences. With the tube on its facets the first (m = 0) frequency was 4.6e-3 below: the
  // chords took 1.8 % off the area of the column inside the tube.
  expect_agreement("surface through a tube", baffled(test_support::tube(0.3, 0.35, 0.4)), false);
}

}  // namespace
}  // namespace sloshfem
