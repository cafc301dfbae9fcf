// Acceptance table of the meridian (azimuthal Fourier) path, issue 13:
//  - upright cylinder R = 1 at h/R = 0.5, 1, 2: error of the first 10 distinct eigenvalues against
//    k tanh(k h), of m_n / m_L of the first three m = 1 modes against Dodge's closed form, and the
//    wall time of the whole analysis (mesh to equivalent models);
//  - sphere R = 1 at fill heights 0.25 .. 1.75: the first m = 0, 1, 2 eigenvalues on three graded
//    meshes (sizes halved) with the observed order, and the half-full m = 1 value against
//    McIver's lambda R = 1.5602;
//  - filled (a, a, c) ellipsoid and sphere at three accuracies: I_l against Zhukovsky's
//    m_L (a^2 - c^2)^2 / (5 (a^2 + c^2)).
//   build/bin/axisymmetric [sizing] [cylinder] [sphere] [ellipsoid]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "modal/analytic_modes.hpp"

using namespace sloshfem;

namespace {

TankAnalysis analyse(TankProblem p, bool coupling, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  TankAnalysis a;
  p.source_file = "benchmark";
  p.method = AnalysisMethod::axisymmetric;
  a.problem = p;
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  if (a.has_free_surface) run_modes_stage(a, {});
  if (coupling) run_coupling_stage(a, {});
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

// mesh.accuracy of the closed-form table: it holds for the first ten 3-D modes (six distinct
// values); the tenth distinct value (k = 7.50 against 5.33) has about 4 times their error.
constexpr double kCylinderAccuracy = 2e-9;

TankProblem cylinder(double depth) {
  TankProblem p;
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = 1.0;
  p.shape.length = 3.0;
  p.fill = {false, depth};
  p.mesh = MeshOptions{0.0, 2, true, true, 0.0, kCylinderAccuracy};
  p.modes = 18;
  return p;
}

// Distinct eigenvalues of the upright cylinder R = 1 at depth h, ascending.
std::vector<double> cylinder_spectrum(double h) {
  std::vector<double> exact;
  for (int m = 0; m <= 12; ++m)
    for (int n = 1; n <= 6; ++n) exact.push_back(cylinder_lambda(m, n, 1.0, h));
  std::sort(exact.begin(), exact.end());
  return exact;
}

void cylinder_table() {
  std::printf("Cylinder R = 1 (18 modes = 10 distinct eigenvalues, mesh.accuracy %.0e)\n", kCylinderAccuracy);
  std::printf("%6s %9s %7s %12s %12s %12s %9s\n", "h/R", "triangles", "nodes", "max|dl|/l", "max|dm|/mL", "max est.",
              "wall [s]");
  for (double h : {0.5, 1.0, 2.0}) {
    double seconds = 0;
    const TankAnalysis a = analyse(cylinder(h), true, seconds);
    const MeridianModes& mm = a.meridian->modes;
    const std::vector<double> exact = cylinder_spectrum(h);
    double dl = 0, dm = 0;
    for (int k = 0; k < 10; ++k) dl = std::max(dl, std::abs(mm.lambda[k] / exact[k] - 1.0));
    int n = 0;
    for (Eigen::Index k = 0; k < a.quantities.lambda.size() && n < 3; ++k)
      if (a.modes.azimuthal->m[k] == 1 && a.quantities.slosh_mass(k, 0) > 0)
        dm = std::max(dm, std::abs(a.quantities.slosh_mass(k, 0) / a.stokes_zhukovsky.liquid_mass -
                                   cylinder_slosh_mass_ratio(++n, 1.0, h)));
    std::printf("%6.2f %9ld %7ld %12.2e %12.2e %12.2e %9.3f\n", h, long(a.meridian->mesh.triangles.rows()),
                long(a.meridian->mesh.nodes.rows()), dl, dm, a.lambda_error_estimate.maxCoeff(), seconds);
  }
}

// The default sizing (10 modes) against mesh.accuracy: largest error and estimate of the first
// six distinct eigenvalues (the ten 3-D modes the accuracy is for).
void sizing_table() {
  std::printf("\nCylinder R = 1, 10 modes, default meridian sizing by mesh.accuracy: first 6 distinct eigenvalues\n");
  std::printf("%9s %6s %9s %9s %12s %12s %9s\n", "accuracy", "h/R", "triangles", "h_s", "max|dl|/l", "max est.",
              "wall [s]");
  for (double accuracy : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9})
    for (double h : {0.5, 1.0, 2.0}) {
      TankProblem p = cylinder(h);
      p.modes = 10;
      p.mesh.accuracy = accuracy;
      double seconds = 0;
      const TankAnalysis a = analyse(p, true, seconds);
      const MeridianModes& mm = a.meridian->modes;
      const std::vector<double> exact = cylinder_spectrum(h);
      double dl = 0, est = 0;
      for (int k = 0; k < 6; ++k) dl = std::max(dl, std::abs(mm.lambda[k] / exact[k] - 1.0));
      for (Eigen::Index n = 0; n < a.lambda_error_estimate.size(); ++n) est = std::max(est, a.lambda_error_estimate[n]);
      std::printf("%9.0e %6.2f %9ld %9.4f %12.2e %12.2e %9.3f\n", accuracy, h, long(a.meridian->mesh.triangles.rows()),
                  a.meridian->mesh.surface_size, dl, est, seconds);
    }
}

void sphere_table() {
  std::printf("\nSphere R = 1: first eigenvalue of m = 0, 1, 2 on three meshes (surface and bulk sizes halved)\n");
  std::printf("%6s %3s %16s %16s %16s %7s\n", "fill h", "m", "h_s = 0.04", "0.02", "0.01", "order");
  for (double fill : {0.25, 0.5, 1.0, 1.5, 1.75}) {
    double lambda[3][3] = {};
    for (int level = 0; level < 3; ++level) {
      TankProblem p;
      p.shape.kind = ShapeKind::sphere;
      p.shape.radius = 1.0;
      p.fill = {false, fill};
      const double hs = 0.04 / (1 << level);
      // accuracy 0.1: the explicit sizes (upper bounds on the meridian path) drive the mesh.
      p.mesh = MeshOptions{2 * hs, 2, true, true, hs, 0.1};
      p.modes = 16;  // the first m = 0 mode of a shallow fill lies beyond the first ten modes
      double seconds = 0;
      const TankAnalysis a = analyse(p, false, seconds);
      const MeridianModes& mm = a.meridian->modes;
      for (int m = 0; m < 3; ++m)
        for (Eigen::Index k = 0; k < mm.lambda.size(); ++k)
          if (mm.m[k] == m && mm.radial_index[k] == 0) {
            lambda[m][level] = mm.lambda[k];
            break;
          }
    }
    for (int m = 0; m < 3; ++m) {
      const double order = std::log2(std::abs(lambda[m][0] - lambda[m][1]) / std::abs(lambda[m][1] - lambda[m][2]));
      std::printf("%6.2f %3d %16.12f %16.12f %16.12f %7.2f\n", fill, m, lambda[m][0], lambda[m][1], lambda[m][2], order);
    }
  }
  TankProblem half;
  half.shape.kind = ShapeKind::sphere;
  half.shape.radius = 1.0;
  half.fill = {false, 1.0};
  half.mesh = MeshOptions{0.0, 2, true, true, 0.0};
  half.modes = 4;
  double seconds = 0;
  const TankAnalysis a = analyse(half, false, seconds);
  std::printf("half-full sphere, first m = 1 mode: lambda R = %.8f (McIver 1989: 1.5602), %.3f s\n",
              a.meridian->modes.lambda[0], seconds);
}

// Error of I_l,xx about the centre against Zhukovsky's closed form, relative to it, or to the
// frozen inertia for the sphere (whose I_l vanishes).
void ellipsoid_table() {
  std::printf("\nFilled ellipsoid (a, a, c), a = 1, default sizing: I_l,xx about the centre vs Zhukovsky\n");
  std::printf("%9s %6s %9s %16s %16s %10s %9s\n", "accuracy", "c", "triangles", "computed", "closed form", "rel.err",
              "wall [s]");
  for (double accuracy : {1e-3, 1e-4, 1e-6})
    for (double c : {0.3, 0.5, 1.0, 1.5, 2.0, 2.5}) {
      TankProblem p;
      p.shape.kind = c == 1.0 ? ShapeKind::sphere : ShapeKind::ellipsoid;
      p.shape.radius = 1.0;
      p.shape.semi_axes = Eigen::Vector3d(1.0, 1.0, c);
      p.fill = {true, 1.0};
      p.mesh.accuracy = accuracy;
      double seconds = 0;
      const TankAnalysis a = analyse(p, true, seconds);
      const double mL = a.problem.density * 4.0 / 3.0 * M_PI * c;
      const double exact = mL / 5.0 * std::pow(1.0 - c * c, 2) / (1.0 + c * c);
      const double I = a.stokes_zhukovsky.liquid_inertia(0, 0);
      const double error = std::abs(I - exact) / (c == 1.0 ? a.stokes_zhukovsky.frozen_inertia(0, 0) : exact);
      std::printf("%9.0e %6.2f %9ld %16.9f %16.9f %10.2e %9.3f\n", accuracy, c, long(a.meridian->mesh.triangles.rows()),
                  I, exact, error, seconds);
    }
}

}  // namespace

// Arguments name the tables to print (sizing, cylinder, sphere, ellipsoid); none: all of them.
int main(int argc, char** argv) {
  const std::vector<std::string> wanted(argv + 1, argv + argc);
  auto run = [&](const std::string& name, void (*table)()) {
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end()) table();
  };
  run("sizing", sizing_table);
  run("cylinder", cylinder_table);
  run("sphere", sphere_table);
  run("ellipsoid", ellipsoid_table);
  return 0;
}
