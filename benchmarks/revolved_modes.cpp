// Sloshing eigenvalues of the 3-D FE path on a revolved meridian mesh (fem/revolved_mesh.hpp):
// the meridian path's graded triangulation at a given accuracy revolved over N sectors into P2/P3
// tetrahedra, solved by the 3-D assembly and eigensolver, against the meridian path at 1e-9. Per
// (meridian accuracy, sectors) it prints the dofs, the largest relative error over the first
// `modes` modes, the error of each distinct mode, and the time of the 3-D part.
// With --ratio S (> 1) a coarse partner (sectors / S, every meridian size times the ratio actually
// used) gives the Richardson estimate at order 2p and its effectivity (estimate / true error);
// --meridian-only keeps the sectors (the meridian sizes' part alone).
// --section: the section alone as the 3-D route sizes it for a third of MERIDIAN_ACCURACY
// (size_revolved_section; SECTORS ignored): its scale, and per meridian mode its true error, the
// route's measured section error and their ratio.
//   build/bin/revolved_modes [--modes N] [--order P] [--ratio S] [--section] TANK MERIDIAN_ACCURACY:SECTORS...
//   TANK: ring:DEPTH:WIDTH (below the surface, in R; R = 1, depth 1.2, thickness R/50) | cylinder
//   (R = 1, depth 1) | bundled (data/tanks/baffled_cylinder.yaml, run from the repository root)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/neumann.hpp"
#include "fem/ordering.hpp"
#include "fem/revolved_mesh.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/pipeline/route_3d_revolved.hpp"
#include "modal/axisymmetric_modes.hpp"
#include "modal/sloshing_modes.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

