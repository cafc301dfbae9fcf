// The analysis chain shared by the commands: tank file -> exact geometry -> liquid mesh ->
// FE space and operators -> sloshing modes -> coupling (CONTRIBUTING.md, layering). run_analysis
// owns the order of the stages: every command, benchmark and test runs them through it.
#pragma once
#include <Eigen/SparseCore>
#include <atomic>
#include <cstdint>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <mutex>
#include <string>

#include "fem/fe_space.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/neumann.hpp"
#include "fem/tank.hpp"
#include "io/pipeline/progress.hpp"
#include "coupling/coupled_modes.hpp"
#include "coupling/damping.hpp"
#include "coupling/flow_regime.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/equivalent_error.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/liquid_coupling.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/reduced_truncation.hpp"
#include "coupling/state_space.hpp"
#include "coupling/stokes_zhukovsky.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {

// Eigenvalues of the coarser mesh behind TankAnalysis::lambda_error_estimate.
// With its groups, azimuthal numbers and liquid coupling, the coarse mesh also gives the
// shape-dependent error bars (coupling/equivalent_error.hpp).
struct TankAnalysis;
struct CoarseModes {
  Eigen::VectorXd lambda;     // ascending, at least as many as the analysis computes
  double surface_size = 0.0;  // its edge length on the free surface (the uniform size without grading)
  Eigen::VectorXi group;      // its degenerate groups
  Eigen::VectorXi azimuthal;  // its azimuthal numbers (empty when the tank is not of revolution about up)
  std::optional<LiquidCoupling> liquid;   // its liquid alone about its cg; empty until computed or when that failed
  std::optional<Eigen::Vector3d> bottom;  // lowest wetted point below its liquid cg
  // The coarse analysis after its modes stage, until complete_coarse_coupling computes `liquid`
  // from it: its Stokes-Zhukovsky solves serve only the coupling stage's shape bars, so a run that
  // stops at the modes does not pay for them.
  std::shared_ptr<TankAnalysis> analysis;
  double rim_edge_size = 0.0;  // MeshingSummary::internal_rim_edge_size of this mesh
  // Tanks with graded rims (route_3d.cpp): a third mesh, the bulk as coarse as this one's and the
  // internals' rims graded down to the analysis mesh's smallest size there (the rims' error follows it),
  // which separates the rims' error from the bulk's.
  // Empty when not solved.
  Eigen::VectorXd rims_fine_lambda;
  double rims_fine_surface_size = 0.0, rims_fine_edge_size = 0.0;
};
// Fills coarse.liquid and coarse.bottom from coarse.analysis (its Stokes-Zhukovsky solves and
// coupling; liquid stays empty when they fail) and releases the analysis. No-op without one.
void complete_coarse_coupling(CoarseModes& coarse);
struct MeridianAnalysis;  // io/pipeline/pipeline_axisymmetric.hpp
struct RevolvedSection;   // io/pipeline/route_3d_revolved.hpp
class AnalysisRoute;      // io/pipeline/analysis_route.hpp

// The stages of an analysis, in the order run_analysis runs them.
enum class Stage { none, mesh, fe, modes, coupling };

// A run refused before meshing because its predicted time exceeds TankAnalysis::time_limit (the
// message gives the prediction); a sweep skips such a level instead of failing.
struct OverTimeLimit : InputError {
  using InputError::InputError;
};

// The time budget of one mesh, modes, analyze or simulate run from the command line [s], the same
// as a sweep level's default: a run predicted to take longer is refused before meshing.
inline constexpr double kDefaultTimeLimit = 600.0;

// The coarser analysis of the error estimate, run on a second thread. Destroying or replacing it
// before its result is taken (a later stage of the fine analysis failed) raises its cancel flag
// first, so that the coarse solve stops at its next check point instead of holding the error back.
class CoarseSolve {
 public:
  using Solve = std::function<std::optional<CoarseModes>(const std::atomic<bool>* cancel)>;
  CoarseSolve() = default;
  explicit CoarseSolve(Solve solve);  // starts `solve` on a new thread
  CoarseSolve(CoarseSolve&&) = default;
  CoarseSolve& operator=(CoarseSolve&& other) noexcept;
  ~CoarseSolve() { cancel(); }
  bool valid() const { return result_.valid(); }
  void wait() const {
    if (result_.valid()) result_.wait();
  }
  std::optional<CoarseModes> get() { return result_.get(); }  // waits for the solve
  void cancel() noexcept {
    if (cancelled_) cancelled_->store(true);
  }

 private:
  std::shared_ptr<std::atomic<bool>> cancelled_;
  std::future<std::optional<CoarseModes>> result_;
};

