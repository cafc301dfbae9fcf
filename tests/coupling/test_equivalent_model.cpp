// Equivalent mechanical models (spring-mass and pendulum) fitted with Ceres to the liquid dynamic
// mass D(omega): closed-form upright cylinder (coupling/reduced_cylinder_reference.hpp) against
// Dodge's formulas, a synthetic rectangular box (two lateral directions, different frequencies),
// D_mech against an independent Lagrangian of the mechanical system, truncation warnings, exports.
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's kernels (see coupled_modes.cpp).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "coupling/dynamic_mass.hpp"
#include "io/results/equivalent_export.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/equivalent_validation.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/reduced_model.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;
const Eigen::Vector3d kXi(0.0, 0.0, 2.0);  // load point on the axis, above the liquid

LiquidCoupling cylinder(double H, int radial_modes = 3, const Eigen::Vector3d& xi = kXi) {
  CylinderReferenceSpec s;
  s.radius = 1.0;
  s.depth = H;
  s.radial_modes = radial_modes;
  s.reference_point = xi;
  s.body_mass = 2000.0;
  s.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  return upright_cylinder_coupling(s);
}

// Dodge's closed forms for the upright cylinder (R = 1).
struct Dodge {
  double omega, mass_fraction, height, length;  // height: slosh mass above the liquid cg
};
Dodge dodge(double H, int n) {
  const double k = bessel_j1_prime_zero(n);
  return {std::sqrt(kG * k * std::tanh(k * H)), 2.0 * std::tanh(k * H) / (k * (k * k - 1.0) * H),
          0.5 * H - 2.0 / k * std::tanh(0.5 * k * H), 1.0 / (k * std::tanh(k * H))};
}

// 50 frequencies on the band, none on the fit grid or on a pole.
std::vector<double> check_frequencies(const EquivalentModelSummary& s, const DynamicMassModel& dm) {
  std::vector<double> w;
  for (int j = 0; j < 50; ++j) {
    const double om = s.band_low * std::pow(s.band_high / s.band_low, (j + 0.2718281828) / 50.0);
    bool ok = true;
    for (double f : s.fit_omegas) ok = ok && std::abs(f - om) > 1e-6 * om;
    for (Eigen::Index n = 0; n < dm.pole_omega.size(); ++n) ok = ok && std::abs(dm.pole_omega(n) - om) > 1e-6 * om;
    if (ok) w.push_back(om);
  }
  return w;
}

// Worst relative error of the listed entries of D_mech against D at the frequencies (floor: 1e-9 of
// the entry's block scale, for entries that vanish by symmetry).
double worst_entry_error(const EquivalentModel& m, const DynamicMassModel& dm, const std::vector<double>& omegas,
                         const std::vector<std::pair<int, int>>& entries, double length) {
  double worst = 0.0;
  for (double w : omegas) {
    const Matrix6d D = dynamic_mass(dm, w), Dm = mechanical_dynamic_mass(m, w);
    for (auto [i, j] : entries) {
      const double scale = m.liquid_mass * (i >= 3 ? length : 1.0) * (j >= 3 ? length : 1.0);
      worst = std::max(worst, std::abs(Dm(i, j) - D(i, j)) / std::max(std::abs(D(i, j)), 1e-9 * scale));
    }
  }
  return worst;
}

// The fit of a model of `type` started 2 % off the exact parameters, pivot at the origin: the
// optimiser, not the start, has to find the answer.
EquivalentModelFit fit_from_perturbed_start(const ReducedModel& r, EquivalentModelType type) {
  EquivalentModelOptions o;
  o.type = type;
  o.initial_perturbation = 0.02;
  o.bottom = Eigen::Vector3d::Zero();
  return fit_equivalent_model(r, o);
}

const std::vector<std::pair<int, int>> kLateralPitch = {{0, 0}, {1, 1}, {0, 4}, {1, 3}, {3, 3}, {4, 4}, {2, 2}};

