// Equivalent models independent of mesh noise (issue 15, point 1): cos/sin partners split by the
// mesh are one "xy" oscillator, genuinely different pairs (box, elliptic section) stay apart, and
// the fixed part is Dodge's planar m_0, z_0, I_0, checked against the closed form on an upright
// cylinder at a fill no other test uses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "coupling/equivalent_model.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/temp_dir.hpp"

#ifndef SLOSHFEM_SOURCE_DIR
#error "SLOSHFEM_SOURCE_DIR must be defined by the build"
#endif

namespace sloshfem {
namespace {

TankAnalysis analyse(TankProblem problem) {
  TankAnalysis a;
  a.problem = std::move(problem);
  a.problem.body.reset();
  const ProgressFunction quiet = [](const std::string&, double) {};
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_mesh_stage(a, quiet);
  run_fe_stage(a, quiet);
  run_modes_stage(a, quiet);
  run_coupling_stage(a, quiet);
  return a;
}

TankAnalysis analyse_yaml(const std::string& yaml) {
  const test_support::TempDir tmp("sloshfem_pairs");
  return analyse(read_tank_file(tmp.write("tank.yaml", yaml)));
}

// Every lateral (m = 1) pair of an upright cylinder is one "xy" oscillator, and the planar fixed
// mass is m_L minus the modal slosh masses of the m = 1 modes along that plane's axis.
void expect_one_xy_per_pair(const TankAnalysis& a, const EquivalentModelFit& fit, const std::string& name) {
  ASSERT_TRUE(a.modes.azimuthal.has_value()) << name;
  const EquivalentModel& m = fit.model;
  const int N = a.reduced.num_modes;
  int m1 = 0;
  double mass_x = 0.0, mass_y = 0.0;
  for (int n = 0; n < N; ++n)
    if (a.modes.azimuthal->m[n] == 1) {
      ++m1;
      mass_x += a.quantities.slosh_mass(n, 0);
      mass_y += a.quantities.slosh_mass(n, 1);
    }
  // A pair cut by the mode count (m1 odd) leaves one one-direction oscillator.
  int xy = 0, single = 0;
  for (const auto& o : m.oscillators) {
    if (o.mass < 1e-6 * m.liquid_mass) continue;  // modes of other m the mesh mixed in (reported as notes)
    (o.direction == "xy" ? xy : single) += 1;
  }
  EXPECT_EQ(xy, m1 / 2) << name;
  EXPECT_EQ(single, m1 % 2) << name;
  const double mL = m.liquid_mass;
  double model_m1 = 0.0, tiny = 0.0;  // the m = 1 oscillators, and the mixed-in modes' (< 1e-6 m_L each)
  for (const auto& o : m.oscillators) (o.mass < 1e-6 * mL ? tiny : model_m1) += o.mass;
  for (int k = 0; k < 2 && single == 0; ++k) {
    EXPECT_NEAR(m.planar_fixed[k].mass, mL - model_m1 - tiny, 1e-9 * mL) << name;
    EXPECT_NEAR(m.planar_fixed[k].mass, mL - model_m1, 1e-6 * mL) << name;
  }
  // Against the modal slosh masses along each axis: equal to the mesh's cos/sin split (mean masses).
  EXPECT_NEAR(m.planar_fixed[0].mass, mL - mass_x, 2e-5 * mL) << name;
  EXPECT_NEAR(m.planar_fixed[1].mass, mL - mass_y, 2e-5 * mL) << name;
  if (single == 0) {
    EXPECT_NEAR(m.planar_fixed[0].mass, m.fixed_mass, 1e-12 * mL) << name;  // 3-D = planar
  }
  std::printf("%s: %d xy oscillators; planar m_0 %.9g kg, m_L - sum of the model's m = 1 masses %.9g kg (rel. %.2e), "
              "m_L - modal slosh masses along x %.9g kg (rel. %.2e)\n",
              name.c_str(), xy, m.planar_fixed[0].mass, mL - model_m1,
              std::abs(m.planar_fixed[0].mass - (mL - model_m1)) / mL, mL - mass_x,
              std::abs(m.planar_fixed[0].mass - (mL - mass_x)) / mL);
}

TEST(EquivalentPairs, DefaultCylinderHasOneXyOscillatorPerPair) {
  TankAnalysis a = analyse(read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/cylinder.yaml"));
  ASSERT_TRUE(a.spring_mass && a.pendulum);
  expect_one_xy_per_pair(a, *a.spring_mass, "cylinder.yaml spring-mass");
  expect_one_xy_per_pair(a, *a.pendulum, "cylinder.yaml pendulum");
}

// Dodge's planar closed form for the K lowest m = 1 radial orders: m_0 / m_L and z_0 above the cg.
std::pair<double, double> dodge_fixed(double R, double h, int K) {
  double m0 = 1.0, moment = 0.0;
  for (int s = 1; s <= K; ++s) {
    const double k = bessel_j1_prime_zero(s);
    const double mf = 2.0 * R * std::tanh(k * h / R) / (k * (k * k - 1.0) * h);
    const double hn = 0.5 * h - 2.0 * R / k * std::tanh(0.5 * k * h / R);
    m0 -= mf;
    moment -= mf * hn;
  }
  return {m0, moment / m0};
}

TEST(EquivalentPairs, PlanarFixedPartMatchesDodgeOnAnUprightCylinder) {
  const double R = 1.0, h = 0.83;
  TankAnalysis a = analyse_yaml(
      "tank: {shape: cylinder, radius: 1.0, length: 1.5}\nfill: {height: 0.83}\nliquid: {density: 1000.0}\n"
      "gravity: [0, 0, -9.81]\nmesh: {size: 0.1, order: 2, curved: true}\nanalysis: {modes: 24}\n");
  ASSERT_TRUE(a.spring_mass.has_value());
  int K = 0;
  for (int n = 0; n < a.reduced.num_modes; ++n) K += a.modes.azimuthal->m[n] == 1 ? 1 : 0;
  K /= 2;
  ASSERT_GE(K, 3);
  const auto [m0, z0] = dodge_fixed(R, h, K);
  for (const EquivalentModelFit* fit : {&*a.spring_mass, &*a.pendulum}) {
    const EquivalentModel& m = fit->model;
    for (int plane = 0; plane < 2; ++plane) {
      const PlanarFixedPart& p = m.planar_fixed[plane];
      EXPECT_NEAR(p.mass / m.liquid_mass, m0, 1e-3 * m0) << to_string(m.type) << " plane " << plane;
      EXPECT_NEAR(p.height, z0, 2e-3 * R) << to_string(m.type) << " plane " << plane;
      std::printf("%s plane %d, %d m = 1 pairs: m_0/m_L %.6f (Dodge %.6f, rel. %.2e), z_0 %.6f m (Dodge %.6f, "
                  "error %.2e R), I_0 %.6g kg m^2\n",
                  to_string(m.type), plane, K, p.mass / m.liquid_mass, m0, std::abs(p.mass / m.liquid_mass - m0) / m0,
                  p.height, z0, std::abs(p.height - z0) / R, p.pitch_inertia);
    }
  }
}

TEST(EquivalentPairs, DifferentSectionsStayApart) {
  const char* tanks[] = {
      "tank: {shape: box, size: [1.0, 1.1, 1.0]}\nfill: {height: 0.5}\nliquid: {density: 1000.0}\n"
      "mesh: {size: 0.15, order: 2}\nanalysis: {modes: 4}\n",
      "tank: {shape: ellipsoid, semi_axes: [1.0, 1.08, 0.8]}\nfill: {fraction: 0.5}\nliquid: {density: 1000.0}\n"
      "mesh: {size: 0.2, order: 2, curved: true}\nanalysis: {modes: 4}\n"};
  for (const char* yaml : tanks) {
    const TankAnalysis a = analyse_yaml(yaml);
    ASSERT_TRUE(a.spring_mass.has_value());
    int x = 0, y = 0;
    for (const auto& o : a.spring_mass->model.oscillators) {
      EXPECT_NE(o.direction, "xy") << yaml;
      x += o.direction == "x" && o.mass > 1e-6 * a.reduced.liquid_mass ? 1 : 0;
      y += o.direction == "y" && o.mass > 1e-6 * a.reduced.liquid_mass ? 1 : 0;
    }
    EXPECT_GE(x, 1) << yaml;
    EXPECT_GE(y, 1) << yaml;
    // The planar fixed masses differ: each plane removes only its own oscillators.
    const EquivalentModel& m = a.spring_mass->model;
    EXPECT_GT(m.planar_fixed[0].mass, m.fixed_mass);
    EXPECT_GT(m.planar_fixed[1].mass, m.fixed_mass);
  }
}

TEST(EquivalentPairs, PairToleranceFollowsTheErrorEstimate) {
  // Closed-form cylinder with the y members' masses perturbed by 3e-5 (a mesh-like split): merged
  // under the default tolerance (1e-4) and under an estimate of 2e-5 per mode, kept apart under 1e-6.
  CylinderReferenceSpec spec;
  LiquidCoupling c = upright_cylinder_coupling(spec);
  for (Eigen::Index n = 1; n < c.c_alpha.rows(); n += 2) {
    const double s = std::sqrt(1.0 + 3e-5);
    c.c_alpha.row(n) *= s;
    c.c_beta.row(n) *= s;
    c.c_tilde.row(n) *= s;
  }
  const ReducedModel r = build_reduced_model(c, static_cast<int>(c.lambda.size()), true);
  EquivalentModelOptions options;
  options.fit = false;
  auto pairs = [&](const EquivalentModelOptions& o) {
    int p = 0;
    for (const auto& osc : closed_form_equivalent_model(r, o).oscillators) p += osc.direction == "xy" ? 1 : 0;
    return p;
  };
  EXPECT_EQ(pairs(options), spec.radial_modes);
  options.mode_error_estimate = Eigen::VectorXd::Constant(r.num_modes, 2e-5);
  EXPECT_EQ(pairs(options), spec.radial_modes);
  options.mode_error_estimate = Eigen::VectorXd::Constant(r.num_modes, 5e-7);
  EXPECT_EQ(pairs(options), 0);
  options.mode_error_estimate.resize(0);
  options.pair_tolerance = 1e-6;
  EXPECT_EQ(pairs(options), 0);
  options.pair_tolerance = -1.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("pair_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace sloshfem
