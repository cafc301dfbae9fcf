// Convergence tables of the meridian path by order (issue 26): for each tank and request, the
// unknowns of the section, the largest true relative eigenvalue error over the modes, the
// largest estimate, the range of the effectivity (estimate / true error, per mode), wall and CPU
// time of the analysis (mesh, modes and their order-raised estimate; no coupling).
//  - bare cylinder R = 1, depth 1 (length 3): true errors against k tanh(k h);
//  - sphere R = 1 at fill heights 0.25, 1.0 and 1.75: true errors against a P4 run at 1e-10,
//    whose own convergence (P4 at 1e-9 and 1e-10, P4 and P5 on the 1e-10 triangulation) is shown,
//    and the half-full lambda R against McIver's 1.5602 (effectivities where the true error is
//    above 3 times the reference's own |P4 - P5|);
//  - the bundled cylinder and capsule (data/tanks, relative to the working directory);
//  - ring baffles: the bundled baffled cylinder by order, and six rings (baffles_table).
//   build/bin/meridian_convergence [cylinder] [sphere] [bundled] [orders] [baffles]
// 40 modes per run unless said. Run from the repository root.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/formats/tank_file.hpp"
#include "modal/analytic_modes.hpp"

using namespace sloshfem;

namespace {

constexpr int kModes = 40;

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Run {
  TankAnalysis a;
  double wall = 0, cpu = 0;
};

Run analyse(TankProblem p) {
  Run r;
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = cpu_seconds();
  p.method = AnalysisMethod::axisymmetric;
  if (p.source_file.empty()) p.source_file = "benchmark";
  r.a.problem = p;
  r.a.picture_mesh = false;
  run_analysis(r.a, Stage::modes);
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu = cpu_seconds() - cpu0;
  return r;
}

TankProblem sphere(double fill, int order, double accuracy) {
  TankProblem p;
  p.shape.kind = ShapeKind::sphere;
  p.shape.radius = 1.0;
  p.fill = {false, fill};
  p.mesh = MeshOptions{0.0, order, true, true, 0.0, accuracy};
  p.modes = kModes;
  return p;
}

TankProblem cylinder(double depth, int order, double accuracy) {
  TankProblem p;
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = 1.0;
  p.shape.length = 3.0;
  p.fill = {false, depth};
  p.mesh = MeshOptions{0.0, order, true, true, 0.0, accuracy};
  p.modes = kModes;
  return p;
}

// Eigenvalue of family (m, radial index) in `modes`, NaN when absent.
double family(const MeridianModes& modes, int m, int radial) {
  for (Eigen::Index k = 0; k < modes.m.size(); ++k)
    if (modes.m[k] == m && modes.radial_index[k] == radial) return modes.lambda[k];
  return std::numeric_limits<double>::quiet_NaN();
}

// One table row: true errors against `exact` (m, radial) -> lambda, estimates, effectivities.
// Effectivities count where the true error is above `floor` (3 times the reference's own
// estimated error; against closed forms 1e-12, the round-off of the dense surface eigen-solves).
void print_row(const char* label, double request, const Run& r,
               const std::function<double(int m, int radial)>& exact, double floor = 1e-12) {
  const MeridianModes& mm = r.a.meridian->modes;
  const MeridianErrorEstimate& e = r.a.meridian->estimate;
  double error = 0, estimate = 0, eff_lo = std::numeric_limits<double>::infinity(), eff_hi = 0;
  int untrusted = 0;
  for (Eigen::Index k = 0; k < mm.lambda.size(); ++k) {
    const double truth = exact(mm.m[k], mm.radial_index[k]);
    const double err = std::abs(mm.lambda[k] / truth - 1.0);
    error = std::max(error, err);
    if (!e.trusted[std::size_t(k)]) ++untrusted;
    estimate = std::max(estimate, e.relative_error[k]);
    if (err > floor) {
      eff_lo = std::min(eff_lo, e.relative_error[k] / err);
      eff_hi = std::max(eff_hi, e.relative_error[k] / err);
    }
  }
  std::printf("%-14s %8.0e %2d %7ld %10.2e %10.2e %6.2f %6.2f %4d %8.3f %8.3f %s\n", label, request,
              r.a.meridian->mesh.order, long(r.a.meridian->mesh.nodes.rows()), error, estimate,
              std::isfinite(eff_lo) ? eff_lo : 0.0, eff_hi, untrusted, r.wall, r.cpu, error <= request ? "" : "MISSED");
}

void header(const char* title) {
  std::printf("\n%s\n%-14s %8s %2s %7s %10s %10s %6s %6s %4s %8s %8s\n", title, "tank", "request", "p", "dofs",
              "max error", "max est.", "eff lo", "eff hi", "untr", "wall [s]", "cpu [s]");
}

const std::vector<double> kRequests = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9};

