#include "io/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>

#include "coupling/vehicle_model.hpp"
#include "fem/cancellation.hpp"
#include "fem/errors.hpp"
#include "fem/stopwatch.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/formats/input_limits.hpp"
#include "io/pipeline/analysis_route.hpp"
#include "io/pipeline/damping_stage.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {
namespace {

// Per mode whether its eigenvalue error estimate exists and is trusted.
std::vector<bool> trusted_estimates(const TankAnalysis& a) {
  std::vector<bool> trusted(std::size_t(a.lambda_error_estimate.size()));
  for (std::size_t n = 0; n < trusted.size(); ++n)
    trusted[n] = std::isfinite(a.lambda_error_estimate(Eigen::Index(n))) &&
                 (a.lambda_error_trusted.empty() || a.lambda_error_trusted[n]);
  return trusted;
}

// The bars of the fits' shape-dependent parameters (coupling/equivalent_error.hpp), null with the
// reason where the route has no second discretisation or the fit's oscillators are not the closed form's.
void shape_error_bars(TankAnalysis& a, const EquivalentModelOptions& options, int N) {
  const std::size_t oscillators = a.spring_mass->model.oscillators.size();
  if (!a.shape_reference) {
    a.equivalent_errors = missing_error_bars(
        oscillators, a.shape_reference_note.empty() ? "no error estimate in this run" : a.shape_reference_note);
    return;
  }
  a.equivalent_errors = equivalent_error_bars(liquid_about_cg(a.coupling), N, options, *a.shape_reference,
                                              trusted_estimates(a));
  bool same = a.equivalent_errors->oscillators.size() == oscillators;
  const EquivalentModel closed = closed_form_equivalent_model(
      build_reduced_model(liquid_about_cg(truncate_coupling(a.coupling, N)), N, true, false), options);
  for (std::size_t k = 0; same && k < oscillators; ++k)
    same = closed.oscillators[k].modes == a.spring_mass->model.oscillators[k].modes;
  if (!same)
    a.equivalent_errors = missing_error_bars(oscillators, "the fitted oscillators differ from the closed-form ones");
}

// Share of each stage in the progress of a run (their typical shares of the time of `analyze`).
double stage_weight(Stage stage) {
  switch (stage) {
    case Stage::mesh: return 0.3;
    case Stage::fe: return 0.1;
    case Stage::modes: return 0.2;
    case Stage::coupling: return 0.4;
    case Stage::none: break;
  }
  return 0.0;
}

// The stage's name in the guard's messages ("meshing: CGAL check failed ...").
const char* stage_name(Stage stage) {
  switch (stage) {
    case Stage::mesh: return "meshing";
    case Stage::fe: return "assembly";
    case Stage::modes: return "sloshing modes";
    case Stage::coupling: return "coupling";
    case Stage::none: break;
  }
  return "analysis";
}

// `progress` for the part [begin, end] of the run; empty when `progress` is.
ProgressFunction part_of(const ProgressFunction& progress, double begin, double end) {
  if (!progress) return {};
  return [progress, begin, end](const std::string& stage, double fraction) {
    progress(stage, begin + (end - begin) * std::clamp(fraction, 0.0, 1.0));
  };
}

// The geometry and the free-surface plane, then the route: the one place the 3-D and meridian
// routes are chosen (use_axisymmetric_method records the choice in a.method).
void mesh_stage(TankAnalysis& a, const ProgressFunction& progress, std::mutex* mesh_lock) {
  std::unique_lock<std::mutex> lock;
  if (mesh_lock) lock = std::unique_lock<std::mutex>(*mesh_lock);
  if (!a.geometry) a.geometry = tank_geometry(a.problem);  // load_tank may have built it
  a.plane = tank_free_surface(a.problem, *a.geometry);
  a.route = use_axisymmetric_method(a) ? &meridian_route() : &three_d_route();
  a.route->mesh(a, progress);
}

void modes_stage(TankAnalysis& a, const ProgressFunction& progress) {
  if (!a.has_free_surface)
    throw InputError(a.problem.source_file + ": fill: the cavity is completely filled, it has no sloshing modes "
                     "(expected a fill below the top of the tank)");
  check_mode_count(a);
  a.route->modes(a, progress);
  run_damping_stage(a);
}

// The exported state space: all N retained modes, or with coupled_only_state_space only those
// that couple (TruncationStudyOptions::coupling_fraction), the others' residues moved to D_inf.
void export_state_space(TankAnalysis& a) {
  const int N = a.reduced.num_modes;
  std::vector<bool> keep(std::size_t(N), true);
  if (a.coupled_only_state_space) {
    const TruncationStudyOptions defaults;
    keep = coupling_modes(liquid_about_cg(truncate_coupling(a.coupling, N)), defaults.coupling_fraction);
  }
  const DynamicMassModel model = select_poles(*a.dynamic_mass, keep, &a.state_space_modes);
  a.state_space = build_state_space(model, a.state_space_modes);
  if (a.damping) {
    const Eigen::VectorXd zeta = a.damping->zeta().head(N);
    Eigen::VectorXd kept(Eigen::Index(a.state_space_modes.size()));
    for (std::size_t k = 0; k < a.state_space_modes.size(); ++k) kept(Eigen::Index(k)) = zeta(a.state_space_modes[k] - 1);
    a.damped_state_space = build_damped_state_space(model, kept);
    a.damped_state_space->state_names = a.state_space->state_names;
  }
}

// The equivalent-model fits of the N kept modes.
void fit_equivalent_models(TankAnalysis& a, const ProgressFunction& progress, int N) {
  report_progress(progress, "equivalent-model fits (Ceres)", 0.75);
  EquivalentModelOptions options;
  // Heights above the bottom are measured from the lowest wetted point below the liquid cg.
  const Eigen::Vector3d cg = a.stokes_zhukovsky.frozen_cg;
  options.bottom = bottom_below(a, cg);
  options.mode_error_estimate = a.lambda_error_estimate;
  // The fits see the liquid alone about its cg, whatever the body and reference point: the same
  // tank at the same fill then gets the same oscillators in analyze, sweep and vehicle (the fit's
  // stopping point would otherwise move with the conditioning, 1e-7 of a small slosh mass).
  // Without the static residual: the N oscillators stand for the N kept modes as in Dodge's
  // models (their slosh masses are the modal ones); the omitted modes' residual stays in
  // D(omega) and the state space, which a mechanical model of N oscillators cannot carry.
  const ReducedModel liquid = build_reduced_model(liquid_about_cg(truncate_coupling(a.coupling, N)), N, true, false);
  const auto fit_start = std::chrono::steady_clock::now();
  options.type = EquivalentModelType::spring_mass;
  a.spring_mass = fit_equivalent_model(liquid, options);
  options.type = EquivalentModelType::pendulum;
  a.pendulum = fit_equivalent_model(liquid, options);
  options.type = EquivalentModelType::spring_mass;
  options.fit = false;
  shape_error_bars(a, options, N);
  if (a.damping) {
    attach_oscillator_damping(a.spring_mass->model, a.damping->zeta().head(N));
    attach_oscillator_damping(a.pendulum->model, a.damping->zeta().head(N));
  }
  a.timings["equivalent_fits"] = seconds_since(fit_start);
}

// The parts of the coupling stage both routes share, after the route's LiquidCoupling: the mode
// selection (N from retained_modes, or one rule for analyze, sweep and the tanks of a vehicle:
// coupling/reduced_truncation.hpp), the reduced oscillator, the coupled modes, D(omega), the
// state-space models and the equivalent-model fits.
void build_reduced_models(TankAnalysis& a, const ProgressFunction& progress, int retained_modes) {
  const auto reduced_start = std::chrono::steady_clock::now();
  const int available = int(a.coupling.lambda.size());
  int N = available;
  if (retained_modes > 0) {
    N = whole_group_count(a.coupling, std::min(retained_modes, available));
    a.truncation_note = N == std::min(retained_modes, available)
                            ? "N set on the command line / simulation block"
                            : "N set on the command line / simulation block, raised to " + std::to_string(N) +
                                  " to keep a degenerate pair whole";
  } else if (available > 0) {
    report_progress(progress, "reduced model: mode selection", 0.5);
    N = choose_num_modes(a.coupling, {}, &a.truncation);
    a.truncation_note = a.truncation.converged
                            ? "smallest N (degenerate groups whole) keeping every coupling mode (slosh mass or moment "
                              ">= 1e-3 of the liquid's) with D(omega) within 1e-6 of all computed modes"
                            : "mode selection not converged with the computed modes (a coupling mode or a D(omega) "
                              "change remains at the last one): all modes kept";
  } else {
    a.truncation_note = "no free surface: no sloshing modes";
  }
  report_progress(progress, "reduced model and coupled modes", 0.6);
  a.reduced = build_reduced_model(a.coupling, N, true);
  if (a.problem.body) {
    a.coupled_modes = compute_coupled_modes(a.reduced);
  } else {
    a.coupled_modes_note = "no body block: the tank's mass and inertia are needed for coupled modes";
  }
  if (N > 0) {
    a.dynamic_mass = dynamic_mass_model(a.reduced);
    export_state_space(a);
    fit_equivalent_models(a, progress, N);
  }
  // Mode selection, reduced model, coupled modes, D(omega), state space and the fits.
  a.timings["reduced_model"] = seconds_since(reduced_start);
}

// Lateral families (m = 1 radial indices) the sweep and schedule tables and the GNC summary show.
constexpr int kLateralFamilies = 3;

// Whether the meridian modes need a larger count: the highest computed mode still couples (the
// modal solve stopped inside the coupling modes, so the selection kept all of them without knowing
// the next one), or fewer than kLateralFamilies m = 1 families were reached (the only family that
// couples to lateral motion and pitch in a tank of revolution).
bool meridian_needs_more_modes(const TankAnalysis& a) {
  const TruncationStudySummary& t = a.truncation;
  if (!t.coupling.empty() && t.coupling.back()) return true;
  const Eigen::VectorXi& m = a.meridian->modes.m;
  return (m.array() == 1).count() < kLateralFamilies;
}

// Rounds of coupling_stage that double the meridian mode count.
constexpr int kMeridianModeRounds = 2;
// 3-D modes up to the third m = 1 family of a circular free surface (the upright cylinder's
// j'_mn below j'_13 = 8.536 at any depth: 2 of m = 0, 3 pairs of m = 1, 2 of m = 2 and of m = 3,
// 1 of m = 4, 5 and 6). Fewer modes than this leave a round asking for more.
constexpr int kThreeLateralFamiliesModes = 22;

// The modes the coupling stage's rounds are expected to ask the meridian solves for, when this
// run ends with them (0 when it does not): analysis.modes doubled until it reaches
// kThreeLateralFamiliesModes, at most kMeridianModeRounds times, within the mode limits. One solve
// for that many gives every round up to it its leading modes (io/pipeline/meridian_pool.hpp)
// instead of a solve per round; a round asking for more solves again.
int meridian_pool_modes(const TankAnalysis& a, Stage last, const AnalysisRun& run) {
  if (last < Stage::coupling || !a.complete_coupling_modes || run.retained_modes > 0 || !a.has_free_surface) return 0;
  long long count = a.problem.modes;
  for (int round = 0; round < kMeridianModeRounds && count < kThreeLateralFamiliesModes; ++round) count *= 2;
  const long long most = std::min<long long>(limits::kMaxModes, a.route->mode_capacity(a).max_modes);
  return int(std::clamp<long long>(count, a.problem.modes, std::max<long long>(most, a.problem.modes)));
}

void coupling_stage(TankAnalysis& a, const ProgressFunction& progress, int retained_modes) {
  a.route->liquid_coupling(a, progress);
  build_reduced_models(a, progress, retained_modes);
  // The meridian solves are cheap and self-contained (their error estimate solves its own
  // order-raised problems), so there the mode count doubles (twice at most) until the highest
  // computed mode no longer couples and three m = 1 families are in; the 3-D path keeps its count
  // (its coarse estimate was started with it) and its selection note says when it did not converge.
  for (int round = 0; round < kMeridianModeRounds && a.complete_coupling_modes && a.meridian && a.has_free_surface && retained_modes <= 0 &&
                      meridian_needs_more_modes(a);
       ++round) {
    const int before = a.problem.modes;
    a.problem.modes = std::min(2 * before, limits::kMaxModes);
    try {
      check_mode_count(a);
    } catch (const InputError&) {
      a.problem.modes = before;
      break;
    }
    modes_stage(a, {});
    a.route->liquid_coupling(a, progress);
    build_reduced_models(a, progress, retained_modes);
    a.truncation_note += " (meridian modes recomputed with " + std::to_string(a.problem.modes) + " instead of " +
                         std::to_string(before) + " to reach the coupling modes)";
  }
}

void run_stage(TankAnalysis& a, Stage stage, const ProgressFunction& progress, const AnalysisRun& run) {
  switch (stage) {
    case Stage::mesh: return mesh_stage(a, progress, run.mesh_lock);
    case Stage::fe: return a.route->fe(a, progress);
    case Stage::modes: return modes_stage(a, progress);
    case Stage::coupling: return coupling_stage(a, progress, run.retained_modes);
    case Stage::none: return;
  }
}

}  // namespace

