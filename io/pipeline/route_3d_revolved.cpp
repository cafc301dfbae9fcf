#include "io/pipeline/route_3d_revolved.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <numbers>

#include "fem/assembly.hpp"
#include "fem/cancellation.hpp"
#include "fem/errors.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/neumann.hpp"
#include "fem/ordering.hpp"
#include "fem/revolved_mesh.hpp"
#include "fem/stopwatch.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "modal/axisymmetric_modes.hpp"
#include "modal/error_estimate.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {
namespace {

// Relative eigenvalue error per (m dtheta)^6 of the P3 revolved mesh: 1.0e-5 to 1.2e-5 on the
// bundled baffled cylinder's m = 3 mode at 10 and 14 sectors, 1.2e-5 to 2.2e-5 on a ring baffle's
// m = 3 and 4 modes at 12 and 16 (benchmarks/revolved_modes.cpp); the largest, rounded up.
constexpr double kRevolvedAzimuthalError = 2.5e-5;
constexpr int kMinRevolvedSectors = 8;
// The meridian mesh for this many times mesh.accuracy: its share of the 3-D error came out about
// 1/100 of the meridian accuracy (1.1e-5 at 1e-3, 9e-7 at 1e-4 on a ring baffle), so a tenth of the
// request; at most kLargestMeridianAccuracy (the meridian's bulk size caps it there anyway).
constexpr double kMeridianAccuracyFactor = 10.0, kLargestMeridianAccuracy = 1e-2;
// The estimate's coarse partner: sectors and meridian sizes this many times coarser (about; the
// sectors are rounded and the ratio actually used is theirs).
constexpr double kRevolvedCoarsening = 1.5;
constexpr double kRevolvedNodesPerTetrahedron = 4.7;

// The coaxial analysis whose meridian mesh is revolved: the problem on its coaxial domain.
TankAnalysis meridian_analysis(const TankProblem& problem, bool has_free_surface) {
  TankAnalysis m;
  m.problem = problem;
  m.problem.mesh.accuracy = std::min(kMeridianAccuracyFactor * problem.mesh.accuracy, kLargestMeridianAccuracy);
  m.geometry = tank_geometry(problem);
  m.plane = tank_free_surface(problem, *m.geometry);
  m.has_free_surface = has_free_surface;
  return m;
}

// Eigenvalues (with groups and azimuthal numbers) of the revolved space, through the pinned factor.
CoarseModes revolved_modes(const TankAnalysis& m, const SurfacePlane& plane, double coarsening, int sectors, int modes,
                           bool blas_lock, const std::atomic<bool>* cancel) {
  const MeridianMesh meridian = scaled_meridian_mesh(m, 3, coarsening);
  check_cancelled(cancel, "coarse mesh");
  const RevolvedSpace r = revolved_fe_space(meridian, plane, sectors, 3);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(r.space), B = free_surface_mass(r.space);
  check_cancelled(cancel, "coarse assembly");
  SloshModeOptions options;
  options.count = modes;
  options.axisymmetric = gravity_aligned_axis(*m.geometry, plane);
  options.cancel = cancel;
  const Eigen::VectorXi order = vertex_graph_ordering(r.space);
  std::unique_lock<std::mutex> lock(blas_thread_count_mutex(), std::defer_lock);
  if (blas_lock) lock.lock();
  const NeumannSolver solver(r.space, A, order);
  const SloshModes s = solve_sloshing_modes(solver.factor(), A, B, r.space.surface_nodes, r.space.nodes, options);
  CoarseModes out;
  out.lambda = s.lambda;
  out.group = s.group;
  if (s.azimuthal) out.azimuthal = s.azimuthal->m;
  out.surface_size = meridian.surface_size;
  return out;
}

// Largest azimuthal number among the first `modes` 3-D modes (m >= 1 counted twice) of a coarse
// meridian solve (P2 at kAzimuthalProbeAccuracy): a baffle reorders the modes, so the bare free
// surface's m_max can be one short (ring 0.05:0.1, 10 modes: the tenth is m = 5, not 4). 0 when the
// solve fails (the caller falls back on revolved_max_azimuthal_number).
constexpr double kAzimuthalProbeAccuracy = 1e-3;
int meridian_max_azimuthal_number(const TankProblem& problem, int modes) {
  try {
    TankAnalysis probe;
    probe.problem = problem;
    probe.problem.method = AnalysisMethod::axisymmetric;
    probe.problem.mesh.order = 2;
    probe.problem.mesh.accuracy = kAzimuthalProbeAccuracy;
    probe.problem.modes = modes + 2;
    probe.picture_mesh = false;
    probe.estimate_errors = false;
    run_analysis(probe, Stage::modes);
    const MeridianModes& mm = probe.meridian->modes;
    int count = 0, m_max = 0;
    for (Eigen::Index k = 0; k < mm.lambda.size() && count < modes; ++k) {
      count += mm.m[k] == 0 ? 1 : 2;
      m_max = std::max(m_max, int(mm.m[k]));
    }
    return count >= modes ? m_max : 0;
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception&) {
    return 0;
  }
}

}  // namespace

int revolved_sectors(double accuracy, int max_azimuthal_number) {
  const double step = std::pow(0.5 * accuracy / kRevolvedAzimuthalError, 1.0 / 6.0);  // largest m dtheta
  const int sectors = int(std::ceil(2 * std::numbers::pi * std::max(max_azimuthal_number, 1) / step));
  return std::max(sectors, kMinRevolvedSectors);
}

