#include "io/pipeline/pipeline_axisymmetric.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/meridian_fe.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/number_format.hpp"
#include "io/pipeline/memory_guard.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {
namespace {

// P2 eigenvalue error model of the graded Mesh_2 sections: the relative error of a mode of
// wavenumber k is about kMeridianErrorCoefficient (k h_s)^4 at free-surface edge length h_s
// (measured on the upright cylinder, benchmarks/axisymmetric.cpp sizing table).
constexpr double kMeridianErrorCoefficient = 1e-3;
// Bulk size: this fraction of the tank size, and a quarter of the liquid depth at most.
constexpr double kMeridianBulkFraction = 0.02;
// Wall turning across one wall edge at mesh.accuracy kReferenceAccuracy [rad]. Sizes and turning
// scale like accuracy^(1/4): P2 isoparametric errors go like h^4 and (h / radius of curvature)^4.
constexpr double kReferenceAccuracy = 1e-4;
constexpr double kWallTurning = 0.15;
// A filled cavity (no eigenvalue to aim at) is meshed as for this fraction of mesh.accuracy: its
// I_l then comes out within about 1e-3 mesh.accuracy on (a, a, c) ellipsoids of c/a = 0.3 to 2.5
// (benchmarks/axisymmetric.cpp ellipsoid table), in well under a second.
constexpr double kFilledAccuracyFraction = 0.1;
// Picture mesh: this many edges across the tank size, between these numbers of angles.
constexpr double kDisplayEdges = 30.0;
constexpr int kMinSectors = 16, kMaxSectors = 48;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void report(const ProgressFunction& progress, const std::string& stage, double fraction) {
  if (progress) progress(stage, fraction);
}

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

// Graded sizing of the meridian mesh: surface size for the relative eigenvalue error
// mesh.accuracy on the first kAccuracyModes 3-D modes, as on the 3-D path (fem/mesh_sizing.hpp)
// with the meridian error model; mesh.size / mesh.surface_size of the tank file, when given, are
// upper bounds (a size written for a 3-D mesh never makes the meridian one less accurate). The
// wall edges turn by at most kWallTurning at the reference accuracy; a filled cavity has a
// uniform bulk size following mesh.accuracy.
MeridianMeshOptions meridian_options(const TankAnalysis& a) {
  const MeshOptions& options = a.problem.mesh;
  const double depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  const double scale = std::pow(options.accuracy / kReferenceAccuracy, 0.25);
  MeridianMeshOptions m;
  double bulk = std::min(kMeridianBulkFraction * a.geometry->size_scale(), 0.25 * depth);
  m.wall_turning = kWallTurning * scale;
  if (!a.has_free_surface) {
    const double filled = std::pow(kFilledAccuracyFraction, 0.25);
    bulk *= scale * filled;
    m.wall_turning *= filled;
  }
  if (options.size > 0) bulk = std::min(bulk, options.size);
  if (!a.has_free_surface) {
    m.grading = DepthGrading{bulk, bulk, 1.0, 1.0};
    return m;
  }
  const SectionProperties section = free_surface_section(*a.geometry, a.plane);
  const double perimeter = 2.0 * std::sqrt(std::numbers::pi * section.area);
  m.grading = depth_grading(kAccuracyModes, section.area, perimeter, bulk, 0.0);
  const double kh = std::pow(options.accuracy / (2.0 * kMeridianErrorCoefficient), 0.25);
  m.grading.surface_size = std::min(bulk, kh / m.grading.k_max);
  if (options.surface_size > 0) m.grading.surface_size = std::min(m.grading.surface_size, options.surface_size);
  return m;
}

// The same mesh family with every length (and the wall turning) times `factor`.
MeridianMeshOptions scaled(MeridianMeshOptions m, double factor) {
  m.grading.surface_size *= factor;
  m.grading.bulk_size *= factor;
  m.wall_turning *= factor;
  return m;
}

}  // namespace

std::string axisymmetric_refusal(const TankGeometry& geometry, const SurfacePlane& plane, const std::string& source_file) {
  if (!geometry.axisymmetric()) return "the tank is not a body of revolution";
  const Eigen::Vector3d axis = geometry.axis_direction().normalized();
  if (std::abs(std::abs(axis.dot(plane.up)) - 1.0) > 1e-12)
    return "the tank axis " + vector_text(axis) + " is not parallel to the apparent gravity " +
           vector_text(-plane.up) + " (within 1e-12)";
  const MeridianFrame frame = meridian_frame(geometry, plane.up);
  const double h = frame.origin.dot(frame.up);
  const double lo = geometry.support_min(plane.up) - h, hi = std::min(geometry.support_max(plane.up), plane.offset) - h;
  constexpr int kProbes = 64;
  try {
    for (int k = 1; k < kProbes; ++k) meridian_wall_radius(geometry, frame, lo + (hi - lo) * k / kProbes, source_file);
  } catch (const InputError&) {
    return "the meridian section is not bounded by one wall radius per height";
  }
  return {};
}

