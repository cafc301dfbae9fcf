// Issue 3 acceptance: with the default (graded) sizing and P2, the first six sloshing modes of a
// box (exact geometry) are within the default mesh.accuracy (1e-4) of lambda = k tanh(k h), modes identified by shape.
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "fem/mesh_sizing.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "modal/analytic_modes.hpp"

namespace sloshfem {
namespace {

struct BoxMode {
  int i, j;
  double lambda;
};

// The box modes sorted by eigenvalue, enough to hold the first `count` (and their degenerate partners).
std::vector<BoxMode> sorted_box_modes(double a, double b, double depth, int count) {
  std::vector<BoxMode> modes;
  for (int i = 0; i <= count; ++i)
    for (int j = 0; j <= count; ++j)
      if (i + j > 0) modes.push_back({i, j, box_lambda(i, j, a, b, depth)});
  std::sort(modes.begin(), modes.end(), [](const BoxMode& x, const BoxMode& y) { return x.lambda < y.lambda; });
  return modes;
}

bool degenerate(double x, double y) { return std::abs(x - y) <= 1e-9 * std::abs(x); }

// Meshes, solves and checks the first six modes. Degenerate exact modes (equal lambda) are
// matched as a group: the computed modes with the largest energy in the span of their shapes.
void check_box(const std::string& name, TankProblem problem) {
  const auto start = std::chrono::steady_clock::now();
  TankAnalysis a;
  a.problem = std::move(problem);
  run_mesh_stage(a, {});
  run_fe_stage(a, {});
  run_modes_stage(a, {});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double len_a = a.problem.shape.size.x(), len_b = a.problem.shape.size.y();
  const double depth = a.problem.fill.value;
  ASSERT_FALSE(a.problem.fill.by_fraction);
  ASSERT_TRUE(a.problem.mesh.graded) << "the default sizing is graded";
  ASSERT_EQ(a.problem.mesh.order, 2);

  Eigen::MatrixXd local(a.space.surface_nodes.size(), 2);
  for (Eigen::Index k = 0; k < local.rows(); ++k) {
    local(k, 0) = a.space.nodes(a.space.surface_nodes[k], 0) - a.geometry->support_min(Eigen::Vector3d::UnitX());
    local(k, 1) = a.space.nodes(a.space.surface_nodes[k], 1) - a.geometry->support_min(Eigen::Vector3d::UnitY());
  }
  std::printf("%s: bulk %.4f surface %.4f, %d tets, %ld dofs, n_G %ld, %.1f s (mesh %.1f s, modes %.1f s)\n",
              name.c_str(), a.mesh_summary.bulk_size, a.mesh_summary.surface_size, a.mesh_summary.tetrahedra,
              long(a.space.nodes.rows()), long(a.space.surface_nodes.size()), seconds, a.timings["mesh"],
              a.timings["modes"]);

  const std::vector<BoxMode> exact = sorted_box_modes(len_a, len_b, depth, 6);
  Eigen::MatrixXd zeta = a.modes.zeta;
  for (std::size_t first = 0; first < 6;) {
    std::size_t end = first + 1;
    while (end < exact.size() && degenerate(exact[end].lambda, exact[first].lambda)) ++end;
    Eigen::MatrixXd shapes(local.rows(), Eigen::Index(end - first));
    for (std::size_t m = first; m < end; ++m)
      shapes.col(Eigen::Index(m - first)) = box_mode_shape(exact[m].i, exact[m].j, len_a, len_b, local);
    // Members of the group inside the first six, each matched to a distinct computed mode.
    for (std::size_t m = first; m < std::min<std::size_t>(end, 6); ++m) {
      const auto [index, fraction] = best_matching_mode(zeta, a.M_G, shapes);
      const double computed = a.quantities.lambda[index];
      const double error = std::abs(computed - exact[m].lambda) / exact[m].lambda;
      std::printf("  (%d,%d)%s lambda %.9f computed %.9f [mode %d, match %.4f] rel. error %.2e\n", exact[m].i,
                  exact[m].j, end - first > 1 ? " (degenerate group)" : "", exact[m].lambda, computed, index + 1,
                  fraction, error);
      EXPECT_GT(fraction, 0.99) << name << " mode (" << exact[m].i << "," << exact[m].j << ")";
      EXPECT_LT(error, kDefaultAccuracy) << name << " mode (" << exact[m].i << "," << exact[m].j << ")";
      zeta.col(index).setZero();  // taken
    }
    first = end;
  }
}

// data/tanks/box.yaml as bundled: 2 x 1 box, 0.5 m deep, 6 modes, default sizing ((2,0)/(0,1) degenerate).
TEST(BoxModes, BundledBoxDefaultSizingWithinTheDefaultAccuracy) {
  check_box("data/tanks/box.yaml", read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/box.yaml"));
}

// The box of the issue's measurement, 1.2 x 0.8, 0.5 m deep, its first six modes requested.
TEST(BoxModes, IssueBoxDefaultSizingWithinTheDefaultAccuracy) {
  TankProblem p;
  p.source_file = "box 1.2x0.8 h=0.5";
  p.shape.kind = ShapeKind::box;
  p.shape.size = Eigen::Vector3d(1.2, 0.8, 1.0);
  p.fill = {false, 0.5};
  p.mesh.size = 0.0;  // as a tank file without mesh.size
  p.mesh.graded = true;
  p.modes = 6;
  check_box(p.source_file, p);
}

}  // namespace
}  // namespace sloshfem
