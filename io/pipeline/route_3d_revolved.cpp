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
// m = 3 and 4 modes at 12 and 16 (benchmarks/revolved_modes.cpp); the largest, rounded up.
constexpr double kRevolvedAzimuthalError = 2.5e-5;
constexpr int kMinRevolvedSectors = 8;
// The sections's share of mesh.accuracy (the sectors take half, revolved_sectors): the section is
// found for its error, measured on the section alone (size_revolved_section). The meridian options
// behind the scale are those of mesh.accuracy, at most kLargestMeridianAccuracy.
constexpr double kSectionShare = 1.0 / 3.0, kLargestMeridianAccuracy = 1e-2;
// Section estimates: Richardson at each mode's observed order from the three sections (Roache's
// three-mesh practice): the sizes that are cheap enough for the request sit where the rims' graded
// zones are still coarse, and the orders come out between 3 and 8 (bundled baffled cylinder at
// 1e-3: 3.2 to 7.6), not at 2p = 6. Outside [kMinSectionOrder, kMaxSectionOrder] the shifts are no
// power law and the section is refined. A mode whose shift is below kNegligibleSectionShare of the
// section's target gets order 2p = 6 unchecked.
constexpr double kSectionOrder = 6.0, kMinSectionOrder = 3.0, kMaxSectionOrder = 8.0, kNegligibleSectionShare = 1e-2;
// The sectors' part: the P3 interpolation in theta errs like dtheta^6 asymptotically, but the
// largest m of a request sits at m dtheta of 1 to 1.7 (revolved_sectors at 1e-4 to 1e-3), where the
// error fell at orders 5.0 to 5.3 (ring baffle, m = 4, 12 to 24 sectors) and 4.2 (the bundled baffled
// cylinder's m = 4 and 5 modes at 19 and 13 sectors). Order 5 keeps the estimate within 0.68 to
// 1.58 of the error over orders 4.2 to 6 at the ratio 1.5.
constexpr double kSectorErrorOrder = 5.0;
constexpr double kMaxScaleStep = 4.0;  // the section's scale from its probe: at most this far from 1
constexpr double kTargetSlack = 1.25;  // a section whose estimate is within this of its target is kept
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

// The meridian route's modes (P3) on the revolved route's section at `scale`, enough for `modes` 3-D modes.
MeridianModes section_modes(const TankAnalysis& m, double scale, int modes) {
  MeridianModeOptions options;
  options.count = modes;
  return solve_meridian_modes(scaled_meridian_mesh(m, 3, scale), options);
}

// Eigenvalues of `other` in the order of `like`'s modes, matched by azimuthal number and radial
// index (NaN where `other` lacks one): the ranks across azimuthal numbers may differ between sections.
Eigen::VectorXd matched_eigenvalues(const MeridianModes& like, const MeridianModes& other) {
  Eigen::VectorXd out = Eigen::VectorXd::Constant(like.lambda.size(), std::numeric_limits<double>::quiet_NaN());
  for (Eigen::Index k = 0; k < like.lambda.size(); ++k)
    for (Eigen::Index j = 0; j < other.lambda.size(); ++j)
      if (other.m[j] == like.m[k] && other.radial_index[j] == like.radial_index[k]) out[k] = other.lambda[j];
  return out;
}

// The section at `scale` with its partner `ratio` times coarser and the section as many times finer.
// How many leading meridian modes make up the first `modes` 3-D modes (m >= 1 counted twice).
Eigen::Index covering(const Eigen::VectorXi& m, int modes) {
  Eigen::Index k = 0;
  for (int count = 0; k < m.size() && count < modes; ++k) count += m[k] == 0 ? 1 : 2;
  return k;
}

RevolvedSection evaluate_section(const TankAnalysis& m, int modes, double scale, double ratio, double target) {
  const MeridianModes fine = section_modes(m, scale, modes + kPartnerExtraModes);
  RevolvedSection s;
  s.scale = scale;
  s.ratio = ratio;
  s.m = fine.m;
  s.fine = fine.lambda;
  s.coarse = matched_eigenvalues(fine, section_modes(m, scale * ratio, modes + kPartnerExtraModes));
  s.finer = matched_eigenvalues(fine, section_modes(m, scale / ratio, modes + kPartnerExtraModes));
  s.covered = covering(s.m, modes);
  const Eigen::Index K = s.fine.size();
  s.estimate.resize(K);
  s.observed_order.setConstant(K, std::numeric_limits<double>::quiet_NaN());
  s.asymptotic = true;
  for (Eigen::Index k = 0; k < K; ++k) {
    const double shift = (s.coarse[k] - s.fine[k]) / s.fine[k];
    s.estimate[k] = std::abs(shift) / (std::pow(ratio, kSectionOrder) - 1.0);
    if (!std::isfinite(s.estimate[k]) || !std::isfinite(s.finer[k])) {
      s.asymptotic = s.asymptotic && k >= s.covered;
      continue;
    }
    if (s.estimate[k] < kNegligibleSectionShare * target) continue;
    const double p = std::log((s.coarse[k] - s.fine[k]) / (s.fine[k] - s.finer[k])) / std::log(ratio);
    s.observed_order[k] = p;
    if (!(p >= kMinSectionOrder && p <= kMaxSectionOrder)) {
      s.asymptotic = s.asymptotic && k >= s.covered;
      continue;
    }
    s.estimate[k] = std::abs(shift) / (std::pow(ratio, p) - 1.0);
  }
  return s;
}

}  // namespace

