#include "io/app/validate.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "coupling/equivalent_validation.hpp"
#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/neumann.hpp"
#include "io/app/analytic_validation.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/app/validate_axisymmetric.hpp"
#include "modal/analytic_modes.hpp"

namespace sloshfem {
namespace {

// Mesh and model settings of the validation runs; the tolerances are analytic_tolerances(quick).
// The full box case runs on the default sizing, graded from the free surface, which is what
// meets 1e-5 (issue 3); uniform 0.055 gives up to 3e-4.
struct Settings {
  double mesh_size;  // for a tank of unit size: the default of data/tanks/cylinder.yaml, twice that when quick
  int oscillators;   // (1, n) pairs of the equivalent-model comparison
  bool box_graded;   // box on the default graded sizing instead of the uniform mesh_size
  AnalyticTolerances tol;
};

Settings settings(bool quick) {
  if (quick) return {0.11, 1, false, analytic_tolerances(true)};
  return {0.055, 1, true, analytic_tolerances(false)};
}

TankAnalysis analyse(TankProblem problem, bool show_progress) {
  TankAnalysis a;
  a.problem = std::move(problem);
  a.estimate_errors = true;
  a.problem.method = AnalysisMethod::three_d;  // the analytic table checks the 3-D engine
  ProgressFunction progress;
  if (show_progress) progress = [](const std::string& stage, double) { std::fprintf(stderr, "  %s\n", stage.c_str()); };
  run_mesh_stage(a, progress);
  run_fe_stage(a, progress);
  run_modes_stage(a, progress);
  return a;
}

void cylinder_case(double depth, const Settings& run, bool show_progress, std::vector<ValidationRow>& rows) {
  const double R = 1.0;
  TankProblem p;
  char name[64];
  std::snprintf(name, sizeof name, "cylinder h/R=%.3g", depth / R);
  p.source_file = std::string("validate:") + name;
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = R;
  p.shape.length = depth + R;
  p.fill = {false, depth};
  p.mesh = {run.mesh_size * R, 2, true};
  p.modes = 14;
  if (show_progress) std::fprintf(stderr, "%s\n", name);
  const TankAnalysis a = analyse(p, show_progress);
  const double liquid_mass = p.density * volume_moments(a.space).volume;
  cylinder_mode_rows(a, name, depth, liquid_mass, run.tol, true, rows);
}

void box_case(const Settings& run, bool show_progress, std::vector<ValidationRow>& rows) {
  const double a_len = 1.2, b_len = 0.8, depth = 0.5;
  TankProblem p;
  const std::string name = "box 1.2x0.8 h=0.5";
  p.source_file = "validate:" + name;
  p.shape.kind = ShapeKind::box;
  p.shape.size = Eigen::Vector3d(a_len, b_len, 1.0);
  p.fill = {false, depth};
  p.mesh = {run.box_graded ? 0.0 : run.mesh_size, 2, false, run.box_graded, 0.0};
  p.modes = 8;
  if (show_progress) std::fprintf(stderr, "%s\n", name.c_str());
  const TankAnalysis a = analyse(p, show_progress);
  box_mode_rows(a, name, depth, run.tol, true, rows);
}

// The FE chain as the coupling source of the equivalent-model validation (Dodge's closed forms).
LiquidCoupling fe_cylinder_coupling(const CylinderReferenceSpec& spec, const Settings& run, bool show_progress) {
  TankProblem p;
  char name[64];
  std::snprintf(name, sizeof name, "validate:equivalent cylinder h/R=%.3g", spec.depth / spec.radius);
  p.source_file = name;
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = spec.radius;
  p.shape.length = spec.depth + spec.radius;
  p.fill = {false, spec.depth};
  p.density = spec.density;
  p.gravity = Eigen::Vector3d(0, 0, -spec.g);
  p.mesh = {run.mesh_size * spec.radius, 2, true};
  p.modes = 12 * spec.radial_modes;
  const TankAnalysis a = analyse(p, show_progress);
  const NeumannSolver solver(a.space, a.A, PinnedStiffnessFactor::Ordering::free);
  const StokesZhukovsky sz =
      compute_stokes_zhukovsky(a.space, a.A, solver, spec.density, spec.reference_point, a.plane.up);
  LiquidCoupling all = make_liquid_coupling(sz, a.modes, a.space, a.M_G, spec.density, spec.g, a.plane.up, std::nullopt);
  // Dodge's K-oscillator model holds the (1, n <= K) pairs only; keep exactly those (the modes
  // with a lateral slosh mass), so the comparison is not blurred by a truncation residual.
  std::vector<Eigen::Index> keep;
  for (Eigen::Index n = 0; n < all.lambda.size() && int(keep.size()) < 2 * spec.radial_modes; ++n) {
    const double slosh_mass = all.c_alpha.row(n).squaredNorm() * all.lambda[n] / spec.density;
    if (slosh_mass > 1e-6 * all.liquid_mass) keep.push_back(n);
  }
  if (int(keep.size()) < 2 * spec.radial_modes)
    throw NumericalError(p.source_file + ": found " + std::to_string(keep.size()) + " lateral modes, expected " +
                         std::to_string(2 * spec.radial_modes));
  LiquidCoupling lateral = all;
  lateral.lambda.resize(Eigen::Index(keep.size()));
  lateral.c_alpha.resize(Eigen::Index(keep.size()), 3);
  lateral.c_beta.resize(Eigen::Index(keep.size()), 3);
  lateral.c_tilde.resize(Eigen::Index(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) {
    lateral.lambda[Eigen::Index(i)] = all.lambda[keep[i]];
    lateral.c_alpha.row(Eigen::Index(i)) = all.c_alpha.row(keep[i]);
    lateral.c_beta.row(Eigen::Index(i)) = all.c_beta.row(keep[i]);
    lateral.c_tilde.row(Eigen::Index(i)) = all.c_tilde.row(keep[i]);
  }
  return lateral;
}

void equivalent_model_cases(const Settings& run, bool show_progress, std::vector<ValidationRow>& rows) {
  CylinderValidationOptions options;
  options.oscillators = run.oscillators;
  options.coupling = [&](const CylinderReferenceSpec& spec) { return fe_cylinder_coupling(spec, run, show_progress); };
  for (const auto& r : validate_cylinder_equivalent_models(options))
    rows.push_back({r.case_name + " " + r.model, r.quantity, r.exact, r.computed, r.relative_error, run.tol.equivalent});
}

}  // namespace

std::vector<ValidationRow> run_validation(bool quick, bool show_progress) {
  const Settings run = settings(quick);
  std::vector<ValidationRow> rows;
  for (double depth : {0.5, 1.0, 2.0}) cylinder_case(depth, run, show_progress, rows);
  box_case(run, show_progress, rows);
  equivalent_model_cases(run, show_progress, rows);
  if (!quick)
    for (const ValidationRow& r : cross_check_rows(show_progress)) rows.push_back(r);
  return rows;
}

void print_validation_table(const std::vector<ValidationRow>& rows, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%-20s %-38s %14s %14s %10s %10s %7s %9s  %s\n", "case", "quantity", "exact",
                "computed", "rel.error", "estimate", "est/err", "tolerance", "status");
  out << line;
  for (const auto& r : rows) {
    char estimate[16] = "-", ratio[16] = "-";
    if (r.estimate >= 0) {
      std::snprintf(estimate, sizeof estimate, "%.2e", r.estimate);
      if (r.relative_error > 0) std::snprintf(ratio, sizeof ratio, "%.2f", r.estimate / r.relative_error);
    }
    std::snprintf(line, sizeof line, "%-20s %-38s %14.9f %14.9f %10.2e %10s %7s %9.1e  %s\n", r.case_name.c_str(),
                  r.quantity.c_str(), r.exact, r.computed, r.relative_error, estimate, ratio, r.tolerance,
                  r.passed() ? "ok" : "FAIL");
    out << line;
  }
}

}  // namespace sloshfem
