// The 3-D route of the analysis (io/pipeline/analysis_route.hpp): a tetrahedral mesh of the liquid
// (CGAL Mesh_3), the P1/P2 FE space on it, the sloshing modes through the one pinned-Neumann
// factorisation, the Richardson error estimate against a coarser mesh solved beside it, and the
// Stokes-Zhukovsky solves.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>

#include "fem/assembly.hpp"
#include "fem/cancellation.hpp"
#include "fem/errors.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/neumann.hpp"
#include "fem/ordering.hpp"
#include "fem/stopwatch.hpp"
#include "fem/thin_layer.hpp"
#include "fem/viscous_integrals.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/analysis_route.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/pipeline/route_3d_revolved.hpp"
#include "io/pipeline/blas_info.hpp"
#include "io/pipeline/memory_guard.hpp"
#include "io/pipeline/stage_guard.hpp"
#include "modal/error_estimate.hpp"

namespace sloshfem {
namespace {

// Share of the meshing time already spent when the mesher announces a step: Mesh_3 dominates.
double meshing_fraction(const std::string& message) {
  if (message.rfind("clipping", 0) == 0) return 0.1;
  if (message.rfind("meshing the liquid volume", 0) == 0) return 0.2;
  if (message.rfind("tagging", 0) == 0) return 0.9;
  return 0.0;
}

// The setting that sized the mesh, for messages.
std::string sizing_field(const MeshOptions& mesh) {
  if (!mesh.graded) return "mesh.size";
  return mesh.surface_size > 0 ? "mesh.surface_size" : "mesh.accuracy";
}

std::string sizing_value(const MeshOptions& mesh) {
  return format_number(!mesh.graded ? mesh.size : mesh.surface_size > 0 ? mesh.surface_size : mesh.accuracy);
}

// InputError when the predicted peak memory of the run exceeds its limit, naming the setting that
// drives it: the dense mode blocks grow with analysis.modes, the rest with the mesh.
void check_memory(const TankAnalysis& a, double tetrahedra, double dofs, double surface_dofs, const char* before) {
  const double limit = double(a.memory_limit > 0 ? a.memory_limit : available_memory_bytes());
  // The coarse analysis of the error estimate runs beside this one with about a sixth of its size.
  const double share = a.estimate_errors ? 1.2 : 1.0;
  const double peak = share * predicted_peak_bytes(tetrahedra, dofs, surface_dofs, a.problem.modes);
  if (peak <= limit) return;
  const bool modes_drive = share * predicted_peak_bytes(tetrahedra, dofs, surface_dofs, 10) <= limit;
  char counts[96];
  std::snprintf(counts, sizeof counts, "%.3g dofs, %.3g free-surface dofs", dofs, surface_dofs);
  const std::string field =
      modes_drive ? "analysis.modes: " + std::to_string(a.problem.modes) : sizing_field(a.problem.mesh) + ": " +
                                                                              sizing_value(a.problem.mesh);
  throw InputError(a.problem.source_file + ": " + field + " needs about " + counts + " and " + format_bytes(peak) +
                   " of memory before " + before + ", more than the " + format_bytes(limit) +
                   (a.memory_limit > 0 ? " of --max-memory" : " available") +
                   (modes_drive ? " (expected fewer modes)" : " (expected a coarser mesh setting)"));
}

double predicted_run_seconds(const MeshEstimate& e, int modes, bool mesh_only) {
  // Wall time of mesh + FE + modes + error estimate on this project's 2-core test machine, fitted
  // to the runs of docs/hardening.md ("Thin liquid layers", time model): Mesh_3 refines about
  // kMesh3TetrahedraPerSecond tetrahedra a second, the layered mesher far more; the solve grows
  // like the factor, dofs^(5/4).
  constexpr double kMesh3TetrahedraPerSecond = 6000.0, kLayeredTetrahedraPerSecond = 2e5;
  constexpr double kSolveSecondsPerDof = 2e-5, kSolveExponent = 1.25;
  // Modes past the first ten (docs/hardening.md, "Mode count in the time prediction"): each costs
  // block solves with the factor, and the Krylov basis work grows like modes^2 times the
  // free-surface dofs. Fitted to the box's modes stage at 10, 100 and 300 modes (40,958 dofs,
  // 4,531 on the free surface) on the shared machine, so it over-reads a quiet one.
  constexpr double kSecondsPerModeSolve = 6.2e-8, kSecondsPerModeSquaredSurfaceDof = 2.3e-7;
  constexpr int kBaseModes = 10;
  const double meshing = e.tetrahedra / (e.thin_layer ? kLayeredTetrahedraPerSecond : kMesh3TetrahedraPerSecond);
  if (mesh_only) return 1.0 + meshing;
  const double factor = std::pow(std::max(e.dofs, 1.0), kSolveExponent);
  const double extra = std::max(modes - kBaseModes, 0);
  const double squares = std::max(double(modes) * modes - double(kBaseModes) * kBaseModes, 0.0);
  return 1.0 + meshing + kSolveSecondsPerDof * factor + kSecondsPerModeSolve * factor * extra +
         kSecondsPerModeSquaredSurfaceDof * e.surface_dofs * squares;
}

void check_time(const TankAnalysis& a, const MeshEstimate& e) {
  if (!(a.time_limit > 0)) return;
  const double seconds = predicted_run_seconds(e, a.problem.modes, a.mesh_only);
  if (seconds <= a.time_limit) return;
  // The mode count is to blame when the run with ten modes would fit.
  const bool modes_drive = !a.mesh_only && predicted_run_seconds(e, std::min(a.problem.modes, 10), false) <= a.time_limit;
  char counts[200];
  std::snprintf(counts, sizeof counts, "%.3g tetrahedra, %.3g dofs and %d modes, predicted %.3g s", e.tetrahedra,
                e.dofs, a.problem.modes, seconds);
  const std::string blame = modes_drive ? modes_blame(a.problem) + std::to_string(a.problem.modes) + " modes"
                                        : a.problem.source_file + ": " + sizing_field(a.problem.mesh) + ": " +
                                              sizing_value(a.problem.mesh);
  throw OverTimeLimit(blame + (modes_drive ? " need about " : " needs about ") + counts + ", over the time budget of " + format_number(a.time_limit) +
                      " s (expected " + (modes_drive ? "fewer modes" : "a coarser mesh setting") +
                      ", or a larger budget: --time-limit, --level-time in sweeps)");
}

// The 3-D path's meshing options for the analysis (sizes resolved into a.problem.mesh), after the
// checks of the mesh estimate: memory, time budget, mode count, free-surface width.
MeshingOptions checked_meshing_options(TankAnalysis& a, MeshEstimate& estimate) {
  MeshOptions& mesh = a.problem.mesh;
  if (mesh.size == 0.0) {
    mesh.size = std::max(automatic_liquid_size(*a.geometry, a.plane, mesh.graded ? kAccuracyModes : 0, mesh.accuracy),
                         mesh.surface_size);
  }
  if (mesh.graded && mesh.surface_size > mesh.size)
    throw InputError(a.problem.source_file + ": mesh.surface_size: " + format_number(mesh.surface_size) +
                     " is larger than mesh.size " + format_number(mesh.size) + " (expected at most mesh.size)");
  if (a.problem.mesh.size > 0.5 * a.geometry->size_scale())
    throw InputError(a.problem.source_file + ": mesh.size: " + format_number(a.problem.mesh.size) +
                     " is too large for this tank (expected at most half its bounding-box diagonal, " +
                     format_number(0.5 * a.geometry->size_scale()) + " m)");
  a.has_free_surface = a.plane.offset < a.geometry->support_max(a.plane.up);
  MeshingOptions options;
  options.size = mesh.size;
  options.graded_modes = mesh.graded ? kAccuracyModes : 0;
  options.surface_size = mesh.surface_size;
  options.accuracy = mesh.accuracy;
  options.order = mesh.order;
  options.singular_edge_ratio = mesh.graded ? mesh.singular_edge_ratio : 0.0;
  options.internal_size_scale = mesh.internal_size_scale;
  options.strategy = mesh.strategy;
  options.thin_layer_layers = mesh.thin_layer_layers;
  estimate = estimate_mesh(*a.geometry, a.plane, a.has_free_surface, options, mesh.order);
  check_memory(a, estimate.tetrahedra, estimate.dofs, estimate.surface_dofs, "meshing");
  check_time(a, estimate);
  check_estimated_mode_count(a, estimate, sizing_field(mesh) + " " + sizing_value(mesh));
  check_free_surface_width(a, estimate.surface_size, sizing_field(mesh) + " " + sizing_value(mesh));
  return options;
}

// The estimate's third mesh on a tank with graded rims (CoarseModes::rims_fine_lambda): the bulk of
// the coarse mesh `out`, its rims graded down to the analysis mesh's smallest size there (the
// automatic floor divided by the coarse mesh's ratio): the elements at a rim set its error. Left
// empty when it cannot be solved: the two-mesh estimate with the rims' order then stands.
void add_rims_fine_mesh(const TankProblem& problem, double fine_surface_size, int modes, const CoarseLimits& limits,
                        const std::atomic<bool>* cancel, CoarseModes& out) {
  TankProblem rims_fine = problem;
  rims_fine.mesh.singular_edge_ratio = problem.mesh.singular_edge_ratio * fine_surface_size / out.surface_size;
  const std::optional<CoarseModes> third = solve_coarse_modes(rims_fine, fine_surface_size, modes, limits, cancel);
  if (!third || !(third->rim_edge_size > 0)) return;
  out.rims_fine_lambda = third->lambda;
  out.rims_fine_surface_size = third->surface_size;
  out.rims_fine_edge_size = third->rim_edge_size;
}

// Starts solve_coarse_modes for the analysis whose sizes run_mesh_stage has just resolved; the
// analysis mesh's surface size is the estimate's (the mesher's own differs by the perimeter of
// its tessellation, and the ratio actually used is measured afterwards).
void start_coarse_modes(TankAnalysis& a, const MeshEstimate& estimate) {
  const double surface_size = estimate.surface_size;
  TankProblem problem = a.problem;
  problem.mesh.strategy = estimate.thin_layer ? MeshStrategy::layered : MeshStrategy::isotropic;
  problem.mesh.thin_layer_layers = estimate.thin_layer_layers;  // solve_coarse_modes scales it
  // Group completion adds at most two modes; four more keep the coarse set ahead of the fine one.
  const int modes = a.problem.modes + 6;
  CoarseLimits limits;
  limits.largest_size = 0.5 * a.geometry->size_scale();
  limits.liquid_depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  limits.memory = a.memory_limit;
  limits.blas_count_lock = a.factor_blas_threads > 1;
  a.coarse_modes = CoarseSolve([problem = std::move(problem), surface_size, modes, limits](const std::atomic<bool>* cancel) {
    std::optional<CoarseModes> out = solve_coarse_modes(problem, surface_size, modes, limits, cancel);
    if (out && out->rim_edge_size > 0) add_rims_fine_mesh(problem, surface_size, modes, limits, cancel, *out);
    return out;
  });
}

// The pinned-Neumann factorisation of the modes stage with a.factor_blas_threads BLAS threads (see
// TankAnalysis), the process's count restored afterwards; threads_used: the count it ran with. It
// waits only for a coarse analysis in the middle of its BLAS calls (blas_thread_count_mutex), not
// for the coarse mesh: at 1e-6 on the P3 cylinder that mesh was still running when this
// factorisation could start (about 1 s of waiting).
std::shared_ptr<const NeumannSolver> factorise_stiffness(TankAnalysis& a, int& threads_used) {
  const auto factorise = [&a] {
    if (a.elimination_order.size() > 0) return std::make_shared<const NeumannSolver>(a.space, a.A, a.elimination_order);
    return std::make_shared<const NeumannSolver>(a.space, a.A, PinnedStiffnessFactor::Ordering::free);
  };
  const int previous = loaded_blas().threads;
  threads_used = previous;
  if (a.factor_blas_threads <= 1 || previous <= 0) return factorise();
  const std::lock_guard<std::mutex> blas(blas_thread_count_mutex());
  if (!set_blas_threads_unless_fixed(a.factor_blas_threads)) return factorise();
  threads_used = a.factor_blas_threads;
  struct Restore {
    int threads;
    ~Restore() { set_blas_threads_unless_fixed(threads); }
  } restore{previous};
  return factorise();
}

// The coarse mesh as the second discretisation of the shape-dependent bars: Richardson with half the
// eigenvalue order, since an eigenvalue error is the square of the energy-norm error of its shape
// (docs/gnc_summary.md says why this is an upper estimate for the smooth functionals m_n, h_n).
void set_shape_reference(TankAnalysis& a, const CoarseModes& coarse, double ratio) {
  a.shape_reference.reset();
  if (!coarse.liquid) {
    a.shape_reference_note = "the coarse mesh's coupling could not be computed";
    return;
  }
  ShapeReference ref;
  ref.liquid = *coarse.liquid;
  ref.bottom = coarse.bottom;
  const Eigen::VectorXi fine_m = a.modes.azimuthal ? a.modes.azimuthal->m : Eigen::VectorXi();
  ref.mode_map = match_modes_by_rank(a.modes.lambda, a.modes.group, coarse.lambda, fine_m, coarse.azimuthal,
                                     &ref.unmatched_reason);
  const double order = 0.5 * a.lambda_error_order;
  ref.divisor = std::abs(std::pow(ratio, order) - 1.0);
  char method[200];
  std::snprintf(method, sizeof method,
                "Richardson against a mesh %.3g times coarser, order %.3g (half the eigenvalue order %.3g)", ratio, order,
                a.lambda_error_order);
  ref.method = method;
  a.shape_reference = std::move(ref);
  a.shape_reference_note.clear();
}

// The order of the analysis mesh's eigenvalue error for estimate_mode_errors: the element's, capped
// by the singular edges of exponent singular_exponent, and on a curved wall with isoparametric
// elements by curved_wall_error_order (5 for P3).
double estimate_order(const TankAnalysis& a, bool exact, double singular_exponent) {
  const bool curved_wall = a.problem.shape.kind != ShapeKind::box && a.problem.shape.kind != ShapeKind::surface;
  const int order = a.problem.mesh.order;
  const double smooth = eigenvalue_error_order(order, exact, singular_exponent);
  return exact && curved_wall ? std::min(smooth, curved_wall_error_order(order)) : smooth;
}

// With the third mesh (add_rims_fine_mesh), the rims' and the bulk's parts of the error, each with
// its own order, replace the two-mesh estimate; returns the note's addition ("" when not used).
std::string split_rim_estimate(TankAnalysis& a, const CoarseModes& coarse, bool exact, double ratio) {
  const MeshingSummary& m = a.mesh_summary;
  const Eigen::Index n = a.modes.lambda.size();
  if (!(m.internal_rim_edge_size > 0) || coarse.rims_fine_lambda.size() < n || !(coarse.rims_fine_surface_size > 0))
    return "";
  const double bulk_order = estimate_order(a, exact, m.ungraded_singular_exponent);
  const double bulk_ratio = coarse.rims_fine_surface_size / m.surface_size;
  const double rim_ratio = coarse.rim_edge_size / m.internal_rim_edge_size;
  // The third mesh's rims share the analysis mesh's floor, but between the floor and the grading's
  // reach they follow the coarse edge size: h_3 / h = bulk_ratio^(mu / p) there, mu < 1 the graded
  // rims' exponent. Taking the bound mu = 1 as their ratio attributes any of it to the rims, never to
  // the bulk (whose factor is 15 times smaller): an over-estimate by at most 1 / (1 - a2 b1 / (a1 b2))
  // (1.7 for P2 at a slit's end) when the floor alone sets the rims' error, where the floor's ratio 1
  // made the deep ring's estimate 0.32 of its error.
  const double rim_ratio_fine = std::max(coarse.rims_fine_edge_size / m.internal_rim_edge_size,
                                         std::pow(bulk_ratio, 1.0 / a.problem.mesh.order));
  try {
    a.lambda_error_estimate = split_error_estimates(a.modes.lambda, a.modes.group, coarse.lambda, ratio, rim_ratio,
                                                    coarse.rims_fine_lambda, bulk_ratio, rim_ratio_fine,
                                                    a.lambda_error_order, bulk_order);
  } catch (const std::invalid_argument&) {
    return "";
  }
  char note[240];
  std::snprintf(note, sizeof note,
                "; rims and bulk separated by a third mesh (bulk %.3g times coarser, rims %.3g times the analysis "
                "mesh's), the bulk extrapolated with order %.2f",
                bulk_ratio, rim_ratio_fine, bulk_order);
  return note;
}

// The Richardson estimate of the modes against the second mesh (split into rims and bulk by a third
// one where solved), its order from the singular edges, and its trust by the geometry and the edges.
void estimate_from_partner(TankAnalysis& a) {
  std::optional<CoarseModes> coarse = a.coarse_modes.valid() ? a.coarse_modes.get() : std::nullopt;
  if (!coarse || coarse->lambda.size() < a.modes.lambda.size())
    throw NumericalError("error estimate: no second mesh of this liquid could be solved (coarser ones are too "
                         "coarse for the layer and the finer one does not fit)");
  const bool curved_wall = a.problem.shape.kind != ShapeKind::box && a.problem.shape.kind != ShapeKind::surface;
  const bool exact = a.problem.mesh.order >= 2 && (a.problem.mesh.curved || !curved_wall);
  const double ratio = coarse->surface_size / a.mesh_summary.surface_size;
  const MeshingSummary& m = a.mesh_summary;
  // A thin plate's rim, graded over more than its thickness, is a slit's end there (exponent 1/2). A
  // contact line graded to restore the rate (contact_line_size_field) keeps the smooth order.
  a.lambda_error_order = estimate_order(a, exact, std::min(m.ungraded_singular_exponent, m.internal_rim_exponent));
  a.lambda_error_estimate =
      richardson_error_estimates(a.modes.lambda, a.modes.group, coarse->lambda, ratio, a.lambda_error_order);
  a.lambda_error_trusted.assign(std::size_t(a.modes.lambda.size()), true);
  a.lambda_error_note.clear();
  const std::string split = split_rim_estimate(a, *coarse, exact, ratio);
  a.coarse = std::move(coarse);
  if (a.space.order == 3 && a.space.partially_curved_edges > 0) {
    // A wall edge pulled back towards its chord (fold-back) leaves the cubic wall O(h^2) off there,
    // and the two meshes do not pull back alike: on the half-full sphere at 1e-4 (layered mesh, 16
    // such edges) the order-6 estimates were 0.01 to 0.07 of the true errors.
    a.lambda_error_trusted.assign(a.lambda_error_trusted.size(), false);
    a.lambda_error_note = "not trusted: " + std::to_string(a.space.partially_curved_edges) +
                          " curved P3 wall edges stop short of the wall (pulled back where an element folded), so "
                          "the geometry is not exact there and the extrapolation's order does not hold";
    return;
  }
  if (m.singular_edges == 0) return;
  char exponent[200];
  std::snprintf(exponent, sizeof exponent, "singular edges (smallest exponent pi/omega = %.3f%s): extrapolated with order %.2f",
                m.smallest_singular_exponent,
                m.internal_rim_exponent < m.smallest_singular_exponent ? ", graded thin plates' rims as slit ends, 0.5" : "",
                a.lambda_error_order);
  a.lambda_error_note = exponent + split;
  if (std::min(m.ungraded_singular_exponent, m.internal_rim_exponent) > m.smallest_singular_exponent &&
      m.smallest_singular_exponent < a.problem.mesh.order)
    a.lambda_error_note += "; the contact lines are graded to keep the element's rate";
  // Unless the grading sets the sizes at an internal's rims on both meshes, they are its thickness
  // bound on both, and their difference misses the edges' error (20 to 400 times too small on ring
  // baffles).
  if (m.singular_edges_on_internals && !(m.internal_edges_graded && m.internal_grading_headroom >= ratio)) {
    a.lambda_error_trusted.assign(a.lambda_error_trusted.size(), false);
    a.lambda_error_note += m.internal_edges_graded
                               ? "; not trusted: the internals' own size bound is below the second mesh's grading at "
                                 "their rims, so the second mesh is not graded alike there"
                               : "; not trusted: the mesh is not graded towards the internals' rims, so the second "
                                 "mesh is as fine there as this one";
  }
}

// Marks as not trusted the modes whose degenerate group the second mesh splits by more than
// kPartnerSpreadLimit times its shift from this mesh (partner_group_spread): that mesh's error is
// not the asymptotic C h^p there.
void flag_split_partner_groups(TankAnalysis& a) {
  if (!a.coarse || a.coarse->lambda.size() < a.modes.lambda.size()) return;
  const Eigen::VectorXd spread = partner_group_spread(a.modes.lambda, a.modes.group, a.coarse->lambda);
  std::string modes;
  double largest = 0.0;
  for (Eigen::Index n = 0; n < spread.size(); ++n) {
    if (!(spread(n) > kPartnerSpreadLimit) || !a.lambda_error_trusted[std::size_t(n)]) continue;
    a.lambda_error_trusted[std::size_t(n)] = false;
    modes += (modes.empty() ? "" : ", ") + std::to_string(n + 1);
    largest = std::max(largest, spread(n));
  }
  if (modes.empty()) return;
  char why[300];
  std::snprintf(why, sizeof why,
                " not trusted: the second mesh splits their degenerate group by up to %.3g times its shift from this "
                "mesh, so its error is not the asymptotic C h^p the extrapolation assumes",
                largest);
  a.lambda_error_note += (a.lambda_error_note.empty() ? "modes " : "; modes ") + modes + why;
}

// On a tank from a surface file the facets are the geometry, but the mesh cuts across the facet
// edges it does not follow (CGAL puts the wall vertices on the facets, not on their edges), so the
// discrete liquid is not the file's: an error of the geometry that does not converge at the element's
// order (on the 128-facet cylinder of data/tanks at the default 1e-4: -2.0e-4 on the first modes
// against the polygon's exact eigenvalues, with estimates of 3.9e-5; 1.37e-3 of the volume off). A
// mode whose estimate is below that relative volume defect is not trusted: an eigenvalue moves by
// about a third to a half of a relative change of the volume, and the defect does not follow the
// extrapolation. The defect is the larger of the straight mesh's and the FE space's: curved P2 / P3
// wall nodes pulled onto the facets round a cut edge off with bulges of both signs, whose net volume
// can vanish (9.1e-7 on the 48-facet OBJ cylinder at 1e-5, 1.8e-3 straight) while their shape does not.
void flag_surface_geometry(TankAnalysis& a) {
  if (a.problem.shape.kind != ShapeKind::surface) return;
  const double exact = a.geometry->clipped_moments(a.plane).volume;
  const double straight = mesh_moments(a.mesh).volume, discrete = volume_moments(a.space).volume;
  const double defect = std::max(std::abs(straight - exact), std::abs(discrete - exact)) / exact;
  std::string modes;
  for (Eigen::Index n = 0; n < a.lambda_error_estimate.size(); ++n) {
    if (!(a.lambda_error_estimate(n) < defect) || !a.lambda_error_trusted[std::size_t(n)]) continue;
    a.lambda_error_trusted[std::size_t(n)] = false;
    modes += (modes.empty() ? "" : ", ") + std::to_string(n + 1);
  }
  if (modes.empty()) return;
  char why[300];
  std::snprintf(why, sizeof why,
                " not trusted: the discrete liquid's volume is %.2g (relative) off the surface file's, more than "
                "their estimates (the mesh cuts across facet edges; a geometric error the extrapolation does not "
                "model)",
                defect);
  a.lambda_error_note += (a.lambda_error_note.empty() ? "modes " : "; modes ") + modes + why;
}

void estimate_mode_errors(TankAnalysis& a) {
  if (a.revolved_sectors > 0) return estimate_revolved_errors(a);
  estimate_from_partner(a);
  flag_split_partner_groups(a);
  flag_surface_geometry(a);
}

class ThreeDRoute final : public AnalysisRoute {
 public:
  void mesh(TankAnalysis& a, const ProgressFunction& progress) const override {
    if (a.revolved_domain) {  // the meridian mesh revolved (route_3d_revolved.hpp); the guards on its counts
      report_progress(progress, "meshing: meridian section revolved", 0.0);
      mesh_revolved(a, [&a](const MeshEstimate& counts) {
        check_memory(a, counts.tetrahedra, counts.dofs, counts.surface_dofs, "meshing");
        check_time(a, counts);
      });
      if (a.estimate_errors && a.has_free_surface) start_revolved_coarse_modes(a);
      return;
    }
    MeshEstimate estimate;
    MeshingOptions options = checked_meshing_options(a, estimate);
    MeshOptions& mesh = a.problem.mesh;
    if (a.estimate_errors && a.has_free_surface) start_coarse_modes(a, estimate);
    options.cancel = a.cancel;
    if (progress)
      options.progress = [&progress](const std::string& message) {
        progress("meshing: " + message, meshing_fraction(message));
      };
    a.mesh = mesh_liquid(*a.geometry, a.plane, a.has_free_surface, options, a.mesh_summary);
    mesh.surface_size = a.mesh_summary.surface_size;
    a.timings["mesh"] = a.mesh_summary.seconds;
  }

