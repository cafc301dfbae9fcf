// `sloshfem sweep` across fill levels (issue 7 acceptance):
//  (a) match_oscillators_by_shape follows a mode family when frequencies of different families
//      cross between levels (ranking by frequency would swap the columns), takes the first of a
//      split cos/sin pair, and leaves a level without that shape empty;
//  (b) the capsule of data/tanks/capsule.yaml over 9 fill fractions 0.1 .. 0.9 (coarse mesh): every
//      level has the first lateral mode, which is the (m = 1, no nodal circle) mode at every level;
//      its frequency never falls as the tank fills, both it and the slosh mass match the upright
//      cylinder's (1, 0) mode while the surface is in the barrel, and both curves are smooth (bounded
//      second differences with at most one change of curvature: no spike from a mixed-in mode).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/app/sweep.hpp"
#include "tests/cli_harness.hpp"

namespace {

using sloshfem::match_oscillators_by_shape;
using TempDir = sloshfem::test_support::TempDir;

TEST(SweepModeMatching, FollowsShapesWhenFrequenciesCross) {
  // A horizontal tank where the transverse "y" mode drops below the longitudinal "x" one as it fills.
  const std::vector<std::vector<std::string>> shapes = {
      {},                    // no free surface / no oscillator
      {"x#0", "y#0", "x#1"},  // reference level: the columns are x#0, y#0, x#1
      {"y#0", "x#0", "x#1"},  // crossing
      {"y#0", "x#1"},         // x#0 absent
  };
  const auto columns = match_oscillators_by_shape(shapes, 3);
  ASSERT_EQ(columns.size(), 4u);
  EXPECT_EQ(columns[0], (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(columns[1], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(columns[2], (std::vector<int>{1, 0, 2})) << "ranking by frequency would mix x#0 and y#0";
  EXPECT_EQ(columns[3], (std::vector<int>{-1, 0, 1}));
}

TEST(SweepModeMatching, SplitPairsAndFewerShapesThanColumns) {
  // Tank of revolution: a cos/sin pair the fit kept apart has one shape; the second copy is skipped.
  const std::vector<std::vector<std::string>> shapes = {
      {"m=1,circles=0", "m=1,circles=0", "m=1,circles=1"},
      {"m=1,circles=0", "m=1,circles=1", "m=1,circles=1"},
  };
  const auto columns = match_oscillators_by_shape(shapes, 3);
  EXPECT_EQ(columns[0], (std::vector<int>{0, 2, -1}));
  EXPECT_EQ(columns[1], (std::vector<int>{0, 1, -1}));
  EXPECT_EQ(match_oscillators_by_shape({}, 3).size(), 0u);
}

TEST(SweepModeMatching, NegligibleOscillatorsTakeNoColumn) {
  // A mode the mesh mixed into a lateral one (empty key, below 1e-6 m_L) sits between two real ones.
  const std::vector<std::vector<std::string>> shapes = {
      {"m=1,circles=0", "", "m=1,circles=1"},
      {"m=1,circles=0", "m=1,circles=1", ""},
  };
  const auto columns = match_oscillators_by_shape(shapes, 3);
  EXPECT_EQ(columns[0], (std::vector<int>{0, 2, -1}));
  EXPECT_EQ(columns[1], (std::vector<int>{0, 1, -1}));
}

using sloshfem::test_support::binary;
using sloshfem::test_support::shell_quote;

std::vector<double> values(const nlohmann::json& sweep, const std::string& column) {
  std::vector<double> v;
  for (const auto& x : sweep.at("columns").at(column).at("values"))
    v.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  return v;
}

// Smoothness of samples y_i at equally spaced x: no second difference above `max_curvature` of the
// range, and at most one sign change of the second differences (ignoring those below 1e-3 of the
// range, mesh noise). A level that picked another mode shows as a spike: two sign changes.
::testing::AssertionResult smooth(const std::vector<double>& y, double max_curvature) {
  const auto [lo, hi] = std::minmax_element(y.begin(), y.end());
  const double range = *hi - *lo;
  if (!(range > 0)) return ::testing::AssertionFailure() << "flat or NaN curve";
  int sign_changes = 0, last_sign = 0;
  for (std::size_t i = 1; i + 1 < y.size(); ++i) {
    const double second = (y[i + 1] - 2 * y[i] + y[i - 1]) / range;
    if (std::abs(second) > max_curvature)
      return ::testing::AssertionFailure() << "second difference " << second << " x range at level " << i;
    if (std::abs(second) < 1e-3) continue;
    const int sign = second > 0 ? 1 : -1;
    sign_changes += last_sign != 0 && sign != last_sign;
    last_sign = sign;
  }
  if (sign_changes > 1) return ::testing::AssertionFailure() << sign_changes << " changes of curvature";
  return ::testing::AssertionSuccess();
}

TEST(SweepCapsule, NineFillFractionsGiveSmoothFirstModeCurves) {
  TempDir tmp;
  const std::string out = tmp.file("sweep"), log = tmp.file("sweep.log");
  const std::string command = shell_quote(binary()) + " sweep " +
                              shell_quote(sloshfem::test_support::source_path("data/tanks/capsule.yaml")) +
                              " --fill 0.1:0.9:0.1 --by fraction --size 0.4 --quiet --out " + shell_quote(out) + " >" +
                              shell_quote(log) + " 2>&1";
  ASSERT_EQ(sloshfem::test_support::run_shell(command), 0) << std::ifstream(log).rdbuf();
  std::ifstream in(out + "/sweep.json");
  const nlohmann::json sweep = nlohmann::json::parse(in);
  EXPECT_EQ(sweep.at("mode_shapes").at("lateral_mode1"), "m=1,circles=0") << "the first lateral mode of a tank of revolution";

  const auto fill = values(sweep, "fill_fraction"), f = values(sweep, "lateral_mode1_frequency"),
             mass = values(sweep, "slosh_mass1"), liquid = values(sweep, "liquid_mass");
  ASSERT_EQ(fill.size(), 9u);
  // Deep in the barrel (R = 1.5 m, g = 25 m/s^2, rho = 1141 kg/m^3) the (1, 0) mode is the upright
  // cylinder's: omega^2 = g k / R tanh(k h / R) -> g k / R and slosh mass 2 rho pi R^3 / (k (k^2 - 1)),
  // k = 1.8412 the first root of J1'. Any other mode is far off (m = 2: 1.14 Hz, (1, 1): 1.52 Hz).
  const double k = 1.841184, R = 1.5, g = 25.0, rho = 1141.0;
  const double f_barrel = std::sqrt(g * k / R) / (2 * M_PI), mass_barrel = 2 * rho * M_PI * R * R * R / (k * (k * k - 1));
  for (std::size_t i = 0; i < fill.size(); ++i) {
    std::printf("fill %.1f  f1 %.5f Hz  slosh mass %.2f kg (%.3f of the liquid)\n", fill[i], f[i], mass[i],
                mass[i] / liquid[i]);
    EXPECT_NEAR(fill[i], 0.1 * double(i + 1), 1e-12);
    ASSERT_TRUE(std::isfinite(f[i]) && std::isfinite(mass[i])) << "level " << i << " has no (1, 0) mode";
    EXPECT_GT(mass[i], 0.0);
    EXPECT_LT(mass[i], liquid[i]);
    // Rises with the depth and with the narrowing top dome; flat (to mesh noise) in the barrel.
    if (i > 0) {
      EXPECT_GT(f[i], f[i - 1] * (1 - 1e-3)) << "level " << i;
    }
    if (fill[i] > 0.35 && fill[i] < 0.85) {
      EXPECT_NEAR(f[i], f_barrel, 5e-3 * f_barrel) << "level " << i;
      EXPECT_NEAR(mass[i], mass_barrel, 2e-2 * mass_barrel) << "level " << i;
    }
  }
  EXPECT_TRUE(smooth(f, 0.5)) << "lateral_mode1_frequency";
  EXPECT_TRUE(smooth(mass, 0.6)) << "slosh_mass1";
}

}  // namespace