bool use_axisymmetric_method(TankAnalysis& a) {
  a.method = "3d";
  if (a.problem.method == AnalysisMethod::three_d) {
    a.method_reason = "analysis.method 3d asked for";
    return false;
  }
  const std::string reason = a.problem.internals.empty()
                           ? axisymmetric_refusal(*a.geometry, a.plane, a.problem.source_file)
                           : "the tank has internals (the meridian path meshes the bare tank)";
  if (!reason.empty()) {
    if (a.problem.method == AnalysisMethod::axisymmetric)
      throw InputError(a.problem.source_file + ": analysis.method: axisymmetric does not apply: " + reason +
                       " (expected auto or 3d for this tank)");
    a.method_reason = "auto: " + reason;
    return false;
  }
  a.method = "axisymmetric";
  a.method_reason = a.problem.method == AnalysisMethod::axisymmetric
                        ? "analysis.method axisymmetric asked for"
                        : "auto: a body of revolution with its axis along the apparent gravity";
  return true;
}

// Triangles of the meridian mesh by the sizing law: the half-section's width R(z) times dz over the
// area sqrt(3)/4 h(d)^2 of a triangle of edge h at depth d, summed over kEstimateSlices heights. The
// wall's curvature refinement is left out, so this is a lower bound on curved walls.
// Mesh_2's triangles under a size bound h are smaller than equilateral ones of edge h: 2.17 times
// as many on the cylinder's uniform sections (--size 0.01 and 0.005).
constexpr double kMesh2TriangleDensity = 2.2;

double estimated_meridian_triangles(const TankAnalysis& a, const MeridianFrame& frame,
                                    const MeridianMeshOptions& options) {
  constexpr int kEstimateSlices = 256;
  const double h0 = frame.origin.dot(frame.up);
  const double bottom = a.geometry->support_min(a.plane.up) - h0;
  const double top = std::min(a.geometry->support_max(a.plane.up), a.plane.offset) - h0;
  const double surface = a.plane.offset - h0;
  const double dz = (top - bottom) / kEstimateSlices;
  double triangles = 0.0;
  for (int k = 0; k < kEstimateSlices; ++k) {
    const double z = bottom + (k + 0.5) * dz;
    const double width = meridian_wall_radius(*a.geometry, frame, z, a.problem.source_file);
    const double h = a.has_free_surface ? graded_size(options.grading, std::max(0.0, surface - z))
                                        : options.grading.bulk_size;
    triangles += width * dz / (std::sqrt(3.0) / 4.0 * h * h);
  }
  return kMesh2TriangleDensity * triangles;
}

// Peak resident memory of a meridian analysis of that many fine triangles, its two coarser
// estimate meshes and the picture mesh included: 48 MB at 12,371 triangles, 177 MB at 50,205 and
// 608 MB at 200,554 (cylinder.yaml, --size 0.02 / 0.01 / 0.005), about 3 kB per triangle.
double predicted_meridian_peak_bytes(double triangles) { return 30e6 + 3.2e3 * triangles; }

// InputError before meshing when the meridian mesh would not fit in memory (the 3-D guard of
// io/pipeline/pipeline.cpp, for the section).
void check_meridian_memory(const TankAnalysis& a, const MeridianFrame& frame, const MeridianMeshOptions& options) {
  const double limit = double(a.memory_limit > 0 ? a.memory_limit : available_memory_bytes());
  const double triangles = estimated_meridian_triangles(a, frame, options);
  const double peak = predicted_meridian_peak_bytes(triangles);
  if (peak <= limit) return;
  const MeshOptions& mesh = a.problem.mesh;
  const std::string field = mesh.size > 0           ? "mesh.size: " + format_number(mesh.size)
                            : mesh.surface_size > 0 ? "mesh.surface_size: " + format_number(mesh.surface_size)
                                                    : "mesh.accuracy: " + format_number(mesh.accuracy);
  char count[64];
  std::snprintf(count, sizeof count, "%.3g", triangles);
  throw InputError(a.problem.source_file + ": " + field + " needs about " + count +
                   " meridian triangles and " + format_bytes(peak) + " of memory before meshing, more than the " +
                   format_bytes(limit) + (a.memory_limit > 0 ? " of --max-memory" : " available") +
                   " (expected a coarser mesh setting)");
}