  void fe(TankAnalysis& a, const ProgressFunction& progress) const override {
    const auto start = std::chrono::steady_clock::now();
    report_progress(progress, "assembly (P" + std::to_string(a.problem.mesh.order) + " space)", 0.0);
    check_cancelled(a.cancel, "assembly");
    const bool curved = a.problem.mesh.order >= 2 && a.problem.mesh.curved;
    if (a.revolved_sectors == 0) a.space = build_fe_space(a.mesh, a.problem.mesh.order, curved ? a.geometry.get() : nullptr);
    std::future<Eigen::VectorXi> ordering;
    if (a.space.order >= 2)
      ordering = std::async(std::launch::async, [&space = a.space] { return vertex_graph_ordering(space); });
    {
      // Eigen 3.4's SparseMatrix has no move assignment: a swap instead of a copy of A.
      Eigen::SparseMatrix<double> A = stiffness_matrix(a.space);
      a.A.swap(A);
    }
    a.B = free_surface_mass(a.space);
    a.M_G = free_surface_mass_restricted(a.space);
    if (ordering.valid()) a.elimination_order = ordering.get();
    check_cancelled(a.cancel, "assembly");
    a.timings["assembly"] = seconds_since(start);
  }

  void modes(TankAnalysis& a, const ProgressFunction& progress) const override {
    check_memory(a, double(a.mesh.tetrahedra.rows()), double(a.space.nodes.rows()), double(a.space.surface_nodes.size()),
                 "factorising");
    const auto start = std::chrono::steady_clock::now();
    report_progress(progress,
                    "factorisation and eigen-solve (" + std::to_string(a.problem.modes) + " sloshing modes, " +
                        std::to_string(a.space.surface_nodes.size()) + " free-surface dofs)",
                    0.0);
    SloshModeOptions options;
    options.count = a.problem.modes;
    options.axisymmetric = gravity_aligned_axis(*a.geometry, a.plane);
    options.cancel = a.cancel;
    check_cancelled(a.cancel, "factorisation");
    const auto factor_start = std::chrono::steady_clock::now();
    int factor_threads = 0;
    a.neumann = factorise_stiffness(a, factor_threads);
    const double factor_seconds = seconds_since(factor_start);
    a.modes = solve_sloshing_modes(a.neumann->factor(), a.A, a.B, a.space.surface_nodes, a.space.nodes, options,
                                   &a.modes_summary);
    a.modes_summary.factor_seconds = factor_seconds;
    a.modes_summary.factor_blas_threads = factor_threads;
    a.modes_summary.total_seconds += factor_seconds;
    Eigen::MatrixXd surface_positions(a.space.surface_nodes.size(), 3);
    for (Eigen::Index k = 0; k < a.space.surface_nodes.size(); ++k)
      surface_positions.row(k) = a.space.nodes.row(a.space.surface_nodes[k]);
    a.quantities = modal_quantities(a.modes, surface_positions, a.M_G, a.problem.density, a.problem.gravity.norm());
    for (Eigen::Index n = 0; n < a.quantities.lambda.size(); ++n)
      if (!std::isfinite(a.quantities.lambda[n]) || !(a.quantities.lambda[n] > 0))
        throw NumericalError("sloshing mode " + std::to_string(n + 1) + " has a non-positive or non-finite eigenvalue");
    a.timings["modes"] = seconds_since(start);
    if (a.estimate_errors) {
      const auto estimate_start = std::chrono::steady_clock::now();
      report_progress(progress, "error estimate (waiting for the coarser mesh)", 0.7);
      estimate_mode_errors(a);
      a.timings["error_estimate"] = seconds_since(estimate_start);
    }
  }

