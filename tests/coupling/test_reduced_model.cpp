// Reduced coupled oscillator and coupled modes on the closed-form upright cylinder
// (R = 1, h = 1, rho = 1000, g = 9.81; coupling/reduced_cylinder_reference.hpp).
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's selfadjoint kernels (see coupled_modes.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>

#include "coupling/coupled_modes.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/reduced_model.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = 3.14159265358979323846;

CylinderReferenceSpec cylinder(int radial_modes, double body_mass, const Eigen::Vector3d& body_inertia,
                               const Eigen::Vector3d& xi = Eigen::Vector3d(0, 0, 2)) {
  CylinderReferenceSpec s;
  s.radial_modes = radial_modes;
  s.reference_point = xi;
  s.body_mass = body_mass;
  s.body_inertia = body_inertia.asDiagonal();
  return s;
}

LiquidCoupling standard(int radial_modes = 3) {
  return upright_cylinder_coupling(cylinder(radial_modes, 2000.0, Eigen::Vector3d(3000, 3000, 1500)));
}

double asymmetry(const Eigen::MatrixXd& A) { return (A - A.transpose()).norm() / A.norm(); }

TEST(CylinderReference, BesselRootsAndSloshMasses) {
  EXPECT_NEAR(bessel_j1_prime_zero(1), 1.841184, 1e-6);
  EXPECT_NEAR(bessel_j1_prime_zero(2), 5.331443, 1e-6);
  EXPECT_NEAR(bessel_j1_prime_zero(3), 8.536316, 1e-6);
  const LiquidCoupling c = standard(3);
  ASSERT_EQ(c.lambda.size(), 6);
  const double mL = 1000.0 * kPi;
  EXPECT_NEAR(c.liquid_mass, mL, 1e-9);
  for (int s = 0; s < 3; ++s) {
    const double k = bessel_j1_prime_zero(s + 1);
    EXPECT_NEAR(c.lambda(2 * s), k * std::tanh(k), 1e-12);
    const double mu = c.density / c.lambda(2 * s);
    const double expected = mL * 2.0 * std::tanh(k) / (k * (k * k - 1.0));
    EXPECT_NEAR(c.c_alpha.row(2 * s).squaredNorm() / mu, expected, 1e-9 * expected);      // x member
    EXPECT_NEAR(c.c_alpha(2 * s + 1, 1) * c.c_alpha(2 * s + 1, 1) / mu, expected, 1e-9 * expected);  // y member
  }
}

// The liquid block of M_r is rho times a Gram matrix (docs/theory.md section 2): with many exact modes
// its Schur complement on the rigid dofs must stay positive semidefinite. This checks c_beta and
// the I_l series against each other, since they were derived independently.
TEST(CylinderReference, LiquidBlockIsAGramMatrix) {
  const ReducedModel r = build_reduced_model(upright_cylinder_coupling(cylinder(60, 0.0, Eigen::Vector3d::Zero())),
                                             120, false);
  Matrix6d schur = r.liquid_rigid_mass;
  for (int n = 0; n < r.num_modes; ++n) {
    Vector6d b;
    b << r.c_alpha.row(n).transpose(), r.c_beta.row(n).transpose();
    schur -= b * b.transpose() / r.modal_mass(n);
  }
  const Eigen::SelfAdjointEigenSolver<Matrix6d> es(schur);
  const Eigen::VectorXd ev = es.eigenvalues();
  std::printf("fixed-part eigenvalues with 120 modes: %.6g %.6g %.6g %.6g %.6g %.6g; m_0/m_L = %.6f\n", ev(0), ev(1),
              ev(2), ev(3), ev(4), ev(5), schur(0, 0) / r.liquid_mass);
  EXPECT_GE(ev.minCoeff(), -1e-9 * ev.maxCoeff());
  EXPECT_GT(schur(0, 0), 0.5 * r.liquid_mass);  // h = R: the fixed mass is a bit over half the liquid
}