TEST(EquivalentModel, CylinderFitRecoversDodgeFromPerturbedStart) {
  for (double H : {0.5, 1.0, 2.0}) {
    const LiquidCoupling c = cylinder(H);
    const ReducedModel r = build_reduced_model(c, 6, true);
    const DynamicMassModel dm = dynamic_mass_model(r);
    for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
      const EquivalentModelFit fit = fit_from_perturbed_start(r, type);
      const EquivalentModel& m = fit.model;
      const EquivalentModelSummary& s = fit.summary;
      ASSERT_EQ(m.oscillators.size(), 3u);
      EXPECT_EQ(s.pairs, 3);
      EXPECT_TRUE(s.converged) << s.termination;
      EXPECT_TRUE(s.warnings.empty()) << s.full_report();
      // The start was off (cost > 0), the end is exact.
      EXPECT_GT(s.initial_cost, 1e-6);
      EXPECT_LT(s.final_cost, 1e-20);
      double mass_sum = m.fixed_mass, first = 0.0, second = 0.0;
      for (int n = 0; n < 3; ++n) {
        const auto& osc = m.oscillators[n];
        const Dodge d = dodge(H, n + 1);
        EXPECT_NEAR(osc.omega, std::sqrt(kG * c.lambda(2 * n)), 1e-8 * osc.omega);  // input modes
        EXPECT_NEAR(osc.omega, d.omega, 1e-10 * d.omega);
        EXPECT_NEAR(osc.mass / c.liquid_mass, d.mass_fraction, 1e-3);
        EXPECT_NEAR(osc.mass / c.liquid_mass, d.mass_fraction, 1e-6 * d.mass_fraction);  // recovered
        EXPECT_NEAR(osc.mass_height, d.height, 1e-8);
        EXPECT_NEAR(osc.length, d.length, 1e-8 * d.length);
        EXPECT_NEAR(osc.hinge_height, d.height + d.length, 1e-8);
        EXPECT_NEAR(*m.above_bottom(osc.mass_height), d.height + 0.5 * H, 1e-8);
        mass_sum += osc.mass;
        first += osc.mass * osc.mass_height;
        second += osc.mass * osc.mass_height * osc.mass_height;
      }
      EXPECT_NEAR(mass_sum, c.liquid_mass, 1e-10 * c.liquid_mass);
      EXPECT_NEAR(m.total_mass(), c.liquid_mass, 1e-10 * c.liquid_mass);
      EXPECT_NEAR(m.fixed_mass * m.fixed_height + first, 0.0, 1e-9 * c.liquid_mass);  // liquid cg
      // I_0 = I_F - m_0 h_0^2 - sum m_n h_n^2 (I_F: Stokes-Zhukovsky pitch inertia about the cg).
      const double IF = c.liquid_inertia(1, 1) - c.liquid_mass * c.ell0.squaredNorm();
      EXPECT_NEAR(m.fixed_inertia(1, 1), IF - m.fixed_mass * m.fixed_height * m.fixed_height - second,
                  1e-8 * c.liquid_mass);
      EXPECT_NEAR(m.fixed_inertia(2, 2), 0.0, 1e-8 * c.liquid_mass);
      // D(omega) at 50 frequencies not used in the fit, lateral and pitch entries; K_s.
      const std::vector<double> omegas = check_frequencies(s, dm);
      ASSERT_GE(omegas.size(), 45u);
      const double err = worst_entry_error(m, dm, omegas, kLateralPitch, s.length_scale);
      EXPECT_LE(err, 1e-6);
      EXPECT_LE((mechanical_static_stiffness(m) - dm.static_stiffness).norm(), 1e-9 * dm.static_stiffness.norm());
      std::printf("h/R = %.1f %-11s: iterations %2d, cost %.2e -> %.2e, residual %.2e, D error at 50 check omegas "
                  "%.2e, cond %.2f\n",
                  H, to_string(type), s.iterations, s.initial_cost, s.final_cost, s.relative_residual, err,
                  s.jacobian_condition);
      for (int n = 0; n < 3; ++n) {
        const auto& osc = m.oscillators[n];
        const Dodge d = dodge(H, n + 1);
        std::printf("   n=%d omega %.12f (Dodge %.12f) m/m_L %.12f (Dodge %.12f) h %.12f (Dodge %.12f) L %.9f hinge %.9f\n",
                    n + 1, osc.omega, d.omega, osc.mass / c.liquid_mass, d.mass_fraction, osc.mass_height, d.height,
                    osc.length, osc.hinge_height);
      }
      std::printf("   m_0/m_L %.12f h_0 %.12f I_0 pitch %.9f kg m^2\n", m.fixed_mass / c.liquid_mass, m.fixed_height,
                  m.fixed_inertia(1, 1));
    }
  }
}

// The FE-independent part: closed-form modal values straight from the coupling vectors, no fit.
TEST(EquivalentModel, ClosedFormModalValuesAreDodge) {
  for (double H : {0.5, 1.0, 2.0})
    for (bool gravity : {false, true}) {
      const LiquidCoupling c = cylinder(H, 3, Eigen::Vector3d(0.0, 0.0, 0.3 * H));
      const ReducedModel r = build_reduced_model(c, 6, gravity);
      EquivalentModelOptions o;
      o.type = EquivalentModelType::pendulum;
      const EquivalentModel m = closed_form_equivalent_model(r, o);
      ASSERT_EQ(m.oscillators.size(), 3u);
      for (int n = 0; n < 3; ++n) {
        const Dodge d = dodge(H, n + 1);
        const auto& osc = m.oscillators[n];
        EXPECT_EQ(osc.direction, "xy");
        EXPECT_EQ(osc.modes, (std::vector<int>{2 * n, 2 * n + 1}));
        EXPECT_NEAR(osc.mass, c.c_alpha(2 * n, 0) * c.c_alpha(2 * n, 0) / r.modal_mass(2 * n), 1e-12 * osc.mass);
        EXPECT_NEAR(osc.mass / c.liquid_mass, d.mass_fraction, 1e-12);
        EXPECT_NEAR(osc.omega, d.omega, 1e-12 * d.omega);
        EXPECT_NEAR(osc.hinge_height, d.height + d.length, 1e-12);  // from w_n
        EXPECT_NEAR(osc.mass_height, d.height, 1e-12);
      }
      // The closed form reproduces D exactly (the cylinder is exactly representable).
      const DynamicMassModel dm = dynamic_mass_model(r);
      for (double w : {0.0, 1.0, 3.0, 5.5, 8.0, 12.0, 30.0}) {
        const Matrix6d D = dynamic_mass(dm, w);
        EXPECT_LE((mechanical_dynamic_mass(m, w) - D).norm(), 1e-11 * D.norm()) << "omega " << w;
      }
      EXPECT_LE((mechanical_static_stiffness(m) - dm.static_stiffness).norm(), 1e-10 * c.liquid_mass * kG);
    }
}