void run_meridian_mesh_stage(TankAnalysis& a, const ProgressFunction& progress) {
  const auto start = std::chrono::steady_clock::now();
  report(progress, "meshing: meridian section (Mesh_2)", 0.0);
  a.has_free_surface = a.plane.offset < a.geometry->support_max(a.plane.up);
  auto m = std::make_shared<MeridianAnalysis>();
  const MeridianFrame frame = meridian_frame(*a.geometry, a.plane.up);
  const MeridianMeshOptions options = meridian_options(a);
  check_meridian_memory(a, frame, options);
  const std::string& file = a.problem.source_file;
  m->mesh = mesh_meridian(*a.geometry, frame, a.plane, a.has_free_surface, options, file);
  if (a.has_free_surface) {
    m->coarse = mesh_meridian(*a.geometry, frame, a.plane, true, scaled(options, 2.0), file);
    m->coarsest = mesh_meridian(*a.geometry, frame, a.plane, true, scaled(options, 4.0), file);
  }
  MeshingSummary& s = a.mesh_summary;
  s.surface_size = m->mesh.surface_size;
  s.bulk_size = m->mesh.bulk_size;
  if (a.picture_mesh) {
    report(progress, "meshing: revolved picture mesh", 0.6);
    const double h = a.geometry->size_scale() / kDisplayEdges;
    m->display = mesh_meridian(*a.geometry, frame, a.plane, a.has_free_surface, {DepthGrading{h, h, 1.0, 1.0}}, file);
    const double radius = m->display.nodes.col(0).maxCoeff();
    m->sectors = std::clamp(int(std::ceil(2 * std::numbers::pi * radius / h)), kMinSectors, kMaxSectors);
    m->revolved = revolve_meridian_mesh(m->display, a.plane, m->sectors);
    a.mesh = m->revolved.mesh;
    s.tetrahedra = int(a.mesh.tetrahedra.rows());
    s.vertices = int(a.mesh.vertices.rows());
    s.boundary_facets = int(a.mesh.facets.rows());
    s.free_surface_facets = int((a.mesh.facet_tags.array() == int(BoundaryTag::free_surface)).count());
    std::tie(s.min_dihedral_deg, s.max_dihedral_deg) = dihedral_angle_range(a.mesh);
  }
  s.connected_components = s.boundary_components = 1;
  a.problem.mesh.surface_size = s.surface_size;
  a.meridian = m;
  s.seconds = seconds_since(start);
  a.timings["mesh"] = s.seconds;
}

void run_meridian_fe_stage(TankAnalysis& a, const ProgressFunction& progress) {
  if (!a.picture_mesh) return;
  const auto start = std::chrono::steady_clock::now();
  report(progress, "picture space (P1 on the revolved mesh)", 0.0);
  a.space = build_fe_space(a.mesh, 1, nullptr);
  a.M_G = free_surface_mass_restricted(a.space);
  a.timings["assembly"] = seconds_since(start);
}

namespace {

bool has_family(const MeridianModes& modes, int m, int radial) {
  for (Eigen::Index k = 0; k < modes.m.size(); ++k)
    if (modes.m[k] == m && modes.radial_index[k] == radial) return true;
  return false;
}

bool covers(const MeridianModes& coarse, const MeridianModes& fine) {
  for (Eigen::Index k = 0; k < fine.m.size(); ++k)
    if (!has_family(coarse, fine.m[k], fine.radial_index[k])) return false;
  return true;
}

// Modes of a coarser mesh with a partner for every (m, radial index) family of `fine`. The coarse
// mesh orders its modes differently near the end of the list (its high modes are the least
// accurate), so the count grows until every family is there or the mesh holds no more.
MeridianModes covering_modes(const MeridianMesh& coarse, const MeridianModeOptions& fine_options,
                             const MeridianModes& fine) {
  MeridianModeOptions options = fine_options;
  options.count = fine_options.count + 6;
  MeridianModes modes = solve_meridian_modes(coarse, options);
  while (!covers(modes, fine) && options.count < 4 * fine_options.count + 6) {
    options.count *= 2;
    try {
      modes = solve_meridian_modes(coarse, options);
    } catch (const NumericalError&) {
      break;  // the coarse mesh holds fewer modes: check_estimates_cover names the limit
    }
  }
  return modes;
}

// Every mode carries an error estimate: a family the coarser meshes cannot resolve at all means
// more modes than this mesh can vouch for.
void check_estimates_cover(const TankProblem& problem, const MeridianModes& fine, const Eigen::VectorXd& estimate) {
  int covered = 0;
  for (Eigen::Index k = 0; k < estimate.size() && std::isfinite(estimate[k]); ++k) covered += fine.m[k] == 0 ? 1 : 2;
  if (covered >= three_d_mode_count(fine)) return;
  throw InputError(modes_blame(problem) + std::to_string(problem.modes) +
                   " modes: the error estimate's coarser meridian mesh resolves only the first " +
                   std::to_string(covered) + " (expected at most " + std::to_string(covered) +
                   " modes for this mesh, or a tighter mesh.accuracy)");
}

}  // namespace

