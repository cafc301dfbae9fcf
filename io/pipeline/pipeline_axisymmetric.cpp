#include "io/pipeline/pipeline_axisymmetric.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "fem/assembly.hpp"
#include "fem/liquid_domain.hpp"
#include "fem/errors.hpp"
#include "fem/meridian_fe.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/stopwatch.hpp"
#include "fem/meridian_viscous.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/analysis_route.hpp"
#include "io/pipeline/meridian_memory.hpp"
#include "io/pipeline/meridian_time.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {
namespace {

// Eigenvalue error model of the graded Mesh_2 sections: the relative error of a mode of
// wavenumber k is about kMeridianErrorCoefficient[p] (k h_s)^(2p) at free-surface edge length h_s
// for order p. Measured on the upright cylinder R = 1, depth 1, 40 modes
// (`build/bin/meridian_convergence orders`): 1e-3 for P2 (errors 0.9 of the request), 1e-5 for P3
// and 4e-8 for P4; the P3 and P4 values here are 1.5 times those, so the errors come out at about
// a third of the request.
constexpr double kMeridianErrorCoefficient[5] = {0, 0, 1e-3, 1.5e-5, 6e-8};
// Bulk size: this fraction of the tank size times p / 2, and a quarter of the liquid depth at most.
constexpr double kMeridianBulkFraction = 0.02;
// Wall turning across one wall edge at mesh.accuracy kReferenceAccuracy [rad]. Sizes and turning
// scale like accuracy^(1/(2p)): order-p isoparametric errors go like h^(2p) and (h / radius of
// curvature)^(2p).
constexpr double kReferenceAccuracy = 1e-4;
constexpr double kWallTurning = 0.15;
// Corner grading zone: this fraction of the tank size, half the liquid depth and kCornerZoneWaves
// over the wavenumber of the last requested mode at most (the singular part of a mode of
// wavenumber k lives within a few 1/k of the corner). On the sphere filled to 1.75 R, 40 modes at
// 1e-8: 3 / k_N gives 10,031 dofs and errors up to 2.3e-9 (effectivities 0.77 to 0.99), the whole
// 0.1 of the tank size 19,233 dofs and 1.5e-9, 1 / k_N 7,589 dofs but 1.6e-7.
constexpr double kCornerZoneFraction = 0.1;
constexpr double kCornerZoneWaves = 3.0;
// The element touching a re-entrant corner (an internal's rim) is held to this fraction of
// mesh.accuracy (MeridianMeshOptions::corner_accuracy): its error hardly falls with the order, so
// where it dominates the order-raised estimate reads only 1 - (p / (p + 1))^(4 mu) of it (0.42 was
// measured at a ring's rim with it at the request, 0.88 to 1.0 a hundred times below).
constexpr double kCornerAccuracyFraction = 1e-2;
// A filled cavity (no eigenvalue to aim at) is meshed as for this fraction of mesh.accuracy: its
// I_l then comes out within about 1e-3 mesh.accuracy on (a, a, c) ellipsoids of c/a = 0.3 to 2.5
// (benchmarks/axisymmetric.cpp ellipsoid table), in well under a second.
constexpr double kFilledAccuracyFraction = 0.1;
// Picture mesh: this many edges across the tank size, between these numbers of angles.
constexpr double kDisplayEdges = 30.0;
constexpr int kMinSectors = 16, kMaxSectors = 48;

std::string vector_text(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

// Graded sizing of the order-p meridian mesh: surface size for the relative eigenvalue error
// mesh.accuracy on every requested 3-D mode (at least kAccuracyModes; the 3-D path aims at the
// first kAccuracyModes only, the 2-D problem affords them all), as on the 3-D path (fem/mesh_sizing.hpp)
// with the meridian error model of order p and its depth growth 1/(2p); mesh.size /
// mesh.surface_size of the tank file, when given, are upper bounds (a size written for a 3-D mesh
// never makes the meridian one less accurate). The wall edges turn by at most kWallTurning at the
// reference accuracy; singular corners are graded for order p + 1 (the error estimate's raised
// solve keeps its rate); a filled cavity has a uniform bulk size following mesh.accuracy.
// The internals' cross-sections in the meridian frame (tank-frame heights along the tank axis from
// tank.origin; the axis is along +-up).
std::vector<MeridianHole> meridian_holes(const TankAnalysis& a) {
  const TankShape& shape = a.problem.shape;
  const MeridianFrame frame = meridian_frame(*a.geometry, a.plane.up);
  const double base = (shape.origin - frame.origin).dot(frame.up);
  const double sign = shape.axis.normalized().dot(frame.up) > 0 ? 1.0 : -1.0;
  std::vector<MeridianHole> holes;
  for (const Internal& in : a.problem.internals) {
    const double z0 = base + sign * in.bottom, z1 = base + sign * in.top;
    holes.push_back({in.inner_radius, in.outer_radius, std::min(z0, z1), std::max(z0, z1)});
  }
  return holes;
}

MeridianMeshOptions meridian_options(const TankAnalysis& a, int order) {
  const MeshOptions& options = a.problem.mesh;
  const double depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  const double scale = std::pow(options.accuracy / kReferenceAccuracy, 0.5 / order);
  MeridianMeshOptions m;
  m.holes = meridian_holes(a);
  m.order = order;
  m.corner_order = order + 1;
  m.corner_accuracy = kCornerAccuracyFraction * options.accuracy;
  m.corner_zone = std::min(kCornerZoneFraction * a.geometry->size_scale(), 0.5 * depth);
  double bulk = std::min(kMeridianBulkFraction * 0.5 * order * a.geometry->size_scale(), 0.25 * depth);
  m.wall_turning = kWallTurning * scale;
  if (!a.has_free_surface) {
    const double filled = std::pow(kFilledAccuracyFraction, 0.5 / order);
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
  m.grading = depth_grading(std::max(kAccuracyModes, a.problem.modes), section.area, perimeter, bulk, 0.0);
  m.growth = 0.5 / order;
  const double kh = std::pow(options.accuracy / (2.0 * kMeridianErrorCoefficient[order]), 0.5 / order);
  m.grading.surface_size = std::min(bulk, kh / m.grading.k_max);
  m.corner_request_size = kh / m.grading.k_max;
  m.corner_zone = std::min(m.corner_zone, kCornerZoneWaves / m.grading.k_max);
  if (options.surface_size > 0) m.grading.surface_size = std::min(m.grading.surface_size, options.surface_size);
  return m;
}

}  // namespace

std::string axisymmetric_refusal(const TankGeometry& geometry, const SurfacePlane& plane) {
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
    for (int k = 1; k < kProbes; ++k) meridian_wall_radius(geometry, frame, lo + (hi - lo) * k / kProbes);
  } catch (const DataError&) {
    return "the meridian section is not bounded by one wall radius per height";
  }
  return {};
}

namespace {

// Why the internals keep the tank off the meridian path (empty when every one is a coaxial body
// of revolution the section can hold): a closed solid given by a surface, or a tube through an end
// of the tank that is not flat and wider than the tube.
std::string internals_refusal(const TankAnalysis& a) {
  for (std::size_t k = 0; k < a.problem.internals.size(); ++k)
    if (a.problem.internals[k].kind == InternalKind::solid)
      return "internals[" + std::to_string(k) + "] is a solid given by a surface (the meridian path takes ring "
             "baffles, discs and tubes)";
  if (a.problem.internals.empty()) return {};
  const TankGeometry& tank = bare_tank(*a.geometry);
  const MeridianFrame frame = meridian_frame(tank, a.plane.up);
  const double h0 = frame.origin.dot(frame.up), L = tank.size_scale();
  const double z_lo = tank.support_min(a.plane.up) - h0, z_hi = tank.support_max(a.plane.up) - h0;
  const double level = std::min(a.plane.offset - h0, z_hi);
  const std::vector<MeridianHole> holes = meridian_holes(a);
  // A flat end of at least radius r at height z (probing just inside the end).
  auto flat_end = [&](double z, double inward, double r) {
    return meridian_wall_radius(tank, frame, z + inward * 1e-9 * L) > r * (1 + 1e-9) &&
           std::abs(tank.implicit(frame.point(r, 0.0, z))) <= 1e-9 * L;
  };
  for (std::size_t k = 0; k < holes.size(); ++k) {
    const MeridianHole& h = holes[k];
    const bool through_bottom = h.z_bottom <= z_lo && h.z_top > z_lo;
    const bool through_top = h.z_top >= z_hi && h.z_bottom < level && !(a.plane.offset - h0 < z_hi);
    if ((through_bottom && !flat_end(z_lo, 1.0, h.r_outer)) || (through_top && !flat_end(z_hi, -1.0, h.r_outer)))
      return "internals[" + std::to_string(k) + "] runs through an end of the tank that is not flat and wider "
             "than it";
  }
  return {};
}

// mesh.order auto on the 3-D path: P3 where it needs fewer unknowns than P2 for mesh.accuracy (at
// or below kThreeDCubicAccuracy, measured on the cylinder: docs/performance.md, "P3 on the 3-D
// path"), else P2. An explicit mesh.surface_size or an ungraded mesh keeps P2: their sizes were
// chosen for P2.
constexpr double kThreeDCubicAccuracy = 3e-5;
int three_d_auto_order(const MeshOptions& mesh) {
  if (mesh.surface_size > 0 || !mesh.graded) return 2;
  return mesh.accuracy <= kThreeDCubicAccuracy ? 3 : 2;
}

// The coaxial domain whose meridian mesh the 3-D route revolves (route_3d_revolved.hpp; null: CGAL):
// graded, order auto or 3, no explicit surface size, a free surface, internals all coaxial.
std::shared_ptr<const TankGeometry> revolvable_domain(const TankAnalysis& a) {
  const MeshOptions& mesh = a.problem.mesh;
  if (a.problem.internals.empty() || !mesh.graded || mesh.surface_size > 0 || (mesh.order != 0 && mesh.order != 3))
    return nullptr;
  TankAnalysis probe;
  probe.problem = a.problem;
  probe.problem.method = AnalysisMethod::automatic;  // tank_geometry's coaxial domain where it can
  try {
    probe.geometry = tank_geometry(probe.problem);
  } catch (const std::exception&) {
    return nullptr;  // the 3-D path's own domain reports what is wrong with the tank
  }
  if (!is_coaxial_domain(*probe.geometry)) return nullptr;
  probe.plane = tank_free_surface(probe.problem, *probe.geometry);
  if (!(probe.plane.offset < probe.geometry->support_max(probe.plane.up))) return nullptr;
  if (!axisymmetric_refusal(bare_tank(*probe.geometry), probe.plane).empty() || !internals_refusal(probe).empty())
    return nullptr;
  return std::shared_ptr<const TankGeometry>(std::move(probe.geometry));
}

// The 3-D path has P1, P2, P3: auto picks P3 on a revolved mesh, else three_d_auto_order; 4 is refused.
bool three_d(TankAnalysis& a) {
  if (!a.revolved_domain) a.revolved_domain = revolvable_domain(a);
  if (a.problem.mesh.order == 0) a.problem.mesh.order = a.revolved_domain ? 3 : three_d_auto_order(a.problem.mesh);
  if (a.problem.mesh.order > 3)
    throw InputError(a.problem.source_file + ": mesh.order: " + std::to_string(a.problem.mesh.order) +
                     " runs on the meridian path only, and this tank takes the 3-D path (" + a.method_reason +
                     ") (expected auto, 1, 2 or 3)");
  return false;
}

// The route by the tank, its internals and the plane, as use_axisymmetric_method says.
bool choose_axisymmetric_method(TankAnalysis& a) {
  a.method = AnalysisMethod::three_d;
  if (a.problem.method == AnalysisMethod::three_d) {
    a.method_reason = "analysis.method 3d asked for";
    return three_d(a);
  }
  std::string reason = axisymmetric_refusal(bare_tank(*a.geometry), a.plane);
  if (reason.empty()) reason = internals_refusal(a);
  if (!reason.empty()) {
    if (a.problem.method == AnalysisMethod::axisymmetric)
      throw InputError(a.problem.source_file + ": analysis.method: axisymmetric does not apply: " + reason +
                       " (expected auto or 3d for this tank)");
    a.method_reason = "auto: " + reason;
    return three_d(a);
  }
  a.method = AnalysisMethod::axisymmetric;
  a.method_reason = a.problem.method == AnalysisMethod::axisymmetric
                        ? "analysis.method axisymmetric asked for"
                        : "auto: a body of revolution with its axis along the apparent gravity";
  return true;
}

}  // namespace

MeridianMesh scaled_meridian_mesh(const TankAnalysis& a, int order, double scale) {
  MeridianMeshOptions options = meridian_options(a, order);
  options.grading.surface_size *= scale;
  options.grading.bulk_size *= scale;
  options.wall_turning *= scale;
  // Every part of the section's error then goes like scale^(2 order): the corners' zones are fixed
  // lengths (not shrunk with the size there, which left a rim's error of order 2 mu in the sizes:
  // 1.17e-5 at scale 1 and 1.58e-5 at 1.5 on a ring baffle), the grading aims at the element order,
  // and the element touching a rim errs like corner_accuracy.
  options.corner_request_size = 0.0;
  options.corner_order = order;
  options.corner_accuracy *= std::pow(scale, 2.0 * order);
  return mesh_meridian(bare_tank(*a.geometry), meridian_frame(*a.geometry, a.plane.up), a.plane, a.has_free_surface,
                       options);
}

bool use_axisymmetric_method(TankAnalysis& a) {
  if (choose_axisymmetric_method(a)) return true;
  // A coaxial domain answers the meridian path's questions only: the 3-D path gets the domain of
  // tessellations and booleans it always had, and the plane of that domain.
  if (!is_coaxial_domain(*a.geometry)) return false;
  a.geometry = tank_geometry(a.problem, false);
  a.plane = tank_free_surface(a.problem, *a.geometry);
  return choose_axisymmetric_method(a);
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
    const double width = meridian_wall_radius(bare_tank(*a.geometry), frame, z);
    const double h = a.has_free_surface ? meridian_graded_size(options, std::max(0.0, surface - z))
                                        : options.grading.bulk_size;
    triangles += width * dz / (std::sqrt(3.0) / 4.0 * h * h);
  }
  return kMesh2TriangleDensity * triangles;
}