// State of one tank analysis; each stage fills its part and records its wall time.
struct TankAnalysis {
  TankProblem problem;
  // FE route the mesh stage chose (three_d or axisymmetric), and why (docs/axisymmetric.md).
  AnalysisMethod method = AnalysisMethod::three_d;
  std::string method_reason;
  const AnalysisRoute* route = nullptr;        // that route's stages; set by the mesh stage
  Stage done = Stage::none;                    // the last stage run_analysis has completed
  std::shared_ptr<MeridianAnalysis> meridian;  // the meridian problems when method is axisymmetric
  std::unique_ptr<TankGeometry> geometry;
  // The 3-D route revolves the meridian mesh of this coaxial domain (io/pipeline/route_3d_revolved.hpp)
  // instead of meshing `geometry` with CGAL; null: CGAL. Set with the route; the sectors by its mesh stage.
  std::shared_ptr<const TankGeometry> revolved_domain;
  int revolved_sectors = 0;
  std::shared_ptr<const RevolvedSection> revolved_section;  // its section's scale and error; set with the sectors
  SurfacePlane plane;
  bool has_free_surface = true;
  LiquidMesh mesh;
  MeshingSummary mesh_summary;
  FeSpace space;
  Eigen::SparseMatrix<double> A;    // stiffness, #N x #N
  Eigen::SparseMatrix<double> B;    // free-surface mass on all nodes, #N x #N
  Eigen::SparseMatrix<double> M_G;  // free-surface mass on the surface nodes, n_G x n_G
  // P2: vertex_graph_ordering(space), made by the FE stage beside the assembly (it needs the mesh
  // only) for the modes stage's factorisation; empty for P1 (CHOLMOD orders it).
  Eigen::VectorXi elimination_order;
  // The one factorisation of the analysis (pinned Neumann stiffness, in elimination_order): made by
  // the modes stage for its eigensolver and reused by the coupling stage for alpha and beta.
  std::shared_ptr<const NeumannSolver> neumann;
  SloshModes modes;
  SloshModeSummary modes_summary;
  ModalQuantities quantities;
  // Per mode: estimated relative error |lambda_h - lambda| / lambda of the eigenvalue (empty when
  // not estimated). Filled by the modes stage.
  Eigen::VectorXd lambda_error_estimate;
  // The order of the extrapolation behind it (modal/error_estimate.hpp: lower near singular edges),
  // and per mode whether the estimate can be trusted; lambda_error_note says why not, or what bounds it.
  double lambda_error_order = 0.0;
  std::vector<bool> lambda_error_trusted;
  std::string lambda_error_note;
  // Damping stage (io/pipeline/damping_stage.hpp, run by the modes stage): Bond / Galilei / Froude numbers,
  // and the per-mode damping estimates when the liquid's viscosity is known.
  std::optional<FlowRegime> flow_regime;
  std::optional<DampingEstimate> damping;
  // Coupling stage (`analyze`):
  StokesZhukovsky stokes_zhukovsky;
  LiquidCoupling coupling;
  TruncationStudySummary truncation;  // empty rows when the truncation was not studied
  std::string truncation_note;        // why N was chosen the way it was
  ReducedModel reduced;               // gravity stiffness on: T + U + V conserved
  std::optional<CoupledModes> coupled_modes;
  std::string coupled_modes_note;     // why coupled modes were not computed
  std::optional<DynamicMassModel> dynamic_mass;
  std::optional<StateSpaceModel> state_space;
  std::optional<StateSpaceModel> damped_state_space;  // with damping: 2 zeta_n omega_n per mode
  // The exported state space (and its damped twin) holds only the coupling modes of the selection
  // (select_poles; `--state-space coupled`) instead of all N retained ones.
  bool coupled_only_state_space = false;
  // Meridian path: recompute the modes with a larger count while the highest computed mode still
  // couples or fewer than three m = 1 families are in (run_coupling_stage); set by the commands
  // (analyze, sweep, vehicle) so that their tables have the lateral families; off for direct use.
  bool complete_coupling_modes = false;
  std::vector<int> state_space_modes;  // 1-based mode numbers of the exported states' modes
  std::optional<EquivalentModelFit> spring_mass, pendulum;  // Ceres fits to D(omega)
  // The second discretisation behind the shape-dependent error bars (the 3-D coarse mesh, or the
  // meridian order-raised solve), set by the route when it has one; shape_reference_note says why not.
  std::optional<ShapeReference> shape_reference;
  std::string shape_reference_note;
  // Bars of m_n, h_n, the hinge heights and the planar fixed parts of the fits (coupling stage).
  std::optional<EquivalentErrorBars> equivalent_errors;
  std::map<std::string, double> timings;  // stage -> seconds
  // Memory a run may use [bytes]; 0: what the machine has available (io/pipeline/memory_guard.hpp).
  std::uint64_t memory_limit = 0;
  // Wall-clock seconds a run may take; > 0: refused before meshing (OverTimeLimit) when the
  // prediction from the mesh estimate is larger (predicted_run_seconds). The command line sets
  // kDefaultTimeLimit unless --time-limit is given.
  double time_limit = 0.0;
  // The mesh stage starts the coarse analysis and the modes stage fills lambda_error_estimate; set by
  // the commands that report modes (it costs a second, coarser solve).
  bool estimate_errors = false;
  // The mesh command solves no modes, so its mesh stage does not check problem.modes against the mesh.
  bool mesh_only = false;
  // Meridian path: revolve a 3-D picture mesh and evaluate the modes on it (mesh, space,
  // modes.zeta / potential, for mesh.vtu, modes.vtu and the report); `sweep` writes no pictures.
  bool picture_mesh = true;
  // The coarser analysis, started by the mesh stage on a second thread so that it overlaps this one;
  // empty when it fails on every ratio tried.
  CoarseSolve coarse_modes;
  // Its result once the modes stage has used it for the estimates; the coupling stage completes its
  // coupling (complete_coarse_coupling) for the shape-dependent bars.
  std::optional<CoarseModes> coarse;
  // BLAS threads of the factorisation (0: keep the process's count). The modes stage raises the
  // count only while it holds blas_thread_count_mutex(), which the coarse analysis holds during its
  // modes stage (its Stokes-Zhukovsky solves come later, in the coupling stage), so every BLAS call
  // of either runs with a count that does not depend on which thread gets there first: the
  // factor's last bits depend on the count. Set by the single-tank commands to the core count.
  int factor_blas_threads = 0;
  // Set on the coarse analysis itself: raised when its owner gives it up, and checked by the mesh,
  // FE and modes stages at their check points (Cancelled, fem/cancellation.hpp); null: never.
  const std::atomic<bool>* cancel = nullptr;
};