  void liquid_coupling(TankAnalysis& a, const ProgressFunction& progress) const override {
    const auto start = std::chrono::steady_clock::now();
    // The modes stage's factorisation serves these solves; a filled cavity (no modes) makes its own.
    if (!a.neumann) {
      report_progress(progress, "factorisation (Neumann problem)", 0.0);
      a.neumann = std::make_shared<const NeumannSolver>(a.space, a.A, PinnedStiffnessFactor::Ordering::free);
    }
    const NeumannSolver& solver = *a.neumann;
    report_progress(progress, "Stokes-Zhukovsky solves (alpha, beta)", 0.2);
    const Eigen::Vector3d xi = default_reference_point(a.space, a.problem.body);
    const double g = a.problem.gravity.norm();
    // The coarse mesh's own Stokes-Zhukovsky solves and coupling, for the shape-dependent bars,
    // beside these (both with the process's BLAS thread count).
    std::future<void> coarse;
    if (a.coarse) coarse = std::async(std::launch::async, [&c = *a.coarse] { complete_coarse_coupling(c); });
    a.stokes_zhukovsky = compute_stokes_zhukovsky(a.space, a.A, solver, a.problem.density, xi, a.plane.up);
    SloshModes none;
    none.zeta.resize(a.space.surface_nodes.size(), 0);
    const SloshModes& modes = a.has_free_surface ? a.modes : none;
    a.coupling = make_liquid_coupling(a.stokes_zhukovsky, modes, a.space, a.M_G, a.problem.density, g, a.plane.up,
                                      a.problem.body, &solver);
    if (coarse.valid()) {
      coarse.get();
      set_shape_reference(a, *a.coarse, a.coarse->surface_size / a.mesh_summary.surface_size);
    }
    a.timings["stokes_zhukovsky"] = seconds_since(start);
  }

