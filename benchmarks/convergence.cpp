// Convergence and timing table of the sloshing eigenvalues on the upright cylinder R = 1,
// depth h = 1 (docs/validation.md): P1, straight P2, curved (isoparametric) P2 and P3 at several
// mesh sizes. Prints DOFs, n_G, stage times, peak memory, the relative error of the first six
// distinct modes (matched by shape), the observed order between consecutive sizes and the
// least-squares order over all sizes.
//   build/bin/convergence [size ...]      (default sizes 0.2 0.14 0.1 0.07)
// Accuracy-driven table (the default graded sizing of `--accuracy`, with the error estimate):
// dofs, worst true error and worst estimate over the six modes, wall and CPU time, peak memory,
// for mesh.order 2, 3 and auto:
//   build/bin/convergence --accuracy [accuracy ...]   (default 1e-4 1e-5 1e-6)
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "io/pipeline/pipeline.hpp"
#include "modal/analytic_modes.hpp"

using namespace sloshfem;

namespace {

constexpr int kFamilies[6][2] = {{1, 1}, {2, 1}, {0, 1}, {3, 1}, {4, 1}, {1, 2}};

struct Row {
  double size = 0;
  long dofs = 0, surface_dofs = 0;
  double mesh_s = 0, assembly_s = 0, factor_s = 0, eigen_s = 0, peak_mb = 0;
  double error[6] = {};
};

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double peak_memory_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

Row run(double size, int order, bool curved) {
  TankAnalysis a;
  a.problem.source_file = "benchmark:cylinder";
  a.problem.shape.kind = ShapeKind::cylinder;
  a.problem.shape.radius = 1.0;
  a.problem.shape.length = 2.0;
  a.problem.fill = {false, 1.0};
  a.problem.mesh = {size, order, curved};
  a.problem.modes = 14;
  a.problem.method = AnalysisMethod::three_d;  // this table measures the 3-D engine
  run_analysis(a, Stage::modes);
  Eigen::MatrixXd local(a.space.surface_nodes.size(), 2);
  for (Eigen::Index k = 0; k < local.rows(); ++k) local.row(k) = a.space.nodes.row(a.space.surface_nodes[k]).head<2>();
  Row row;
  row.size = size;
  row.dofs = a.space.nodes.rows();
  row.surface_dofs = a.space.surface_nodes.size();
  row.mesh_s = a.timings["mesh"];
  row.assembly_s = a.timings["assembly"];
  row.factor_s = a.modes_summary.factor_seconds;
  row.eigen_s = a.modes_summary.eigen_seconds;
  row.peak_mb = peak_memory_mb();
  for (int f = 0; f < 6; ++f) {
    const int m = kFamilies[f][0], n = kFamilies[f][1];
    const int index = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(m, n, 1.0, local)).first;
    const double exact = cylinder_lambda(m, n, 1.0, 1.0);
    row.error[f] = std::abs(a.quantities.lambda[index] - exact) / exact;
  }
  return row;
}

// One graded run at `accuracy` (order 0: auto) with the error estimate, as `sloshfem modes --method
// 3d --accuracy` does it; prints one table row.
void accuracy_row(double accuracy, int order) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = cpu_seconds();
  TankAnalysis a;
  a.problem.source_file = "benchmark:cylinder";
  a.problem.shape.kind = ShapeKind::cylinder;
  a.problem.shape.radius = 1.0;
  a.problem.shape.length = 2.0;
  a.problem.fill = {false, 1.0};
  a.problem.mesh.size = 0.0;
  a.problem.mesh.graded = true;
  a.problem.mesh.curved = true;
  a.problem.mesh.accuracy = accuracy;
  a.problem.mesh.order = order;
  a.problem.modes = 10;
  a.problem.method = AnalysisMethod::three_d;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = cpu_seconds() - cpu_start;
  Eigen::MatrixXd local(a.space.surface_nodes.size(), 2);
  for (Eigen::Index k = 0; k < local.rows(); ++k) local.row(k) = a.space.nodes.row(a.space.surface_nodes[k]).head<2>();
  double worst = 0.0, estimate = 0.0;
  for (const auto& f : kFamilies) {
    const int index = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(f[0], f[1], 1.0, local)).first;
    const double exact = cylinder_lambda(f[0], f[1], 1.0, 1.0);
    worst = std::max(worst, std::abs(a.quantities.lambda[index] - exact) / exact);
    if (index < a.lambda_error_estimate.size()) estimate = std::max(estimate, a.lambda_error_estimate[index]);
  }
  std::printf("%9.0e %5s %3d %8ld %6ld %10.2e %10.2e %7.1f %7.1f %8.0f\n", accuracy, order == 0 ? "auto" : "", a.space.order,
              long(a.space.nodes.rows()), long(a.space.surface_nodes.size()), worst, estimate, wall, cpu, peak_memory_mb());
  std::fflush(stdout);
}

