// The meridian (azimuthal Fourier) path for tanks of revolution with their axis along gravity
// (issue 13): closed-form cylinder eigenvalues and slosh masses, the half-full sphere against
// McIver, Zhukovsky's I_l of a filled ellipsoid, the change of reference point, the choice of
// method and the refusal of tanks that are not axisymmetric along g.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fem/errors.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/formats/tank_file.hpp"
#include "modal/analytic_modes.hpp"
#include "tests/cli_harness.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

TankAnalysis analyse(const std::string& yaml, int modes, bool coupling = true) {
  const test_support::TempDir tmp("sloshfem_axisym");
  TankAnalysis a;
  a.problem = read_tank_file(tmp.write("tank.yaml", yaml));
  a.problem.modes = modes;
  // A filled cavity has no modes: the coupling stage goes on without them.
  run_analysis(a, coupling ? Stage::coupling : Stage::fe);
  if (!coupling && a.has_free_surface) run_analysis(a, Stage::modes);
  return a;
}

std::string cylinder_yaml(double depth, const std::string& extra = "", double length = 3.0) {
  return "tank: {shape: cylinder, radius: 1.0, length: " + std::to_string(length) + "}\nfill: {height: " +
         std::to_string(depth) +
         "}\nliquid: {density: 1000.0}\ngravity: [0, 0, -9.81]\n" + extra;
}

// First distinct eigenvalues of the upright cylinder R = 1 at depth h: lambda = k tanh(k h) over
// the zeros of J_m'.
std::vector<std::pair<double, int>> cylinder_spectrum(double depth, int count) {
  std::vector<std::pair<double, int>> all;
  for (int m = 0; m <= 12; ++m)
    for (int n = 1; n <= 6; ++n) all.emplace_back(cylinder_lambda(m, n, 1.0, depth), m);
  std::sort(all.begin(), all.end());
  all.resize(count);
  return all;
}

// Largest relative error of the first `count` distinct eigenvalues and of m_n / m_L of the m = 1
// modes among them (each of a cos/sin pair carries the slosh mass of one lateral axis).
struct CylinderErrors {
  double lambda = 0, slosh_mass = 0;
  int lateral = 0;
};
CylinderErrors cylinder_errors(const TankAnalysis& a, double depth, int count) {
  const MeridianModes& modes = a.meridian->modes;
  const auto exact = cylinder_spectrum(depth, count);
  CylinderErrors e;
  EXPECT_GE(modes.lambda.size(), count);
  for (int k = 0; k < std::min<int>(count, int(modes.lambda.size())); ++k) {
    EXPECT_EQ(modes.m[k], exact[k].second) << "h = " << depth << ", mode " << k;
    e.lambda = std::max(e.lambda, std::abs(modes.lambda[k] / exact[k].first - 1.0));
  }
  const double mL = a.stokes_zhukovsky.liquid_mass;
  for (Eigen::Index k = 0; k + 1 < a.quantities.lambda.size(); ++k) {
    if (a.modes.azimuthal->m[k] != 1 || a.quantities.slosh_mass(k, 0) == 0.0) continue;
    const double closed = cylinder_slosh_mass_ratio(++e.lateral, 1.0, depth);
    e.slosh_mass = std::max({e.slosh_mass, std::abs(a.quantities.slosh_mass(k, 0) / mL - closed),
                             std::abs(a.quantities.slosh_mass(k + 1, 1) / mL - closed)});
  }
  return e;
}