void run_analysis(TankAnalysis& a, Stage last, const AnalysisRun& run) {
  constexpr Stage kStages[] = {Stage::mesh, Stage::fe, Stage::modes, Stage::coupling};
  double total = 0.0;
  for (const Stage stage : kStages)
    if (stage > a.done && stage <= last) total += stage_weight(stage);
  double begin = 0.0;
  for (const Stage stage : kStages) {
    if (stage <= a.done || stage > last) continue;
    const double end = begin + stage_weight(stage) / total;
    const ProgressFunction progress = part_of(run.progress, begin, end);
    begin = end;
    // A filled cavity has no modes: only a run that asks for them ends here with the error.
    if (stage == Stage::modes && a.meridian) a.meridian->pool_modes = meridian_pool_modes(a, last, run);
    if (!(stage == Stage::modes && !a.has_free_surface && last > Stage::modes))
      run_guarded(stage_name(stage), [&] { run_stage(a, stage, progress, run); }, run.quiet);
    a.done = stage;
  }
}

CoarseSolve::CoarseSolve(Solve solve) : cancelled_(std::make_shared<std::atomic<bool>>(false)) {
  result_ = std::async(std::launch::async,
                       [solve = std::move(solve), flag = cancelled_] { return solve(flag.get()); });
}

CoarseSolve& CoarseSolve::operator=(CoarseSolve&& other) noexcept {
  if (this == &other) return *this;
  cancel();
  cancelled_ = std::move(other.cancelled_);
  result_ = std::move(other.result_);  // waits for the replaced solve, which stops at its next check point
  return *this;
}

