// Mode selection (coupling/reduced_truncation.hpp) and the static correction of the omitted modes
// (ReducedModel::static_residual_mass) on the closed-form cylinder: no coupling mode dropped while an
// uncoupled one is kept, pairs whole, the same N with and without a body, and K_s, D(0) exact for
// every N (-rho g I_Gamma, rho I_Gamma, m_L).
#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/reduced_truncation.hpp"
#include <numbers>
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

LiquidCoupling standard(int radial_modes) {
  CylinderReferenceSpec s;
  s.radial_modes = radial_modes;
  s.reference_point = Eigen::Vector3d(0, 0, 2);
  s.body_mass = 2000.0;
  s.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  return upright_cylinder_coupling(s);
}

// Inserts an uncoupled pair (zero coupling rows) just above the first coupled pair, as the (2,1)
// pair of a capsule sits between its (1,1) and (1,2) pairs.
LiquidCoupling with_uncoupled_pair(const LiquidCoupling& c) {
  const Eigen::Index n = c.lambda.size();
  LiquidCoupling out = c;
  out.lambda.resize(n + 2);
  out.lambda << c.lambda.head(2), Eigen::Vector2d::Constant(1.5 * c.lambda(0)), c.lambda.tail(n - 2);
  for (Eigen::MatrixXd* m : {&out.c_alpha, &out.c_beta, &out.c_tilde}) {
    const Eigen::MatrixXd old = *m;
    m->setZero(n + 2, 3);
    m->topRows(2) = old.topRows(2);
    m->bottomRows(n - 2) = old.bottomRows(n - 2);
  }
  return out;
}

TEST(Truncation, ChoosesTheSmallestConvergedNumberOfModes) {
  TruncationStudySummary s;
  const int N = choose_num_modes(standard(40), {}, &s);
  std::printf("%s", s.full_report().c_str());
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(N, s.chosen_num_modes);
  EXPECT_EQ(s.available_modes, 80);
  for (const TruncationRow& r : s.rows) {
    EXPECT_EQ(r.num_modes % 2, 0) << "a cos/sin pair was split";
    EXPECT_EQ(r.compared_with, 80);
    EXPECT_EQ(r.omega.size(), 3);
  }
  const auto chosen = std::find_if(s.rows.begin(), s.rows.end(), [&](const TruncationRow& r) { return r.num_modes == N; });
  ASSERT_NE(chosen, s.rows.end());
  EXPECT_LT(chosen->dynamic_mass_change, 1e-6);
  EXPECT_EQ(chosen->dropped_coupling_modes, 0);
  for (auto it = s.rows.begin(); it != chosen; ++it)
    EXPECT_TRUE(it->dynamic_mass_change >= 1e-6 || it->dropped_coupling_modes > 0);
  // Those beyond N fall below 1e-3 of m_L.
  for (int n = N; n < s.available_modes; ++n) EXPECT_FALSE(s.coupling[std::size_t(n)]) << n;
  const std::string csv = s.csv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(s.rows.size()) + 1);
  EXPECT_EQ(csv.rfind("N [-],N_all [-],", 0), 0u);
}

// Issue 28 found 1: the old rule compared N with 2N and stopped at N = 4 on a capsule, keeping an
// uncoupled pair and dropping the coupled (1,2) pair with 165 kg per mode.
TEST(Truncation, NeverDropsACouplingModeWhileKeepingAnUncoupledOne) {
  const LiquidCoupling c = with_uncoupled_pair(standard(6));
  TruncationStudySummary s;
  const int N = choose_num_modes(c, {}, &s);
  std::printf("%s", s.full_report().c_str());
  EXPECT_FALSE(s.coupling[2]);
  EXPECT_FALSE(s.coupling[3]);
  EXPECT_TRUE(s.coupling[4]);  // the second coupled pair
  EXPECT_TRUE(s.coupling[5]);
  EXPECT_GE(N, 6);
  for (int n = N; n < s.available_modes; ++n) EXPECT_FALSE(s.coupling[std::size_t(n)]);
  EXPECT_EQ(N % 2, 0);
}

TEST(Truncation, TheSameModesWithAndWithoutABodyAndForAnyReferencePoint) {
  CylinderReferenceSpec bare;
  bare.radial_modes = 12;
  bare.reference_point = Eigen::Vector3d(0, 0, 0.5);  // liquid cg
  CylinderReferenceSpec with_body = bare;
  with_body.reference_point = Eigen::Vector3d(0.1, -0.2, 2.0);
  with_body.body_mass = 2000.0;
  with_body.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  TruncationStudySummary a, b;
  const int Na = choose_num_modes(upright_cylinder_coupling(bare), {}, &a);
  const int Nb = choose_num_modes(upright_cylinder_coupling(with_body), {}, &b);
  EXPECT_EQ(Na, Nb);
  EXPECT_EQ(a.coupling, b.coupling);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    EXPECT_NEAR(a.rows[i].dynamic_mass_change, b.rows[i].dynamic_mass_change, 1e-9 * a.rows[i].dynamic_mass_change);
  EXPECT_EQ(a.rows[0].omega.size(), 0);  // no body: no coupled frequencies
  EXPECT_EQ(b.rows[0].omega.size(), 3);
}