// The default sizing (mesh.accuracy 1e-4 on the first ten 3-D modes, six distinct values): those
// values within 1e-4, each Richardson estimate finite and within a factor 3 of the true error.
// The tank of data/tanks/cylinder.yaml (length 2, half full) is among them: its coarsest estimate
// mesh is not yet asymptotic for the m = 4 mode, whose observed order 2.2 once made the estimate
// 3.2 times the true error.
TEST(Axisymmetric, CylinderDefaultSizingMeetsTheDefaultAccuracy) {
  for (const auto& [depth, length] : std::vector<std::pair<double, double>>{{0.5, 3.0}, {1.0, 3.0}, {2.0, 3.0}, {1.0, 2.0}}) {
    const TankAnalysis a = analyse(cylinder_yaml(depth, "", length), 10);
    ASSERT_EQ(a.method, AnalysisMethod::axisymmetric);
    const CylinderErrors e = cylinder_errors(a, depth, 6);
    EXPECT_LT(e.lambda, 1e-4) << "h = " << depth;
    EXPECT_LT(e.slosh_mass, 1e-5) << "h = " << depth;
    EXPECT_EQ(e.lateral, 2) << "h = " << depth;
    const auto exact = cylinder_spectrum(depth, 10);
    ASSERT_EQ(a.lambda_error_estimate.size(), a.quantities.lambda.size());
    for (Eigen::Index n = 0; n < a.quantities.lambda.size(); ++n) {
      const double estimate = a.lambda_error_estimate[n];
      const double error = std::abs(a.quantities.lambda[n] / exact[a.modes.group[n]].first - 1.0);
      EXPECT_TRUE(std::isfinite(estimate)) << "h = " << depth << ", mode " << n;
      EXPECT_GT(estimate, error / 3) << "h = " << depth << ", mode " << n;
      EXPECT_LT(estimate, 3 * error) << "h = " << depth << ", mode " << n;
    }
  }
}

// A tight accuracy: the ten distinct values of 18 modes and the slosh masses of Dodge's closed
// form (the 1e-8 acceptance table is benchmarks/axisymmetric.cpp, at a finer setting).
TEST(Axisymmetric, CylinderTightAccuracyMatchesClosedForm) {
  const double depth = 1.0;
  const TankAnalysis a = analyse(cylinder_yaml(depth, "mesh: {accuracy: 1e-7}\n"), 18);
  const CylinderErrors e = cylinder_errors(a, depth, 10);
  EXPECT_LT(e.lambda, 1e-6);
  EXPECT_LT(e.slosh_mass, 1e-7);
  EXPECT_EQ(e.lateral, 2);  // the third m = 1 mode (k = 8.536) lies beyond the 10 distinct values
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(a.meridian->modes.lambda[k] / cylinder_spectrum(depth, 6)[k].first, 1.0, 1e-7) << "mode " << k;
}

TEST(Axisymmetric, HalfFullSphereFirstLateralModeMatchesMcIver) {
  const TankAnalysis a = analyse(
      "tank: {shape: sphere, radius: 1.0}\nfill: {height: 1.0}\nliquid: {density: 1000.0}\ngravity: [0, 0, -9.81]\n", 4,
      false);
  const MeridianModes& modes = a.meridian->modes;
  ASSERT_EQ(modes.m[0], 1);
  EXPECT_NEAR(modes.lambda[0], 1.5602, 5e-5);  // McIver (1989), lambda R to the digits given
}

// Zhukovsky: the filled (a, a, c) ellipsoid has I_l = m_L (a^2 - c^2)^2 / (5 (a^2 + c^2)) about its
// centre, at the default mesh.accuracy within 1e-6 for flat and long ones (the filled-cavity sizing
// follows the accuracy and the wall curvature), and a sphere's vanishes (checked against its
// frozen inertia).
TEST(Axisymmetric, FilledEllipsoidLiquidInertiaIsZhukovskys) {
  for (const double c : {0.3, 0.5, 1.0, 1.5, 2.0}) {
    const std::string shape = c == 1.0 ? "{shape: sphere, radius: 1.0}"
                                       : "{shape: ellipsoid, semi_axes: [1.0, 1.0, " + std::to_string(c) + "]}";
    const TankAnalysis a =
        analyse("tank: " + shape + "\nfill: {fraction: 1.0}\nliquid: {density: 1000.0}\ngravity: [0, 0, -9.81]\n", 4);
    ASSERT_EQ(a.method, AnalysisMethod::axisymmetric);
    ASSERT_FALSE(a.has_free_surface);
    const double mL = 1000.0 * 4.0 / 3.0 * M_PI * c;
    const double exact = mL / 5.0 * std::pow(1.0 - c * c, 2) / (1.0 + c * c);
    const double scale = c == 1.0 ? a.stokes_zhukovsky.frozen_inertia(0, 0) : exact;
    const Eigen::Matrix3d& I = a.stokes_zhukovsky.liquid_inertia;
    EXPECT_LT(std::abs(I(0, 0) - exact) / scale, 1e-6) << "c = " << c;
    EXPECT_LT(std::abs(I(1, 1) - exact) / scale, 1e-6) << "c = " << c;
    EXPECT_NEAR(I(2, 2) / scale, 0.0, 1e-12) << "c = " << c;
    EXPECT_NEAR(a.stokes_zhukovsky.liquid_mass / mL, 1.0, 1e-6) << "c = " << c;  // isoparametric P2 section
  }
}