// How run_analysis runs the stages of one analysis.
struct AnalysisRun {
  ProgressFunction progress;        // the run's progress, fractions of [0, 1] over the stages it runs
  int retained_modes = 0;           // coupling: N of the reduced model; 0: the truncation study chooses
  std::mutex* mesh_lock = nullptr;  // held while meshing when not null: sweep threads mesh one at a time
  bool quiet = true;                // false: library warnings of a stage are printed on stderr
};

// Runs the stages after analysis.done up to `last`, each inside the stage guard (run_guarded,
// io/pipeline/stage_guard.hpp: a library failure becomes one line naming the stage), and records
// the last one done:
//   mesh      geometry and free-surface plane, the route (3-D or meridian, chosen once here), the
//             liquid mesh (and on the 3-D route, with estimate_errors, the coarse solve's start);
//   fe        FE space (order, curved from the problem), stiffness and free-surface masses;
//   modes     sloshing modes, modal quantities, error estimates and the damping stage; a filled
//             cavity has none: an InputError when `last` is modes, skipped on the way to coupling;
//   coupling  Stokes-Zhukovsky fields, I_l, the modal coupling, the reduced oscillator (N chosen by
//             the truncation study when a body makes the coupled problem well posed, or
//             run.retained_modes), coupled modes, D(omega), the state-space and equivalent models.
// Calling it again with a later `last` continues from where it stopped.
void run_analysis(TankAnalysis& analysis, Stage last, const AnalysisRun& run = {});
// The checks the 3-D route makes from the mesh estimate before meshing (memory, time budget, mode
// count, free-surface width), on their own: a sweep or schedule checks every level with them before
// its first level runs. No-op on the meridian path.
void check_mesh_limits(const TankProblem& problem, std::uint64_t memory_limit, bool solves_modes = true);

// Held by whoever calls BLAS while another analysis of the process may change OpenBLAS's (global)
// thread count: the modes stage of an analysis with factor_blas_threads around its factorisation
// (the count raised and restored inside), and solve_coarse_modes around its modes stage
// (CoarseLimits::blas_count_lock). The coarse analysis then always calls BLAS with the process's
// count, and the analysis it serves never waits for its mesh.
std::mutex& blas_thread_count_mutex();

// Sloshing eigenvalues of `problem` (sizes resolved by the mesh stage; fine_surface_size the
// free-surface edge length of the analysis mesh) on a mesh twice as coarse, or 1.5 times when that
// one cannot be meshed or solved; empty when neither works. For lambda_error_estimate.
struct CoarseLimits {
  double largest_size = 0.0;  // mesh.size bound of the tank (half its bounding-box diagonal)
  double liquid_depth = 0.0;
  std::uint64_t memory = 0;   // TankAnalysis::memory_limit
  // Hold blas_thread_count_mutex() around the BLAS calls: the analysis it serves raises the BLAS
  // thread count for its factorisation (TankAnalysis::factor_blas_threads).
  bool blas_count_lock = false;
};
// Returns empty at once when `cancel` is raised (null: never).
std::optional<CoarseModes> solve_coarse_modes(const TankProblem& problem, double fine_surface_size, int modes,
                                              const CoarseLimits& limits, const std::atomic<bool>* cancel = nullptr);

// The liquid of `c` without the body, about its own cg x_F (the fits and the error bars see it).
LiquidCoupling liquid_about_cg(LiquidCoupling c);
// The lowest wetted point of the analysis' tank straight below `cg` along up (heights above the bottom).
Eigen::Vector3d bottom_below(const TankAnalysis& a, const Eigen::Vector3d& cg);

// Axis of revolution when the tank is axisymmetric about the gravity direction (modes then have
// an azimuthal number), otherwise empty.
std::optional<RevolutionAxis> gravity_aligned_axis(const TankGeometry& geometry, const SurfacePlane& plane);

}  // namespace sloshfem