// ---- D_mech against an independent derivation: the exact nonlinear kinematics of the mechanical
// system (rotation exp([theta x]), spherical/planar pendulum geometry), M from the velocity
// Jacobian, K from the Hessian of the gravity + spring potential by central differences, then
// elimination of the oscillator coordinates: L(omega) = Z_uu - Z_us Z_ss^-1 Z_su, Z = K - omega^2 M.

Eigen::Matrix3d rotation(const Eigen::Vector3d& t) {
  const double a = t.norm();
  return a == 0.0 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, t / a).toRotationMatrix();
}

struct Lagrangian {
  Eigen::MatrixXd M, K;
  int n = 6;
};

Lagrangian mechanical_lagrangian(const EquivalentModel& m) {
  struct Dof {
    int osc;
    Eigen::Vector3d e;
    double stiffness, length;
  };
  std::vector<Dof> dofs;
  for (size_t i = 0; i < m.oscillators.size(); ++i) {
    const auto& o = m.oscillators[i];
    if (o.direction == "xy") {
      dofs.push_back({static_cast<int>(i), m.lateral_x, o.stiffness, o.length});
      dofs.push_back({static_cast<int>(i), m.lateral_y, o.stiffness_y, o.length_y});
    } else {
      dofs.push_back({static_cast<int>(i), o.axis, o.stiffness, o.length});
    }
  }
  const int n = 6 + static_cast<int>(dofs.size());
  const Eigen::Vector3d P = m.load_point;
  // Absolute position of oscillator i's mass for generalized coordinates q.
  auto mass_position = [&](int i, const Eigen::VectorXd& q) {
    const auto& o = m.oscillators[i];
    Eigen::Vector3d rel = Eigen::Vector3d::Zero();
    double lift = 0.0;  // pendulum on a gimbal: each swing s about its own axis, L above the mass
    for (size_t d = 0; d < dofs.size(); ++d)
      if (dofs[d].osc == i) {
        rel += q(6 + d) * dofs[d].e;
        lift += dofs[d].length - std::sqrt(dofs[d].length * dofs[d].length - q(6 + d) * q(6 + d));
      }
    Eigen::Vector3d body = o.mass_position + rel;
    if (m.type == EquivalentModelType::pendulum) body += lift * m.up;
    return Eigen::Vector3d(P + q.head<3>() + rotation(q.segment<3>(3)) * (body - P));
  };
  auto fixed_position = [&](const Eigen::VectorXd& q) {
    return Eigen::Vector3d(P + q.head<3>() + rotation(q.segment<3>(3)) * (m.fixed_position - P));
  };
  auto potential = [&](const Eigen::VectorXd& q) {
    double V = m.fixed_mass * m.g * m.up.dot(fixed_position(q));
    for (size_t i = 0; i < m.oscillators.size(); ++i) {
      V += m.oscillators[i].mass * m.g * m.up.dot(mass_position(static_cast<int>(i), q));
      if (m.type == EquivalentModelType::spring_mass)
        for (size_t d = 0; d < dofs.size(); ++d)
          if (dofs[d].osc == static_cast<int>(i)) V += 0.5 * dofs[d].stiffness * q(6 + d) * q(6 + d);
    }
    return V;
  };
  Lagrangian L;
  L.n = n;
  L.M = Eigen::MatrixXd::Zero(n, n);
  L.K = Eigen::MatrixXd::Zero(n, n);
  const double h1 = 1e-6;
  auto jacobian = [&](auto&& pos) {
    Eigen::MatrixXd J(3, n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = Eigen::VectorXd::Zero(n), qm = Eigen::VectorXd::Zero(n);
      qp(j) = h1;
      qm(j) = -h1;
      J.col(j) = (pos(qp) - pos(qm)) / (2 * h1);
    }
    return J;
  };
  const Eigen::MatrixXd J0 = jacobian(fixed_position);
  L.M += m.fixed_mass * J0.transpose() * J0;
  L.M.block<3, 3>(3, 3) += m.fixed_inertia;  // angular velocity = theta' at theta = 0
  for (size_t i = 0; i < m.oscillators.size(); ++i) {
    const Eigen::MatrixXd J = jacobian([&](const Eigen::VectorXd& q) { return mass_position(static_cast<int>(i), q); });
    L.M += m.oscillators[i].mass * J.transpose() * J;
  }
  const double h2 = 1e-4;
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      auto at = [&](double da, double db) {
        Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
        q(a) += da;
        q(b) += db;
        return potential(q);
      };
      const double v = (at(h2, h2) - at(h2, -h2) - at(-h2, h2) + at(-h2, -h2)) / (4 * h2 * h2);
      L.K(a, b) = L.K(b, a) = v;
    }
  return L;
}

