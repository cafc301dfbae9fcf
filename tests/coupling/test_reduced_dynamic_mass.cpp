// Liquid dynamic mass D(omega) and its state-space realisation on the closed-form cylinder.
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's selfadjoint kernels (see coupled_modes.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "coupling/coupled_modes.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/state_space.hpp"
#include "fem/errors.hpp"
#include "io/results/state_space_export.hpp"

namespace sloshfem {
namespace {

constexpr double kZxi = 2.0;  // xi on the axis, 1.5 m above the liquid cg

LiquidCoupling standard(int radial_modes) {
  CylinderReferenceSpec s;
  s.radial_modes = radial_modes;
  s.reference_point = Eigen::Vector3d(0, 0, kZxi);
  s.body_mass = 2000.0;
  s.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  return upright_cylinder_coupling(s);
}

// Load on the liquid by eliminating the modal rows of M_r, K_r directly (no partial fractions):
// L(omega) = Z_uu - Z_ua Z_aa^{-1} Z_au, Z = K - omega^2 M, body part removed.
Matrix6d direct_load(const ReducedModel& r, double omega) {
  const int N = r.num_modes;
  const Eigen::MatrixXd Z = r.K - omega * omega * r.M;
  Matrix6d L = Z.bottomRightCorner<6, 6>() + omega * omega * r.body_mass;
  if (N > 0)
    L -= Z.bottomLeftCorner(6, N) * Z.topLeftCorner(N, N).partialPivLu().solve(Z.topRightCorner(N, 6));
  return L;
}

TEST(DynamicMass, AgreesWithDirectEliminationAndIsSymmetric) {
  const LiquidCoupling c = standard(10);
  for (bool gravity : {false, true}) {
    const ReducedModel r = build_reduced_model(c, 20, gravity);
    const DynamicMassModel d = dynamic_mass_model(r);
    EXPECT_LE((direct_load(r, 0.0) - d.static_stiffness).norm(), 1e-12 * d.static_stiffness.norm());
    double worst = 0.0, worst_sym = 0.0;
    for (int i = 0; i < 50; ++i) {
      const double omega = 0.05 * std::pow(1.12, i) + 1e-3;  // 0.05 .. 14 rad/s, off the poles
      const Matrix6d D = dynamic_mass(d, omega);
      const Matrix6d L = -omega * omega * D + d.static_stiffness;
      const double scale = omega * omega * D.norm() + d.static_stiffness.norm();
      worst = std::max(worst, (direct_load(r, omega) - L).norm() / scale);
      worst_sym = std::max(worst_sym, (D - D.transpose()).norm() / D.norm());
    }
    EXPECT_LE(worst, 1e-10);
    EXPECT_LE(worst_sym, 1e-15);
  }
}

TEST(DynamicMass, PolesAtTheSloshingFrequencies) {
  const ReducedModel r = build_reduced_model(standard(5), 10, true);
  const DynamicMassModel d = dynamic_mass_model(r);
  for (int p = 0; p < 5; ++p) {
    const double wp = r.omega(2 * p);
    ASSERT_DOUBLE_EQ(wp, std::sqrt(r.g * standard(5).lambda(2 * p)));
    Matrix6d residue = Matrix6d::Zero();  // the cos/sin pair shares the pole
    for (int n = 2 * p; n < 2 * p + 2; ++n)
      residue += wp * wp * d.pole_vectors.col(n) * d.pole_vectors.col(n).transpose() / d.modal_mass(n);
    // D minus the pole term is continuous across omega_p, and the pole term dominates near it.
    auto regular = [&](double w) { return Matrix6d(dynamic_mass(d, w) - residue / (wp * wp - w * w)); };
    const double below = wp * (1.0 - 1e-7), above = wp * (1.0 + 1e-7);
    EXPECT_LE((regular(below) - regular(above)).norm(), 1e-5 * regular(above).norm());
    EXPECT_GT(dynamic_mass(d, below)(0, 0), 0.0);
    EXPECT_LT(dynamic_mass(d, above)(0, 0), 0.0);
    EXPECT_THROW(dynamic_mass(d, wp), NumericalError);
    // Rank 2 for the pair, rank 1 per mode.
    const Eigen::JacobiSVD<Matrix6d> svd(residue);
    EXPECT_LE(svd.singularValues()(2), 1e-12 * svd.singularValues()(0));
  }
}

// omega -> infinity: the fixed part D_inf, whose translation block is m_L - sum m_n (not the
// rigid-lid block M_LL of M_r, which the modes' antiphase response reduces).
TEST(DynamicMass, HighFrequencyLimitIsTheFixedPart) {
  const ReducedModel r = build_reduced_model(standard(30), 60, true);
  const DynamicMassModel d = dynamic_mass_model(r);
  const double wmax = r.omega.maxCoeff();
  const Matrix6d Dhi = dynamic_mass(d, 1e5 * wmax);
  EXPECT_LE((Dhi - d.high_frequency_mass).norm(), 1e-9 * d.high_frequency_mass.norm());
  double slosh = 0.0;
  for (int n = 0; n < 60; n += 2) slosh += r.c_alpha(n, 0) * r.c_alpha(n, 0) / r.modal_mass(n);
  EXPECT_NEAR(d.high_frequency_mass(0, 0), r.liquid_mass - slosh, 1e-9 * r.liquid_mass);
  EXPECT_NEAR(d.high_frequency_mass(1, 1), r.liquid_mass - slosh, 1e-9 * r.liquid_mass);
  EXPECT_NEAR(d.high_frequency_mass(2, 2), r.liquid_mass, 1e-9 * r.liquid_mass);  // m = 1 modes do not heave
  std::printf("omega -> inf: D_xx = %.6f kg = m_0 (M_LL_xx = m_L = %.6f kg), D_thy,thy = %.6f (I_l,yy = %.6f)\n",
              d.high_frequency_mass(0, 0), r.liquid_mass, d.high_frequency_mass(4, 4), r.liquid_rigid_mass(4, 4));
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(d.high_frequency_mass);
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
}

// omega -> 0: translation is the whole liquid mass for any N; rotation is the quasi-static
// level-surface flow: each slosh mass acts at its pendulum hinge z_n + 1/lambda_n, and about the
// axis nothing follows the tank (I_l,zz = 0), unlike the frozen liquid.
TEST(DynamicMass, LowFrequencyLimit) {
  const LiquidCoupling c = standard(30);
  for (int N : {2, 60}) {
    const ReducedModel r = build_reduced_model(c, N, true);
    const Matrix6d D0 = low_frequency_mass(dynamic_mass_model(r));
    EXPECT_LE((D0.topLeftCorner<3, 3>() - c.liquid_mass * Eigen::Matrix3d::Identity()).norm(), 1e-12 * c.liquid_mass);
    double cross = c.liquid_mass * c.ell0.z(), pitch = c.liquid_inertia(1, 1);
    for (int n = 0; n < N; n += 2) {
      const double k = bessel_j1_prime_zero(n / 2 + 1);
      const double mn = c.c_alpha(n, 0) * c.c_alpha(n, 0) * c.lambda(n) / c.density;
      const double zn = 1.0 - 2.0 / k * std::tanh(0.5 * k), L = 1.0 / c.lambda(n);
      cross += mn * L;
      pitch += mn * ((zn + L - kZxi) * (zn + L - kZxi) - (zn - kZxi) * (zn - kZxi));
    }
    EXPECT_NEAR(D0(0, 4), cross, 1e-10 * c.liquid_mass);
    EXPECT_NEAR(D0(4, 4), pitch, 1e-10 * pitch);
    EXPECT_NEAR(D0(5, 5), 0.0, 1e-9);
    const Eigen::SelfAdjointEigenSolver<Matrix6d> es(D0);
    EXPECT_GE(es.eigenvalues().minCoeff(), -1e-9 * es.eigenvalues().maxCoeff());
    if (N == 60)
      std::printf("omega -> 0 (N = 60): D_xx %.6f (m_L %.6f) | D_x,thy %.6f (frozen m_L ell0_z %.6f) | "
                  "D_thy,thy %.6f (frozen %.6f) | D_thz,thz %.3g (frozen %.6f) kg, kg m, kg m^2\n",
                  D0(0, 0), c.liquid_mass, D0(0, 4), c.liquid_mass * c.ell0.z(), D0(4, 4), c.frozen_inertia(1, 1),
                  D0(5, 5), c.frozen_inertia(2, 2));
  }
}

// The coupled frequencies of body + liquid are where -omega^2 (M_body + D(omega)) + K_s is singular.
TEST(DynamicMass, CoupledFrequenciesAreRootsOfTheBodyImpedance) {
  const ReducedModel r = build_reduced_model(standard(10), 20, true);
  const DynamicMassModel d = dynamic_mass_model(r);
  const Eigen::VectorXd w = oscillation_omegas(compute_coupled_modes(r));
  for (int k = 0; k < 4; ++k) {
    const Matrix6d Z = -w(k) * w(k) * (r.body_mass + dynamic_mass(d, w(k))) + d.static_stiffness;
    const Eigen::JacobiSVD<Matrix6d> svd(Z);
    EXPECT_LE(svd.singularValues()(5), 1e-9 * svd.singularValues()(0)) << "omega " << w(k);
  }
}

TEST(StateSpace, ReproducesDynamicMassAtFiftyFrequencies) {
  const ReducedModel r = build_reduced_model(standard(10), 20, true);
  const DynamicMassModel d = dynamic_mass_model(r);
  const StateSpaceModel ss = build_state_space(d);
  ASSERT_EQ(ss.A.rows(), 40);
  std::vector<double> grid;
  const double w1 = r.omega(0), wmax = r.omega(19);
  for (int i = 0; i < 20; ++i) grid.push_back(0.01 * w1 * std::pow(90.0, i / 19.0));  // 0.01 .. 0.9 omega_1
  for (int p = 0; p + 1 < 10; ++p) grid.push_back(std::sqrt(r.omega(2 * p) * r.omega(2 * p + 2)));
  for (int i = 0; i < 21; ++i) grid.push_back(1.1 * wmax * std::pow(100.0 / 1.1, i / 20.0));
  ASSERT_EQ(grid.size(), 50u);
  double worst = 0.0, worst_imag = 0.0;
  for (double w : grid) {
    const Eigen::MatrixXcd H = frequency_response(ss, w);
    const Matrix6d D = dynamic_mass(d, w);
    worst = std::max(worst, (H.real() - D).norm() / D.norm());
    worst_imag = std::max(worst_imag, H.imag().norm() / D.norm());
  }
  std::printf("state space vs D(omega) at 50 frequencies: max relative error %.3e (imaginary part %.3e)\n", worst,
              worst_imag);
  EXPECT_LE(worst, 1e-10);
  EXPECT_LE(worst_imag, 1e-10);
  EXPECT_THROW(frequency_response(ss, r.omega(0)), NumericalError);
}

TEST(StateSpace, ExportsAndNames) {
  const ReducedModel r = build_reduced_model(standard(2), 4, true);
  const DynamicMassModel d = dynamic_mass_model(r);
  const StateSpaceModel ss = build_state_space(d);
  const nlohmann::json j = state_space_json(ss);
  EXPECT_EQ(j["schema"], "sloshfem.state_space/1");
  EXPECT_EQ(j["A"].size(), 8u);
  EXPECT_EQ(j["B"][0].size(), 6u);
  EXPECT_EQ(j["C"].size(), 6u);
  EXPECT_EQ(j["D"][5].size(), 6u);
  EXPECT_EQ(j["state_names"][0], "a1_rel");
  EXPECT_EQ(j["state_names"][7], "a4_rel_dot");
  EXPECT_EQ(j["input_units"][3], "rad/s^2");
  EXPECT_EQ(j["output_units"][5], "N m");
  EXPECT_DOUBLE_EQ(j["D"][0][0].get<double>(), d.high_frequency_mass(0, 0));
  const std::string a = state_space_csv(ss, StateSpaceMatrix::A);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 9);
  EXPECT_EQ(a.substr(0, a.find('\n')), "row,a1_rel,a2_rel,a3_rel,a4_rel,a1_rel_dot,a2_rel_dot,a3_rel_dot,a4_rel_dot");
  const std::string b = state_space_csv(ss, StateSpaceMatrix::B);
  EXPECT_EQ(b.substr(0, b.find('\n')), "row,xi_x_ddot,xi_y_ddot,xi_z_ddot,theta_x_ddot,theta_y_ddot,theta_z_ddot");

  const std::string csv = dynamic_mass_csv(d, {0.0, 1.0, 2.0});
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 37);
  EXPECT_NE(header.find("D(xi_x|theta_y) [kg m]"), std::string::npos);
  EXPECT_NE(header.find("D(theta_z|theta_z) [kg m^2]"), std::string::npos);
  EXPECT_THROW(dynamic_mass_csv(d, {r.omega(0)}), NumericalError);
}

}  // namespace
}  // namespace sloshfem
