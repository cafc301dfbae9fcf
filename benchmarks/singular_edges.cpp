// Convergence of the 3-D sloshing eigenvalues on tanks with singular edges (docs/performance.md,
// "Singular-edge grading"): an upright cylinder R = 1 filled to 1.2 with a ring baffle (thickness
// R/50) `depth` below the surface and `width` wide, or a sphere R = 1 filled above its equator.
// For each accuracy and grading it prints the dofs, the wall time, the first `modes` eigenvalues
// and their error estimates, and at the end the errors against the Richardson extrapolation of
// the last two levels with the observed order of the last three (the finest levels must be
// asymptotic; the table says which order it used).
//   build/bin/singular_edges ring DEPTH WIDTH EDGE_RATIO ACCURACY...
//   build/bin/singular_edges sphere FILL_FRACTION EDGE_RATIO ACCURACY...
// EDGE_RATIO 0: no singular-edge grading (the mesh before it existed).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "io/pipeline/pipeline.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

namespace {

constexpr int kModes = 10;

struct Level {
  double accuracy = 0;
  long dofs = 0;
  double seconds = 0, surface_size = 0;
  Eigen::VectorXd lambda, estimate;
  std::vector<int> trusted;
};

TankProblem ring_tank(double depth, double width) {
  TankProblem p;
  p.source_file = "benchmark:ring";
  p.shape = test_support::cylinder(1.0, 2.0);
  p.fill = {false, 1.2};
  p.internals.push_back(test_support::ring_baffle(1.2, depth, width, 0.02));
  return p;
}

TankProblem sphere_tank(double fraction) {
  TankProblem p;
  p.source_file = "benchmark:sphere";
  p.shape.kind = ShapeKind::sphere;
  p.shape.radius = 1.0;
  p.fill = {true, fraction};
  return p;
}

Level run(TankProblem problem, double edge_ratio, double accuracy) {
  problem.mesh.graded = true;
  problem.mesh.size = 0.0;
  problem.mesh.accuracy = accuracy;
  problem.mesh.singular_edge_ratio = edge_ratio;
  problem.modes = kModes;
  problem.method = AnalysisMethod::three_d;
  TankAnalysis a;
  a.problem = problem;
  a.estimate_errors = true;
  const auto start = std::chrono::steady_clock::now();
  run_analysis(a, Stage::modes);
  Level l;
  l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  l.accuracy = accuracy;
  l.dofs = long(a.space.nodes.rows());
  l.surface_size = a.mesh_summary.surface_size;
  l.lambda = a.modes.lambda;
  l.estimate = a.lambda_error_estimate;
  std::printf("accuracy %.0e: %ld dofs, %.1f s, singular edges %d (smallest exponent %.3f), estimate order %.2f\n",
              accuracy, l.dofs, l.seconds, a.mesh_summary.singular_edges, a.mesh_summary.smallest_singular_exponent,
              a.lambda_error_order);
  for (int n = 0; n < kModes; ++n)
    std::printf("  mode %2d  lambda %.10f  estimate %.2e%s\n", n + 1, l.lambda[n], l.estimate[n],
                a.lambda_error_trusted.size() > std::size_t(n) && !a.lambda_error_trusted[std::size_t(n)] ? " (not trusted)" : "");
  std::fflush(stdout);
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string kind = argc > 1 ? argv[1] : "";
  const int first = kind == "ring" ? 5 : 4;
  if ((kind != "ring" && kind != "sphere") || argc <= first) {
    std::fprintf(stderr, "usage: singular_edges ring DEPTH WIDTH EDGE_RATIO ACCURACY...\n"
                         "       singular_edges sphere FILL_FRACTION EDGE_RATIO ACCURACY...\n");
    return 2;
  }
  const TankProblem problem =
      kind == "ring" ? ring_tank(std::atof(argv[2]), std::atof(argv[3])) : sphere_tank(std::atof(argv[2]));
  const double edge_ratio = std::atof(argv[first - 1]);
  std::vector<Level> levels;
  for (int i = first; i < argc; ++i) levels.push_back(run(problem, edge_ratio, std::atof(argv[i])));
  if (levels.size() < 3) return 0;
  // Extrapolation from the last three levels, mode by mode, with their observed order in terms of
  // the free-surface size, which every size of the mesh follows (the rims' grading too).
  const Level &a = levels[levels.size() - 3], &b = levels[levels.size() - 2], &c = levels.back();
  std::printf("\nmode  observed order (in h)  extrapolated lambda  true error per level (estimate / true)\n");
  for (int n = 0; n < kModes; ++n) {
    const double hb = a.surface_size / b.surface_size, hc = b.surface_size / c.surface_size;
    const double d1 = a.lambda[n] - b.lambda[n], d2 = b.lambda[n] - c.lambda[n];
    // Solve d1 / d2 = (hb^q - 1) hc^q / (hc^q - 1) for q by bisection.
    const auto residual = [&](double q) {
      return (std::pow(hb, q) - 1.0) * std::pow(hc, q) / (std::pow(hc, q) - 1.0) - d1 / d2;
    };
    double lo = 0.3, hi = 8.0, q = std::numeric_limits<double>::quiet_NaN();
    if (d1 * d2 > 0 && residual(lo) * residual(hi) < 0) {
      for (int it = 0; it < 100; ++it) {
        const double mid = 0.5 * (lo + hi);
        (residual(lo) * residual(mid) <= 0 ? hi : lo) = mid;
      }
      q = 0.5 * (lo + hi);
    }
    const double limit = std::isfinite(q) ? c.lambda[n] - d2 / (std::pow(hc, q) - 1.0) : c.lambda[n];
    std::printf("%4d  %6.2f  %.10f ", n + 1, q, limit);
    for (const Level& l : levels) {
      const double e = std::abs(l.lambda[n] - limit) / limit;
      std::printf("  %.2e (%.2f)", e, l.estimate[n] / e);
    }
    std::printf("\n");
  }
  return 0;
}