Matrix6d eliminated_load(const Lagrangian& L, double omega) {
  const Eigen::MatrixXd Z = L.K - omega * omega * L.M;
  const int s = L.n - 6;
  Matrix6d out = Z.topLeftCorner<6, 6>();
  if (s > 0) out -= Z.topRightCorner(6, s) * Z.bottomRightCorner(s, s).partialPivLu().solve(Z.bottomLeftCorner(s, 6));
  return out;
}

// A hand-made model with a tilted up, an off-axis load point, a pair and two one-direction
// oscillators (one at a lateral offset), a fixed mass with a full inertia tensor.
EquivalentModel hand_model(EquivalentModelType type) {
  EquivalentModel m;
  m.type = type;
  m.g = kG;
  m.up = Eigen::Vector3d(0.1, -0.2, 1.0).normalized();
  m.lateral_x = (Eigen::Vector3d::UnitX() - m.up.x() * m.up).normalized();
  m.lateral_y = m.up.cross(m.lateral_x);
  m.liquid_cg = Eigen::Vector3d(0.1, 0.05, 0.6);
  m.load_point = Eigen::Vector3d(0.4, -0.3, 1.7);
  m.gravity_stiffness = true;
  auto add = [&](const char* dir, const Eigen::Vector3d& axis, double mass, double omega, double h, double off) {
    EquivalentOscillator o;
    o.direction = dir;
    o.axis = axis;
    o.mass = mass;
    o.omega = omega;
    o.stiffness = mass * omega * omega;
    o.length = kG / (omega * omega);
    o.mass_height = h;
    o.hinge_height = h + o.length;
    o.lateral_offset = off;
    o.mass_position = m.liquid_cg + h * m.up + off * m.up.cross(axis);
    o.hinge_position = o.mass_position + o.length * m.up;
    o.omega_y = omega;
    o.stiffness_y = o.stiffness;
    o.length_y = o.length;
    o.hinge_height_y = o.hinge_height;
    o.hinge_position_y = o.hinge_position;
    m.oscillators.push_back(o);
  };
  const Eigen::Vector3d e = (std::cos(0.5) * m.lateral_x + std::sin(0.5) * m.lateral_y);
  add("xy", m.lateral_x, 300.0, 3.5, -0.2, 0.0);
  add("x", e, 120.0, 5.0, 0.1, 0.15);
  add("y", m.up.cross(e), 40.0, 7.0, 0.25, -0.1);
  // A pair split in frequency (as a mesh splits one): lateral_y swings at its own omega.
  EquivalentOscillator& pair = m.oscillators.front();
  pair.omega_y = 3.7;
  pair.stiffness_y = pair.mass * pair.omega_y * pair.omega_y;
  pair.length_y = kG / (pair.omega_y * pair.omega_y);
  pair.hinge_height_y = pair.mass_height + pair.length_y;
  pair.hinge_position_y = pair.mass_position + pair.length_y * m.up;
  m.fixed_mass = 800.0;
  m.fixed_position = m.liquid_cg + Eigen::Vector3d(0.02, -0.03, -0.1);
  m.fixed_inertia << 150, 5, -3, 5, 140, 2, -3, 2, 60;
  m.liquid_mass = m.total_mass();
  return m;
}

TEST(EquivalentModel, MechanicalDynamicMassMatchesTheLagrangianOfTheMechanism) {
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    const EquivalentModel m = hand_model(type);
    const Lagrangian L = mechanical_lagrangian(m);
    const Matrix6d K = mechanical_static_stiffness(m);
    double worst = 0.0;
    for (double w : {0.0, 0.7, 2.0, 3.3, 4.2, 6.1, 7.5, 11.0}) {
      const Matrix6d mech = -w * w * mechanical_dynamic_mass(m, w) + K;
      const Matrix6d lag = eliminated_load(L, w);
      const double scale = w * w * mechanical_dynamic_mass(m, w).norm() + K.norm();
      worst = std::max(worst, (mech - lag).norm() / scale);
    }
    EXPECT_LE(worst, 1e-6) << to_string(type);
    std::printf("%-11s: -omega^2 D_mech + K_mech vs eliminated Lagrangian of the mechanism: %.2e (finite differences)\n",
                to_string(type), worst);
  }
  // Spring-mass and pendulum with k = m g / L and the same mass position are one system.
  const EquivalentModel a = hand_model(EquivalentModelType::spring_mass), b = hand_model(EquivalentModelType::pendulum);
  for (double w : {0.3, 4.0, 9.0})
    EXPECT_LE((mechanical_dynamic_mass(a, w) - mechanical_dynamic_mass(b, w)).norm(),
              1e-14 * mechanical_dynamic_mass(a, w).norm());
  EXPECT_THROW(mechanical_dynamic_mass(a, 5.0), NumericalError);
}

