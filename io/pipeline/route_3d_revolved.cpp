#include "io/pipeline/route_3d_revolved.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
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
// m = 3 and 4 modes at 12 and 16 (benchmarks/revolved_modes.cpp), on sections for 10 times the
// request. On the sections sized by size_revolved_section (surface sizes up to 0.23 R at 1e-4) the
// m = 4 modes of the rings 0.5 R deep read 4.7e-5 (0.1 R wide) and 6.8e-5 (0.3 R wide) at 23
// sectors, the part of the error that mixes the section's size with the sectors'
// (build/bin/singular_edges); the largest, rounded up.
constexpr double kRevolvedAzimuthalError = 7.5e-5;
constexpr int kMinRevolvedSectors = 8;
// The section's share of mesh.accuracy (the sectors take half, revolved_sectors): the section is
// found for its error, measured on the section alone (size_revolved_section). The meridian options
// behind the scale are those of mesh.accuracy, at most kLargestMeridianAccuracy.
constexpr double kSectionShare = 1.0 / 3.0, kLargestMeridianAccuracy = 1e-2;
// The section's part of each mode's error is measured: the section's own meridian modes against
// the meridian route's run on the tank at kReferenceShare of the request (not below
// kFinestReferenceAccuracy), whose own estimate must be trusted. A Richardson estimate on the
// section was tried and dropped: Mesh_2's sections at nearby scales are not similar, and the
// observed orders of one mode scattered from 2.4 to 8.5 between scales 1.9 and 3.3 (bundled
// baffled cylinder at 1e-3).
constexpr double kReferenceShare = 1e-3, kFinestReferenceAccuracy = 1e-10;
// The sectors' part: the P3 interpolation in theta errs like dtheta^6 asymptotically, but the
// largest m of a request sits at m dtheta of 1 to 1.7 (revolved_sectors at 1e-4 to 1e-3), and the
// partner's at 1.5 times that: there the error fell at orders 5.0 to 5.3 (ring baffle, m = 4, 12 to
// 24 sectors) and 3.5 (the bundled baffled cylinder's m = 4 modes between 11 and 16 sectors, at
// 1e-3). Order 4.5 keeps the estimate within 0.62 to 1.95 of the error over orders 3.5 to 6 at the
// partner's ratio 1.45.
constexpr double kSectorErrorOrder = 4.5;
constexpr double kMaxScaleStep = 4.0;  // the section's scale from its probe: at most this far from 1
// The estimate's partner: this many times fewer sectors (about; the ratio is the rounded one's),
// with the section as many times coarser.
constexpr double kRevolvedCoarsening = 1.5;
constexpr double kRevolvedNodesPerTetrahedron = 4.7;
constexpr int kPartnerExtraModes = 6;  // as the CGAL partner: group completion and a margin

// The coaxial analysis whose meridian mesh is revolved: the problem on its coaxial domain.
TankAnalysis meridian_analysis(const TankProblem& problem, bool has_free_surface) {
  TankAnalysis m;
  m.problem = problem;
  m.problem.mesh.accuracy = std::min(problem.mesh.accuracy, kLargestMeridianAccuracy);
  m.geometry = tank_geometry(problem);
  m.plane = tank_free_surface(problem, *m.geometry);
  m.has_free_surface = has_free_surface;
  return m;
}

// Eigenvalues (with groups and azimuthal numbers) of the revolved space, through the pinned factor.
CoarseModes revolved_modes(const TankAnalysis& m, const SurfacePlane& plane, double scale, int sectors, int modes,
                           bool blas_lock, const std::atomic<bool>* cancel) {
  const MeridianMesh meridian = scaled_meridian_mesh(m, 3, scale);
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

// How many leading meridian modes make up the first `modes` 3-D modes (m >= 1 counted twice).
Eigen::Index covering(const Eigen::VectorXi& m, int modes) {
  Eigen::Index k = 0;
  for (int count = 0; k < m.size() && count < modes; ++k) count += m[k] == 0 ? 1 : 2;
  return k;
}

}  // namespace

