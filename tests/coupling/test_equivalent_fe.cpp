// Equivalent mechanical models fitted to D(omega) of reduced models built from finite-element
// couplings (issue "equivalent models", FE acceptance): the upright cylinder at h/R = 0.5, 1, 2 with
// the default data/tanks/cylinder.yaml settings (curved P2, size 0.055), a rectangular box (two
// directions with different frequencies) and a capsule with ellipsoidal domes.
// ctest label: slow
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "coupling/equivalent_model.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "modal/analytic_modes.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

// The analysis up to the reduced model, without the body (the liquid alone in a moving tank).
TankAnalysis analyse(const std::string& yaml, int modes) {
  const test_support::TempDir tmp("sloshfem_eqfe");
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("tank.yaml", yaml));
  a.problem.modes = modes;
  a.problem.body.reset();
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(a, Stage::coupling);
  return a;
}

// Relative frequency error of the oscillator that represents FE mode n (either direction of a pair).
double frequency_error(const EquivalentModel& m, const ReducedModel& r, int n) {
  for (const auto& o : m.oscillators)
    for (size_t k = 0; k < o.modes.size(); ++k)
      if (o.modes[k] == n) {
        const double w = k == 0 ? o.omega : o.omega_y;
        return std::abs(w - r.omega(n)) / r.omega(n);
      }
  return INFINITY;
}

// The fit the pipeline made: of the liquid alone about its cg, on the plain truncation (the static
// residual of the omitted modes stays in a.reduced's D(omega), which N oscillators cannot carry).
const EquivalentModelFit& pipeline_fit(const TankAnalysis& a, EquivalentModelType type) {
  const std::optional<EquivalentModelFit>& fit = type == EquivalentModelType::pendulum ? a.pendulum : a.spring_mass;
  if (!fit) throw std::logic_error("the pipeline made no equivalent-model fit");
  return *fit;
}

const EquivalentOscillator* oscillator_of(const EquivalentModel& m, int n) {
  for (const auto& o : m.oscillators)
    for (int k : o.modes)
      if (k == n) return &o;
  return nullptr;
}

// Every acceptance point that does not depend on the tank: exact FE frequencies for every
// oscillator, masses summing to m_L, the closed-form masses kept by the fit, D reproduced at the
// check frequencies (lateral and pitch entries against D itself; every entry against the
// representable part the fit targets).
void expect_faithful(const TankAnalysis& a, const EquivalentModelFit& fit, const std::string& name) {
  const EquivalentModel& m = fit.model;
  const EquivalentModelSummary& s = fit.summary;
  ASSERT_FALSE(m.oscillators.empty()) << name;
  ASSERT_EQ(m.oscillators.size(), fit.closed_form.oscillators.size()) << name;
  for (size_t i = 0; i < m.oscillators.size(); ++i)
    for (int n : m.oscillators[i].modes) EXPECT_LE(frequency_error(m, a.reduced, n), 1e-8) << name << " mode " << n + 1;
  EXPECT_NEAR(m.total_mass(), a.reduced.liquid_mass, 1e-10 * a.reduced.liquid_mass) << name;
  for (size_t i = 0; i < m.oscillators.size(); ++i)
    EXPECT_NEAR(m.oscillators[i].mass, fit.closed_form.oscillators[i].mass, 1e-6 * fit.closed_form.oscillators[i].mass)
        << name << " oscillator " << i + 1;
  // cos/sin partners that the mesh splits within its discretisation error are one xy oscillator
  // with their mean values (issue 15), so D is reproduced to the split, not to rounding.
  EXPECT_LE(s.max_check_error_lateral_pitch, 1e-4) << name;
  EXPECT_LE(s.max_check_error, 1e-9) << name;
  EXPECT_LE(s.unrepresentable_fraction, 1e-4) << name;
  std::printf("%-28s %-11s %zu oscillators: D error lateral/pitch %.2e, all entries %.2e (not representable %.2e), "
              "D_rep %.2e, %d iterations\n",
              name.c_str(), to_string(m.type), m.oscillators.size(), s.max_check_error_lateral_pitch,
              s.max_check_error_full, s.unrepresentable_fraction, s.max_check_error, s.iterations);
}

std::string cylinder_yaml(double depth) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "tank: {shape: cylinder, radius: 1.0, length: %.17g}\n"
                "fill: {height: %.17g}\n"
                "liquid: {density: 1000.0}\n"
                "gravity: [0, 0, -9.81]\n"
                "mesh: {size: 0.055, order: 2, curved: true}\n",
                depth + 1.0, depth);
  return buf;
}