// ---- Synthetic rectangular box a x b, depth h (x in [-a/2, a/2], y in [-b/2, b/2], bottom z = 0):
// modes cos(k (x + a/2)), k = i pi / a (i odd couples to x), lambda = k tanh(k h), M_G-normalised
// zeta = sqrt(2/(a b)) cos(...), c_alpha = rho int zeta x = -2 rho sqrt(2/(a b)) b / k^2, so
// m = c_alpha^2 lambda / rho = 8 rho b tanh(k h) / (a k^3), m/m_L = 8 tanh(k h) / (k^3 a^2 h);
// slosh-mass height h/2 - (2/k) tanh(k h/2) above the cg; c_beta = (x_s - xi) x c_alpha,
// c_tilde = c_alpha x up / rho (alpha~ = X x up). I_l: the frozen inertia (any symmetric tensor
// keeps the coupling self-consistent for this test).
struct BoxMode {
  double k, lambda, mass, height;
  bool along_x;
};

LiquidCoupling box_coupling(double a, double b, double h, const Eigen::Vector3d& xi, std::vector<BoxMode>* modes) {
  const double rho = 1000.0;
  LiquidCoupling c;
  c.density = rho;
  c.g = kG;
  c.up = Eigen::Vector3d::UnitZ();
  c.liquid_mass = rho * a * b * h;
  c.xi = xi;
  c.frozen_cg = Eigen::Vector3d(0, 0, 0.5 * h);
  c.surface_centroid = Eigen::Vector3d(0, 0, h);
  c.ell0 = c.frozen_cg - xi;
  const double mL = c.liquid_mass;
  const Eigen::Matrix3d steiner = mL * (c.ell0.squaredNorm() * Eigen::Matrix3d::Identity() - c.ell0 * c.ell0.transpose());
  c.frozen_inertia = Eigen::Vector3d(mL * (b * b + h * h) / 12, mL * (a * a + h * h) / 12, mL * (a * a + b * b) / 12)
                         .asDiagonal();
  c.frozen_inertia += steiner;
  c.liquid_inertia = c.frozen_inertia;
  std::vector<BoxMode> list;
  for (int i : {1, 3}) {
    for (bool x : {true, false}) {
      const double L = x ? a : b;
      const double k = i * kPi / L;
      list.push_back({k, k * std::tanh(k * h), mL * 8.0 * std::tanh(k * h) / (k * k * k * L * L * h),
                      0.5 * h - 2.0 / k * std::tanh(0.5 * k * h), x});
    }
  }
  std::sort(list.begin(), list.end(), [](const BoxMode& p, const BoxMode& q) { return p.lambda < q.lambda; });
  const int n = static_cast<int>(list.size());
  c.lambda.resize(n);
  c.c_alpha = Eigen::MatrixXd::Zero(n, 3);
  c.c_beta = Eigen::MatrixXd::Zero(n, 3);
  c.c_tilde = Eigen::MatrixXd::Zero(n, 3);
  for (int r = 0; r < n; ++r) {
    const BoxMode& md = list[r];
    const double mu = rho / md.lambda;
    const double sign = r % 2 ? -1.0 : 1.0;  // eigenvector signs are arbitrary
    const Eigen::Vector3d ca = sign * std::sqrt(md.mass * mu) * (md.along_x ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
    const Eigen::Vector3d xs(0, 0, 0.5 * h + md.height);
    c.lambda(r) = md.lambda;
    c.c_alpha.row(r) = ca.transpose();
    c.c_beta.row(r) = (xs - xi).cross(ca).transpose();
    c.c_tilde.row(r) = (ca / rho).cross(c.up).transpose();
  }
  if (modes) *modes = list;
  return c;
}

TEST(EquivalentModel, BoxFitsTwoIndependentDirections) {
  const double a = 2.0, b = 1.2, h = 0.8;
  std::vector<BoxMode> modes;
  const LiquidCoupling c = box_coupling(a, b, h, Eigen::Vector3d(0.3, -0.2, 1.5), &modes);
  const ReducedModel r = build_reduced_model(c, 4, true);
  const DynamicMassModel dm = dynamic_mass_model(r);
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    const EquivalentModelFit fit = fit_from_perturbed_start(r, type);
    const EquivalentModel& m = fit.model;
    ASSERT_EQ(m.oscillators.size(), 4u);
    EXPECT_EQ(fit.summary.pairs, 0);
    EXPECT_TRUE(fit.summary.warnings.empty()) << fit.summary.full_report();
    EXPECT_GT(fit.summary.initial_cost, 1e-6);
    double total = m.fixed_mass;
    for (int n = 0; n < 4; ++n) {
      const auto& osc = m.oscillators[n];
      const BoxMode& md = modes[n];
      EXPECT_EQ(osc.direction, md.along_x ? "x" : "y");
      EXPECT_NEAR(osc.omega, std::sqrt(kG * md.lambda), 1e-8 * osc.omega);
      EXPECT_NEAR(osc.mass, md.mass, 1e-6 * md.mass);
      EXPECT_NEAR(osc.mass_height, md.height, 1e-8);
      EXPECT_NEAR(osc.lateral_offset, 0.0, 1e-8);
      EXPECT_NEAR(std::abs(osc.axis.dot(md.along_x ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY())), 1.0, 1e-12);
      total += osc.mass;
      std::printf("box %-11s osc %d (%s): omega %.10f (input %.10f), m/m_L %.10f (8 tanh(kh)/(k^3 L^2 h) = %.10f), "
                  "h %.8f\n",
                  to_string(type), n + 1, osc.direction.c_str(), osc.omega, std::sqrt(kG * md.lambda),
                  osc.mass / c.liquid_mass, md.mass / c.liquid_mass, osc.mass_height);
    }
    EXPECT_NEAR(total, c.liquid_mass, 1e-10 * c.liquid_mass);
    EXPECT_NEAR(m.oscillators[0].omega / m.oscillators[1].omega, std::sqrt(modes[0].lambda / modes[1].lambda), 1e-9);
    const std::vector<double> omegas = check_frequencies(fit.summary, dm);
    std::vector<std::pair<int, int>> entries = kLateralPitch;
    entries.push_back({5, 5});  // yaw: off-axis xi
    entries.push_back({0, 5});
    const double err = worst_entry_error(m, dm, omegas, entries, fit.summary.length_scale);
    EXPECT_LE(err, 1e-6);
    std::printf("box %-11s: %zu check omegas, worst entry error %.2e, residual %.2e, %d iterations\n",
                to_string(type), omegas.size(), err, fit.summary.relative_residual, fit.summary.iterations);
  }
}