int accuracy_table(int argc, char** argv) {
  std::vector<double> accuracies;
  for (int i = 2; i < argc; ++i) accuracies.push_back(std::atof(argv[i]));
  if (accuracies.empty()) accuracies = {1e-4, 1e-5, 1e-6};
  std::printf("cylinder R = 1, h = 1, 10 modes, graded sizing for --accuracy, curved; true error: worst relative error of\n"
              "the six modes (m,n) vs (k/R) tanh(k h/R); estimate: worst of their estimates; times of the whole run\n"
              "(mesh, estimate's second mesh, assembly, modes); peak: process high-water mark so far\n");
  std::printf("%9s %5s %3s %8s %6s %10s %10s %7s %7s %8s\n", "accuracy", "order", "p", "dofs", "n_G", "true err",
              "estimate", "wall s", "cpu s", "peak MB");
  for (double accuracy : accuracies)
    for (int order : {2, 3, 0}) accuracy_row(accuracy, order);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--accuracy") == 0) return accuracy_table(argc, argv);
  std::vector<double> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atof(argv[i]));
  if (sizes.empty()) sizes = {0.2, 0.14, 0.1, 0.07};
  struct Space {
    const char* name;
    int order;
    bool curved;
  };
  const Space spaces[] = {{"P1", 1, false}, {"P2 straight", 2, false}, {"P2 curved", 2, true}, {"P3 curved", 3, true}};
  std::printf("cylinder R = 1, h = 1; errors: relative, lambda(m,n) vs (k/R) tanh(k h/R); order: log(e_i/e_{i-1})/log(h_i/h_{i-1})\n");
  std::printf("peak memory is the process high-water mark so far (ru_maxrss)\n\n");
  for (const Space& s : spaces) {
    std::printf("%s\n%6s %8s %6s %7s %7s %7s %7s %8s", s.name, "size", "dofs", "n_G", "mesh", "assem", "factor",
                "eigen", "peak MB");
    for (const auto& f : kFamilies) std::printf("   err(%d,%d)", f[0], f[1]);
    std::printf("\n");
    std::vector<Row> rows;
    for (double h : sizes) {
      rows.push_back(run(h, s.order, s.curved));
      const Row& r = rows.back();
      std::printf("%6.3f %8ld %6ld %7.2f %7.2f %7.2f %7.2f %8.0f", r.size, r.dofs, r.surface_dofs, r.mesh_s,
                  r.assembly_s, r.factor_s, r.eigen_s, r.peak_mb);
      for (double e : r.error) std::printf("  %9.2e", e);
      std::printf("\n");
      if (rows.size() > 1) {
        const Row& p = rows[rows.size() - 2];
        std::printf("%6s %8s %6s %7s %7s %7s %7s %8s", "", "", "", "", "", "", "", "order");
        for (int f = 0; f < 6; ++f) std::printf("  %9.2f", std::log(r.error[f] / p.error[f]) / std::log(r.size / p.size));
        std::printf("\n");
      }
    }
    // Least-squares slope of log(error) against log(size) over all sizes.
    std::printf("%6s %8s %6s %7s %7s %7s %7s %8s", "", "", "", "", "", "", "", "fit");
    for (int f = 0; f < 6; ++f) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0;
      for (const Row& r : rows) {
        const double x = std::log(r.size), y = std::log(r.error[f]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
      }
      const double n = double(rows.size());
      std::printf("  %9.2f", (n * sxy - sx * sy) / (n * sxx - sx * sx));
    }
    std::printf("\n\n");
  }
  return 0;
}