void check_cylinder(double H) {
  // 24 modes reach the (1,3) pair (k = 8.536) at every depth ratio here.
  const TankAnalysis a = analyse(cylinder_yaml(H), 24);
  ASSERT_TRUE(a.modes.azimuthal.has_value());
  const double k1 = bessel_prime_zero(1, 1);
  const double dodge = 2.0 * std::tanh(k1 * H) / (k1 * (k1 * k1 - 1.0) * H);
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    const EquivalentModelFit& fit = pipeline_fit(a, type);
    char name[64];
    std::snprintf(name, sizeof name, "cylinder h/R=%g", H);
    expect_faithful(a, fit, name);
    // The first three lateral pairs (m = 1, radial index 1..3), found by shape: both members of
    // each have an oscillator at their own FE frequency.
    int pairs = 0;
    for (int n = 0; n < a.reduced.num_modes; ++n) {
      if (a.modes.azimuthal->m(n) != 1 || a.modes.azimuthal->fraction(n) < 0.9) continue;
      const EquivalentOscillator* osc = oscillator_of(fit.model, n);
      ASSERT_NE(osc, nullptr) << name << " mode " << n + 1;
      EXPECT_LE(frequency_error(fit.model, a.reduced, n), 1e-8) << name << " mode " << n + 1;
      ++pairs;
    }
    EXPECT_GE(pairs, 6) << name << ": the first three m = 1 pairs";
    const EquivalentOscillator* first = oscillator_of(fit.model, 0);
    ASSERT_NE(first, nullptr);
    const double m1 = first->mass / fit.model.liquid_mass;
    EXPECT_NEAR(m1, dodge, 1e-3 * dodge) << name;
    std::printf("%s %s: m_1/m_L %.9f (Dodge %.9f, rel %.2e), omega_1 %.10f (FE %.10f)\n", name, to_string(type), m1,
                dodge, std::abs(m1 - dodge) / dodge, first->omega, a.reduced.omega(0));
  }
}

TEST(EquivalentModelFE, CylinderHalfRadiusDeep) { check_cylinder(0.5); }
TEST(EquivalentModelFE, CylinderOneRadiusDeep) { check_cylinder(1.0); }
TEST(EquivalentModelFE, CylinderTwoRadiiDeep) { check_cylinder(2.0); }

TEST(EquivalentModelFE, BoxHasTwoDirectionsWithTheirOwnFrequencies) {
  const TankAnalysis a = analyse(
      "tank: {shape: box, size: [1.2, 0.8, 1.0]}\n"
      "fill: {height: 0.5}\n"
      "liquid: {density: 1000.0}\n"
      "gravity: [0, 0, -9.81]\n"
      "mesh: {size: 0.1, order: 2}\n",
      12);
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    const EquivalentModelFit& fit = pipeline_fit(a, type);
    expect_faithful(a, fit, "box 1.2 x 0.8, depth 0.5");
    // The heaviest x and y oscillators are the (1,0) and (0,1) modes: k = pi/1.2 and pi/0.8.
    const EquivalentOscillator *x = nullptr, *y = nullptr;
    for (const auto& osc : fit.model.oscillators) {
      if (osc.direction == "x" && (!x || osc.mass > x->mass)) x = &osc;
      if (osc.direction == "y" && (!y || osc.mass > y->mass)) y = &osc;
    }
    ASSERT_TRUE(x && y);
    const double kx = std::acos(-1.0) / 1.2, ky = std::acos(-1.0) / 0.8;
    EXPECT_NEAR(x->omega, std::sqrt(9.81 * kx * std::tanh(0.5 * kx)), 1e-3 * x->omega);
    EXPECT_NEAR(y->omega, std::sqrt(9.81 * ky * std::tanh(0.5 * ky)), 1e-3 * y->omega);
    EXPECT_GT(std::abs(x->omega - y->omega), 0.1 * x->omega);
  }
}

TEST(EquivalentModelFE, CapsuleWithDomes) {
  const TankAnalysis a = analyse(
      "tank: {shape: capsule, radius: 1.5, length: 4.0, domes: {bottom: {ellipsoidal: 0.7}, top: {ellipsoidal: 0.7}}}\n"
      "fill: {fraction: 0.6}\n"
      "liquid: {density: 1141.0}\n"
      "gravity: [0, 0, -25.0]\n"
      "mesh: {size: 0.15, order: 2, curved: true}\n",
      12);
  for (EquivalentModelType type : {EquivalentModelType::spring_mass, EquivalentModelType::pendulum}) {
    expect_faithful(a, pipeline_fit(a, type), "capsule, 0.7 domes, 60 %");
  }
}

}  // namespace
}  // namespace sloshfem
