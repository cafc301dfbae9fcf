// Cones, frustums and tori on the two FE paths (issue 16, point 4; docs/geometry.md, "Validation of
// cones, frustums and tori"): the right-angle inverted cone against its closed form, convergence of
// the 3-D path under refinement, agreement of the 3-D and meridian paths within the 3-D error
// estimate, and the symmetry classes of the lowest torus modes.
// ctest label: slow
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem {
namespace {

// Safety factor on the 3-D Richardson estimate, as in the meridian cross-check (io/app/validate_axisymmetric.cpp).
constexpr double kEstimateSafety = 2.0;

struct Spectrum {
  Eigen::VectorXd lambda;
  Eigen::VectorXi m;         // azimuthal number of each mode
  Eigen::VectorXd estimate;  // relative eigenvalue error estimates (3-D, when asked for)
  int tetrahedra = 0;
};

// The first `modes` sloshing modes of `problem` on `method`; size > 0: uniform P2 mesh of that edge
// length, else the graded sizing at `accuracy`.
Spectrum spectrum(TankProblem problem, AnalysisMethod method, double size, int modes, bool estimate = false,
                  double accuracy = 1e-7) {
  TankAnalysis a;
  a.problem = std::move(problem);
  a.problem.source_file = "test";
  a.problem.method = method;
  a.problem.modes = modes;
  a.problem.mesh.size = size;
  a.problem.mesh.graded = !(size > 0.0);
  a.problem.mesh.accuracy = accuracy;
  a.estimate_errors = estimate;
  a.picture_mesh = false;
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  run_modes_stage(a, {});
  Spectrum s{a.quantities.lambda, a.modes.azimuthal->m, a.lambda_error_estimate, a.mesh_summary.tetrahedra};
  return s;
}

// Index of the first mode of azimuthal number m.
int first_of(const Spectrum& s, int m) {
  for (Eigen::Index k = 0; k < s.m.size(); ++k)
    if (s.m[k] == m) return int(k);
  ADD_FAILURE() << "no mode with m = " << m;
  return 0;
}

TankProblem cone(double r0, double r1, double length, double fill_height, Dome bottom = {}) {
  TankProblem p;
  p.shape.kind = ShapeKind::cone;
  p.shape.radius = r0;
  p.shape.top_radius = r1;
  p.shape.length = length;
  p.shape.bottom = bottom;
  p.fill = FillSpec{false, fill_height};
  return p;
}

// Observed order of convergence from the errors at the mesh sizes (least squares of log e on log h).
double observed_order(const std::vector<double>& sizes, const std::vector<double>& errors) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(sizes.size());
  for (std::size_t k = 0; k < sizes.size(); ++k) {
    const double x = std::log(sizes[k]), y = std::log(errors[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// A cone of semi-apex angle 45 degrees standing on its apex, filled to h: phi = x z is harmonic, its
// normal derivative on the wall r = z vanishes, and d phi / dz = phi / h on z = h, so the first
// lateral eigenvalue is exactly 1 / h (omega^2 = g / h).
TEST(ShapeValidation, RightAngleInvertedConeHasTheClosedFormLateralEigenvalue) {
  const double h = 0.8, exact = 1.0 / h;
  const TankProblem p = cone(0.0, 1.0, 1.0, h);
  const Spectrum meridian = spectrum(p, AnalysisMethod::axisymmetric, 0.0, 6);
  const double meridian_error = std::abs(meridian.lambda[first_of(meridian, 1)] / exact - 1.0);
  std::printf("meridian: lambda_1 = %.12f, exact %.12f, relative error %.2e\n",
              meridian.lambda[first_of(meridian, 1)], exact, meridian_error);
  EXPECT_LT(meridian_error, 1e-9);
  // 3-D, straight P2 (curving folds elements at the apex, docs/geometry.md).
  std::vector<double> sizes = {0.2, 0.14, 0.1}, errors;
  for (const double size : sizes) {
    TankProblem q = p;
    q.mesh.curved = false;
    const Spectrum s = spectrum(q, AnalysisMethod::three_d, size, 4);
    errors.push_back(std::abs(s.lambda[first_of(s, 1)] / exact - 1.0));
    std::printf("3-D h = %.3f: %d tetrahedra, lambda_1 = %.8f, relative error %.2e\n", size, s.tetrahedra,
                s.lambda[first_of(s, 1)], errors.back());
  }
  const double order = observed_order(sizes, errors);
  std::printf("3-D observed order %.2f\n", order);
  EXPECT_GT(order, 2.5);
  EXPECT_LT(errors.back(), 2e-3);
}

// A frustum narrowing upwards, bare and with a hemispherical bottom dome: the first lateral (m = 1)
// and first axisymmetric (m = 0) eigenvalues of curved P2 on uniform meshes converge to the meridian
// path's (at 1e-7) with the P2 order, and the finest 3-D run agrees with the meridian path within its
// own error estimate.
TEST(ShapeValidation, FrustumsConvergeToTheMeridianPath) {
  const std::vector<std::pair<std::string, TankProblem>> tanks = {
      {"frustum", cone(1.0, 0.5, 1.2, 0.9)},
      {"frustum with dome", cone(1.0, 0.5, 1.2, 1.4, Dome{DomeKind::hemispherical, 1.0})},
  };
  for (const auto& [name, p] : tanks) {
    const Spectrum reference = spectrum(p, AnalysisMethod::axisymmetric, 0.0, 10);
    const std::vector<double> sizes = {0.3, 0.21, 0.15};
    std::vector<Spectrum> runs;
    for (const double size : sizes) runs.push_back(spectrum(p, AnalysisMethod::three_d, size, 10, size == sizes.back()));
    for (const int m : {1, 0}) {
      const double exact = reference.lambda[first_of(reference, m)];
      std::vector<double> errors;
      for (std::size_t r = 0; r < runs.size(); ++r) {
        const int k = first_of(runs[r], m);
        errors.push_back(std::abs(runs[r].lambda[k] / exact - 1.0));
        std::printf("%s m = %d, h = %.3f: %d tetrahedra, lambda = %.8f (meridian %.8f), error %.2e\n", name.c_str(),
                    m, sizes[r], runs[r].tetrahedra, runs[r].lambda[k], exact, errors.back());
      }
      const int k = first_of(runs.back(), m);
      const double estimate = runs.back().estimate.size() > k ? runs.back().estimate[k] : 0.0;
      const double order = observed_order(sizes, errors);
      std::printf("%s m = %d: observed order %.2f; finest error %.2e, estimate %.2e\n", name.c_str(), m, order,
                  errors.back(), estimate);
      EXPECT_GT(order, 2.5) << name << " m = " << m;
      EXPECT_LE(errors.back(), kEstimateSafety * estimate) << name << " m = " << m;
    }
  }
}

// Half-full upright torus (the meridian path does not apply: two wall radii per height): the lowest
// modes run around the ring, m = 1, 2, 3 in that order, each a degenerate cos / sin pair, before the
// first mode across the section; the 3-D modes keep these classes on every mesh, and their
// eigenvalues converge under refinement. Curved P2 is already within about 1e-5 on these meshes,
// the level of Mesh_3's mesh-to-mesh noise (measured on a third mesh, 0.08: changes 5e-8 to 3e-5, not
// monotone), so the test asks for converged values (the change between two meshes, and the finer
// mesh's estimate, below 1e-4) rather than an observed order.
TEST(ShapeValidation, TorusModesConvergeInTheirSymmetryClasses) {
  TankProblem p;
  p.shape.kind = ShapeKind::torus;
  p.shape.major_radius = 1.2;
  p.shape.minor_semi_axes = Eigen::Vector2d(0.3, 0.3);
  p.fill = FillSpec{true, 0.5};
  const int modes = 6;
  const std::vector<double> sizes = {0.16, 0.113};
  std::vector<Spectrum> runs;
  for (const double size : sizes) {
    runs.push_back(spectrum(p, AnalysisMethod::three_d, size, modes, size == sizes.back()));
    const Spectrum& s = runs.back();
    std::printf("torus h = %.3f: %d tetrahedra, (m, lambda) =", size, s.tetrahedra);
    for (Eigen::Index k = 0; k < modes; ++k) {
      std::printf(" (%d, %.6f)", s.m[k], s.lambda[k]);
      EXPECT_EQ(s.m[k], 1 + k / 2) << "h = " << size << ", mode " << k;
      if (k % 2 == 1) {
        EXPECT_LT(std::abs(s.lambda[k] / s.lambda[k - 1] - 1.0), 1e-3) << "pair " << k;
      }
    }
    std::printf("\n");
  }
  for (Eigen::Index k = 0; k < modes; ++k) {
    const double change = std::abs(runs[1].lambda[k] / runs[0].lambda[k] - 1.0);
    std::printf("torus mode %d (m = %d): relative change %.2e, finer mesh's estimate %.2e\n", int(k) + 1,
                runs[1].m[k], change, runs[1].estimate[k]);
    EXPECT_LT(change, 1e-4) << "mode " << k;
    EXPECT_LT(runs[1].estimate[k], 1e-4) << "mode " << k;
  }
}

}  // namespace
}  // namespace sloshfem
