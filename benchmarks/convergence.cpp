// Convergence and timing table of the sloshing eigenvalues on the upright cylinder R = 1,
// depth h = 1 (docs/validation.md): P1, straight P2 and curved (isoparametric) P2 at several
// mesh sizes. Prints DOFs, n_G, stage times, peak memory, the relative error of the first six
// distinct modes (matched by shape), the observed order between consecutive sizes and the
// least-squares order over all sizes.
//   build/bin/convergence [size ...]      (default sizes 0.2 0.14 0.1 0.07)
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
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
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  run_modes_stage(a, {});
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

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> sizes;
  for (int i = 1; i < argc; ++i) sizes.push_back(std::atof(argv[i]));
  if (sizes.empty()) sizes = {0.2, 0.14, 0.1, 0.07};
  struct Space {
    const char* name;
    int order;
    bool curved;
  };
  const Space spaces[] = {{"P1", 1, false}, {"P2 straight", 2, false}, {"P2 curved", 2, true}};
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