RevolvedSection size_revolved_section(const TankAnalysis& m, int modes, double ratio, double target) {
  const MeridianModes probe = section_modes(m, 1.0, modes);
  const Eigen::VectorXd coarse = matched_eigenvalues(probe, section_modes(m, ratio, modes));
  double worst = 0.0;
  for (Eigen::Index k = 0; k < covering(probe.m, modes); ++k)
    if (std::isfinite(coarse[k])) worst = std::max(worst, std::abs(coarse[k] / probe.lambda[k] - 1.0));
  worst /= std::pow(ratio, kSectionOrder) - 1.0;
  double scale = worst > 0.0 ? std::pow(target / worst, 1.0 / kSectionOrder) : kMaxScaleStep;
  scale = std::clamp(scale, 1.0 / kMaxScaleStep, kMaxScaleStep);
  constexpr int kRetries = 6;  // down to ratio^-3 of the probe's scale, by half steps
  RevolvedSection s;
  for (int attempt = 0;; ++attempt, scale /= std::sqrt(ratio)) {
    s = evaluate_section(m, modes, scale, ratio, target);
    if ((s.asymptotic && s.worst_estimate() <= kTargetSlack * target) || attempt == kRetries) break;
  }
  // The probe's order 6 undershoots where the orders are lower: one step to the target at the
  // smallest observed order, kept where it stays a power law within the target.
  double order = kSectionOrder;
  for (Eigen::Index k = 0; k < s.covered; ++k)
    if (std::isfinite(s.observed_order[k])) order = std::min(order, s.observed_order[k]);
  if (!s.asymptotic || !(s.worst_estimate() > 0.0) || s.worst_estimate() > 0.5 * target) return s;
  const double step = std::min(kMaxScaleStep, std::pow(target / s.worst_estimate(), 1.0 / order));
  RevolvedSection larger = evaluate_section(m, modes, s.scale * step, ratio, target);
  return larger.asymptotic && larger.worst_estimate() <= kTargetSlack * target ? larger : s;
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
  int m_max = meridian_max_azimuthal_number(a.problem, modes);
  if (m_max == 0) m_max = revolved_max_azimuthal_number(*m.geometry, m.plane, modes);
  a.revolved_sectors = revolved_sectors(a.problem.mesh.accuracy, m_max);
  const double ratio = double(a.revolved_sectors) / revolved_partner_sectors(a.revolved_sectors);
  auto section = std::make_shared<RevolvedSection>(
      size_revolved_section(m, modes, ratio, kSectionShare * m.problem.mesh.accuracy));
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
      if ((m < 0 || s.m[k] == m) && std::isfinite(s.coarse[k]) &&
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
  a.lambda_error_order = kSectionOrder;
  a.lambda_error_estimate = revolved_error_estimates(a.modes.lambda, a.modes.group, coarse->lambda, error, shift,
                                                     double(a.revolved_sectors) / partner, kSectorErrorOrder);
  const bool trusted = s.asymptotic && matched;
  a.lambda_error_trusted.assign(std::size_t(a.modes.lambda.size()), trusted);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double p : s.observed_order)
    if (std::isfinite(p)) lo = std::min(lo, p), hi = std::max(hi, p);
  char orders[80] = "all shifts negligible";
  if (hi >= lo) std::snprintf(orders, sizeof orders, "observed orders %.2f to %.2f", lo, hi);
  char note[400];
  std::snprintf(note, sizeof note,
                "meridian section revolved over %d sectors: the section's part by Richardson at order 6 on the section "
                "alone (scale %.3g, ratio %.3g, %s), the sectors' part against %d sectors at order %.1f%s",
                a.revolved_sectors, s.scale, s.ratio, orders, partner, kSectorErrorOrder,
                trusted ? "" : matched ? "; not trusted: the section's observed order is outside [3, 8]"
                                       : "; not trusted: a mode has no meridian mode of its azimuthal number");
  a.lambda_error_note = note;
  a.coarse = std::move(coarse);
}

}  // namespace sloshfem