namespace {

TankProblem tank(const std::string& spec) {
  if (spec == "bundled") return read_tank_file("data/tanks/baffled_cylinder.yaml");
  TankProblem p;
  p.source_file = "benchmark:" + spec;
  if (spec == "cylinder") {
    p.shape = test_support::cylinder(1.0, 2.0);
    p.fill = {false, 1.0};
    return p;
  }
  const auto colon = spec.find(':'), second = spec.find(':', colon + 1);
  if (spec.substr(0, colon) != "ring" || second == std::string::npos) {
    std::fprintf(stderr, "unknown tank %s (expected ring:DEPTH:WIDTH, cylinder or bundled)\n", spec.c_str());
    std::exit(2);
  }
  p.shape = test_support::cylinder(1.0, 2.0);
  p.fill = {false, 1.2};
  p.internals.push_back(test_support::ring_baffle(1.2, std::atof(spec.substr(colon + 1, second - colon - 1).c_str()),
                                                  std::atof(spec.substr(second + 1).c_str()), 0.02));
  return p;
}

// Eigenvalues of the revolved P`order` space of `meridian` over `sectors` (the 3-D assembly and
// the pinned-Neumann eigensolver, as the 3-D route runs them).
Eigen::VectorXd revolved_eigenvalues(const TankAnalysis& a, const MeridianMesh& meridian, int sectors, int order,
                                     int modes, long& tets, long& dofs, double& min_det) {
  const RevolvedSpace r = revolved_fe_space(meridian, a.plane, sectors, order);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(r.space), B = free_surface_mass(r.space);
  SloshModeOptions options;
  options.count = modes;
  options.axisymmetric = gravity_aligned_axis(*a.geometry, a.plane);
  const NeumannSolver solver(r.space, A, vertex_graph_ordering(r.space));
  tets = long(r.mesh.tetrahedra.rows());
  dofs = long(r.space.nodes.rows());
  min_det = r.min_jacobian_ratio;
  return solve_sloshing_modes(solver.factor(), A, B, r.space.surface_nodes, r.space.nodes, options).lambda;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The section's part alone, as the 3-D route sizes it (size_revolved_section for a third of the
// meridian accuracy against meridian_reference, partner ratio `ratio`): the scale found, and per
// meridian mode the section's true error (against the reference at 1e-9), the route's measured
// section error and its effectivity.
void print_section_errors(const TankAnalysis& a, const TankAnalysis& truth, double ratio, int modes) {
  const std::optional<TankAnalysis> reference = meridian_reference(a.problem, modes);
  if (!reference) {
    std::printf("section at %.0e: the meridian reference failed\n", a.problem.mesh.accuracy);
    return;
  }
  const RevolvedSection s = size_revolved_section(a, reference->meridian->modes, reference->meridian->estimate, modes,
                                                  ratio, a.problem.mesh.accuracy / 3.0);
  const MeridianModes& r = truth.meridian->modes;
  std::printf("section at %.0e: scale %.3f, %ld triangles, ratio %.3f, reference %s\n", a.problem.mesh.accuracy,
              s.scale, long(scaled_meridian_mesh(a, 3, s.scale).triangles.rows()), ratio,
              s.reference_trusted ? "trusted" : "NOT trusted");
  double lo = 1e300, hi = 0;
  for (Eigen::Index k = 0; k < s.covered; ++k) {
    Eigen::Index j = -1;
    for (Eigen::Index i = 0; i < r.lambda.size(); ++i)
      if (r.m[i] == s.m[k] && r.radial_index[i] == s.radial[k]) j = i;
    if (j < 0) continue;
    const double e = s.fine[k] / r.lambda[j] - 1.0;
    if (std::abs(e) > 1e-9) lo = std::min(lo, s.estimate[k] / std::abs(e)), hi = std::max(hi, s.estimate[k] / std::abs(e));
    std::printf("  m %d: section error %+.3e, measured %.3e, effectivity %.2f\n", int(s.m[k]), e, s.estimate[k],
                s.estimate[k] / std::abs(e));
  }
  std::printf("  effectivity %.2f - %.2f (errors above 1e-9)\n", lo, hi);
}

}  // namespace

int main(int argc, char** argv) {
  int modes = 10, order = 3;
  double ratio = 0;
  bool meridian_only = false, section = false;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--modes" && i + 1 < argc) modes = std::atoi(argv[++i]);
    else if (a == "--order" && i + 1 < argc) order = std::atoi(argv[++i]);
    else if (a == "--ratio" && i + 1 < argc) ratio = std::atof(argv[++i]);
    else if (a == "--meridian-only") meridian_only = true;
    else if (a == "--section") section = true;
    else args.push_back(a);
  }
  if (args.size() < 2) {
    std::fprintf(stderr, "usage: revolved_modes [--modes N] [--order P] TANK MERIDIAN_ACCURACY:SECTORS...\n");
    return 2;
  }
  const TankProblem base = tank(args[0]);
  TankAnalysis ref;
  ref.problem = base;
  ref.problem.method = AnalysisMethod::axisymmetric;
  ref.problem.mesh = MeshOptions{};
  ref.problem.mesh.order = 0;
  ref.problem.mesh.accuracy = 1e-9;
  ref.problem.modes = modes + 10;
  ref.picture_mesh = false;
  ref.estimate_errors = false;
  run_analysis(ref, Stage::modes);
  std::printf("%s, %d modes, reference meridian at 1e-9\n", args[0].c_str(), modes);
  std::printf("| meridian accuracy | sectors | tets | dofs | min det ratio | max error | errors of the distinct modes | 3-D seconds |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (std::size_t i = 1; i < args.size(); ++i) {
    const auto colon = args[i].find(':');
    TankAnalysis a;
    a.problem = base;
    a.problem.method = AnalysisMethod::axisymmetric;
    a.problem.mesh = MeshOptions{};
    a.problem.mesh.order = order;
    a.problem.mesh.accuracy = std::atof(args[i].substr(0, colon).c_str());
    a.problem.modes = modes;
    a.picture_mesh = false;
    run_analysis(a, Stage::mesh);
    const int sectors = std::atoi(args[i].substr(colon + 1).c_str());
    if (section) {
      print_section_errors(a, ref, ratio > 1 ? ratio : 1.5, modes);
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    long tets = 0, dofs = 0, coarse_tets = 0, coarse_dofs = 0;
    double min_det = 0, coarse_det = 0;
    const Eigen::VectorXd lambda =
        revolved_eigenvalues(a, scaled_meridian_mesh(a, order, 1.0), sectors, order, modes, tets, dofs, min_det);
    const double seconds = seconds_since(start);
    // The estimate's coarse partner: sectors / ratio, every meridian size times the same ratio.
    Eigen::VectorXd coarse;
    double s = 0;
    if (ratio > 1) {
      const int coarse_sectors = meridian_only ? sectors : std::max(3, int(std::lround(sectors / ratio)));
      s = meridian_only ? ratio : double(sectors) / coarse_sectors;
      coarse = revolved_eigenvalues(a, scaled_meridian_mesh(a, order, s), coarse_sectors, order, modes + 4,
                                    coarse_tets, coarse_dofs, coarse_det);
    }
    double worst = 0, lo = 1e300, hi = 0;
    std::string list;
    for (int n = 0; n < modes && n < int(lambda.size()); ++n) {
      const double e = lambda[n] / ref.modes.lambda[n] - 1.0;
      worst = std::max(worst, std::abs(e));
      double estimate = 0;
      if (coarse.size() > n) {
        estimate = std::abs(coarse[n] - lambda[n]) / (std::pow(s, 2.0 * order) - 1.0) / lambda[n];
        lo = std::min(lo, estimate / std::abs(e));
        hi = std::max(hi, estimate / std::abs(e));
      }
      if (n == 0 || std::abs(ref.modes.lambda[n] / ref.modes.lambda[n - 1] - 1.0) > 1e-9) {
        char b[48];
        std::snprintf(b, sizeof b, coarse.size() > n ? " %+.2e (%.2e)" : " %+.2e", e, estimate);
        list += b;
      }
    }
    if (ratio > 1)
      std::printf("|   | coarse: %ld dofs, ratio %.3f, effectivity %.2f - %.2f | | | | | | |\n", coarse_dofs, s, lo, hi);
    std::printf("| %s | %d | %ld | %ld | %.3f | %.2e |%s | %.1f |\n", args[i].substr(0, colon).c_str(), sectors,
                tets, dofs, min_det, worst, list.c_str(),
                seconds);
    std::fflush(stdout);
  }
  return 0;
}
