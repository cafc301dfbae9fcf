// Damping estimates (docs/damping.md): the FE wall integral against its closed form on upright
// cylinders, the boundary-layer estimate against the Stephens correlation (3 fills, 2
// viscosities), the damped state-space model, damped D(omega) and the equivalent dampers.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include "coupling/damping.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "fem/errors.hpp"
#include "io/pipeline/damping_stage.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

constexpr double kG = 9.81;
constexpr double kK11 = 1.8411837813406593;  // first zero of J1'

// Upright cylinder R = 1, depth h, curved P2 at size 0.2, 4 modes, damping stage run.
TankAnalysis analyse_cylinder(double depth, double nu) {
  const test_support::TempDir tmp("sloshfem_damping");
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "tank: {shape: cylinder, radius: 1.0, length: %.17g}\n"
                "fill: {height: %.17g}\n"
                "liquid: {density: 1000.0, kinematic_viscosity: %.17g}\n"
                "gravity: [0, 0, -9.81]\n"
                "mesh: {size: 0.2, order: 2, curved: true}\n"
                "analysis: {modes: 4}\n",
                depth + 0.5, depth, nu);
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("tank.yaml", yaml));
  const ProgressFunction quiet = [](const std::string&, double) {};
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_mesh_stage(a, quiet);
  run_fe_stage(a, quiet);
  run_modes_stage(a, quiet);
  return a;
}

// Closed form of (D3) for the (1,1) mode of an upright cylinder R = 1 at depth h:
// u = J1(k r) cos(theta) cosh(k (z + h)) / cosh(k h); wall = side + bottom, energy = lambda int_Gamma0 u^2.
double cylinder_wall_zeta(double h, double nu) {
  const double k = kK11, s = std::sinh(2.0 * k * h), c = std::cosh(k * h);
  const double side = (0.5 * h + s / (4.0 * k)) + k * k * (-0.5 * h + s / (4.0 * k));
  const double bottom = 0.5 * (k * k - 1.0);
  const double wall = (side + bottom) / (c * c);                    // / (pi J1(k)^2)
  const double energy = std::tanh(k * h) * (k * k - 1.0) / (2.0 * k);  // / (pi J1(k)^2)
  const double omega = std::sqrt(kG * k * std::tanh(k * h));
  return 0.5 * std::sqrt(nu / (2.0 * omega)) * wall / energy;
}

TEST(Damping, WallTermMatchesClosedFormAndStephensBand) {
  const double fills[3] = {0.4, 1.0, 2.0};
  const double viscosities[2] = {1e-6, 1e-5};
  for (double h : fills) {
    TankAnalysis a = analyse_cylinder(h, viscosities[0]);
    for (double nu : viscosities) {
      a.problem.kinematic_viscosity = nu;
      run_damping_stage(a);
      ASSERT_TRUE(a.damping.has_value());
      const double exact_wall = cylinder_wall_zeta(h, nu);
      int compared = 0;
      for (int n = 0; n < 2; ++n) {  // the (1,1) pair
        const ModeDampingEstimate& m = a.damping->modes[n];
        ASSERT_TRUE(m.stephens.has_value()) << "h " << h << " mode " << n + 1;
        EXPECT_EQ(m.mikishev.has_value(), h >= 1.0);
        EXPECT_EQ(m.interior_method, "fe_hessian");
        // P2 at size 0.2: the trace gradient carries an O(h^2) error of a few percent.
        EXPECT_NEAR(m.zeta_wall, exact_wall, 0.06 * exact_wall) << "h " << h << " nu " << nu;
        // Interior term: O(nu) against the O(sqrt(nu)) layers.
        EXPECT_LT(m.zeta_interior, 0.2 * m.zeta_wall);
        EXPECT_NEAR(m.zeta, m.zeta_wall + m.zeta_interior, 1e-15);
        // The correlation scatters by tens of percent about its data and laminar theory (no contact
        // line, no meniscus) lies below experiments: a factor-of-two band around Stephens.
        const double ratio = m.zeta / *m.stephens;
        EXPECT_GE(ratio, 0.5);
        EXPECT_LE(ratio, 2.0);
        std::printf("h/R %.1f nu %.0e mode %d: zeta %.4e (wall %.4e exact %.4e, interior %.2e, film %.3e), "
                    "Stephens %.4e, ratio %.3f%s\n",
                    h, nu, n + 1, m.zeta, m.zeta_wall, exact_wall, m.zeta_interior, m.zeta_surface_film, *m.stephens,
                    ratio, m.mikishev ? (", Mikishev ratio " + std::to_string(m.zeta / *m.mikishev)).c_str() : "");
        ++compared;
      }
      EXPECT_EQ(compared, 2);
    }
  }
}