std::mutex& blas_thread_count_mutex() {
  static std::mutex mutex;
  return mutex;
}

LiquidCoupling liquid_about_cg(LiquidCoupling c) {
  c.body_mass = 0.0;
  c.body_inertia.setZero();
  return move_reference_point(c, c.frozen_cg);
}

Eigen::Vector3d bottom_below(const TankAnalysis& a, const Eigen::Vector3d& cg) {
  return cg - (a.plane.up.dot(cg) - a.geometry->support_min(a.plane.up)) * a.plane.up;
}

std::optional<CoarseModes> solve_coarse_modes(const TankProblem& problem, double fine_surface_size, int modes,
                                              const CoarseLimits& limits, const std::atomic<bool>* cancel) {
  // Ratio 2 keeps the coarse solve at about a sixth of the fine one and the two errors a factor 16
  // apart, so that mesh-to-mesh noise (tens of % of the error on unstructured meshes) cannot cancel
  // their difference; 1.5 and 1.25 are fallbacks for shallow layers a twice coarser mesh cannot fill.
  const MeshOptions fine = problem.mesh;
  // A uniform mesh on a thin layer may admit no coarser one: then a finer mesh serves instead.
  for (const double ratio : {2.0, 1.5, 1.25, 1.0 / 1.5}) {
    if (cancel && cancel->load()) return std::nullopt;
    auto analysis = std::make_shared<TankAnalysis>();
    TankAnalysis& coarse = *analysis;
    coarse.problem = problem;
    coarse.cancel = cancel;
    coarse.memory_limit = limits.memory;
    coarse.estimate_errors = false;
    MeshOptions& mesh = coarse.problem.mesh;
    mesh.size = std::min(fine.size * ratio, limits.largest_size);
    if (fine.graded) {
      // The free-surface size carries the estimate; a bulk size that a shallow layer cannot hold
      // several cells deep would only make the coarse mesh fail.
      mesh.size = std::min(mesh.size, std::max(fine.size, limits.liquid_depth / 3));
      mesh.surface_size = std::min(fine_surface_size * ratio, mesh.size);
    }
    // A layered fine mesh of N layers: the coarse one gets N / ratio, so that the layer thickness
    // scales with the edge length (fem/thin_layer.cpp makes N even for ratio 2).
    if (fine.thin_layer_layers > 0)
      mesh.thin_layer_layers = std::max(1, int(std::lround(fine.thin_layer_layers / ratio)));
    coarse.problem.modes = modes;
    try {
      run_analysis(coarse, Stage::fe);
      if (int(coarse.space.surface_nodes.size()) < modes + 3) continue;
      std::unique_lock<std::mutex> blas;
      if (limits.blas_count_lock) blas = std::unique_lock<std::mutex>(blas_thread_count_mutex());
      run_analysis(coarse, Stage::modes);
    } catch (const Cancelled&) {
      return std::nullopt;
    } catch (const std::exception&) {
      continue;
    }
    CoarseModes out;
    out.lambda = coarse.modes.lambda;
    out.surface_size = coarse.mesh_summary.surface_size;
    out.group = coarse.modes.group;
    out.rim_edge_size = coarse.mesh_summary.internal_rim_edge_size;
    if (coarse.modes.azimuthal) out.azimuthal = coarse.modes.azimuthal->m;
    // Its coupling waits for the coupling stage; the owner's cancel flag may not outlive this solve.
    coarse.cancel = nullptr;
    out.analysis = std::move(analysis);
    return out;
  }
  return std::nullopt;
}

void complete_coarse_coupling(CoarseModes& coarse) {
  if (!coarse.analysis) return;
  const std::shared_ptr<TankAnalysis> analysis = std::move(coarse.analysis);
  TankAnalysis& a = *analysis;
  // Without its coupling the eigenvalue estimate still stands; the bars say why they are missing.
  try {
    a.route->liquid_coupling(a, {});
    coarse.liquid = liquid_about_cg(a.coupling);
    coarse.bottom = bottom_below(a, a.stokes_zhukovsky.frozen_cg);
  } catch (const std::exception&) {
    coarse.liquid.reset();
    coarse.bottom.reset();
  }
}

std::optional<RevolutionAxis> gravity_aligned_axis(const TankGeometry& geometry, const SurfacePlane& plane) {
  if (!geometry.axisymmetric()) return std::nullopt;
  const Eigen::Vector3d axis = geometry.axis_direction().normalized();
  if (std::abs(std::abs(axis.dot(plane.up)) - 1.0) > 1e-12) return std::nullopt;
  return RevolutionAxis{geometry.axis_origin(), axis};
}

}  // namespace sloshfem