void cylinder_table() {
  header("Cylinder R = 1, depth 1, 40 modes: against k tanh(k h) (order auto)");
  auto exact = [](int m, int radial) { return cylinder_lambda(m, radial + 1, 1.0, 1.0); };
  for (double request : kRequests) print_row("cylinder", request, analyse(cylinder(1.0, 0, request)), exact);
  print_row("cylinder", 1e-10, analyse(cylinder(1.0, 0, 1e-10)), exact);
}

// Fixed orders against the same requests: the order's rate (error against dofs) on the cylinder
// and the sphere filled to 1.75 R (contact corner of 138.6 degrees, exponent 1.30).
void orders_table() {
  header("Fixed orders, cylinder R = 1, depth 1, 40 modes");
  auto exact = [](int m, int radial) { return cylinder_lambda(m, radial + 1, 1.0, 1.0); };
  for (int order : {2, 3, 4})
    for (double request : {1e-4, 1e-6, 1e-8}) {
      char label[32];
      std::snprintf(label, sizeof label, "cylinder P%d", order);
      print_row(label, request, analyse(cylinder(1.0, order, request)), exact);
    }
}

void sphere_table() {
  for (double fill : {0.25, 1.0, 1.75}) {
    const Run reference = analyse(sphere(fill, 4, 1e-10));
    const MeridianModes& ref = reference.a.meridian->modes;
    const Run coarser = analyse(sphere(fill, 4, 1e-9));
    double change = 0, raised = 0;
    for (Eigen::Index k = 0; k < ref.lambda.size(); ++k) {
      change = std::max(change, std::abs(family(coarser.a.meridian->modes, ref.m[k], ref.radial_index[k]) / ref.lambda[k] - 1));
      raised = std::max(raised, reference.a.meridian->estimate.relative_error[k]);
    }
    std::printf("\nSphere R = 1, fill %.2f: reference P4 at 1e-10 (%ld dofs, %.2f s wall, %.2f s cpu): "
                "max change from P4 at 1e-9 %.2e, max |P4 - P5| on its triangulation %.2e\n",
                fill, long(reference.a.meridian->mesh.nodes.rows()), reference.wall, reference.cpu, change, raised);
    for (const MeridianCorner& c : reference.a.meridian->mesh.corners)
      std::printf("  corner %s at (%.4f, %.4f): interior angle %.2f deg, exponent %.4f\n", c.kind.c_str(), c.point.x(),
                  c.point.y(), c.angle * 180 / M_PI, c.exponent);
    if (fill == 1.0)
      std::printf("  half full, first m = 1 mode: lambda R = %.8f (McIver 1989: 1.5602)\n", family(ref, 1, 0));
    header("  40 modes against the reference (order auto)");
    auto exact = [&](int m, int radial) { return family(ref, m, radial); };
    char label[32];
    std::snprintf(label, sizeof label, "sphere %.2f", fill);
    for (double request : kRequests) print_row(label, request, analyse(sphere(fill, 0, request)), exact, 3 * raised);
  }
}

// The bundled tanks as a user runs them (`modes --order auto --accuracy ...`, 40 modes), against
// a P4 run at 1e-10 (the cylinder is also in the closed-form table).
void bundled_table() {
  for (const char* name : {"cylinder", "capsule", "sphere"}) {
    TankProblem p = read_tank_file(std::string("data/tanks/") + name + ".yaml");
    p.modes = kModes;
    TankProblem reference_problem = p;
    reference_problem.mesh.order = 4;
    reference_problem.mesh.accuracy = 1e-10;
    const Run reference = analyse(reference_problem);
    const MeridianModes& ref = reference.a.meridian->modes;
    header((std::string("data/tanks/") + name + ".yaml --order auto, 40 modes, against P4 at 1e-10").c_str());
    auto exact = [&](int m, int radial) { return family(ref, m, radial); };
    const double floor = 3 * reference.a.meridian->estimate.relative_error.maxCoeff();
    std::printf("  reference: %ld dofs, max |P4 - P5| %.2e, %.2f s wall, %.2f s cpu\n",
                long(reference.a.meridian->mesh.nodes.rows()), floor / 3, reference.wall, reference.cpu);
    for (double request : {1e-4, 1e-6, 1e-8, 1e-10}) {
      TankProblem q = p;
      q.mesh.order = 0;  // --order auto: the bundled files pin P2 for the 3-D path
      q.mesh.accuracy = request;
      print_row(name, request, analyse(q), exact, floor);
    }
  }
}