// Moving xi off the axis: beta[xi] = beta[xi_a] + (xi_a - xi) x alpha. Rotating the tank about a
// vertical axis through xi only carries the liquid along (no rotation field about the tank axis),
// so I_l,zz = m_L |xi_a - xi|^2 exactly, and `tech-prop-i` holds for the shifted fields.
TEST(Axisymmetric, OffAxisReferencePointFollowsTheChangeOfPoint) {
  const std::string body = "body: {mass: 100.0, cg: [0.3, -0.2, 1.4], inertia: [[10, 0, 0], [0, 10, 0], [0, 0, 5]]}\n";
  const TankAnalysis a = analyse(cylinder_yaml(1.0, body), 6);
  const StokesZhukovsky& sz = a.stokes_zhukovsky;
  EXPECT_LT(sz.residuals.rotation_momentum, 1e-10);
  EXPECT_NEAR(sz.liquid_inertia(2, 2) / (sz.liquid_mass * (0.3 * 0.3 + 0.2 * 0.2)), 1.0, 1e-12);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sz.liquid_inertia);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  const TankAnalysis on_axis = analyse(cylinder_yaml(1.0), 6);
  EXPECT_EQ(on_axis.stokes_zhukovsky.liquid_inertia(2, 2), 0.0);
}

TEST(Axisymmetric, AutoPicksTheMeridianPathOnlyForTanksOfRevolutionAlongGravity) {
  const test_support::TempDir tmp("sloshfem_axisym_method");
  auto choose = [&](const std::string& yaml) {
    TankAnalysis a;
    a.problem = read_tank_file(tmp.write("tank.yaml", yaml));
    a.geometry = TankGeometry::create(a.problem.shape);
    a.plane = free_surface_plane(*a.geometry, a.problem.gravity, a.problem.fill);
    use_axisymmetric_method(a);
    return analysis_method_name(a.method) + ": " + a.method_reason;
  };
  // auto is the default, in the problem and in a tank file without analysis.method.
  EXPECT_EQ(TankProblem{}.method, AnalysisMethod::automatic);
  EXPECT_EQ(choose(cylinder_yaml(1.0)), "axisymmetric: auto: a body of revolution with its axis along the apparent gravity");
  EXPECT_EQ(choose("tank: {shape: cylinder, radius: 1.0, length: 3.0}\nfill: {height: 1.0}\nliquid: {density: 1000.0}\n"
                   "gravity: [0.001, 0, -9.81]\n")
                .rfind("3d: auto: the tank axis [0, 0, 1] is not parallel to the apparent gravity", 0),
            0u);
  EXPECT_EQ(choose(cylinder_yaml(1.0, "analysis: {method: 3d}\n")), "3d: analysis.method 3d asked for");
  EXPECT_EQ(choose(cylinder_yaml(1.0, "analysis: {method: axisymmetric}\n")),
            "axisymmetric: analysis.method axisymmetric asked for");
  EXPECT_EQ(choose("tank: {shape: box, size: [1, 1, 1]}\nfill: {height: 0.5}\nliquid: {density: 1000.0}\n"),
            "3d: auto: the tank is not a body of revolution");
  // A viscous or named liquid takes the meridian path too: its damping integrals are meridian ones.
  EXPECT_EQ(choose("tank: {shape: cylinder, radius: 1.0, length: 3.0}\nfill: {height: 1.0}\n"
                   "liquid: {density: 1000.0, kinematic_viscosity: 1e-6}\n"),
            "axisymmetric: auto: a body of revolution with its axis along the apparent gravity");
  EXPECT_EQ(choose("tank: {shape: sphere, radius: 1.0}\nfill: {fraction: 0.5}\nliquid: {density: 1141.0, name: lox}\n"),
            "axisymmetric: auto: a body of revolution with its axis along the apparent gravity");
  EXPECT_EQ(choose("tank: {shape: cylinder, radius: 1.0, length: 3.0}\nfill: {height: 1.0}\n"
                   "liquid: {density: 1000.0}\ninternals:\n  - {type: ring_baffle, height: 0.5, inner_radius: 0.8, "
                   "thickness: 0.03}\n"),
            "axisymmetric: auto: a body of revolution with its axis along the apparent gravity");
  // Issue 26: coaxial rings, discs and tubes run on the meridian path, except a tube through a
  // curved end (the section would need the wall's crossing of the tube).
  EXPECT_EQ(choose("tank: {shape: sphere, radius: 1.0}\nfill: {fraction: 0.5}\nliquid: {density: 1000.0}\n"
                   "internals:\n  - {type: tube, outer_radius: 0.2, inner_radius: 0.1, top: 0.0}\n")
                .rfind("3d: auto: internals[0] runs through an end of the tank that is not flat", 0),
            0u);
  try {
    choose("tank: {shape: cylinder, radius: 1.0, length: 3.0}\nfill: {height: 1.0}\nliquid: {density: 1000.0}\n"
           "gravity: [0.001, 0, -9.81]\nanalysis: {method: axisymmetric}\n");
    ADD_FAILURE() << "a tilted-gravity cylinder was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not parallel to the apparent gravity"), std::string::npos) << e.what();
  }
}

