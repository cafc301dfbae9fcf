// Shape-dependent error bars of the equivalent models (coupling/equivalent_error.hpp, issue 28
// deliver 4): on the closed-form cylinder coupling, a second discretisation whose shapes differ by a
// known amount gives exactly that difference (over the divisor) in m_n, h_n, the hinge and m_0;
// unmatched or untrusted modes give null bars with the reason, never zero; a pair one
// discretisation splits is compared as one oscillator.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "coupling/equivalent_error.hpp"
#include "coupling/reduced_cylinder_reference.hpp"

namespace sloshfem {
namespace {

constexpr double kDivisor = 3.0;

LiquidCoupling cylinder() {
  CylinderReferenceSpec spec;
  spec.radial_modes = 2;  // modes 1-2: the (1,1) pair, 3-4: the (1,2) pair
  spec.reference_point = Eigen::Vector3d(0, 0, 0.5);  // the liquid cg: the fits see the liquid about it
  return upright_cylinder_coupling(spec);
}

ShapeReference reference(const LiquidCoupling& other) {
  ShapeReference ref;
  ref.liquid = other;
  ref.mode_map = {0, 1, 2, 3};
  ref.divisor = kDivisor;
  ref.method = "test";
  return ref;
}

const std::vector<bool> kTrusted(4, true);

TEST(EquivalentErrorBars, AScaledFirstPairGivesItsMassDifferenceAndAShiftedOneItsHeight) {
  const LiquidCoupling fine = cylinder();
  LiquidCoupling other = fine;
  const double scale = 1.001, shift = 2e-3;
  // Scaling c_alpha and c_beta of the (1,1) pair scales its slosh mass by scale^2 and keeps its height.
  other.c_alpha.topRows(2) *= scale;
  other.c_beta.topRows(2) *= scale;
  const EquivalentErrorBars bars = equivalent_error_bars(fine, 4, {}, reference(other), kTrusted);
  ASSERT_EQ(bars.oscillators.size(), 2u);
  const double m1 = fine.c_alpha.row(0).squaredNorm() * fine.lambda(0) / fine.density;
  ASSERT_TRUE(bars.oscillators[0].mass && bars.oscillators[0].mass_height && bars.oscillators[0].hinge_height);
  EXPECT_NEAR(*bars.oscillators[0].mass, m1 * (scale * scale - 1) / kDivisor, 1e-9 * m1);
  EXPECT_NEAR(*bars.oscillators[0].mass_height, 0.0, 1e-12);
  EXPECT_NEAR(*bars.oscillators[1].mass, 0.0, 1e-9 * m1);
  ASSERT_TRUE(bars.planes[0].mass && bars.planes[1].mass);
  EXPECT_NEAR(*bars.planes[0].mass, m1 * (scale * scale - 1) / kDivisor, 1e-9 * m1);  // m_0 = m_L - sum m_n
  EXPECT_TRUE(bars.planes[0].reason.empty());

  // c_beta = (x_s - xi) x c_alpha: raising the mass by `shift` raises its height and its hinge by it.
  LiquidCoupling raised = fine;
  for (int n = 0; n < 2; ++n)
    raised.c_beta.row(n) += (shift * Eigen::Vector3d::UnitZ()).cross(Eigen::Vector3d(fine.c_alpha.row(n))).transpose();
  const EquivalentErrorBars h = equivalent_error_bars(fine, 4, {}, reference(raised), kTrusted);
  ASSERT_TRUE(h.oscillators[0].mass_height && h.oscillators[0].hinge_height);
  EXPECT_NEAR(*h.oscillators[0].mass_height, shift / kDivisor, 1e-9);
  EXPECT_NEAR(*h.oscillators[0].hinge_height, shift / kDivisor, 1e-9);
  EXPECT_NEAR(*h.oscillators[0].mass, 0.0, 1e-9 * m1);
  ASSERT_TRUE(h.planes[0].height);
  EXPECT_GT(*h.planes[0].height, 0.0);  // z_0 moves with the slosh mass's first moment
}

TEST(EquivalentErrorBars, UnmatchedOrUntrustedModesGiveNullBarsWithTheReasonNeverZero) {
  const LiquidCoupling fine = cylinder();
  ShapeReference ref = reference(fine);
  ref.mode_map[2] = -1;
  ref.unmatched_reason = "mode matching ambiguous: test";
  const EquivalentErrorBars bars = equivalent_error_bars(fine, 4, {}, ref, kTrusted);
  ASSERT_EQ(bars.oscillators.size(), 2u);
  EXPECT_TRUE(bars.oscillators[0].mass.has_value());  // the first pair is matched
  EXPECT_FALSE(bars.oscillators[1].mass || bars.oscillators[1].mass_height || bars.oscillators[1].hinge_height);
  EXPECT_EQ(bars.oscillators[1].reason, "mode matching ambiguous: test");
  for (const PlaneErrorBars& p : bars.planes) {
    EXPECT_FALSE(p.mass || p.height || p.pitch_inertia);  // m_0 holds every oscillator's mass
    EXPECT_FALSE(p.reason.empty());
  }
  std::vector<bool> trusted = kTrusted;
  trusted[0] = false;
  const EquivalentErrorBars untrusted = equivalent_error_bars(fine, 4, {}, reference(fine), trusted);
  EXPECT_FALSE(untrusted.oscillators[0].mass);
  EXPECT_NE(untrusted.oscillators[0].reason.find("not trusted"), std::string::npos);
  EXPECT_TRUE(untrusted.oscillators[1].mass.has_value());
  const EquivalentErrorBars none = missing_error_bars(3, "no error estimate in this run");
  ASSERT_EQ(none.oscillators.size(), 3u);
  EXPECT_FALSE(none.oscillators[2].mass);
  EXPECT_EQ(none.planes[1].reason, "no error estimate in this run");
}

TEST(EquivalentErrorBars, APairTheOtherDiscretisationSplitsIsComparedAsOneOscillator) {
  const LiquidCoupling fine = cylinder();
  LiquidCoupling other = fine;
  other.lambda(1) *= 1.01;  // beyond the pair tolerance: two one-direction oscillators there
  const EquivalentErrorBars bars = equivalent_error_bars(fine, 4, {}, reference(other), kTrusted);
  ASSERT_EQ(bars.oscillators.size(), 2u);
  ASSERT_TRUE(bars.oscillators[0].mass && bars.oscillators[0].hinge_height) << bars.oscillators[0].reason;
  // The y member's slosh mass c_alpha^2 lambda / rho and its L = 1 / lambda change, its height does
  // not: the pair's mean mass and mean hinge move by half of the member's change.
  const double m1 = fine.c_alpha.row(0).squaredNorm() * fine.lambda(0) / fine.density;
  EXPECT_NEAR(*bars.oscillators[0].mass, 0.5 * 0.01 * m1 / kDivisor, 1e-9 * m1);
  EXPECT_NEAR(*bars.oscillators[0].mass_height, 0.0, 1e-12);
  const double dL = 1.0 / fine.lambda(1) - 1.0 / other.lambda(1);
  EXPECT_NEAR(*bars.oscillators[0].hinge_height, 0.5 * dL / kDivisor, 1e-9);
}

}  // namespace
}  // namespace sloshfem
