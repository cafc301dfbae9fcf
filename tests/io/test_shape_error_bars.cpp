// Shape-dependent error bars through the pipeline (issue 28 deliver 4): on an upright cylinder,
// whose slosh masses, heights and hinges have closed forms, the meridian path's bars (difference to
// the order-raised solve) are the true error to within a factor two, and the 3-D path's (Richardson
// against the coarse mesh with half the eigenvalue order) bound it from above without being
// uselessly large; a 3-D run without an estimate has null bars with the reason.
// ctest label: slow
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

constexpr double kR = 1.0, kH = 1.0, kRho = 1000.0, kG = 9.81;
constexpr double kK1 = 1.8411837813406593;  // first zero of J1'

TankAnalysis analyse(const std::string& mesh, const std::string& method, bool estimate) {
  const test_support::TempDir tmp("sloshfem_shape_bars");
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("tank.yaml", "tank: {shape: cylinder, radius: 1.0, length: 2.0}\n"
                                                     "fill: {height: 1.0}\nliquid: {density: 1000.0}\n"
                                                     "gravity: [0, 0, -9.81]\nmesh: " + mesh + "\n"
                                                     "analysis: {modes: 6, method: " + method + "}\n"));
  a.estimate_errors = estimate;
  run_analysis(a, Stage::coupling);
  return a;
}

struct Exact {
  double mass, height, hinge;  // the (1,1) pair's slosh mass and its height and hinge above the bottom
};

Exact exact_first_pair() {
  const double t = std::tanh(kK1 * kH / kR);
  const double lambda = kK1 / kR * t;
  const double mass = 2 * kRho * M_PI * kR * kR * kR * t / (kK1 * (kK1 * kK1 - 1));
  const double height = kH - 2 * kR / kK1 * std::tanh(kK1 * kH / (2 * kR));
  return {mass, height, height + 1.0 / lambda};
}

struct Check {
  double bar, error;
};

// The first oscillator's bars and true errors: mass, mass height, hinge height.
std::array<Check, 3> first_pair(const TankAnalysis& a) {
  const EquivalentModel& spring = a.spring_mass->model;
  const EquivalentModel& pendulum = a.pendulum->model;
  const OscillatorErrorBars& b = a.equivalent_errors->oscillators.at(0);
  EXPECT_TRUE(b.mass && b.mass_height && b.hinge_height) << b.reason;
  const Exact e = exact_first_pair();
  const std::array<Check, 3> out = {
      Check{b.mass.value_or(0), std::abs(spring.oscillators[0].mass - e.mass)},
      Check{b.mass_height.value_or(0), std::abs(*spring.above_bottom(spring.oscillators[0].mass_height) - e.height)},
      Check{b.hinge_height.value_or(0), std::abs(*pendulum.above_bottom(pendulum.oscillators[0].hinge_height) - e.hinge)}};
  for (const char* name : {"mass", "height", "hinge"}) {
    const Check& c = out[std::size_t(name[0] == 'm' ? 0 : name[0] == 'h' && name[1] == 'e' ? 1 : 2)];
    std::printf("  %-6s bar %.3e  true error %.3e  bar/error %.2f\n", name, c.bar, c.error, c.bar / c.error);
  }
  return out;
}

TEST(ShapeErrorBars, MeridianBarsAreTheTrueErrorOfTheCylinderFirstPair) {
  const TankAnalysis a = analyse("{accuracy: 1e-3, order: 2, curved: true}", "axisymmetric", true);
  ASSERT_TRUE(a.equivalent_errors);
  std::printf("meridian, accuracy 1e-3 (%s):\n", a.equivalent_errors->method.c_str());
  for (const Check& c : first_pair(a)) {
    EXPECT_GT(c.bar, 0.5 * c.error);
    EXPECT_LT(c.bar, 2.0 * c.error);
  }
  for (const PlaneErrorBars& p : a.equivalent_errors->planes) EXPECT_TRUE(p.mass && p.height && p.pitch_inertia) << p.reason;
}

TEST(ShapeErrorBars, ThreeDBarsBoundTheTrueErrorFromAbove) {
  const TankAnalysis a = analyse("{size: 0.3, order: 2, curved: true}", "3d", true);
  ASSERT_TRUE(a.equivalent_errors);
  std::printf("3-D, size 0.3 (%s):\n", a.equivalent_errors->method.c_str());
  for (const Check& c : first_pair(a)) {
    EXPECT_GT(c.bar, c.error);
    EXPECT_LT(c.bar, 100.0 * c.error);
  }
  const TankAnalysis none = analyse("{size: 0.3, order: 2, curved: true}", "3d", false);
  ASSERT_TRUE(none.equivalent_errors);
  EXPECT_FALSE(none.equivalent_errors->oscillators.at(0).mass);
  EXPECT_EQ(none.equivalent_errors->oscillators.at(0).reason, "no error estimate in this run");
  EXPECT_FALSE(none.equivalent_errors->planes[0].mass);
}

}  // namespace
}  // namespace sloshfem