TEST(ReducedModel, BlocksSymmetryAndPositivity) {
  const LiquidCoupling c = standard(3);
  for (bool gravity : {false, true}) {
    const ReducedModel r = build_reduced_model(c, 6, gravity);
    ASSERT_EQ(r.M.rows(), 12);
    EXPECT_LE(asymmetry(r.M), 1e-12);
    EXPECT_LE((r.K - r.K.transpose()).norm(), 1e-12 * r.K.norm());
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(r.M).info(), Eigen::Success);
    using Matrix12d = Eigen::Matrix<double, 12, 12>;
    const Matrix12d M12 = r.M;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix12d>(M12).eigenvalues().minCoeff(), 0.0);
    // Layout of docs/theory.md section 2.
    EXPECT_DOUBLE_EQ(r.M(0, 0), c.density / c.lambda(0));
    EXPECT_DOUBLE_EQ(r.M(0, 6), c.c_alpha(0, 0));
    EXPECT_DOUBLE_EQ(r.M(0, 10), c.c_beta(0, 1));
    EXPECT_DOUBLE_EQ(r.M(6, 6), c.body_mass + c.liquid_mass);
    EXPECT_DOUBLE_EQ(r.M(6, 10), c.liquid_mass * c.ell0.z());  // -m_L [ell0 x]_{x,y} = m_L ell0_z
    EXPECT_DOUBLE_EQ(r.M(10, 6), c.liquid_mass * c.ell0.z());
    EXPECT_DOUBLE_EQ(r.M(10, 10), c.body_inertia(1, 1) + c.liquid_inertia(1, 1));
    EXPECT_DOUBLE_EQ(r.K(0, 0), c.density * c.g);
    EXPECT_DOUBLE_EQ(r.K(0, 10), c.density * c.g * c.c_tilde(0, 1));
    EXPECT_EQ((r.K.block<3, 12>(6, 0).norm()), 0.0);  // xi never enters K
    EXPECT_EQ((r.K.bottomRightCorner<3, 3>().norm() > 0.0), gravity);
  }
  const ReducedModel r = build_reduced_model(c, 2, true);
  const std::vector<std::string> names = {"a1",     "a2",      "xi_x",    "xi_y",   "xi_z",
                                          "theta_x", "theta_y", "theta_z"};
  EXPECT_EQ(r.dof_names, names);
  EXPECT_EQ(r.dof_units.front(), "m^2");
  EXPECT_EQ(r.dof_units[2], "m");
  EXPECT_EQ(r.dof_units.back(), "rad");
}

TEST(ReducedModel, RejectsBadInput) {
  const LiquidCoupling c = standard(3);
  EXPECT_THROW(build_reduced_model(c, 7, false), std::invalid_argument);
  EXPECT_THROW(build_reduced_model(c, -1, false), std::invalid_argument);
  LiquidCoupling bad = c;
  bad.ell0.x() += 0.1;
  EXPECT_THROW(build_reduced_model(bad, 2, false), NumericalError);
  bad = c;
  bad.lambda(1) = 0.0;
  EXPECT_THROW(build_reduced_model(bad, 2, false), NumericalError);
  bad = c;
  bad.c_beta.conservativeResize(5, 3);
  EXPECT_THROW(build_reduced_model(bad, 2, false), NumericalError);
  bad = c;
  bad.liquid_inertia(0, 1) = 1.0;
  EXPECT_THROW(build_reduced_model(bad, 2, false), NumericalError);
}

