#include "io/app/validate_axisymmetric.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "coupling/dynamic_mass.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"

namespace sloshfem {
namespace {

// mesh.accuracy of the meridian runs: a reference far below any 3-D run's error, in milliseconds.
constexpr double kMeridianReferenceAccuracy = 1e-7;
// Reliability of the 3-D Richardson estimates on unstructured meshes (mesh-to-mesh noise): the
// capsule's true errors reach 1.2 to 2 times the estimate at mesh.accuracy 1e-3 (measured).
constexpr double kEstimateSafety = 2.0;

TankAnalysis analyse(const TankProblem& problem, AnalysisMethod method, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  TankAnalysis a;
  a.problem = problem;
  a.problem.method = method;
  a.estimate_errors = true;
  a.picture_mesh = false;
  if (method == AnalysisMethod::axisymmetric) {
    a.problem.mesh.accuracy = std::min(a.problem.mesh.accuracy, kMeridianReferenceAccuracy);
    a.problem.mesh.order = 0;  // the meridian's own choice (P4 at this accuracy); the order given is the 3-D one
  }
  run_analysis(a, Stage::coupling);
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

// Per degenerate group of the 3-D modes: mean lambda, first mode index, and summed lateral slosh mass.
struct Group {
  double lambda = 0.0;
  int first = 0, size = 0;
  double lateral_mass = 0.0;
};

std::vector<Group> groups_of(const TankAnalysis& a) {
  std::vector<Group> groups;
  for (Eigen::Index n = 0; n < a.quantities.lambda.size(); ++n) {
    if (n == 0 || a.modes.group[n] != a.modes.group[n - 1]) groups.push_back({0.0, int(n), 0, 0.0});
    Group& g = groups.back();
    g.lambda += a.quantities.lambda[n];
    ++g.size;
    g.lateral_mass += a.quantities.slosh_mass(n, 0) + a.quantities.slosh_mass(n, 1);
  }
  for (Group& g : groups) g.lambda /= g.size;
  return groups;
}

}  // namespace

CrossCheck cross_check_methods(const std::string& name, TankProblem problem, int distinct, int lateral) {
  CrossCheck c;
  c.name = name;
  problem.body.reset();
  // Enough 3-D modes for `distinct` distinct values (and `lateral` m = 1 ones) on the meridian side.
  TankProblem probe = problem;
  probe.modes = 2 * std::max(distinct, 2 * lateral);
  double seconds = 0.0;
  const TankAnalysis ax = analyse(probe, AnalysisMethod::axisymmetric, seconds);
  c.seconds_axisymmetric = seconds;
  const MeridianModes& mm = ax.meridian->modes;
  int modes = 0, found = 0;
  for (Eigen::Index k = 0; k < mm.lambda.size() && (k < distinct || found < lateral); ++k) {
    modes += mm.m[k] == 0 ? 1 : 2;
    found += mm.m[k] == 1;
  }
  problem.modes = modes;
  const TankAnalysis td = analyse(problem, AnalysisMethod::three_d, seconds);
  c.seconds_3d = seconds;
  const std::vector<Group> groups = groups_of(td);
  for (int k = 0; k < distinct && k < int(groups.size()); ++k) {
    c.frequency_change.push_back(std::sqrt(groups[k].lambda / mm.lambda[k]) - 1.0);
    c.frequency_difference.push_back(std::abs(c.frequency_change.back()));
    const int n = groups[k].first;
    // |df| / f = |dl| / (2 l): the eigenvalue estimate, with its safety factor, in frequency terms.
    c.frequency_tolerance.push_back(td.lambda_error_estimate.size() > n
                                        ? 0.5 * kEstimateSafety * td.lambda_error_estimate[n] + 1e-12
                                        : 1e-4);
    c.frequency_trusted.push_back(std::size_t(n) < td.lambda_error_trusted.size() && td.lambda_error_trusted[n]);
    c.frequency_3d.push_back(std::sqrt(groups[k].lambda * problem.gravity.norm()) / (2 * M_PI));
  }
  // m = 1 modes in order on both sides: the groups carrying lateral mass, the meridian m = 1 pairs.
  const double mL = ax.stokes_zhukovsky.liquid_mass;
  std::vector<double> lateral_3d, lateral_ax;
  for (const Group& g : groups)
    if (g.lateral_mass > 1e-6 * mL) lateral_3d.push_back(g.lateral_mass);
  for (Eigen::Index n = 0; n < ax.quantities.lambda.size(); ++n)
    if (ax.modes.azimuthal->m[n] == 1 && ax.quantities.slosh_mass(n, 0) > 0)
      lateral_ax.push_back(ax.quantities.slosh_mass(n, 0) + ax.quantities.slosh_mass(n + 1, 1));
  for (int k = 0; k < lateral && k < int(lateral_3d.size()) && k < int(lateral_ax.size()); ++k)
    c.slosh_mass_difference.push_back(std::abs(lateral_3d[k] - lateral_ax[k]) / mL);
  c.inertia_difference = (td.stokes_zhukovsky.liquid_inertia - ax.stokes_zhukovsky.liquid_inertia).norm() /
                         ax.stokes_zhukovsky.liquid_inertia.norm();
  // D(omega) with the same number of modes on both sides, on the meridian run's fit grid.
  const TankAnalysis ax_same = [&] {
    TankProblem p = problem;
    return analyse(p, AnalysisMethod::axisymmetric, seconds);
  }();
  if (ax_same.dynamic_mass && td.dynamic_mass && ax_same.spring_mass) {
    const double l = std::cbrt(ax_same.stokes_zhukovsky.volume);
    Eigen::Matrix<double, 6, 1> s;
    s << 1, 1, 1, 1 / l, 1 / l, 1 / l;
    const Eigen::Matrix<double, 6, 6> S = s.asDiagonal();
    for (double w : ax_same.spring_mass->summary.fit_omegas) {
      const auto Dax = dynamic_mass(*ax_same.dynamic_mass, w), D3 = dynamic_mass(*td.dynamic_mass, w);
      c.dynamic_mass_difference =
          std::max(c.dynamic_mass_difference, (S * (D3 - Dax) * S).norm() / (S * Dax * S).norm());
    }
  } else {
    c.dynamic_mass_difference = INFINITY;
  }
  return c;
}

std::vector<std::pair<std::string, TankProblem>> cross_check_tanks() {
  std::vector<std::pair<std::string, TankProblem>> tanks;
  TankProblem base;
  base.source_file = "validate";
  base.mesh = MeshOptions{0.0, 2, true, true, 0.0};  // the default graded sizing
  TankProblem cylinder = base;
  cylinder.shape.kind = ShapeKind::cylinder;
  cylinder.shape.radius = 1.0;
  cylinder.shape.length = 2.0;
  cylinder.fill = {false, 1.0};
  tanks.emplace_back("cylinder h=1", cylinder);
  for (double h : {0.5, 1.5}) {
    TankProblem sphere = base;
    sphere.shape.kind = ShapeKind::sphere;
    sphere.shape.radius = 1.0;
    sphere.fill = {false, h};
    char name[32];
    std::snprintf(name, sizeof name, "sphere h=%.2g", h);
    tanks.emplace_back(name, sphere);
  }
  TankProblem capsule = base;
  capsule.shape.kind = ShapeKind::capsule;
  capsule.shape.radius = 1.0;
  capsule.shape.length = 1.0;
  capsule.shape.bottom = capsule.shape.top = Dome{DomeKind::ellipsoidal, 0.7};
  capsule.fill = {true, 0.5};
  tanks.emplace_back("capsule 0.7 domes", capsule);
  return tanks;
}

std::vector<ValidationRow> cross_check_rows(bool show_progress) {
  std::vector<ValidationRow> rows;
  for (const auto& [name, problem] : cross_check_tanks()) {
    if (show_progress) std::fprintf(stderr, "  cross-check %s: 3-D and meridian\n", name.c_str());
    const CrossCheck c = cross_check_methods(name, problem, 6, 3);
    const std::string case_name = name + " 3d/ax";
    for (std::size_t k = 0; k < c.frequency_difference.size(); ++k)
      rows.push_back({case_name, "frequency " + std::to_string(k + 1) + " difference", 0.0, c.frequency_difference[k],
                      c.frequency_difference[k], c.frequency_tolerance[k]});
    for (std::size_t k = 0; k < c.slosh_mass_difference.size(); ++k)
      rows.push_back({case_name, "m=1 slosh mass " + std::to_string(k + 1) + " difference / m_L", 0.0,
                      c.slosh_mass_difference[k], c.slosh_mass_difference[k], 1e-3});
    rows.push_back({case_name, "I_l difference", 0.0, c.inertia_difference, c.inertia_difference, 1e-3});
    rows.push_back({case_name, "D(omega) difference on the fit grid", 0.0, c.dynamic_mass_difference,
                    c.dynamic_mass_difference, 1e-3});
  }
  return rows;
}

}  // namespace sloshfem