// The order of the meridian mesh: mesh.order when given (1 means the meridian's lowest, 2), else
// the one of 2, 3, 4 whose sizing needs the fewest unknowns for the solve and its order-raised
// estimate, p^2 + (p + 1)^2 per triangle (a filled cavity, which has no eigenvalue to aim at,
// keeps P2).
int meridian_order(const TankAnalysis& a, const MeridianFrame& frame) {
  const MeshOptions& options = a.problem.mesh;
  if (options.order != 0) return std::max(2, options.order);
  if (!a.has_free_surface) return 2;
  int best = 2;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int p = 2; p <= 4; ++p) {
    const double cost = (p * p + (p + 1) * (p + 1)) * estimated_meridian_triangles(a, frame, meridian_options(a, p));
    if (cost < best_cost) {
      best_cost = cost;
      best = p;
    }
  }
  return best;
}

void run_meridian_mesh_stage(TankAnalysis& a, const ProgressFunction& progress) {
  const auto start = std::chrono::steady_clock::now();
  report_progress(progress, "meshing: meridian section (Mesh_2)", 0.0);
  a.has_free_surface = a.plane.offset < a.geometry->support_max(a.plane.up);
  auto m = std::make_shared<MeridianAnalysis>();
  const MeridianFrame frame = meridian_frame(*a.geometry, a.plane.up);
  const MeridianMeshOptions options = meridian_options(a, meridian_order(a, frame));
  check_meridian_memory(a, estimated_meridian_triangles(a, frame, options), options.order);
  check_meridian_time(a, meridian_work(a, frame, options, estimated_meridian_triangles(a, frame, options)));
  const TankGeometry& tank = bare_tank(*a.geometry);
  m->mesh = mesh_meridian(tank, frame, a.plane, a.has_free_surface, options);
  m->graded_order = options.corner_order;
  m->order_auto = a.problem.mesh.order == 0;
  a.problem.mesh.order = m->mesh.order;
  MeshingSummary& s = a.mesh_summary;
  s.surface_size = m->mesh.surface_size;
  s.bulk_size = m->mesh.bulk_size;
  if (a.picture_mesh) {
    report_progress(progress, "meshing: revolved picture mesh", 0.6);
    const double h = a.geometry->size_scale() / kDisplayEdges;
    MeridianMeshOptions display;
    display.grading = DepthGrading{h, h, 1.0, 1.0};
    display.holes = options.holes;
    m->display = mesh_meridian(tank, frame, a.plane, a.has_free_surface, display);
    const double radius = m->display.nodes.col(0).maxCoeff();
    m->sectors = std::clamp(int(std::ceil(2 * std::numbers::pi * radius / h)), kMinSectors, kMaxSectors);
    m->revolved = revolve_meridian_mesh(m->display, a.plane, m->sectors);
    a.mesh = m->revolved.mesh;
    s.tetrahedra = int(a.mesh.tetrahedra.rows());
    s.vertices = int(a.mesh.vertices.rows());
    s.boundary_facets = int(a.mesh.facets.rows());
    s.free_surface_facets = int((a.mesh.facet_tags.array() == int(BoundaryTag::free_surface)).count());
    std::tie(s.min_dihedral_deg, s.max_dihedral_deg) = dihedral_angle_range(a.mesh);
    check_meridian_mode_memory(a, m->mesh, a.mesh.vertices.rows());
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
  report_progress(progress, "picture space (P1 on the revolved mesh)", 0.0);
  a.space = build_fe_space(a.mesh, 1, nullptr);
  a.M_G = free_surface_mass_restricted(a.space);
  a.timings["assembly"] = seconds_since(start);
}

namespace {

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
  if (!m.pool || m.pool->count < a.problem.modes) {
    MeridianModeOptions options;
    options.count = std::max(a.problem.modes, m.pool_modes);
    // The Stokes-Zhukovsky problems are m = 1 solves: done with the m = 1 factors of both solves.
    options.m1_loads = meridian_rotation_loads(m.mesh);
    report_progress(progress, "meridian eigen-solves by azimuthal number", 0.0);
    m.pool = MeridianModePool{options.count, solve_meridian_modes(m.mesh, options), {}};
    report_progress(progress, "meridian eigen-solves of order p + 1 (error estimate)", 0.5);
    m.pool->estimate = estimate_meridian_errors(bare_tank(*a.geometry), m.mesh, m.pool->modes, m.graded_order,
                                                meridian_rotation_loads);
  }
  if (a.problem.modes >= m.pool->count) {
    // No later round asks for more than this one: the solve is this round's.
    m.modes = std::move(m.pool->modes);
    m.estimate = std::move(m.pool->estimate);
    m.pool.reset();
  } else {
    const std::vector<Eigen::Index> columns = leading_meridian_columns(m.pool->modes, a.problem.modes);
    m.modes = meridian_columns(m.pool->modes, columns);
    m.estimate = estimate_columns(m.pool->estimate, columns);
  }
  const Eigen::VectorXd& estimate = m.estimate.relative_error;
  check_estimates_cover(a.problem, m.modes, estimate);
  const double rho = a.problem.density, g = a.problem.gravity.norm();
  m.expansion = expand_meridian_modes(m.modes, m.mesh, rho, g);
  const MeridianModeExpansion& e = m.expansion;
  const Eigen::Index N = e.modes.lambda.size();
  a.lambda_error_estimate = estimate(e.meridian_index);
  for (Eigen::Index n = 0; n < N; ++n)
    if (!m.estimate.trusted[std::size_t(e.meridian_index[n])])
      a.lambda_error_estimate[n] = std::numeric_limits<double>::quiet_NaN();
  a.modes = e.modes;
  a.quantities = e.quantities;
  if (a.picture_mesh) {
    report_progress(progress, "mode shapes on the revolved mesh", 0.8);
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

// The order-raised solve of the error estimate as the second discretisation of the shape-dependent
// bars: its modes are those of the fine solve family for family, so the 3-D modes match one to one
// (families it lacks stay unmatched); the difference itself is the bar (divisor 1), as for lambda.
void set_meridian_shape_reference(TankAnalysis& a, const Eigen::Vector3d& xi) {
  const MeridianAnalysis& m = *a.meridian;
  const MeridianModes& raised = m.estimate.raised_modes;
  std::vector<Eigen::Index> kept;  // raised columns with a partner
  for (Eigen::Index k = 0; k < raised.lambda.size(); ++k)
    if (std::isfinite(raised.lambda[k])) kept.push_back(k);
  MeridianModes partner;
  partner.lambda = raised.lambda(kept);
  partner.m = raised.m(kept);
  partner.radial_index = raised.radial_index(kept);
  partner.u = raised.u(Eigen::all, kept);
  const double rho = a.problem.density, g = a.problem.gravity.norm();
  const MeridianModeExpansion expansion = expand_meridian_modes(partner, m.estimate.raised, rho, g);
  const MeridianStokesZhukovsky sz = meridian_stokes_zhukovsky(m.estimate.raised, rho, xi, &raised.m1_solutions);
  ShapeReference ref;
  ref.liquid = liquid_about_cg(meridian_liquid_coupling(sz, partner, expansion, m.estimate.raised, g, a.problem.body));
  ref.bottom = bottom_below(a, sz.sz.frozen_cg);
  // Fine 3-D mode n is (column k, sine s); the partner's 3-D modes are in the order of its columns.
  const MeridianModeExpansion& fine = m.expansion;
  ref.mode_map.assign(std::size_t(fine.meridian_index.size()), -1);
  for (Eigen::Index n = 0; n < fine.meridian_index.size(); ++n) {
    const auto at = std::find(kept.begin(), kept.end(), Eigen::Index(fine.meridian_index[n]));
    if (at == kept.end()) continue;
    for (Eigen::Index r = 0; r < expansion.meridian_index.size(); ++r)
      if (expansion.meridian_index[r] == int(at - kept.begin()) && expansion.sine[r] == fine.sine[n]) ref.mode_map[std::size_t(n)] = int(r);
  }
  ref.unmatched_reason = "the order-raised solve has no partner for this mode";
  ref.divisor = 1.0;
  ref.method = std::string("difference to the ") + MeridianErrorEstimate::method;
  a.shape_reference = std::move(ref);
  a.shape_reference_note.clear();
}

void run_meridian_coupling_stage(TankAnalysis& a, const ProgressFunction& progress) {
  const auto start = std::chrono::steady_clock::now();
  MeridianAnalysis& m = *a.meridian;
  report_progress(progress, "Stokes-Zhukovsky (m = 1 meridian solves)", 0.0);
  const Eigen::Vector4d mom = meridian_moments(m.mesh);
  const Eigen::Vector3d xi = a.problem.body ? a.problem.body->cg : m.mesh.frame.point(0.0, 0.0, mom[1] / mom[0]);
  m.stokes_zhukovsky = meridian_stokes_zhukovsky(m.mesh, a.problem.density, xi, &m.modes.m1_solutions);
  a.stokes_zhukovsky = m.stokes_zhukovsky.sz;
  a.coupling = meridian_liquid_coupling(m.stokes_zhukovsky, m.modes, m.expansion, m.mesh, a.problem.gravity.norm(),
                                        a.problem.body);
  // A filled cavity has no modes, so no order-raised solve to compare with.
  if (m.estimate.raised.nodes.rows() > 0)
    set_meridian_shape_reference(a, xi);
  else
    a.shape_reference_note = "no sloshing modes: no second discretisation to compare with";
  a.timings["stokes_zhukovsky"] = seconds_since(start);
}

namespace {

// The meridian route (io/pipeline/analysis_route.hpp): the stages above, behind the interface.
class MeridianRoute final : public AnalysisRoute {
 public:
  // fem's section tracing says what is wrong with the section, io names the file and the key.
  void mesh(TankAnalysis& a, const ProgressFunction& progress) const override {
    try {
      run_meridian_mesh_stage(a, progress);
    } catch (const GeometryError&) {
      throw;
    } catch (const DataError& e) {
      throw InputError(a.problem.source_file + ": tank: " + e.what());
    }
  }
  void fe(TankAnalysis& a, const ProgressFunction& progress) const override { run_meridian_fe_stage(a, progress); }
  void modes(TankAnalysis& a, const ProgressFunction& progress) const override {
    run_meridian_modes_stage(a, progress);
  }
  void liquid_coupling(TankAnalysis& a, const ProgressFunction& progress) const override {
    run_meridian_coupling_stage(a, progress);
  }

  // solve_meridian_modes: azimuthal number m < max_m gives up to n_G - 3 modes (n_G - 2 without the
  // constant, one node fewer on the axis for m > 0), counted twice in 3-D for m > 0.
  ModeCapacity mode_capacity(const TankAnalysis& a) const override {
    const long long n_G = static_cast<long long>(a.meridian->mesh.surface_nodes.size());
    return {n_G, std::max(0LL, n_G - 3) * (1 + 2 * (MeridianModeOptions{}.max_m - 1))};
  }

  // The 3-D integrals of the 3-D modes on the meridian path: those of each meridian mode (theta
  // done analytically) times the square of the 3-D mode's amplitude; the cos and sin modes of a pair
  // share them.
  void dissipation_integrals(const TankAnalysis& a, ModeDissipationIntegrals& in) const override {
    const MeridianAnalysis& m = *a.meridian;
    const MeridianDissipationIntegrals per = meridian_dissipation_integrals(m.mesh, m.modes.u, m.modes.m);
    const MeridianModeExpansion& e = m.expansion;
    const Eigen::VectorXd c2 = e.amplitude.array().square();
    in.energy = c2.cwiseProduct(per.energy(e.meridian_index));
    in.wall = c2.cwiseProduct(per.wall(e.meridian_index));
    in.surface = c2.cwiseProduct(per.surface(e.meridian_index));
    // int |grad grad phi|^2 diverges at a re-entrant corner (phi ~ rho^mu, mu < 1: the integrand
    // rho^(2 mu - 4) rho is not integrable), so on a mesh graded towards an internal's rim it grows
    // without bound with the refinement (the first mode of data/tanks/baffled_cylinder.yaml gave
    // 7.4e-3 at the default accuracy and 6.7e-2 at 1e-8): there the interior term falls back to
    // Lamb's deep-water estimate (coupling/damping.cpp), and results.json says so in interior_method.
    const bool reentrant = std::ranges::any_of(m.mesh.corners, [](const MeridianCorner& c) { return c.exponent < 1; });
    if (!reentrant) in.hessian = c2.cwiseProduct(per.hessian(e.meridian_index));
  }
};

}  // namespace

const AnalysisRoute& meridian_route() {
  static const MeridianRoute route;
  return route;
}

}  // namespace sloshfem