// K_tt is the Hessian of V(theta) = -m_L g0 . (R(theta) ell0) with the exact rotation matrix.
TEST(ReducedModel, GravityStiffnessIsTheHessianOfV) {
  const double mL = 1234.0, g = 9.81;
  const Eigen::Vector3d g0(0, 0, -g);
  for (const Eigen::Vector3d& ell0 : {Eigen::Vector3d(0, 0, -1.5), Eigen::Vector3d(0.3, -0.2, -0.7)}) {
    auto V = [&](const Eigen::Vector3d& th) {
      const double a = th.norm();
      const Eigen::Matrix3d Rm = a > 0 ? Eigen::AngleAxisd(a, th / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
      return -mL * g0.dot(Rm * ell0);
    };
    const double h = 1e-4;
    Eigen::Matrix3d H;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d ei = h * Eigen::Vector3d::Unit(i), ej = h * Eigen::Vector3d::Unit(j);
        H(i, j) = (V(ei + ej) - V(ei - ej) - V(-ei + ej) + V(-ei - ej)) / (4 * h * h);
      }
    const Eigen::Matrix3d K = gravity_rotation_stiffness(mL, g0, ell0);
    EXPECT_LE((K - H).norm(), 1e-6 * K.norm());
  }
  // Liquid cg 1.5 m below xi: restoring m_L g d in pitch and roll, nothing in yaw.
  const Eigen::Matrix3d K = gravity_rotation_stiffness(mL, g0, Eigen::Vector3d(0, 0, -1.5));
  EXPECT_NEAR(K(0, 0), mL * g * 1.5, 1e-9);
  EXPECT_NEAR(K(1, 1), mL * g * 1.5, 1e-9);
  EXPECT_NEAR(K(2, 2), 0.0, 1e-12);
  // Above xi: an inverted pendulum.
  EXPECT_LT(gravity_rotation_stiffness(mL, g0, Eigen::Vector3d(0, 0, 1.5))(0, 0), 0.0);
}

TEST(ReducedModel, ForcePowerAndLiquidLoad) {
  const LiquidCoupling c = standard(3);
  const ReducedModel r = build_reduced_model(c, 6, true);
  const Eigen::Vector3d R(120.0, -40.0, 75.0), A(0.8, -0.1, 0.3);
  const Eigen::VectorXd F = reduced_force(r, R, A);
  const Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(12, -1.0, 2.0);
  const Eigen::Vector3d uA = v.segment<3>(6) + Eigen::Vector3d(v.segment<3>(9)).cross(A - c.xi);
  EXPECT_NEAR(F.dot(v), R.dot(uA), 1e-12 * R.norm() * uA.norm());
  // Body equations with the liquid load: m_S xi'' = R + f, I_S theta'' = (x_A - xi) x R + m.
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(12, 0.3, -0.2);
  const Eigen::VectorXd qdd = r.M.llt().solve(F - r.K * q);
  const Vector6d load = liquid_load_on_tank(r, q, qdd);
  EXPECT_LE((c.body_mass * qdd.segment<3>(6) - R - load.head<3>()).norm(), 1e-10 * R.norm());
  EXPECT_LE((c.body_inertia * qdd.segment<3>(9) - (A - c.xi).cross(R) - load.tail<3>()).norm(), 1e-10 * R.norm());
  // U + V = q^T K q / 2.
  const ReducedEnergies e = reduced_energies(r, q, v);
  EXPECT_NEAR(e.interaction + e.gravity, 0.5 * q.dot(r.K * q), 1e-12 * std::abs(q.dot(r.K * q)));
  EXPECT_NEAR(e.kinetic, 0.5 * v.dot(r.M * v), 1e-12 * v.dot(r.M * v));
}