TEST(Damping, ClosedFormWallTermIsTheDeepLiquidLimit) {
  // (D3) for deep liquid: (1/2) sqrt(nu / (2 omega)) (k^2 + 1) / (k^2 - 1), docs/damping.md.
  const double nu = 1e-6, k = kK11;
  const double deep = 0.5 * std::sqrt(nu / (2.0 * std::sqrt(kG * k))) * (k * k + 1.0) / (k * k - 1.0);
  EXPECT_NEAR(cylinder_wall_zeta(8.0, nu), deep, 1e-9 * deep);
  EXPECT_NEAR(deep / (std::sqrt(nu) * std::pow(kG, -0.25)), 0.558, 1e-3);
}

TEST(Damping, CorrelationsOnlyForUprightCylinders) {
  EXPECT_NEAR(stephens_damping_ratio(1e-6, 1.0, 10.0, kG), 0.79e-3 * std::pow(kG, -0.25), 1e-9);
  EXPECT_NEAR(mikishev_damping_ratio(1e-6, 1.0, kG), 0.83e-3 * std::pow(kG, -0.25), 1e-12);
  const test_support::TempDir tmp("sloshfem_damping");
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("sphere.yaml",
                                       "tank: {shape: sphere, radius: 1.0}\nfill: {fraction: 0.5}\n"
                                       "liquid: {density: 1000.0, name: water}\nmesh: {size: 0.3, order: 1}\n"
                                       "analysis: {modes: 2}\n"));
  const ProgressFunction quiet = [](const std::string&, double) {};
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_mesh_stage(a, quiet);
  run_fe_stage(a, quiet);
  run_modes_stage(a, quiet);
  ASSERT_TRUE(a.damping.has_value());
  for (const auto& m : a.damping->modes) {
    EXPECT_FALSE(m.stephens.has_value());
    EXPECT_FALSE(m.mikishev.has_value());
    EXPECT_TRUE(m.mikishev_sphere.has_value());  // the sphere's own correlation, on its first pair
    EXPECT_EQ(m.interior_method, "lamb_deep_water");
    EXPECT_GT(m.zeta, 0.0);
  }
}

TEST(Damping, SphereCorrelationFormAndFillDependence) {
  // At h = R both branches give delta = 0.131 B^0.359 (continuous); B = 10^4 nu / (g^1/2 (2R)^3/2).
  const double nu = 1e-6, R = 0.5;
  const double B = 1e4 * nu / (std::sqrt(kG) * std::pow(2.0 * R, 1.5));
  const double half = 0.131 * std::pow(B, 0.359) / (2.0 * M_PI);
  EXPECT_NEAR(mikishev_sphere_damping_ratio(nu, R, R, kG), half, 1e-15);
  EXPECT_NEAR(mikishev_sphere_damping_ratio(nu, R, R * (1 + 1e-12), kG), half, 1e-12 * half);
  EXPECT_NEAR(mikishev_sphere_damping_ratio(nu, R, 0.5 * R, kG), 2.0 * half, 1e-15);  // R/h
  EXPECT_NEAR(mikishev_sphere_damping_ratio(nu, R, 1.5 * R, kG), half * 1.23 / 0.73, 1e-12);
  EXPECT_THROW(mikishev_sphere_damping_ratio(nu, R, 0.0, kG), InputError);
  EXPECT_THROW(mikishev_sphere_damping_ratio(nu, R, 2.0 * R, kG), InputError);
}

// The boundary-layer estimate against the sphere correlation, R = 1, water, curved P2 at size
// 0.25, below and above half full (the two branches). Measured: ratio 0.20 at h/R = 0.6 and 0.094
// at h/R = 1.4. The band [0.05, 1] says that laminar theory on a clean surface (no contact-line,
// meniscus or film losses) stays below the experiments the correlation fits, as it does for the
// cylinder against Stephens (0.65 to 0.79), and within a factor of 20: the correlation's B^0.359
// against laminar theory's Ga^-1/2 makes the ratio drift as Ga^-0.141 with tank size and
// viscosity, and its fill factor rises towards full where laminar theory falls (docs/damping.md).
TEST(Damping, SphereBoundaryLayerAgainstMikishevBand) {
  const test_support::TempDir tmp("sloshfem_damping");
  const ProgressFunction quiet = [](const std::string&, double) {};
  for (const double h : {0.6, 1.4}) {
    char yaml[512];
    std::snprintf(yaml, sizeof yaml,
                  "tank: {shape: sphere, radius: 1.0}\nfill: {height: %.17g}\n"
                  "liquid: {density: 1000.0, kinematic_viscosity: 1.0e-6}\ngravity: [0, 0, -9.81]\n"
                  "mesh: {size: 0.25, order: 2, curved: true}\nanalysis: {modes: 3}\n",
                  h);
    TankAnalysis a;
    a.problem = read_tank_file(tmp.write("sphere.yaml", yaml));
    run_mesh_stage(a, quiet);
    run_fe_stage(a, quiet);
    run_modes_stage(a, quiet);
    ASSERT_TRUE(a.damping.has_value());
    int compared = 0;
    for (int n = 0; n < 2; ++n) {  // the first lateral pair
      const ModeDampingEstimate& m = a.damping->modes[n];
      ASSERT_TRUE(m.mikishev_sphere.has_value()) << "h " << h << " mode " << n + 1;
      EXPECT_FALSE(m.stephens.has_value());
      EXPECT_NEAR(*m.mikishev_sphere, mikishev_sphere_damping_ratio(1e-6, 1.0, h, kG), 1e-9 * *m.mikishev_sphere);
      const double ratio = m.zeta / *m.mikishev_sphere;
      std::printf("sphere h/R %.1f mode %d: zeta %.4e (wall %.4e, interior %.2e, film %.3e), Mikishev sphere %.4e, "
                  "ratio %.3f (with the film %.3f)\n",
                  h, n + 1, m.zeta, m.zeta_wall, m.zeta_interior, m.zeta_surface_film, *m.mikishev_sphere, ratio,
                  (m.zeta + m.zeta_surface_film) / *m.mikishev_sphere);
      EXPECT_GE(ratio, 0.05);
      EXPECT_LE(ratio, 1.0);
      ++compared;
    }
    EXPECT_EQ(compared, 2);
    EXPECT_FALSE(a.damping->modes[2].mikishev_sphere.has_value());
  }
}

