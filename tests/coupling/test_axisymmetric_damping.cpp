// Viscous damping integrals on the meridian path (issue 13, docs/axisymmetric.md): the meridian
// forms of the wall, free-surface and Hessian integrals against closed forms of the upright
// cylinder's exact modes J_m(k r) cosh(k (z + h)), and the damping estimates of the meridian path
// against the 3-D path on the cross-check tanks (cylinder, sphere at two fills, capsule).
// ctest label: slow
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "fem/meridian_viscous.hpp"
#include "fem/reference_tables.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/app/sweep.hpp"
#include "io/app/validate_axisymmetric.hpp"

namespace sloshfem {
namespace {

TankAnalysis analyse(TankProblem problem, AnalysisMethod method, int modes) {
  TankAnalysis a;
  a.problem = std::move(problem);
  a.problem.method = method;
  a.problem.modes = modes;
  a.picture_mesh = false;
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  run_modes_stage(a, {});
  return a;
}

TankProblem upright_cylinder(double depth, double accuracy) {
  TankProblem p;
  p.source_file = "test";
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = 1.0;
  p.shape.length = 2.0;
  p.fill = {false, depth};
  p.mesh = MeshOptions{0.0, 2, true, true, 0.0};
  p.mesh.accuracy = accuracy;
  return p;
}

double bessel_derivative(int m, double x) {
  return m == 0 ? -std::cyl_bessel_j(1, x) : 0.5 * (std::cyl_bessel_j(m - 1, x) - std::cyl_bessel_j(m + 1, x));
}

// The zero of J_m' near `guess`, by Newton on J_m' with J_m'' from Bessel's equation.
double bessel_derivative_zero(int m, double guess) {
  double x = guess;
  for (int it = 0; it < 50; ++it) {
    const double d1 = bessel_derivative(m, x);
    const double d2 = -d1 / x - (1.0 - m * m / (x * x)) * std::cyl_bessel_j(m, x);
    x -= d1 / d2;
  }
  return x;
}

// int_0^1 f(r) dr by composite 16-point Gauss-Legendre on 64 panels (interior points only).
template <class F>
double radial_integral(F f) {
  static const std::vector<std::pair<double, double>> rule = gauss_legendre_01(16);
  constexpr int panels = 64;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p)
    for (const auto& [x, w] : rule) sum += w / panels * f((p + x) / panels);
  return sum;
}

// The integrals of meridian_dissipation_integrals for u = J_m(k r) cosh(k zeta), zeta the height
// above the bottom, R = 1, depth h (docs/axisymmetric.md): with Theta_m and
// C = int_0^h cosh^2, S = int_0^h sinh^2,
//   energy  = Theta [(k^2 A1 + m^2 A3) C + k^2 A2 S],
//   wall    = Theta [J_m(k)^2 (k^2 S + m^2 C) + (k^2 A1 + m^2 A3)]   (side, bottom),
//   surface = Theta cosh^2(k h) (k^2 A1 + m^2 A3),
//   hessian = Theta [B1 C + B2 S],
// A1 = int J'^2 r, A2 = int J^2 r, A3 = int J^2 / r, B1 = int [k^4 J''^2 + k^4 J^2 + (k J'/r -
// m^2 J/r^2)^2 + 2 m^2 (k J'/r - J/r^2)^2] r, B2 = int [2 k^4 J'^2 + 2 m^2 k^2 J^2 / r^2] r (J of k r).
MeridianDissipationIntegrals cylinder_closed_form(int m, double k, double h) {
  const double m2 = double(m) * m, theta = m == 0 ? 2 * std::numbers::pi : std::numbers::pi;
  auto J = [&](double r) { return std::cyl_bessel_j(m, k * r); };
  auto Jp = [&](double r) { return bessel_derivative(m, k * r); };
  auto Jpp = [&](double r) { return -Jp(r) / (k * r) - (1.0 - m2 / (k * k * r * r)) * J(r); };
  const double A1 = radial_integral([&](double r) { return Jp(r) * Jp(r) * r; });
  const double A2 = radial_integral([&](double r) { return J(r) * J(r) * r; });
  const double A3 = radial_integral([&](double r) { return J(r) * J(r) / r; });
  const double B1 = radial_integral([&](double r) {
    const double a = k * Jp(r) / r - m2 * J(r) / (r * r), b = k * Jp(r) / r - J(r) / (r * r);
    return (std::pow(k, 4) * (Jpp(r) * Jpp(r) + J(r) * J(r)) + a * a + 2 * m2 * b * b) * r;
  });
  const double B2 = radial_integral([&](double r) {
    return (2 * std::pow(k, 4) * Jp(r) * Jp(r) + 2 * m2 * k * k * J(r) * J(r) / (r * r)) * r;
  });
  const double C = 0.5 * h + std::sinh(2 * k * h) / (4 * k), S = -0.5 * h + std::sinh(2 * k * h) / (4 * k);
  const double Jk = std::cyl_bessel_j(m, k), radial = k * k * A1 + m2 * A3;
  MeridianDissipationIntegrals c;
  c.energy = Eigen::VectorXd::Constant(1, theta * (radial * C + k * k * A2 * S));
  c.wall = Eigen::VectorXd::Constant(1, theta * (Jk * Jk * (k * k * S + m2 * C) + radial));
  c.surface = Eigen::VectorXd::Constant(1, theta * std::pow(std::cosh(k * h), 2) * radial);
  c.hessian = Eigen::VectorXd::Constant(1, theta * (B1 * C + B2 * S));
  return c;
}

double relative(double value, double exact) { return std::abs(value - exact) / std::abs(exact); }

// The meridian mesh of the upright cylinder R = 1 at depth h for mesh.accuracy `accuracy`.
MeridianMesh cylinder_mesh(double h, double size) {
  TankAnalysis a;
  a.problem = upright_cylinder(h, 1e-4);
  a.problem.mesh.size = a.problem.mesh.surface_size = size;
  a.problem.method = AnalysisMethod::axisymmetric;
  a.picture_mesh = false;
  run_mesh_stage(a, {});
  return a.meridian->mesh;
}

MeridianDissipationIntegrals interpolated_mode_integrals(const MeridianMesh& mesh, int m, double k, double h) {
  const double bottom = mesh.surface_level - h;
  Eigen::MatrixXd U(mesh.nodes.rows(), 1);
  for (Eigen::Index i = 0; i < mesh.nodes.rows(); ++i)
    U(i, 0) = std::cyl_bessel_j(m, k * mesh.nodes(i, 0)) * std::cosh(k * (mesh.nodes(i, 1) - bottom));
  return meridian_dissipation_integrals(mesh, U, Eigen::VectorXi::Constant(1, m));
}

// The integrals of the exact modes, interpolated at the P2 nodes of uniform meridian meshes (edge
// 0.01 and 0.005), against the closed forms for m = 0 .. 3 at two depths: this checks the meridian
// forms (theta terms, 1/r on the axis elements, the wall and surface traces) and their
// quadrature. Energy, wall and surface come out within 1e-8 (measured: below 2e-10). The Hessian
// of a P2 interpolant is first-order accurate, so its squared integral converges like h^2
// (measured 6e-8 to 5e-6 on the finer mesh; the observed order between the two unstructured,
// non-nested meshes scatters from 1.5 to 3.3): its order-2 Richardson value is checked within
// 2e-6 (measured 1e-7 to 1.1e-6).
TEST(AxisymmetricDamping, CylinderIntegralsMatchTheClosedForms) {
  const double guesses[4] = {3.83, 1.84, 3.05, 4.20};
  for (const double h : {0.5, 1.0}) {
    const MeridianMesh coarse = cylinder_mesh(h, 0.01), fine = cylinder_mesh(h, 0.005);
    std::printf("%ld / %ld triangles\n", long(coarse.triangles.rows()), long(fine.triangles.rows()));
    for (int m = 0; m <= 3; ++m) {
      const double k = bessel_derivative_zero(m, guesses[m]);
      const MeridianDissipationIntegrals exact = cylinder_closed_form(m, k, h);
      const MeridianDissipationIntegrals c = interpolated_mode_integrals(coarse, m, k, h);
      const MeridianDissipationIntegrals f = interpolated_mode_integrals(fine, m, k, h);
      const double e_coarse = relative(c.hessian[0], exact.hessian[0]);
      const double e_fine = relative(f.hessian[0], exact.hessian[0]);
      const double order = std::log2(e_coarse / e_fine);
      const double richardson = (4.0 * f.hessian[0] - c.hessian[0]) / 3.0;
      std::printf("h = %.1f, m = %d, k = %.6f: relative errors energy %.2e, wall %.2e, surface %.2e, hessian %.2e "
                  "(coarser %.2e, order %.2f, Richardson %.2e)\n",
                  h, m, k, relative(f.energy[0], exact.energy[0]), relative(f.wall[0], exact.wall[0]),
                  relative(f.surface[0], exact.surface[0]), e_fine, e_coarse, order,
                  relative(richardson, exact.hessian[0]));
      EXPECT_LT(relative(f.energy[0], exact.energy[0]), 1e-8) << "h = " << h << ", m = " << m;
      EXPECT_LT(relative(f.wall[0], exact.wall[0]), 1e-8) << "h = " << h << ", m = " << m;
      EXPECT_LT(relative(f.surface[0], exact.surface[0]), 1e-8) << "h = " << h << ", m = " << m;
      EXPECT_LT(e_fine, 1e-5) << "h = " << h << ", m = " << m;
      EXPECT_LT(e_fine, e_coarse) << "h = " << h << ", m = " << m;
      EXPECT_LT(relative(richardson, exact.hessian[0]), 2e-6) << "h = " << h << ", m = " << m;
    }
  }
}

// Damping components of a distinct mode: the mean over its degenerate group (the 3-D mesh splits a
// cos/sin pair and mixes it; the pair's total is what the meridian pair carries per mode).
struct Components {
  double lambda = 0, wall = 0, interior = 0, film = 0;
  int m = -1, size = 0;
};

std::vector<Components> distinct_components(const TankAnalysis& a) {
  std::vector<Components> out;
  for (Eigen::Index n = 0; n < a.quantities.lambda.size(); ++n) {
    if (n == 0 || a.modes.group[n] != a.modes.group[n - 1]) {
      out.emplace_back();
      if (a.modes.azimuthal) out.back().m = a.modes.azimuthal->m[n];
    }
    const ModeDampingEstimate& d = a.damping->modes[std::size_t(n)];
    Components& c = out.back();
    c.lambda += a.quantities.lambda[n];
    c.wall += d.zeta_wall;
    c.interior += d.zeta_interior;
    c.film += d.zeta_surface_film;
    ++c.size;
  }
  for (Components& c : out)
    for (double* v : {&c.lambda, &c.wall, &c.interior, &c.film}) *v /= c.size;
  return out;
}

// zeta_wall, zeta_interior and zeta_film of the first six distinct modes (m = 0, 1, 2 among them)
// on the meridian path (mesh.accuracy 1e-7, a reference) against the 3-D path (curved P2 at
// mesh.accuracy kThreeDAccuracy), water nu = 1e-6 m^2/s. The tolerances are the orders of the 3-D
// discretisation error: the relative eigenvalue error e (about kThreeDAccuracy) is the squared
// relative energy-norm error of the mode, so its gradients are off by about sqrt(e) (the wall and
// film integrals: tolerance sqrt(e), 3.2e-2); element Hessians of P2 are first order, off by about
// e^(1/4), and the vertex-affine Hessian of the curved 3-D elements adds the same order (the
// interior term: tolerance e^(1/4) / 2, 8.9e-2). Measured: wall 4.1e-3, film 1.9e-3, interior 3.3e-2.
constexpr double kThreeDAccuracy = 1e-3;
constexpr double kGradientFactor = 1.0, kHessianFactor = 0.5;

TEST(AxisymmetricDamping, MeridianAndThreeDDampingAgreeOnTheCrossCheckTanks) {
  for (auto [name, problem] : cross_check_tanks()) {
    problem.kinematic_viscosity = 1e-6;
    problem.gravity = Eigen::Vector3d(0, 0, -9.81);
    problem.mesh.accuracy = kThreeDAccuracy;
    TankAnalysis three_d = analyse(problem, AnalysisMethod::three_d, 12);
    problem.mesh.accuracy = 1e-7;
    TankAnalysis meridian = analyse(problem, AnalysisMethod::axisymmetric, 12);
    ASSERT_TRUE(three_d.damping && meridian.damping) << name;
    const std::vector<Components> a = distinct_components(meridian), b = distinct_components(three_d);
    const double gradient_tolerance = kGradientFactor * std::sqrt(kThreeDAccuracy);
    const double hessian_tolerance = kHessianFactor * std::pow(kThreeDAccuracy, 0.25);
    std::vector<int> seen_m;
    for (std::size_t k = 0; k < 6 && k < a.size(); ++k) {
      std::size_t best = 0;
      for (std::size_t j = 1; j < b.size(); ++j)
        if (std::abs(b[j].lambda - a[k].lambda) < std::abs(b[best].lambda - a[k].lambda)) best = j;
      ASSERT_LT(relative(b[best].lambda, a[k].lambda), 1e-2) << name << ": no 3-D partner for distinct mode " << k + 1;
      const Components& c = b[best];
      std::printf("%-18s mode %zu (m = %d, lambda %.5f): zeta_wall %.4e / %.4e (%.1e), zeta_interior %.4e / %.4e "
                  "(%.1e), zeta_film %.4e / %.4e (%.1e)\n",
                  name.c_str(), k + 1, a[k].m, a[k].lambda, a[k].wall, c.wall, relative(c.wall, a[k].wall),
                  a[k].interior, c.interior, relative(c.interior, a[k].interior), a[k].film, c.film,
                  relative(c.film, a[k].film));
      EXPECT_LT(relative(c.wall, a[k].wall), gradient_tolerance) << name << ", distinct mode " << k + 1;
      EXPECT_LT(relative(c.film, a[k].film), gradient_tolerance) << name << ", distinct mode " << k + 1;
      EXPECT_LT(relative(c.interior, a[k].interior), hessian_tolerance) << name << ", distinct mode " << k + 1;
      seen_m.push_back(a[k].m);
    }
    for (int m : {0, 1, 2})
      EXPECT_NE(std::find(seen_m.begin(), seen_m.end(), m), seen_m.end()) << name << ": m = " << m;
  }
}

// A sweep level of a tank of revolution with a viscous liquid runs on the meridian path and
// carries, like a 3-D level, a damping estimate and an eigenvalue error estimate per oscillator.
TEST(AxisymmetricDamping, MeridianSweepLevelsCarryDampingAndErrorEstimates) {
  for (auto [name, problem] : cross_check_tanks()) {
    problem.kinematic_viscosity = 1.72e-7;
    for (const double fill : {0.2, 0.7}) {
      TankAnalysis probe;
      probe.problem = problem;
      probe.problem.fill = {true, fill};
      probe.geometry = TankGeometry::create(probe.problem.shape);
      probe.plane = free_surface_plane(*probe.geometry, probe.problem.gravity, probe.problem.fill);
      EXPECT_TRUE(use_axisymmetric_method(probe)) << name << ": " << probe.method_reason;
      const SweepLevel level = run_sweep_level(problem, true, fill, nullptr);
      ASSERT_FALSE(level.oscillators.empty()) << name << ", fill " << fill;
      for (const SweepOscillator& o : level.oscillators) {
        EXPECT_TRUE(std::isfinite(o.values[1]) && o.values[1] >= 0) << name << ", fill " << fill << ": estimate";
        EXPECT_TRUE(std::isfinite(o.values[6]) && o.values[6] > 0) << name << ", fill " << fill << ": zeta";
      }
    }
  }
}

// The computed meridian modes (not interpolants) at mesh.accuracy 1e-8: their wall, film and
// Hessian ratios to the energy, the quantities (D3)-(D5) use, against the closed forms of the
// exact modes, m = 0 .. 3. Measured: wall 3e-8 to 5.7e-7, film below 2.4e-9, Hessian 1.5e-6 to
// 2.6e-5 (first-order P2 Hessians; at the default accuracy 1e-4: wall 1.5e-5 to 2.4e-4, Hessian
// 4.7e-4 to 2.3e-3).
TEST(AxisymmetricDamping, CylinderModeRatiosMatchTheClosedForms) {
  const double guesses[4] = {3.83, 1.84, 3.05, 4.20}, h = 1.0;
  const TankAnalysis a = analyse(upright_cylinder(h, 1e-8), AnalysisMethod::axisymmetric, 12);
  const MeridianModes& modes = a.meridian->modes;
  const MeridianDissipationIntegrals fe = meridian_dissipation_integrals(a.meridian->mesh, modes.u, modes.m);
  int checked = 0;
  for (Eigen::Index k = 0; k < modes.m.size(); ++k) {
    if (modes.radial_index[k] != 0 || modes.m[k] > 3) continue;
    const int m = modes.m[k];
    const MeridianDissipationIntegrals exact = cylinder_closed_form(m, bessel_derivative_zero(m, guesses[m]), h);
    const double wall = relative(fe.wall[k] / fe.energy[k], exact.wall[0] / exact.energy[0]);
    const double film = relative(fe.surface[k] / fe.energy[k], exact.surface[0] / exact.energy[0]);
    const double hessian = relative(fe.hessian[k] / fe.energy[k], exact.hessian[0] / exact.energy[0]);
    std::printf("m = %d: wall/energy %.2e, film/energy %.2e, hessian/energy %.2e\n", m, wall, film, hessian);
    EXPECT_LT(wall, 1e-6) << "m = " << m;
    EXPECT_LT(film, 1e-6) << "m = " << m;
    EXPECT_LT(hessian, 1e-4) << "m = " << m;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

}  // namespace
}  // namespace sloshfem