// N = 0: the rigid body carrying the liquid's mass, static moment and I_l.
TEST(CoupledModes, NoModesLeavesTheRigidBody) {
  const LiquidCoupling c = standard(3);
  const ReducedModel r = build_reduced_model(c, 0, true);
  ASSERT_EQ(r.M.rows(), 6);
  Matrix6d expected = Matrix6d::Zero();
  expected.topLeftCorner<3, 3>() = (c.body_mass + c.liquid_mass) * Eigen::Matrix3d::Identity();
  expected.topRightCorner<3, 3>() = -c.liquid_mass * cross_matrix(c.ell0);
  expected.bottomLeftCorner<3, 3>() = c.liquid_mass * cross_matrix(c.ell0);
  expected.bottomRightCorner<3, 3>() = c.body_inertia + c.liquid_inertia;
  EXPECT_LE((r.M - expected).norm(), 1e-12 * expected.norm());

  const CoupledModes free = compute_coupled_modes(build_reduced_model(c, 0, false));
  EXPECT_EQ(free.num_rigid(), 6);
  EXPECT_EQ(free.label[0], "translation x");
  EXPECT_EQ(free.label[3], "rotation about (1, 0, 0)");
  EXPECT_EQ(free.label[5], "rotation about (0, 0, 1)");

  // Gravity stiffness on: yaw stays free, pitch and roll become pendulum oscillations about the
  // combined centre of mass: omega^2 = K_yy / (I_yy - (m_L ell0_z)^2 / (m_S + m_L)).
  const CoupledModes m = compute_coupled_modes(r);
  ASSERT_EQ(m.num_rigid(), 4);
  EXPECT_EQ(m.label[3], "rotation about (0, 0, 1)");
  const double I = c.body_inertia(1, 1) + c.liquid_inertia(1, 1);
  const double coupling = c.liquid_mass * c.ell0.z();
  const double w2 = r.rotation_stiffness(1, 1) / (I - coupling * coupling / (c.body_mass + c.liquid_mass));
  const Eigen::VectorXd w = oscillation_omegas(m);
  ASSERT_EQ(w.size(), 2);
  EXPECT_NEAR(w(0) * w(0), w2, 1e-10 * w2);
  EXPECT_NEAR(w(1) * w(1), w2, 1e-10 * w2);
}

TEST(CoupledModes, EigenpairsKernelAndOrthogonality) {
  const LiquidCoupling c = standard(5);
  for (bool gravity : {false, true}) {
    const ReducedModel r = build_reduced_model(c, 10, gravity);
    const CoupledModes m = compute_coupled_modes(r);
    const int n = 16;
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd phi = m.shapes.col(k);
      const double res = (r.K * phi - m.omega_squared(k) * r.M * phi).norm();
      EXPECT_LE(res, 1e-9 * r.K.norm() * phi.norm()) << m.label[k];
      if (k < m.num_rigid()) continue;
      for (int j = 0; j < m.num_rigid(); ++j) EXPECT_NEAR(m.shapes.col(j).dot(r.M * phi), 0.0, 1e-9 * r.M.norm());
    }
    // Yaw is free in both cases (alpha~ has no component about up); without K_tt the free-surface
    // effect alone makes pitch and roll statically unstable (`angle-petit`: K is indefinite).
    EXPECT_EQ(m.free_rotations, 1);
    EXPECT_NEAR(m.rotation_axes.col(0).z(), 1.0, 1e-12);
    int unstable = 0;
    for (CoupledModeKind k : m.kind) unstable += k == CoupledModeKind::unstable;
    EXPECT_EQ(unstable, gravity ? 0 : 2);
  }
  // Liquid cg off the vertical through xi: K_tt indefinite, nothing rotates freely.
  const ReducedModel off = build_reduced_model(
      upright_cylinder_coupling(cylinder(3, 2000.0, Eigen::Vector3d(3000, 3000, 1500), Eigen::Vector3d(0.3, 0, 2))), 6,
      true);
  const CoupledModes m = compute_coupled_modes(off);
  EXPECT_EQ(m.free_rotations, 0);
  EXPECT_EQ(m.kind[3], CoupledModeKind::unstable);
}

TEST(CoupledModes, SingularMassIsAnError) {
  // Axisymmetric liquid, no body: nothing carries inertia about the axis.
  const ReducedModel r =
      build_reduced_model(upright_cylinder_coupling(cylinder(3, 0.0, Eigen::Vector3d::Zero())), 6, true);
  EXPECT_THROW(compute_coupled_modes(r), NumericalError);
}

