// The meridian path against the 3-D path on the tanks of `validate` (issue 13): cylinder, sphere at
// two fills, capsule with ellipsoidal domes, the 3-D side on a coarse automatic mesh. For each, the
// first six distinct frequencies agree within the 3-D run's own error estimate (with the factor 2
// of io/app/validate_axisymmetric.cpp), the m = 1 slosh
// masses and I_l within 1e-3, and D(omega) on the equivalent-model fit grid within 1e-3 relative.
// ctest label: slow
#include <gtest/gtest.h>

#include "io/app/validate_axisymmetric.hpp"

namespace sloshfem {
namespace {

// mesh.accuracy of the 3-D runs: coarse (seconds per tank), yet fine enough that the 3-D error in
// D(omega) stays below the 1e-3 asked of the agreement (5e-4 gave 1.1e-3 on the sphere at h = 1.5
// once the sizing model aimed at the accuracy rather than below it).
constexpr double kThreeDAccuracy = 3e-4;

TEST(AxisymmetricCrossCheck, MeridianAndThreeDAgreeOnTheValidateTanks) {
  for (auto [name, problem] : cross_check_tanks()) {
    problem.mesh.accuracy = kThreeDAccuracy;
    const CrossCheck c = cross_check_methods(name, problem, 6, 3);
    ASSERT_EQ(c.frequency_difference.size(), 6u) << name;
    for (std::size_t k = 0; k < c.frequency_difference.size(); ++k)
      EXPECT_LE(c.frequency_difference[k], c.frequency_tolerance[k]) << name << ", distinct frequency " << k + 1;
    EXPECT_GE(c.slosh_mass_difference.size(), 2u) << name;
    for (std::size_t k = 0; k < c.slosh_mass_difference.size(); ++k)
      EXPECT_LT(c.slosh_mass_difference[k], 1e-3) << name << ", m = 1 mode " << k + 1;
    EXPECT_LT(c.inertia_difference, 1e-3) << name;
    EXPECT_LT(c.dynamic_mass_difference, 1e-3) << name;
    std::printf("%-20s 3-D %.1f s, meridian %.2f s; max frequency difference %.2e, slosh mass %.2e, I_l %.2e, D %.2e\n",
                name.c_str(), c.seconds_3d, c.seconds_axisymmetric,
                *std::max_element(c.frequency_difference.begin(), c.frequency_difference.end()),
                c.slosh_mass_difference.empty() ? 0.0
                                                : *std::max_element(c.slosh_mass_difference.begin(),
                                                                    c.slosh_mass_difference.end()),
                c.inertia_difference, c.dynamic_mass_difference);
  }
}

}  // namespace
}  // namespace sloshfem