TEST(EquivalentModel, TooFewOscillatorsReportsResidualAndWarning) {
  const ReducedModel r = build_reduced_model(cylinder(1.0), 6, true);
  EquivalentModelOptions o;
  o.num_oscillators = 1;
  const EquivalentModelFit fit = fit_equivalent_model(r, o);
  const EquivalentModelSummary& s = fit.summary;
  EXPECT_EQ(s.oscillators, 1);
  EXPECT_EQ(s.dropped_modes.size(), 4u);
  EXPECT_GT(s.relative_residual, o.warning_residual);
  ASSERT_FALSE(s.warnings.empty());
  bool residual_warning = false;
  for (const auto& w : s.warnings) residual_warning = residual_warning || w.find("fit residual") != std::string::npos;
  EXPECT_TRUE(residual_warning);
  const std::string report = s.full_report();
  EXPECT_NE(report.find("WARNING"), std::string::npos);
  EXPECT_NE(report.find("Relative residual"), std::string::npos);
  // The dropped slosh mass is in the fixed part.
  EXPECT_NEAR(fit.model.total_mass(), r.liquid_mass, 1e-10 * r.liquid_mass);
  EXPECT_NEAR(fit.model.fixed_mass, r.liquid_mass - fit.model.oscillators[0].mass, 1e-9);
  std::printf("one oscillator for three pairs: residual %.3e, check %.3e, D_inf %.3e\n%s", s.relative_residual,
              s.max_check_error, s.high_frequency_error, report.c_str());
}

// Holding the frequencies at the sloshing frequencies (no spurious resonance) with too few
// oscillators: the pole stays put, the other parameters absorb what they can, the residual is shown.
TEST(EquivalentModel, HeldFrequenciesStayAtTheSloshingFrequencies) {
  const ReducedModel r = build_reduced_model(cylinder(1.0), 6, true);
  EquivalentModelOptions o;
  o.num_oscillators = 1;
  o.fix_frequencies = true;
  o.initial_perturbation = 0.02;
  const EquivalentModelFit fit = fit_equivalent_model(r, o);
  EXPECT_DOUBLE_EQ(fit.model.oscillators[0].omega, r.omega(0));
  EXPECT_TRUE(fit.summary.parameter_table[1].held);
  EXPECT_EQ(fit.summary.parameters, 10);
  EXPECT_FALSE(fit.summary.warnings.empty());
  EXPECT_NE(fit.summary.full_report().find("[held]"), std::string::npos);
  std::printf("held omega_1 = %.12f, residual %.3e, check %.3e\n", fit.model.oscillators[0].omega,
              fit.summary.relative_residual, fit.summary.max_check_error);
  // All oscillators held: still exact on the cylinder.
  o.num_oscillators = -1;
  const EquivalentModelFit all = fit_equivalent_model(r, o);
  EXPECT_LE(all.summary.max_check_error, 1e-10);
  EXPECT_NEAR(all.model.oscillators[2].mass, all.closed_form.oscillators[2].mass, 1e-9 * all.model.oscillators[2].mass);
}