TEST(Axisymmetric, CommandLineRefusesAxisymmetricOnABoxWithExitCode2) {
  const std::string bin = sloshfem::test_support::binary();
  const test_support::TempDir tmp("sloshfem_axisym_cli");
  const std::string cmd = std::string(bin) + " modes " + SLOSHFEM_SOURCE_DIR +
                          "/data/tanks/box.yaml --method axisymmetric --quiet --out " + tmp.file("out") + " 2> " +
                          tmp.file("err");
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(tmp.file("err"));
  const std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("analysis.method: axisymmetric does not apply: the tank is not a body of revolution"),
            std::string::npos)
      << message;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("out") + "/results.json"));
}

// The default method from the command line: `mesh` (no --method) on an upright cylinder runs the
// meridian path, the same cylinder under a tilted gravity the 3-D one, and results.json says which
// and why; --method axisymmetric on the tilted one is refused with exit code 2 and no output.
TEST(Axisymmetric, CommandLineDefaultPicksThePathAndRecordsWhy) {
  const test_support::TempDir tmp("sloshfem_axisym_default");
  auto mesh = [&](const std::string& name, const std::string& gravity, const std::vector<std::string>& extra) {
    const std::string tank = tmp.write(name + ".yaml", "tank: {shape: cylinder, radius: 1.0, length: 2.0}\n"
                                                       "fill: {height: 1.0}\nliquid: {density: 1000.0}\ngravity: " +
                                                           gravity + "\nmesh: {size: 0.4, order: 1}\n");
    std::vector<std::string> args = {"mesh", tank, "--quiet", "--out", tmp.file(name)};
    args.insert(args.end(), extra.begin(), extra.end());
    return test_support::run_sloshfem(args, tmp);
  };
  ASSERT_EQ(mesh("upright", "[0, 0, -9.81]", {}).code, 0);
  const nlohmann::json upright = nlohmann::json::parse(test_support::slurp(tmp.file("upright") + "/results.json"));
  EXPECT_EQ(upright.at("method"), "axisymmetric");
  EXPECT_EQ(upright.at("method_reason"), "auto: a body of revolution with its axis along the apparent gravity");
  ASSERT_EQ(mesh("tilted", "[1.0, 0, -9.81]", {}).code, 0);
  const nlohmann::json tilted = nlohmann::json::parse(test_support::slurp(tmp.file("tilted") + "/results.json"));
  EXPECT_EQ(tilted.at("method"), "3d");
  EXPECT_EQ(tilted.at("method_reason").get<std::string>().rfind("auto: the tank axis [0, 0, 1] is not parallel", 0), 0u)
      << tilted.at("method_reason");
  const test_support::CliOutcome refused = mesh("refused", "[1.0, 0, -9.81]", {"--method", "axisymmetric"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("analysis.method: axisymmetric does not apply: the tank axis"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(std::filesystem::exists(tmp.file("refused") + "/results.json"));
}

}  // namespace
}  // namespace sloshfem