std::optional<TankAnalysis> meridian_reference(const TankProblem& problem, int modes) {
  try {
    TankAnalysis r;
    r.problem = problem;
    r.problem.method = AnalysisMethod::axisymmetric;
    r.problem.mesh.order = 0;
    r.problem.mesh.accuracy = std::max(kReferenceShare * problem.mesh.accuracy, kFinestReferenceAccuracy);
    r.problem.modes = modes + kPartnerExtraModes;
    r.picture_mesh = false;
    r.estimate_errors = true;
    run_analysis(r, Stage::modes);
    return r;
  } catch (const Cancelled&) {
    throw;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

namespace {

// The meridian route's modes (P3) on the revolved route's section at `scale`, enough for `modes` 3-D modes.
MeridianModes section_modes(const TankAnalysis& m, double scale, int modes) {
  MeridianModeOptions options;
  options.count = modes;
  return solve_meridian_modes(scaled_meridian_mesh(m, 3, scale), options);
}

// Index in `other` of each mode of `like` by azimuthal number and radial index (-1 where `other`
// lacks one): the ranks across azimuthal numbers may differ between sections.
std::vector<Eigen::Index> matching_modes(const Eigen::VectorXi& m, const Eigen::VectorXi& radial, const MeridianModes& other) {
  std::vector<Eigen::Index> out(std::size_t(m.size()), -1);
  for (Eigen::Index k = 0; k < m.size(); ++k)
    for (Eigen::Index j = 0; j < other.lambda.size(); ++j)
      if (other.m[j] == m[k] && other.radial_index[j] == radial[k]) out[std::size_t(k)] = j;
  return out;
}

// The section at `scale` against the reference (the reference's modes, their errors and trust).
RevolvedSection measure_section(const TankAnalysis& m, const MeridianModes& reference, const MeridianErrorEstimate& ref_error,
                                int modes, double scale, double ratio) {
  const MeridianModes fine = section_modes(m, scale, modes + kPartnerExtraModes);
  RevolvedSection s;
  s.scale = scale;
  s.ratio = ratio;
  s.m = fine.m;
  s.radial = fine.radial_index;
  s.fine = fine.lambda;
  s.covered = covering(s.m, modes);
  const Eigen::Index K = s.fine.size();
  s.reference.setConstant(K, std::numeric_limits<double>::quiet_NaN());
  s.estimate = s.reference;
  s.reference_trusted = true;
  const std::vector<Eigen::Index> match = matching_modes(s.m, s.radial, reference);
  for (Eigen::Index k = 0; k < K; ++k) {
    const Eigen::Index j = match[std::size_t(k)];
    const bool ok = j >= 0 && ref_error.trusted.size() > std::size_t(j) && ref_error.trusted[std::size_t(j)] &&
                    std::isfinite(ref_error.relative_error[j]);
    if (k < s.covered && !ok) s.reference_trusted = false;
    if (j < 0) continue;
    s.reference[k] = reference.lambda[j];
    s.estimate[k] = std::abs(s.fine[k] / reference.lambda[j] - 1.0);
  }
  return s;
}

}  // namespace

RevolvedSection size_revolved_section(const TankAnalysis& m, const MeridianModes& reference,
                                      const MeridianErrorEstimate& reference_error, int modes, double ratio,
                                      double target) {
  // The probe's error at scale 1 gives the first scale tried (errors go like scale^6 where they
  // are a power law); each miss steps down by sqrt(ratio), the first scale within the target stays.
  const RevolvedSection probe = measure_section(m, reference, reference_error, modes, 1.0, ratio);
  const double worst = probe.worst_estimate();
  double scale = worst > 0.0 ? std::pow(target / worst, 1.0 / 6.0) : kMaxScaleStep;
  scale = std::clamp(scale, 1.0 / kMaxScaleStep, kMaxScaleStep);
  constexpr int kSteps = 12;
  RevolvedSection s = probe;
  for (int step = 0; step < kSteps; ++step, scale /= std::sqrt(ratio)) {
    if (scale == 1.0) break;
    s = measure_section(m, reference, reference_error, modes, scale, ratio);
    if (s.worst_estimate() <= target) break;
  }
  if (!(s.worst_estimate() <= target) && probe.worst_estimate() <= target) s = probe;
  // The partner's section, for the shift its coarser section makes.
  const MeridianModes coarse = section_modes(m, s.scale * s.ratio, modes + kPartnerExtraModes);
  const std::vector<Eigen::Index> match = matching_modes(s.m, s.radial, coarse);
  s.coarse.setConstant(s.fine.size(), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index k = 0; k < s.fine.size(); ++k)
    if (match[std::size_t(k)] >= 0) s.coarse[k] = coarse.lambda[match[std::size_t(k)]];
  return s;
}

int revolved_partner_sectors(int sectors) { return std::max(3, int(std::lround(sectors / kRevolvedCoarsening))); }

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
  // The meridian reference gives m_max (a baffle reorders the modes: ring 0.05:0.1's tenth mode
  // is m = 5, where the bare free surface's rule says 4) and the section's errors.
  const std::optional<TankAnalysis> reference = meridian_reference(a.problem, modes);
  int m_max = 0;
  if (reference) {
    const MeridianModes& r = reference->meridian->modes;
    for (Eigen::Index k = 0; k < covering(r.m, modes); ++k) m_max = std::max(m_max, int(r.m[k]));
  }
  if (m_max == 0) m_max = revolved_max_azimuthal_number(*m.geometry, m.plane, modes);
  a.revolved_sectors = revolved_sectors(a.problem.mesh.accuracy, m_max);
  const double ratio = double(a.revolved_sectors) / revolved_partner_sectors(a.revolved_sectors);
  std::shared_ptr<RevolvedSection> section;
  if (reference)
    section = std::make_shared<RevolvedSection>(size_revolved_section(m, reference->meridian->modes, reference->meridian->estimate,
                                                                      modes, ratio, kSectionShare * m.problem.mesh.accuracy));
  else
    section = std::make_shared<RevolvedSection>();  // scale 1, no reference: the estimate stays untrusted
  section->ratio = ratio;
  a.revolved_section = section;
  const MeridianMesh meridian = scaled_meridian_mesh(m, 3, section->scale);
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
  const int sectors = revolved_partner_sectors(a.revolved_sectors);
  const double scale = a.revolved_section->scale * a.revolved_section->ratio;
  const int modes = a.problem.modes + kPartnerExtraModes;
  a.coarse_modes = CoarseSolve([problem = a.problem, free = a.has_free_surface, sectors, scale, modes,
                                lock = a.factor_blas_threads > 1](const std::atomic<bool>* cancel) {
    std::optional<CoarseModes> out;
    try {
      const TankAnalysis m = meridian_analysis(problem, free);
      out = revolved_modes(m, m.plane, scale, sectors, modes, lock, cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception&) {
      out.reset();
    }
    return out;
  });
}

namespace {

// Per 3-D mode the section's part of its error and the partner's section shift, from the meridian
// mode of its azimuthal number (any, without a classification) nearest in eigenvalue.
void section_parts(const TankAnalysis& a, const RevolvedSection& s, Eigen::VectorXd& error, Eigen::VectorXd& shift,
                   bool& matched) {
  const Eigen::Index N = a.modes.lambda.size();
  error.setZero(N);
  shift.setZero(N);
  matched = true;
  for (Eigen::Index n = 0; n < N; ++n) {
    const int m = a.modes.azimuthal ? a.modes.azimuthal->m[n] : -1;
    Eigen::Index best = -1;
    for (Eigen::Index k = 0; k < s.fine.size(); ++k)
      if ((m < 0 || s.m[k] == m) && std::isfinite(s.coarse[k]) && std::isfinite(s.estimate[k]) &&
          (best < 0 || std::abs(s.fine[k] - a.modes.lambda[n]) < std::abs(s.fine[best] - a.modes.lambda[n])))
        best = k;
    if (best < 0) {
      matched = false;
      continue;
    }
    error[n] = s.estimate[best];
    shift[n] = (s.coarse[best] - s.fine[best]) / s.fine[best];
  }
}

}  // namespace

void estimate_revolved_errors(TankAnalysis& a) {
  std::optional<CoarseModes> coarse = a.coarse_modes.valid() ? a.coarse_modes.get() : std::nullopt;
  if (!coarse || coarse->lambda.size() < a.modes.lambda.size() || !a.revolved_section)
    throw NumericalError("error estimate: the coarser revolved mesh of this liquid could not be solved");
  const RevolvedSection& s = *a.revolved_section;
  const int partner = revolved_partner_sectors(a.revolved_sectors);
  Eigen::VectorXd error, shift;
  bool matched = false;
  section_parts(a, s, error, shift, matched);
  a.lambda_error_order = kSectorErrorOrder;
  a.lambda_error_estimate = revolved_error_estimates(a.modes.lambda, a.modes.group, coarse->lambda, error, shift,
                                                     double(a.revolved_sectors) / partner, kSectorErrorOrder);
  const bool trusted = s.reference_trusted && matched;
  a.lambda_error_trusted.assign(std::size_t(a.modes.lambda.size()), trusted);
  char note[400];
  std::snprintf(note, sizeof note,
                "meridian section revolved over %d sectors: the section's part measured against the meridian path at "
                "%.0e (section scale %.3g, largest part %.2g), the sectors' part by Richardson against %d sectors at "
                "order %.1f%s",
                a.revolved_sectors, std::max(kReferenceShare * a.problem.mesh.accuracy, kFinestReferenceAccuracy),
                s.scale, s.worst_estimate(), partner, kSectorErrorOrder,
                trusted ? ""
                : matched ? "; not trusted: the meridian reference's own estimate is not trusted, or it failed"
                          : "; not trusted: a mode has no meridian mode of its azimuthal number");
  a.lambda_error_note = note;
  a.coarse = std::move(coarse);
}

}  // namespace sloshfem