// A pole without lateral slosh mass (a yaw-only mode, like the (1,1) mode of a box) cannot be
// represented by lateral oscillators: the fit runs and says so.
TEST(EquivalentModel, YawOnlyModeIsReportedNotHidden) {
  LiquidCoupling c = box_coupling(2.0, 1.2, 0.8, Eigen::Vector3d(0, 0, 1.5), nullptr);
  const int n = static_cast<int>(c.lambda.size());
  c.lambda.conservativeResize(n + 1);
  c.c_alpha.conservativeResize(n + 1, 3);
  c.c_beta.conservativeResize(n + 1, 3);
  c.c_tilde.conservativeResize(n + 1, 3);
  const double k = kPi * std::sqrt(1.0 / 4.0 + 1.0 / 1.44);
  c.lambda(n) = k * std::tanh(0.8 * k);
  c.c_alpha.row(n).setZero();
  c.c_tilde.row(n).setZero();
  c.c_beta.row(n) = Eigen::RowVector3d(0.0, 0.0, 40.0);
  const ReducedModel r = build_reduced_model(c, n + 1, true);
  const EquivalentModelFit fit = fit_equivalent_model(r, EquivalentModelOptions());
  EXPECT_EQ(fit.summary.oscillators, 4);
  ASSERT_EQ(fit.summary.nonlateral_modes.size(), 1u);
  bool flagged = false;
  for (const auto& w : fit.summary.warnings) flagged = flagged || w.find("not representable") != std::string::npos;
  EXPECT_TRUE(flagged) << fit.summary.full_report();
  std::printf("yaw-only mode: residual %.3e, check %.3e\n", fit.summary.relative_residual, fit.summary.max_check_error);
}

TEST(EquivalentModel, OneDirectionOscillatorsForPairsAreAlsoExact) {
  const ReducedModel r = build_reduced_model(cylinder(1.0), 6, false);
  EquivalentModelOptions o;
  o.merge_degenerate_pairs = false;
  const EquivalentModelFit fit = fit_equivalent_model(r, o);
  ASSERT_EQ(fit.model.oscillators.size(), 6u);
  EXPECT_EQ(fit.model.oscillators[0].direction, "x");
  EXPECT_EQ(fit.model.oscillators[1].direction, "y");
  EXPECT_LE(fit.summary.max_check_error, 1e-10);
  double slosh = 0.0;
  for (const auto& osc : fit.model.oscillators) slosh += osc.mass;
  EXPECT_NEAR(fit.model.fixed_mass, r.liquid_mass - slosh, 1e-9);  // = m_L - 2 sum m_n: a different, exact model
}

// At h/R = 0.5 the (1,1) members carry 0.66 m_L each: as two one-direction oscillators (a pair a
// mesh split) the 3-D m_0 is negative while each plane keeps 0.34 m_L rigid. A penalty on m_0 >= 0
// pulled the fit to m_1 = 0.5 m_L; the positivity that D_inf asks for is per plane.
TEST(EquivalentModel, SplitHeavyPairKeepsItsMassesWithNegativeFixedMass) {
  const ReducedModel r = build_reduced_model(cylinder(0.5), 6, true);
  EquivalentModelOptions o;
  o.merge_degenerate_pairs = false;
  o.initial_perturbation = 1e-3;
  const EquivalentModelFit fit = fit_equivalent_model(r, o);
  ASSERT_EQ(fit.model.oscillators.size(), 6u);
  for (size_t i = 0; i < 6; ++i)
    EXPECT_NEAR(fit.model.oscillators[i].mass, fit.closed_form.oscillators[i].mass, 1e-8 * r.liquid_mass) << i;
  EXPECT_NEAR(fit.model.oscillators[0].mass / r.liquid_mass, 0.660108467, 1e-8);
  EXPECT_LT(fit.model.fixed_mass, 0.0);
  double plane = r.liquid_mass;
  for (const auto& osc : fit.model.oscillators)
    if (osc.direction == "x") plane -= osc.mass;
  EXPECT_NEAR(fit.model.plane_fixed_mass.x(), plane, 1e-9 * r.liquid_mass);
  EXPECT_GT(fit.model.plane_fixed_mass.x(), 0.3 * r.liquid_mass);
  EXPECT_LE(fit.summary.max_check_error, 1e-9);
}