// A reference P4 run at 1e-10 of `p` and its own convergence (max change from P4 at 1e-9, max
// |P4 - P5| on its triangulation), printed; returns the run.
Run reference_of(const TankProblem& p, const char* name) {
  TankProblem fine = p, coarser = p;
  fine.mesh.order = coarser.mesh.order = 4;
  fine.mesh.accuracy = 1e-10;
  coarser.mesh.accuracy = 1e-9;
  Run reference = analyse(fine);
  const Run c = analyse(coarser);
  const MeridianModes& ref = reference.a.meridian->modes;
  double change = 0;
  for (Eigen::Index k = 0; k < ref.lambda.size(); ++k)
    change = std::max(change, std::abs(family(c.a.meridian->modes, ref.m[k], ref.radial_index[k]) / ref.lambda[k] - 1));
  std::printf("\n%s: reference P4 at 1e-10 (%ld dofs, %.2f s wall, %.2f s cpu): max change from P4 at 1e-9 %.2e, "
              "max |P4 - P5| on its triangulation %.2e\n",
              name, long(reference.a.meridian->mesh.nodes.rows()), reference.wall, reference.cpu, change,
              reference.a.meridian->estimate.relative_error.maxCoeff());
  return reference;
}

// Ring baffles (issue 26): the bundled baffled cylinder (40 modes) by order and request, and
// rings of thickness R / 50 at depths 0.05, 0.15 and 0.5 R below the surface, widths 0.1 and
// 0.3 R, in a cylinder R = 1 filled to 1 (20 modes), at requests 1e-4, 1e-6 and 1e-8; all against
// a P4 run at 1e-10.
void baffles_table() {
  TankProblem bundled = read_tank_file("data/tanks/baffled_cylinder.yaml");
  bundled.modes = kModes;
  const Run reference = reference_of(bundled, "data/tanks/baffled_cylinder.yaml, 40 modes");
  const MeridianModes& ref = reference.a.meridian->modes;
  auto exact = [&](int m, int radial) { return family(ref, m, radial); };
  const double floor = 3 * reference.a.meridian->estimate.relative_error.maxCoeff();
  header("  by order and request");
  for (int order : {0, 2, 3, 4})
    for (double request : {1e-4, 1e-6, 1e-8}) {
      TankProblem q = bundled;
      q.mesh.order = order;
      q.mesh.accuracy = request;
      char label[32];
      std::snprintf(label, sizeof label, order ? "baffled P%d" : "baffled auto", order);
      print_row(label, request, analyse(q), exact, floor);
    }
  for (double depth : {0.05, 0.15, 0.5})
    for (double width : {0.1, 0.3}) {
      TankProblem p = cylinder(1.0, 0, 1e-4);
      p.modes = 20;
      Internal ring;
      ring.inner_radius = 1.0 - width;
      ring.outer_radius = std::numeric_limits<double>::infinity();
      ring.bottom = 1.0 - depth - 0.01;
      ring.top = 1.0 - depth + 0.01;
      p.internals.push_back(ring);
      char name[64];
      std::snprintf(name, sizeof name, "ring depth %.2f R, width %.1f R, thickness R/50, 20 modes", depth, width);
      const Run r = reference_of(p, name);
      auto truth = [&](int m, int radial) { return family(r.a.meridian->modes, m, radial); };
      const double f = 3 * r.a.meridian->estimate.relative_error.maxCoeff();
      header("  order auto");
      for (double request : {1e-4, 1e-6, 1e-8}) {
        TankProblem q = p;
        q.mesh.accuracy = request;
        std::snprintf(name, sizeof name, "ring %.2f/%.1f", depth, width);
        print_row(name, request, analyse(q), truth, f);
      }
    }
}

}  // namespace

// Arguments name the tables to print; none: all of them.
int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::vector<std::string> wanted(argv + 1, argv + argc);
  auto run = [&](const std::string& name, void (*table)()) {
    if (wanted.empty() || std::find(wanted.begin(), wanted.end(), name) != wanted.end()) table();
  };
  run("cylinder", cylinder_table);
  run("orders", orders_table);
  run("sphere", sphere_table);
  run("bundled", bundled_table);
  run("baffles", baffles_table);
  return 0;
}