TEST(Truncation, ReportsWhenTheAvailableModesDoNotSuffice) {
  TruncationStudySummary s;
  const int N = choose_num_modes(standard(3), {}, &s);
  EXPECT_FALSE(s.converged);  // the third pair still couples
  EXPECT_EQ(N, 6);
  ASSERT_EQ(s.rows.size(), 2u);  // N = 2 and 4 against all 6
  EXPECT_EQ(s.rows[0].compared_with, 6);
  EXPECT_GT(s.rows[1].dropped_coupling_modes, 0);
  EXPECT_NE(s.full_report().find("not converged"), std::string::npos);

  TruncationStudyOptions bad;
  bad.num_frequencies = 0;
  EXPECT_THROW(choose_num_modes(standard(3), bad), std::invalid_argument);
  LiquidCoupling none = standard(0);
  EXPECT_THROW(choose_num_modes(none), std::invalid_argument);
}

// The closed-form sum behind P: sum_s m_s / lambda_s = rho I_Gamma (m_s, lambda_s of the m = 1
// modes), i.e. the modal sum of D(0)(theta_y, xi_x) tends to the exact free-surface moment.
TEST(StaticCorrection, TheModalSumsTendToTheExactMoments) {
  CylinderReferenceSpec spec;
  spec.radial_modes = 40;
  spec.surface_moments = true;
  const LiquidCoupling c = upright_cylinder_coupling(spec);
  const Eigen::Matrix3d sum = c.c_tilde.transpose() * c.c_alpha;
  const Eigen::Matrix3d tilt = c.density * c.c_tilde.transpose() * c.c_tilde;
  EXPECT_NEAR(sum(1, 0), c.surface_moments->translation(1, 0), 1e-6 * std::abs(sum(1, 0)));
  EXPECT_NEAR(tilt(0, 0), c.surface_moments->tilt(0, 0), 1e-6 * tilt(0, 0));
}

// Issue 28 found 4: K_theta_theta was the truncated modal sum (-7686.96 N m/rad for R = 1 against
// -rho g pi R^4 / 4 = -7704.76), the DC gain M_y / x'' 783.58 against rho I_Gamma = 785.40.
TEST(StaticCorrection, StaticStiffnessAndDcGainAreExactForEveryN) {
  CylinderReferenceSpec spec;
  spec.radial_modes = 6;
  spec.surface_moments = true;
  spec.reference_point = Eigen::Vector3d(0, 0, 1.0);  // on the free surface: ell0 = (0, 0, -1/2)
  const LiquidCoupling c = upright_cylinder_coupling(spec);
  const double I_Gamma = std::numbers::pi / 4.0, rho = c.density, g = c.g, mL = c.liquid_mass;
  for (int N : {2, 4, 12}) {
    const ReducedModel r = build_reduced_model(c, N, false);
    ASSERT_TRUE(r.static_correction);
    const DynamicMassModel dm = dynamic_mass_model(r);
    EXPECT_NEAR(dm.static_stiffness(3, 3), -rho * g * I_Gamma, 1e-9 * rho * g * I_Gamma) << N;
    EXPECT_NEAR(dm.static_stiffness(4, 4), -rho * g * I_Gamma, 1e-9 * rho * g * I_Gamma) << N;
    const Matrix6d D0 = low_frequency_mass(dm);
    EXPECT_NEAR(D0(0, 0), mL, 1e-9 * mL);
    EXPECT_NEAR(D0(1, 1), mL, 1e-9 * mL);
    // theta_y row, xi_x column: m_L [ell0 x]_yx + rho I_Gamma = m_L ell0_z + rho I_Gamma.
    EXPECT_NEAR(D0(4, 0), mL * c.ell0.z() + rho * I_Gamma, 1e-9 * mL) << N;
    EXPECT_NEAR(D0(3, 1), -(mL * c.ell0.z() + rho * I_Gamma), 1e-9 * mL) << N;
    // Without the correction it is the truncated sum, short of the exact value.
    const Matrix6d D0_truncated = low_frequency_mass(dynamic_mass_model(build_reduced_model(c, N, false, false)));
    EXPECT_GT(std::abs(D0_truncated(4, 0) - D0(4, 0)), 1e-6 * rho * I_Gamma);
  }
}

}  // namespace
}  // namespace sloshfem
