// Accuracy and cost of the 3-D path on tanks with singular edges (docs/performance.md, "Error
// estimates near singular edges"), against the meridian path at 1e-9 as the reference: ring baffles
// (thickness R/50) in an upright cylinder R = 1 filled to 1.2, the bundled baffled cylinder, and a
// sphere R = 1 filled above its equator. Per request it prints the order that ran, the dofs, the
// largest true relative eigenvalue error over the first `modes` modes, the largest estimate, the
// range of the effectivity (estimate / true error, per trusted mode, where the true error is above
// kResolvedError), whether the estimates are trusted, and wall time, CPU time (user + sys) and peak
// RSS of the analysis (mesh, modes, estimate; no coupling). "+ split": the rims' and the bulk's
// errors were separated by the estimate's third mesh (io/pipeline/route_3d.cpp). Every analysis runs in its own child
// process, so CPU time and peak RSS are its own.
//   build/bin/singular_edges [--edge-ratio X] [--modes N] [--tilt DEG] TANK ACCURACY...
//   TANK: ring:DEPTH:WIDTH (below the surface, in R) | bundled | sphere:FILL_HEIGHT (in R) |
//         cylinder:FILL_HEIGHT (R = 1) | box:FILL_HEIGHT (2 x 1 x 1 m, analytic reference) |
//         file:PATH[:FILL_HEIGHT] (a tank file, filled to that height above its lowest point)
//   --edge-ratio X: MeshOptions::singular_edge_ratio (0: no grading; default: the automatic one)
//   --order P: the 3-D runs' element order (default auto)
//   --per-mode: also the estimate's partner mesh per mode (its error against the reference, and its
//     ratio to the analysis mesh's, against ratio^order in the asymptotic range)
//   --tilt DEG: gravity of the 3-D runs tilted by DEG degrees about y (spheres only: the reference stays upright)
// Run from the repository root (bundled reads data/tanks/baffled_cylinder.yaml).
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

namespace {

// Errors below this are at the reference's own accuracy: no effectivity is computed for them.
constexpr double kResolvedError = 1e-8;
constexpr double kReferenceAccuracy = 1e-9;

struct Outcome {
  bool ok = false;
  int order = 0, trusted = 0, split = 0;
  long dofs = 0;
  double wall = 0, cpu = 0, peak_mb = 0, estimate_order = 0;
  std::vector<double> lambda, estimate, partner, trusted_mode;  // partner: the estimate's coarser mesh's eigenvalues
  double partner_ratio = 0;                        // its free-surface size / the analysis mesh's
  std::string message;
};

TankProblem tank(const std::string& spec) {
  TankProblem p;
  if (spec == "bundled") return read_tank_file("data/tanks/baffled_cylinder.yaml");
  if (spec.rfind("file:", 0) == 0) {  // file:PATH or file:PATH:FILL_HEIGHT (above the tank's lowest point)
    const std::string rest = spec.substr(5);
    const auto colon = rest.find(':');
    p = read_tank_file(rest.substr(0, colon));
    if (colon != std::string::npos) p.fill = {false, std::atof(rest.substr(colon + 1).c_str())};
    return p;
  }
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  p.source_file = "benchmark:" + spec;
  if (kind == "ring") {
    const auto second = spec.find(':', colon + 1);
    const double depth = std::atof(spec.substr(colon + 1, second - colon - 1).c_str());
    const double width = std::atof(spec.substr(second + 1).c_str());
    p.shape = test_support::cylinder(1.0, 2.0);
    p.fill = {false, 1.2};
    p.internals.push_back(test_support::ring_baffle(1.2, depth, width, 0.02));
  } else if (kind == "cylinder") {  // R = 1, filled to FILL_HEIGHT
    p.shape = test_support::cylinder(1.0, 2.0 * std::max(1.0, std::atof(spec.substr(colon + 1).c_str())));
    p.fill = {false, std::atof(spec.substr(colon + 1).c_str())};
  } else if (kind == "box") {  // 2 x 1 x 1 m, filled to FILL_HEIGHT
    p.shape = test_support::box(Eigen::Vector3d(2.0, 1.0, 1.0));
    p.fill = {false, std::atof(spec.substr(colon + 1).c_str())};
  } else if (kind == "sphere") {
    p.shape = test_support::sphere(1.0);
    p.fill = {false, std::atof(spec.substr(colon + 1).c_str())};
  } else {
    std::fprintf(stderr, "unknown tank %s (expected ring:DEPTH:WIDTH, bundled, sphere:FILL_HEIGHT, cylinder:FILL_HEIGHT or file:PATH[:FILL_HEIGHT])\n", spec.c_str());
    std::exit(2);
  }
  return p;
}

// Runs the analysis in a child process; the child sends back the numbers through a pipe.
Outcome analyse(const TankProblem& problem) {
  int fd[2];
  if (pipe(fd) != 0) std::exit(3);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    FILE* out = fdopen(fd[1], "w");
    try {
      TankAnalysis a;
      a.problem = problem;
      a.picture_mesh = false;
      a.estimate_errors = problem.method == AnalysisMethod::three_d;
      run_analysis(a, Stage::modes);
      const long dofs = a.meridian ? long(a.meridian->mesh.nodes.rows()) : long(a.space.nodes.rows());
      const int order = a.meridian ? a.meridian->mesh.order : a.space.order;
      int trusted = 0;
      for (std::size_t n = 0; n < a.lambda_error_trusted.size() && n < std::size_t(problem.modes); ++n)
        trusted += a.lambda_error_trusted[n];
      const bool split = a.lambda_error_note.find("third mesh") != std::string::npos;
      std::fprintf(out, "ok %d %ld %d %.17g %ld %d\n", order, dofs, trusted, a.lambda_error_order,
                   long(a.modes.lambda.size()), int(split));
      for (Eigen::Index n = 0; n < a.modes.lambda.size(); ++n)
        std::fprintf(out, "%d %.17g %.17g %.17g\n",
                     std::size_t(n) < a.lambda_error_trusted.size() ? int(a.lambda_error_trusted[std::size_t(n)]) : 1,
                     a.modes.lambda[n],
                     n < a.lambda_error_estimate.size() ? a.lambda_error_estimate[n] : 0.0,
                     a.coarse && n < a.coarse->lambda.size() ? a.coarse->lambda[n] : 0.0);
      std::fprintf(out, "%.17g\n", a.coarse ? a.coarse->surface_size / a.mesh_summary.surface_size : 0.0);
    } catch (const std::exception& e) {
      std::fprintf(out, "failed %s\n", e.what());
    }
    std::fclose(out);
    _exit(0);
  }
  close(fd[1]);
  FILE* in = fdopen(fd[0], "r");
  Outcome o;
  char word[16] = {};
  if (std::fscanf(in, "%15s", word) == 1 && std::string(word) == "ok") {
    long n = 0;
    if (std::fscanf(in, "%d %ld %d %lg %ld %d", &o.order, &o.dofs, &o.trusted, &o.estimate_order, &n, &o.split) == 6) {
      o.lambda.resize(std::size_t(n));
      o.estimate.resize(std::size_t(n));
      o.partner.resize(std::size_t(n));
      o.trusted_mode.resize(std::size_t(n));
      for (long k = 0; k < n; ++k)
        if (std::fscanf(in, "%lg %lg %lg %lg", &o.trusted_mode[std::size_t(k)], &o.lambda[std::size_t(k)],
                        &o.estimate[std::size_t(k)], &o.partner[std::size_t(k)]) != 4)
          break;
      o.ok = std::fscanf(in, "%lg", &o.partner_ratio) == 1;
    }
  } else {
    char line[2000] = {};
    if (std::fgets(line, sizeof line, in)) o.message = line;
  }
  std::fclose(in);
  int status = 0;
  rusage u{};
  wait4(pid, &status, 0, &u);
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  o.cpu = double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  o.peak_mb = double(u.ru_maxrss) / 1024.0;
  return o;
}