void run_meridian_modes_stage(TankAnalysis& a, const ProgressFunction& progress) {
  const auto start = std::chrono::steady_clock::now();
  MeridianAnalysis& m = *a.meridian;
  MeridianModeOptions options;
  options.count = a.problem.modes;
  report(progress, "meridian eigen-solves by azimuthal number", 0.0);
  m.modes = solve_meridian_modes(m.mesh, options);
  report(progress, "meridian eigen-solves on the coarser meshes (error estimate)", 0.5);
  m.coarse_modes = covering_modes(m.coarse, options, m.modes);
  m.coarsest_modes = covering_modes(m.coarsest, options, m.modes);
  const Eigen::VectorXd estimate = meridian_error_estimate(m.modes, m.coarse_modes, &m.coarsest_modes);
  check_estimates_cover(a.problem, m.modes, estimate);
  const double rho = a.problem.density, g = a.problem.gravity.norm();
  m.expansion = expand_meridian_modes(m.modes, m.mesh, rho, g);
  const MeridianModeExpansion& e = m.expansion;
  const Eigen::Index N = e.modes.lambda.size();
  a.lambda_error_estimate = estimate(e.meridian_index);
  a.modes = e.modes;
  a.quantities = e.quantities;
  if (a.picture_mesh) {
    report(progress, "mode shapes on the revolved mesh", 0.8);
    const Eigen::MatrixXd values = evaluate_meridian_fields(m.mesh, m.modes.u, m.revolved.meridian_point);
    a.modes.potential.resize(values.rows(), N);
    for (Eigen::Index n = 0; n < N; ++n) {
      const double mt = e.modes.azimuthal->m[n];
      const Eigen::ArrayXd angle = mt * m.revolved.theta.array();
      const Eigen::ArrayXd factor = e.sine[n] ? Eigen::ArrayXd(angle.sin()) : Eigen::ArrayXd(angle.cos());
      a.modes.potential.col(n) = e.amplitude[n] * values.col(e.meridian_index[n]).array() * factor;
    }
    a.modes.zeta = a.modes.potential(a.space.surface_nodes, Eigen::all);
  }
  SloshModeSummary& s = a.modes_summary;
  s.method_used = SloshModeOptions::Method::shift_invert;
  s.dofs = int(m.mesh.nodes.rows());
  s.surface_dofs = int(m.mesh.surface_nodes.size());
  s.modes = int(N);
  s.degenerate_groups = int((m.modes.m.array() > 0).count());
  s.max_relative_residual = m.modes.max_relative_residual;
  s.operator_applications = m.modes.operator_applications;
  s.total_seconds = s.eigen_seconds = seconds_since(start);
  for (Eigen::Index n = 0; n < N; ++n)
    if (!std::isfinite(a.quantities.lambda[n]) || !(a.quantities.lambda[n] > 0))
      throw NumericalError("sloshing mode " + std::to_string(n + 1) + " has a non-positive or non-finite eigenvalue");
  a.timings["modes"] = seconds_since(start);
}

void run_meridian_coupling_stage(TankAnalysis& a, const ProgressFunction& progress) {
  const auto start = std::chrono::steady_clock::now();
  MeridianAnalysis& m = *a.meridian;
  report(progress, "Stokes-Zhukovsky (m = 1 meridian solves)", 0.0);
  const Eigen::Vector4d mom = meridian_moments(m.mesh);
  const Eigen::Vector3d xi = a.problem.body ? a.problem.body->cg : m.mesh.frame.point(0.0, 0.0, mom[1] / mom[0]);
  m.stokes_zhukovsky = meridian_stokes_zhukovsky(m.mesh, a.problem.density, xi);
  a.stokes_zhukovsky = m.stokes_zhukovsky.sz;
  a.coupling = meridian_liquid_coupling(m.stokes_zhukovsky, m.modes, m.expansion, m.mesh, a.problem.gravity.norm(),
                                        a.problem.body);
  a.timings["stokes_zhukovsky"] = seconds_since(start);
}

}  // namespace sloshfem