// m_S, I_S -> infinity: the tank is held, the coupled sloshing frequencies are the fixed-tank ones.
TEST(CoupledModes, HeavyBodyGivesFixedTankFrequencies) {
  const LiquidCoupling c = upright_cylinder_coupling(cylinder(10, 1e12, Eigen::Vector3d::Constant(1e12)));
  const ReducedModel r = build_reduced_model(c, 20, true);
  const CoupledModes m = compute_coupled_modes(r);
  std::vector<double> slosh;
  for (int k = 0; k < m.omega.size(); ++k)
    if (m.kind[k] == CoupledModeKind::oscillation && m.sloshing_fraction(k) > 0.5) slosh.push_back(m.omega(k));
  ASSERT_EQ(slosh.size(), 20u);
  double worst = 0.0;
  for (int n = 0; n < 20; ++n) worst = std::max(worst, std::abs(slosh[n] - r.omega(n)) / r.omega(n));
  std::printf("heavy body: max relative gap to fixed-tank frequencies %.3e\n", worst);
  EXPECT_LE(worst, 1e-6);
}

// Finite body mass, rotation blocked by a huge I_S: the first lateral coupled frequency against
// the 2-DOF hand model (rigid m_S + m_0, slosh mass m_1 on k_1 = m_1 omega_1^2, free-free):
//   omega^2 = omega_1^2 (m_S + m_0 + m_1) / (m_S + m_0),  m_0 = m_L - m_1.
TEST(CoupledModes, FiniteBodyMatchesTwoDofHandModel) {
  const double mS = 2000.0;
  const LiquidCoupling c = upright_cylinder_coupling(cylinder(30, mS, Eigen::Vector3d::Constant(1e14)));
  const double mL = c.liquid_mass;
  const double w1 = std::sqrt(c.g * c.lambda(0));
  const double m1 = c.c_alpha(0, 0) * c.c_alpha(0, 0) * c.lambda(0) / c.density;
  const double hand = w1 * std::sqrt((mS + mL) / (mS + mL - m1));
  auto first_lateral = [&](int N) {
    const Eigen::VectorXd w = oscillation_omegas(compute_coupled_modes(build_reduced_model(c, N, true)));
    for (int k = 0; k < w.size(); ++k)
      if (w(k) > 0.5 * w1) return w(k);
    return 0.0;
  };
  // First pair only: the reduced model is the hand model (up to the 1e-14 rotational leak).
  const double two = first_lateral(2);
  EXPECT_NEAR(two, hand, 1e-9 * hand);
  // All 60 modes: the other slosh masses respond quasi-statically; the exact value is the first
  // root of m_S + D_xx(omega) = 0, D_xx = m_L - sum m_n + sum m_n omega_n^2 / (omega_n^2 - omega^2).
  const double all = first_lateral(60);
  auto secular = [&](double w) {
    double s = mS + mL;
    for (int n = 0; n < 60; n += 2) {
      const double mn = c.c_alpha(n, 0) * c.c_alpha(n, 0) * c.lambda(n) / c.density;
      const double wn2 = c.g * c.lambda(n);
      s += mn * w * w / (wn2 - w * w);
    }
    return s;
  };
  double lo = w1 * (1 + 1e-12), hi = std::sqrt(c.g * c.lambda(2)) * (1 - 1e-12);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (secular(mid) > 0 ? hi : lo) = mid;
  }
  EXPECT_NEAR(all, 0.5 * (lo + hi), 1e-9 * all);
  // Rotation free (I_S = 3000 kg m^2): pitch coupling moves the frequency further.
  const LiquidCoupling free_rot = upright_cylinder_coupling(cylinder(30, mS, Eigen::Vector3d(3000, 3000, 1500)));
  const Eigen::VectorXd wr = oscillation_omegas(compute_coupled_modes(build_reduced_model(free_rot, 60, true)));
  std::printf("fixed-tank omega_1 %.10f | hand model %.10f | reduced N=2 %.10f | N=60 %.10f | secular %.10f rad/s\n",
              w1, hand, two, all, 0.5 * (lo + hi));
  std::printf("with pitch free (I_S = 3000): coupled omegas %.10f %.10f %.10f %.10f rad/s\n", wr(0), wr(1), wr(2),
              wr(3));
}

}  // namespace
}  // namespace sloshfem