// The box's eigenvalues k tanh(k h), k = pi sqrt((i/a)^2 + (j/b)^2), ascending with repeats.
Outcome box_reference(const TankProblem& p, int modes) {
  Outcome o;
  const double a = p.shape.size.x(), b = p.shape.size.y(), h = p.fill.value;
  for (int i = 0; i < 16; ++i)
    for (int j = 0; j < 16; ++j) {
      if (i == 0 && j == 0) continue;
      const double k = 3.141592653589793 * std::hypot(i / a, j / b);
      o.lambda.push_back(k * std::tanh(k * h));
    }
  std::sort(o.lambda.begin(), o.lambda.end());
  o.lambda.resize(std::size_t(modes + 10));
  o.ok = true;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  double edge_ratio = -1.0;
  bool ratio_given = false;
  int modes = 10;
  double tilt = 0.0;
  bool per_mode = false;
  int order = 0;  // the 3-D runs' mesh.order (0: auto)
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--edge-ratio" && i + 1 < argc) {
      edge_ratio = std::atof(argv[++i]);
      ratio_given = true;
    } else if (a == "--tilt" && i + 1 < argc) {
      tilt = std::atof(argv[++i]) * 3.141592653589793 / 180.0;
    } else if (a == "--order" && i + 1 < argc) {
      order = std::atoi(argv[++i]);
    } else if (a == "--per-mode") {
      per_mode = true;
    } else if (a == "--modes" && i + 1 < argc) {
      modes = std::atoi(argv[++i]);
    } else {
      args.push_back(a);
    }
  }
  if (args.size() < 2) {
    std::fprintf(stderr, "usage: singular_edges [--edge-ratio X] [--modes N] [--order P] [--per-mode] [--tilt DEG] ring:DEPTH:WIDTH|bundled|sphere:FILL|cylinder:FILL|file:PATH[:FILL] ACCURACY...\n");
    return 2;
  }
  const TankProblem base = tank(args[0]);
  if (tilt != 0.0 && base.shape.kind != ShapeKind::sphere) {
    std::fprintf(stderr, "--tilt applies to spheres only (their modes do not depend on gravity's direction)\n");
    return 2;
  }
  TankProblem ref_problem = base;
  ref_problem.method = AnalysisMethod::axisymmetric;
  ref_problem.mesh = MeshOptions{};
  ref_problem.mesh.order = 0;
  ref_problem.mesh.graded = true;
  ref_problem.mesh.size = 0.0;
  ref_problem.mesh.accuracy = kReferenceAccuracy;
  ref_problem.modes = modes + 10;
  const bool box = base.shape.kind == ShapeKind::box;
  const Outcome ref = box ? box_reference(base, modes) : analyse(ref_problem);
  if (!ref.ok || int(ref.lambda.size()) < modes) {
    std::fprintf(stderr, "reference failed: %s\n", ref.message.c_str());
    return 3;
  }
  if (box)
    std::printf("%s, %d modes; reference: analytic\n", args[0].c_str(), modes);
  else
    std::printf("%s, %d modes; reference: meridian P%d at %.0e, %ld dofs, %.1f s CPU\n", args[0].c_str(), modes, ref.order,
                kReferenceAccuracy, ref.dofs, ref.cpu);
  std::printf("| request | p | dofs | max true error | max estimate | effectivity | trusted | estimate order | wall [s] | CPU [s] | peak [MB] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (std::size_t i = 1; i < args.size(); ++i) {
    TankProblem p = base;
    p.method = AnalysisMethod::three_d;
    // A sphere's modes do not depend on the direction of gravity: the 3-D run under tilted gravity
    // (its free surface crossing the tessellation's latitude rings) against the upright reference.
    if (tilt != 0.0) p.gravity = 9.81 * Eigen::Vector3d(std::sin(tilt), 0.0, -std::cos(tilt));
    p.mesh.graded = true;
    p.mesh.size = 0.0;
    p.mesh.surface_size = 0.0;
    p.mesh.order = order;
    p.mesh.accuracy = std::atof(args[i].c_str());
    if (ratio_given) p.mesh.singular_edge_ratio = edge_ratio;
    p.modes = modes;
    const Outcome o = analyse(p);
    if (!o.ok) {
      std::printf("| %s | failed: %s | | | | | | | %.1f | %.1f | %.0f |\n", args[i].c_str(), o.message.c_str(), o.wall,
                  o.cpu, o.peak_mb);
      std::fflush(stdout);
      continue;
    }
    double worst = 0, worst_estimate = 0, lo = 1e300, hi = 0;
    for (int n = 0; n < modes && n < int(o.lambda.size()); ++n) {
      const double e = std::abs(o.lambda[std::size_t(n)] - ref.lambda[std::size_t(n)]) / ref.lambda[std::size_t(n)];
      worst = std::max(worst, e);
      if (o.trusted_mode[std::size_t(n)] > 0) worst_estimate = std::max(worst_estimate, o.estimate[std::size_t(n)]);
      if (e > kResolvedError && o.trusted_mode[std::size_t(n)] > 0) {
        lo = std::min(lo, o.estimate[std::size_t(n)] / e);
        hi = std::max(hi, o.estimate[std::size_t(n)] / e);
      }
    }
    char range[64] = "-";
    if (hi > 0) std::snprintf(range, sizeof range, "%.2f - %.2f", lo, hi);
    std::printf("| %s | %d | %ld | %.2e | %.2e | %s | %d/%d | %.2f%s | %.1f | %.1f | %.0f |\n", args[i].c_str(), o.order,
                o.dofs, worst, worst_estimate, range, o.trusted, modes, o.estimate_order,
                o.split ? " + split" : "", o.wall, o.cpu, o.peak_mb);
    std::printf("|   | per mode: signed error (3-D / reference - 1), estimate (- not trusted):");
    for (int n = 0; n < modes && n < int(o.lambda.size()); ++n) {
      std::printf(" %+.2e ", o.lambda[std::size_t(n)] / ref.lambda[std::size_t(n)] - 1.0);
      if (o.trusted_mode[std::size_t(n)] > 0)
        std::printf("%.2e;", o.estimate[std::size_t(n)]);
      else
        std::printf("(%.2e) -;", o.estimate[std::size_t(n)]);
    }
    std::printf(" |\n");
    if (per_mode && o.partner_ratio > 0) {
      // The partner mesh's own error against the reference: in the asymptotic range of order q,
      // coarse / fine = ratio^q.
      std::printf("|   | partner mesh %.3f times coarser; per mode: fine error, partner error, their ratio (ratio^%.0f = %.3g):",
                  o.partner_ratio, o.estimate_order, std::pow(o.partner_ratio, o.estimate_order));
      for (int n = 0; n < modes && n < int(o.lambda.size()); ++n) {
        const double r = ref.lambda[std::size_t(n)];
        const double fine = o.lambda[std::size_t(n)] / r - 1.0, coarse = o.partner[std::size_t(n)] / r - 1.0;
        std::printf(" %+.2e %+.2e %.3g;", fine, coarse, coarse / fine);
      }
      std::printf(" |\n");
    }
    std::fflush(stdout);
  }
  return 0;
}