int revolved_max_azimuthal_number(const TankGeometry& geometry, const SurfacePlane& plane, int modes) {
  const SectionProperties section = free_surface_section(geometry, plane);
  const double radius = std::sqrt(section.area / std::numbers::pi);
  const double k = weyl_wavenumber(modes, section.area, 2 * std::numbers::pi * radius);
  // First root of J_m': m + 0.8086 m^(1/3) + 0.0725 m^(-1/3) (within 2 % from m = 1).
  const auto root = [](int m) { return m + 0.8086165 * std::cbrt(m) + 0.07249 / std::cbrt(m); };
  int m = 1;
  while (root(m + 1) <= k * radius) ++m;
  return m;
}

void mesh_revolved(TankAnalysis& a, const std::function<void(const MeshEstimate&)>& check) {
  const auto start = std::chrono::steady_clock::now();
  a.has_free_surface = a.plane.offset < a.revolved_domain->support_max(a.plane.up);
  const TankAnalysis m = meridian_analysis(a.problem, a.has_free_surface);
  a.plane = m.plane;  // Gamma0 of the coaxial domain, which the meridian mesh has
  const int modes = std::max(a.problem.modes, 1);
  int m_max = meridian_max_azimuthal_number(a.problem, modes);
  if (m_max == 0) m_max = revolved_max_azimuthal_number(*m.geometry, m.plane, modes);
  a.revolved_sectors = revolved_sectors(a.problem.mesh.accuracy, m_max);
  const MeridianMesh meridian = scaled_meridian_mesh(m, 3, 1.0);
  // Counts before revolving: 3 tetrahedra per triangle and sector (fewer at the axis), 4.7 P3 nodes
  // per tetrahedron (4.66 to 4.68 measured on ring-baffled cylinders), and on Gamma0 the meridian's
  // surface nodes times 3 per sector (vertices and edge nodes; face nodes left out).
  MeshEstimate counts;
  counts.tetrahedra = 3.0 * double(meridian.triangles.rows()) * a.revolved_sectors;
  counts.dofs = kRevolvedNodesPerTetrahedron * counts.tetrahedra;
  counts.surface_dofs = 3.0 * double(meridian.surface_nodes.size()) * a.revolved_sectors;
  counts.surface_size = meridian.surface_size;
  counts.bulk_size = meridian.bulk_size;
  counts.thin_layer = true;  // the time model's fast-mesher rate: revolving takes no Mesh_3 time
  if (check) check(counts);
  RevolvedSpace r = revolved_fe_space(meridian, a.plane, a.revolved_sectors, 3);
  a.mesh = std::move(r.mesh);
  a.space = std::move(r.space);
  a.problem.mesh.order = 3;
  MeshingSummary& s = a.mesh_summary;
  s = MeshingSummary{};
  s.surface_size = meridian.surface_size;
  s.bulk_size = meridian.bulk_size;
  s.tetrahedra = int(a.mesh.tetrahedra.rows());
  s.vertices = int(a.mesh.vertices.rows());
  s.boundary_facets = int(a.mesh.facets.rows());
  s.free_surface_facets = int((a.mesh.facet_tags.array() == int(BoundaryTag::free_surface)).count());
  std::tie(s.min_dihedral_deg, s.max_dihedral_deg) = dihedral_angle_range(a.mesh);
  s.connected_components = s.boundary_components = 1;
  a.problem.mesh.surface_size = s.surface_size;
  a.problem.mesh.size = s.bulk_size;  // what results.json's input.mesh reports as the sizes used
  s.seconds = seconds_since(start);
  a.timings["mesh"] = s.seconds;
}

void start_revolved_coarse_modes(TankAnalysis& a) {
  const int sectors = std::max(3, int(std::lround(a.revolved_sectors / kRevolvedCoarsening)));
  const double ratio = double(a.revolved_sectors) / sectors;
  const int modes = a.problem.modes + 6;  // as the CGAL partner: group completion and a margin
  a.coarse_modes = CoarseSolve([problem = a.problem,
                                free = a.has_free_surface, sectors, ratio, modes,
                                lock = a.factor_blas_threads > 1](const std::atomic<bool>* cancel) {
    std::optional<CoarseModes> out;
    try {
      const TankAnalysis m = meridian_analysis(problem, free);
      out = revolved_modes(m, m.plane, ratio, sectors, modes, lock, cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception&) {
      out.reset();
    }
    return out;
  });
}

void estimate_revolved_errors(TankAnalysis& a) {
  std::optional<CoarseModes> coarse = a.coarse_modes.valid() ? a.coarse_modes.get() : std::nullopt;
  if (!coarse || coarse->lambda.size() < a.modes.lambda.size())
    throw NumericalError("error estimate: the coarser revolved mesh of this liquid could not be solved");
  const double ratio = coarse->surface_size / a.mesh_summary.surface_size;
  a.lambda_error_order = 6.0;
  a.lambda_error_estimate =
      richardson_error_estimates(a.modes.lambda, a.modes.group, coarse->lambda, ratio, a.lambda_error_order);
  // Not trusted: on a ring baffle (benchmarks/revolved_modes.cpp --ratio 1.5) this read 0.64 of the
  // error of the modes the sectors dominate but 0.03 of those the meridian section dominates (about
  // 1e-5 at a meridian accuracy of 1e-3, nearly the same on the coarser section): the part of the
  // error that does not follow the meridian sizes is not yet understood.
  a.lambda_error_trusted.assign(std::size_t(a.modes.lambda.size()), false);
  char note[300];
  std::snprintf(note, sizeof note,
                "meridian mesh revolved over %d sectors: Richardson against the revolved mesh %.3g times coarser in "
                "the meridian and in theta, order 6; not trusted: it reads 0.03 to 0.64 of the true errors on a "
                "ring baffle",
                a.revolved_sectors, ratio);
  a.lambda_error_note = note;
  a.coarse = std::move(coarse);
}

}  // namespace sloshfem