  ModeCapacity mode_capacity(const TankAnalysis& a) const override {
    const long long n_G = static_cast<long long>(a.space.surface_nodes.size());
    return {n_G, std::max(0LL, n_G - 2)};
  }

  // The integrals of the 3-D FE modes (the hessian with P2 and P3). int |grad grad u|^2 diverges
  // at a re-entrant edge (u ~ rho^mu, mu = pi/omega < 1: the integrand rho^(2 mu - 4) rho is not
  // integrable), so on a mesh refined towards a baffle's rim it grows without bound; there the
  // interior term falls back to Lamb's deep-water estimate, as on the meridian path, and
  // results.json says so in interior_method.
  void dissipation_integrals(const TankAnalysis& a, ModeDissipationIntegrals& in) const override {
    const Eigen::MatrixXd& U = a.modes.potential;
    in.energy = (U.transpose() * (a.A * U)).diagonal();
    in.wall = boundary_gradient_energies(a.space, FacetSelection::wall, U);
    in.surface = boundary_gradient_energies(a.space, FacetSelection::free_surface, U);
    const bool reentrant = a.mesh_summary.singular_edges > 0 && a.mesh_summary.smallest_singular_exponent < 1.0;
    if (a.space.order >= 2 && !reentrant) in.hessian = hessian_energies(a.space, U);
  }
};

}  // namespace

const AnalysisRoute& three_d_route() {
  static const ThreeDRoute route;
  return route;
}

void check_mesh_limits(const TankProblem& problem, std::uint64_t memory_limit, bool solves_modes) {
  TankAnalysis a;
  a.problem = problem;
  a.memory_limit = memory_limit;
  a.estimate_errors = solves_modes;
  a.mesh_only = !solves_modes;
  a.geometry = tank_geometry(a.problem);
  a.plane = tank_free_surface(a.problem, *a.geometry);
  if (use_axisymmetric_method(a) || a.revolved_domain) return;
  MeshEstimate estimate;
  checked_meshing_options(a, estimate);
}

}  // namespace sloshfem