// The reduced model of the closed-form cylinder coupling (no mesh), 3 radial orders.
ReducedModel reference_reduced() {
  CylinderReferenceSpec spec;
  spec.depth = 1.0;
  spec.body_mass = 500.0;
  spec.body_inertia = 100.0 * Eigen::Matrix3d::Identity();
  return build_reduced_model(upright_cylinder_coupling(spec), 6, true);
}

Eigen::VectorXd test_zeta(int n) {
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z(i) = 0.004 * (1 + i / 2);  // pairs share a ratio
  return z;
}

TEST(Damping, DampedStateSpacePolesAndResponse) {
  const DynamicMassModel dm = dynamic_mass_model(reference_reduced());
  const Eigen::VectorXd zeta = test_zeta(static_cast<int>(dm.pole_omega.size()));
  const StateSpaceModel ss = build_damped_state_space(dm, zeta);
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Eigen::MatrixXd>(ss.A).eigenvalues();
  for (Eigen::Index n = 0; n < dm.pole_omega.size(); ++n) {
    const double w = dm.pole_omega(n);
    const std::complex<double> expected(-zeta(n) * w, w * std::sqrt(1.0 - zeta(n) * zeta(n)));
    double best = INFINITY;
    for (Eigen::Index k = 0; k < poles.size(); ++k) best = std::min(best, std::abs(poles(k) - expected));
    EXPECT_LE(best, 1e-10 * w) << "mode " << n + 1;
  }
  for (double w : {0.3, 2.9, 3.0, 4.5, 12.0}) {
    const Eigen::MatrixXcd H = frequency_response(ss, w);
    const Eigen::MatrixXcd D = damped_dynamic_mass(dm, zeta, w);
    EXPECT_LE((H - D).norm(), 1e-10 * D.norm()) << "omega " << w;
  }
  // Zero damping gives the undamped D; D(0) keeps m_L in translation.
  const Eigen::MatrixXcd D0 = damped_dynamic_mass(dm, Eigen::VectorXd::Zero(zeta.size()), 2.0);
  EXPECT_LE((D0.real() - dynamic_mass(dm, 2.0)).norm(), 1e-12 * D0.norm());
  EXPECT_LE((damped_dynamic_mass(dm, zeta, 0.0).real() - low_frequency_mass(dm)).norm(), 1e-12 * D0.norm());
}

TEST(Damping, EquivalentDampersReproduceDampedD) {
  const ReducedModel r = reference_reduced();
  const DynamicMassModel dm = dynamic_mass_model(r);
  const Eigen::VectorXd zeta = test_zeta(r.num_modes);
  EquivalentModelOptions options;
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    options.type = type;
    const EquivalentModelFit fit = fit_equivalent_model(r, options);
    const std::vector<OscillatorDamper> dampers = oscillator_dampers(fit.model, zeta);
    ASSERT_EQ(dampers.size(), fit.model.oscillators.size());
    for (size_t i = 0; i < dampers.size(); ++i) {
      const auto& o = fit.model.oscillators[i];
      EXPECT_NEAR(dampers[i].c, 2.0 * zeta(o.modes.front()) * o.mass * o.omega, 1e-12 * dampers[i].c);
    }
    for (double w : {0.5, 2.0, 3.1, 5.0, 9.0}) {
      const Eigen::MatrixXcd D = damped_dynamic_mass(dm, zeta, w);
      const Eigen::MatrixXcd Dm = damped_mechanical_dynamic_mass(fit.model, dampers, w, fit.model.load_point);
      // Translation and pitch entries (Dodge's model: the closed-form cylinder is exactly representable).
      const std::array<int, 4> idx = {0, 1, 3, 4};
      double err = 0.0, ref = 0.0;
      for (int a : idx)
        for (int b : idx) {
          err += std::norm(Dm(a, b) - D(a, b));
          ref += std::norm(D(a, b));
        }
      EXPECT_LE(std::sqrt(err / ref), 1e-7) << to_string(type) << " omega " << w;
    }
  }
}

}  // namespace
}  // namespace sloshfem