TEST(EquivalentModel, JsonAndCsvExports) {
  const ReducedModel r = build_reduced_model(cylinder(1.0), 6, true);
  EquivalentModelOptions o;
  o.bottom = Eigen::Vector3d::Zero();
  const EquivalentModelFit spring = fit_equivalent_model(r, o);
  o.type = EquivalentModelType::pendulum;
  o.bottom.reset();
  const EquivalentModelFit pendulum = fit_equivalent_model(r, o);
  const nlohmann::json j = nlohmann::json::parse(equivalent_models_json(spring, pendulum).dump());
  EXPECT_EQ(j["spring_mass"]["type"], "spring_mass");
  EXPECT_EQ(j["pendulum"]["type"], "pendulum");
  EXPECT_EQ(j["spring_mass"]["oscillators"].size(), 3u);
  EXPECT_NEAR(j["spring_mass"]["fixed"]["mass"].get<double>(), spring.model.fixed_mass, 1e-12);
  EXPECT_NEAR(j["spring_mass"]["reference"]["cg_above_bottom"].get<double>(), 0.5, 1e-15);
  EXPECT_TRUE(j["pendulum"]["reference"]["cg_above_bottom"].is_null());
  EXPECT_TRUE(j["pendulum"]["oscillators"][0]["hinge_height_above_bottom"].is_null());
  EXPECT_EQ(j["pendulum"]["oscillators"][0]["modes"], nlohmann::json::array({1, 2}));
  EXPECT_EQ(j["spring_mass"]["units"]["stiffness"], "N/m");
  EXPECT_LT(j["spring_mass"]["fit"]["relative_residual"].get<double>(), 1e-10);
  EXPECT_EQ(j["spring_mass"]["fit"]["parameters"].size(), 18u);
  EXPECT_TRUE(j["spring_mass"]["fit"]["warnings"].empty());

  const std::string csv = equivalent_model_csv(spring.model);
  std::istringstream in(csv);
  std::string line;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  ASSERT_EQ(lines.size(), 6u);  // header, three oscillators, the two planar fixed parts
  EXPECT_EQ(lines[0].rfind("index [-],type [-],direction [-],modes [-],mass [kg]", 0), 0u);
  EXPECT_EQ(lines[1].rfind("1,spring_mass,xy,1;2,", 0), 0u);
  for (std::size_t i = 1; i < lines.size(); ++i)
    EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), ','), std::count(lines[0].begin(), lines[0].end(), ',')) << i;
  // Issue 28 found 6: the fixed part (m_0, z_0, I_0) per plane is in the table.
  EXPECT_EQ(lines[4].rfind("fixed_x,fixed,x,", 0), 0u);
  EXPECT_EQ(lines[5].rfind("fixed_y,fixed,y,", 0), 0u);
  std::string m0 = lines[4].substr(std::string("fixed_x,fixed,x,,").size());
  EXPECT_NEAR(std::stod(m0.substr(0, m0.find(','))), spring.model.planar_fixed[0].mass, 1e-9 * spring.model.liquid_mass);
  const std::string pcsv = equivalent_model_csv(pendulum.model);
  EXPECT_NE(pcsv.find(",,"), std::string::npos);  // heights above an unknown bottom are empty
  // With the shape error bars: four more columns, set cells where a bar is given, empty where null.
  EquivalentErrorBars bars = missing_error_bars(3, "test");
  bars.oscillators[0] = {0.25, 1e-3, 2e-3, ""};
  bars.planes[1] = {0.5, 3e-3, 0.125, ""};
  std::istringstream with_bars(equivalent_model_csv(spring.model, &bars));
  std::vector<std::string> rows;
  while (std::getline(with_bars, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NE(rows[0].find(",pitch_inertia [kg m^2],mass_error [kg],mass_height_error [m],hinge_height_error [m],"
                         "pitch_inertia_error [kg m^2]"),
            std::string::npos);
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_EQ(std::count(rows[i].begin(), rows[i].end(), ','), std::count(rows[0].begin(), rows[0].end(), ',')) << i;
  EXPECT_EQ(rows[1].substr(rows[1].size() - std::string(",0.25,0.001,0.002,").size()), ",0.25,0.001,0.002,");
  EXPECT_EQ(rows[2].substr(rows[2].size() - 4), ",,,,");
  EXPECT_EQ(rows[5].substr(rows[5].size() - std::string(",0.5,0.003,,0.125").size()), ",0.5,0.003,,0.125");
  const std::string text = equivalent_full_report(spring);
  EXPECT_NE(text.find("Fixed mass m_0"), std::string::npos);
  std::printf("%s", text.c_str());
}

TEST(EquivalentModel, CylinderValidationTable) {
  const std::vector<EquivalentValidationRow> rows = validate_cylinder_equivalent_models();
  ASSERT_FALSE(rows.empty());
  double worst = 0.0;
  int cases = 0;
  for (const auto& row : rows) {
    worst = std::max(worst, row.relative_error);
    EXPECT_LE(row.relative_error, 1e-8) << row.case_name << " " << row.model << " " << row.quantity;
    if (row.quantity == "omega_1" && row.model == "spring_mass") ++cases;
  }
  EXPECT_EQ(cases, 3);
  std::printf("%s", equivalent_validation_table(rows).c_str());
}

TEST(EquivalentModel, BadInputIsRejected) {
  const ReducedModel r = build_reduced_model(cylinder(1.0), 6, true);
  EquivalentModelOptions o;
  o.band_high = 0.9;
  EXPECT_THROW(fit_equivalent_model(r, o), std::invalid_argument);
  o = EquivalentModelOptions();
  o.num_oscillators = -2;
  EXPECT_THROW(fit_equivalent_model(r, o), std::invalid_argument);
  // No modes: the fixed part only, reported.
  const EquivalentModelFit none = fit_equivalent_model(build_reduced_model(cylinder(1.0), 0, true), EquivalentModelOptions());
  EXPECT_TRUE(none.model.oscillators.empty());
  EXPECT_NEAR(none.model.fixed_mass, r.liquid_mass, 1e-9);
  EXPECT_FALSE(none.summary.warnings.empty());
}

}  // namespace
}  // namespace sloshfem
