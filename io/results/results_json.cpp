#include "io/results/results_json.hpp"
#include "io/results/trusted_estimate.hpp"
#include "fem/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include <sstream>

#include "io/results/equivalent_export.hpp"
#include "io/pipeline/blas_info.hpp"
#include "io/results/state_space_export.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/machine_resources.hpp"

namespace sloshfem {
namespace {

double relative_error(double computed, double exact) { return std::abs(computed - exact) / std::abs(exact); }

// The distinct entries of `items` (sorted in place).
template <class T>
std::size_t distinct(std::vector<T>& items) {
  std::sort(items.begin(), items.end());
  return std::size_t(std::unique(items.begin(), items.end()) - items.begin());
}

// Number of Lagrange nodes: vertices (P1), plus one per edge (P2), or two per edge and one per
// face (P3); same count on Gamma0.
std::pair<long, long> dof_counts(const LiquidMesh& mesh, int order) {
  // Sorted vectors rather than sets: a picture mesh of 66,000 tetrahedra took 14 % of `mesh`.
  std::vector<std::pair<int, int>> edge_list, surface_edge_list;
  std::vector<int> surface_vertex_list;
  edge_list.reserve(6 * std::size_t(mesh.tetrahedra.rows()));
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) edge_list.push_back(std::minmax(mesh.tetrahedra(t, i), mesh.tetrahedra(t, j)));
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    if (mesh.facet_tags[f] != int(BoundaryTag::free_surface)) continue;
    for (int k = 0; k < 3; ++k) {
      surface_vertex_list.push_back(mesh.facets(f, k));
      surface_edge_list.push_back(std::minmax(mesh.facets(f, k), mesh.facets(f, (k + 1) % 3)));
    }
  }
  const long edges = long(distinct(edge_list)), surface_edges = long(distinct(surface_edge_list));
  const long surface_vertices = long(distinct(surface_vertex_list));
  const long nv = long(mesh.vertices.rows());
  if (order == 1) return {nv, surface_vertices};
  if (order == 2) return {nv + edges, surface_vertices + surface_edges};
  // P3: two nodes per edge and one per face (4 T faces, each interior one counted twice: F = 2 T + B / 2).
  const long faces = 2 * long(mesh.tetrahedra.rows()) + long(mesh.facets.rows()) / 2;
  long surface_facets = 0;
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) surface_facets += mesh.facet_tags[f] == int(BoundaryTag::free_surface);
  return {nv + 2 * edges + faces, surface_vertices + 2 * surface_edges + surface_facets};
}

}  // namespace

std::string json_text(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

nlohmann::json resources_json(const DetectedResources& r) {
  return {{"workers", r.workers}, {"workers_source", r.workers_source}, {"memory_bytes", r.memory_bytes},
          {"memory_source", r.memory_source}};
}

nlohmann::json results_header(const TankProblem& problem) {
  nlohmann::json input = {{"file", problem.source_file},
                          {"shape", shape_name(problem.shape.kind)},
                          {"origin", to_json(problem.shape.origin)},
                          {"axis", to_json(problem.shape.axis)},
                          {"fill", {{problem.fill.by_fraction ? "fraction" : "height", problem.fill.value}}},
                          {"density", problem.density},
                          {"gravity", to_json(problem.gravity)},
                          {"mesh",
                           {{"size", problem.mesh.size},
                            {"graded", problem.mesh.graded},
                            {"surface_size", problem.mesh.surface_size},
                            {"order", problem.mesh.order},
                            {"curved", problem.mesh.curved}}},
                          {"modes", problem.modes}};
  // The rest of what the run was given, so the report's Inputs table is complete.
  static const char* const kMethods[] = {"auto", "3d", "axisymmetric"};
  input["method"] = kMethods[int(problem.method)];
  input["liquid"] = {{"name", problem.liquid_name.empty() ? nlohmann::json() : nlohmann::json(problem.liquid_name)},
                     {"kinematic_viscosity", problem.kinematic_viscosity ? nlohmann::json(*problem.kinematic_viscosity)
                                                                         : nlohmann::json()},
                     {"surface_tension", problem.surface_tension ? nlohmann::json(*problem.surface_tension)
                                                                 : nlohmann::json()}};
  if (problem.body)
    input["body"] = {{"mass", problem.body->mass}, {"cg", to_json(problem.body->cg)}, {"inertia", to_json(problem.body->inertia)}};
  nlohmann::json internals = nlohmann::json::array();
  static const char* const kKinds[] = {"ring_baffle", "disc", "tube", "solid"};
  for (const Internal& in : problem.internals) {
    nlohmann::json item = {{"kind", kKinds[std::min(int(in.kind), 3)]}};
    if (in.kind != InternalKind::solid) {
      item["inner_radius"] = in.inner_radius;
      item["outer_radius"] = std::isfinite(in.outer_radius) ? nlohmann::json(in.outer_radius) : nlohmann::json("wall");
      item["bottom"] = std::isfinite(in.bottom) ? nlohmann::json(in.bottom) : nlohmann::json("through");
      item["top"] = std::isfinite(in.top) ? nlohmann::json(in.top) : nlohmann::json("through");
    } else {
      item["surface_file"] = in.surface_file;
    }
    internals.push_back(item);
  }
  if (!internals.empty()) input["internals"] = internals;
  const BlasInfo blas = loaded_blas();
  const nlohmann::json software = {{"name", "sloshfem"},
                                   {"version", SLOSHFEM_VERSION},
                                   {"blas", {{"vendor", blas.vendor}, {"library", blas.library}, {"threads", blas.threads}}},
                                   {"resources", resources_json(detect_resources())}};
  return {{"schema", "sloshfem.results/1"}, {"software", software}, {"input", input}};
}

void add_liquid_blocks(nlohmann::json& results, const TankProblem& problem, const TankGeometry& geometry,
                       const SurfacePlane& plane, const LiquidMesh& mesh, const MeshingSummary& summary) {
  const double rho = problem.density;
  const Moments discrete = mesh_moments(mesh);
  const Moments exact = geometry.clipped_moments(plane);
  const Eigen::Vector3d cg = discrete.centroid(), exact_cg = exact.centroid();
  // The exact (curved) geometry's values, the ones the curved FE model, the Stokes-Zhukovsky stage and
  // the equivalent models use; the straight-sided mesh's are secondary, under `mesh`.
  results["liquid"] = {
      {"density", rho},
      {"source", "exact tank geometry (curved)"},
      {"volume", exact.volume},
      {"mass", rho * exact.volume},
      {"cg", to_json(exact_cg)},
      {"frozen_inertia", to_json(rho * exact.inertia_about(exact_cg))},
      {"mesh", {{"source", "straight-sided tetrahedra"}, {"volume", discrete.volume}, {"mass", rho * discrete.volume},
                {"cg", to_json(cg)}, {"frozen_inertia", to_json(rho * discrete.inertia_about(cg))}}},
      {"exact", {{"volume", exact.volume}, {"mass", rho * exact.volume}, {"cg", to_json(exact_cg)},
                 {"frozen_inertia", to_json(rho * exact.inertia_about(exact_cg))}}},
      {"volume_relative_error", relative_error(discrete.volume, exact.volume)},
      {"fill_height", plane.offset - geometry.support_min(plane.up)},
      {"fill_fraction", exact.volume / geometry.clipped_moments({plane.up, geometry.support_max(plane.up)}).volume}};
  nlohmann::json surface = {{"present", mesh.has_free_surface}, {"normal", to_json((plane.up.array() + 0.0).matrix())}, {"offset", plane.offset}};
  if (mesh.has_free_surface) {
    const SectionProperties s = mesh_free_surface_section(mesh);
    const SectionProperties e = free_surface_section(geometry, plane);
    surface["area"] = s.area;
    surface["centroid"] = to_json(s.centroid);
    surface["exact"] = {{"area", e.area}, {"centroid", to_json(e.centroid)}};
    surface["area_relative_error"] = relative_error(s.area, e.area);
  } else {
    surface["area"] = 0.0;
    surface["centroid"] = nullptr;
  }
  results["free_surface"] = surface;
  const auto [dofs, surface_dofs] = dof_counts(mesh, problem.mesh.order);
  results["mesh"] = {{"role", "computation"},
                     {"size", summary.bulk_size},
                     {"surface_size", summary.surface_size},
                     {"tetrahedra", summary.tetrahedra},
                     {"vertices", summary.vertices},
                     {"boundary_facets", summary.boundary_facets},
                     {"free_surface_facets", summary.free_surface_facets},
                     {"order", problem.mesh.order},
                     {"curved", problem.mesh.order >= 2 && problem.mesh.curved},
                     {"dofs", dofs},
                     {"free_surface_dofs", surface_dofs},
                     {"min_dihedral_deg", summary.min_dihedral_deg},
                     {"max_dihedral_deg", summary.max_dihedral_deg},
                     {"free_surface_max_plane_deviation", summary.max_plane_deviation},
                     {"connected_components", summary.connected_components},
                     {"boundary_components", summary.boundary_components},
                     {"first_betti_number", summary.first_betti_number},
                     {"simply_connected", summary.simply_connected},
                     {"partially_snapped_wall_vertices", summary.partially_snapped_wall_vertices},
                     {"strategy", summary.thin_layer_layers > 0 ? "thin layer" : "isotropic"},
                     {"thin_layer_layers", summary.thin_layer_layers},
                     {"volume_relative_error", relative_error(discrete.volume, exact.volume)}};
}

void add_modes_block(nlohmann::json& results, const TankAnalysis& a) {
  // A property of the FE space, which `mesh` does not build: written with the modes.
  results["mesh"]["partially_curved_wall_edges"] = a.space.partially_curved_edges;
  // The volume the FE model integrates over (curved elements): on a revolved mesh with few sectors
  // the straight tetrahedra's volume_relative_error is percents while this one is round-off.
  // The meridian path's `space` is only the P1 picture of its revolved mesh: no such value there.
  if (a.method == AnalysisMethod::three_d)
    results["mesh"]["fe_volume_relative_error"] =
        relative_error(volume_moments(a.space).volume, a.geometry->clipped_moments(a.plane).volume);
  if (a.revolved_sectors > 0) {
    results["mesh"]["strategy"] = "revolved meridian";
    results["mesh"]["revolved_sectors"] = a.revolved_sectors;
  }
  const ModalQuantities& q = a.quantities;
  nlohmann::json modes = nlohmann::json::array();
  for (Eigen::Index n = 0; n < q.lambda.size(); ++n) {
    nlohmann::json mode = {{"index", n + 1},
                           {"lambda", q.lambda[n]},
                           {"omega", q.omega[n]},
                           {"frequency_hz", q.frequency_hz[n]},
                           {"modal_mass", q.modal_mass[n]},
                           {"slosh_mass", to_json(Eigen::Vector3d(q.slosh_mass.row(n).transpose()))},
                           {"coupling", to_json(Eigen::Vector3d(q.coupling.row(n).transpose()))},
                           {"group", a.modes.group[n]}};
    if (n < a.lambda_error_estimate.size()) {
      // An estimate that cannot be trusted is not printed as a number (docs/performance.md).
      const bool trusted = std::size_t(n) >= a.lambda_error_trusted.size() || a.lambda_error_trusted[std::size_t(n)];
      mode["error_estimate_trusted"] = trusted;
      if (trusted) mode["relative_error_estimate"] = a.lambda_error_estimate[n];
    }
    if (a.modes.azimuthal) {
      mode["azimuthal_m"] = a.modes.azimuthal->m[n];
      mode["azimuthal_purity"] = a.modes.azimuthal->fraction[n];
      mode["radial_index"] = a.modes.azimuthal->radial_index[n];
    }
    modes.push_back(mode);
  }
  results["modes"] = modes;
  if (a.lambda_error_order > 0) {
    const MeshingSummary& m = a.mesh_summary;
    results["error_estimate"] = {{"order", a.lambda_error_order}, {"singular_edges", m.singular_edges}};
    if (m.singular_edges > 0) {
      results["error_estimate"]["smallest_singular_exponent"] = m.smallest_singular_exponent;
      results["error_estimate"]["singular_edge_length"] = m.singular_edge_length;
    }
    if (!a.lambda_error_note.empty()) results["error_estimate"]["note"] = a.lambda_error_note;
  }
  add_damping_blocks(results, a);
  const SloshModeSummary& s = a.modes_summary;
  results["modal_solver"] = {
      {"method", s.method_used == SloshModeOptions::Method::dense_schur ? "dense_schur" : "shift_invert"},
      {"dofs", s.dofs},
      {"free_surface_dofs", s.surface_dofs},
      {"max_relative_residual", s.max_relative_residual},
      {"max_orthonormality_error", s.max_orthonormality_error},
      {"block_size", s.block_size},
      {"block_steps", s.block_steps},
      {"operator_applications", s.operator_applications},
      {"factor_seconds", s.factor_seconds},
      {"factor_blas_threads", s.factor_blas_threads},
      {"eigen_seconds", s.eigen_seconds},
      {"post_seconds", s.post_seconds},
      {"surface_area", q.surface_area},
      {"surface_centroid", to_json(q.surface_centroid)}};
}

void add_coupling_blocks(nlohmann::json& results, const TankAnalysis& a) {
  const StokesZhukovsky& sz = a.stokes_zhukovsky;
  results["liquid_inertia"] = {
      {"reference_point", to_json(sz.xi)},
      {"reference", a.problem.body ? "body cg (body.cg)" : "frozen liquid cg (no body block)"},
      {"I_l", to_json(sz.liquid_inertia)},
      {"frozen_inertia", to_json(sz.frozen_inertia)},
      {"ratio", sz.inertia_ratio()},
      {"note", "I_l = rho a(beta_j, beta_k) of the Galilean-irrotational liquid (inertie-liquide); "
               "frozen_inertia = the same liquid as a rigid body, what Lomen's tank-relative "
               "irrotational hypothesis effectively uses"}};
  const auto& r = sz.residuals;
  results["stokes_zhukovsky"] = {
      {"x0", to_json(sz.surface_centroid)}, {"x_F", to_json(sz.frozen_cg)}, {"ell0", to_json(sz.ell0)},
      {"liquid_mass", sz.liquid_mass}, {"volume", sz.volume}, {"surface_area", sz.surface_area},
      {"residuals", {{"alpha_minus_X", r.alpha_deviation}, {"tech_prop_i_translation", r.translation_momentum},
                     {"tech_prop_i_rotation", r.rotation_momentum}, {"tech_prop_iii_translation", r.translation_moment},
                     {"tech_prop_iii_rotation", r.rotation_moment}, {"inertia_asymmetry", r.inertia_asymmetry}}}};
  const ReducedModel& m = a.reduced;
  results["reduced_model"] = {{"num_modes", m.num_modes},
                              {"available_modes", a.coupling.lambda.size()},
                              {"truncation", a.truncation_note},
                              {"gravity_stiffness", m.gravity_stiffness},
                              {"dof_names", m.dof_names},
                              {"dof_units", m.dof_units},
                              {"M", to_json(m.M)},
                              {"K", to_json(m.K)},
                              {"K_tt", to_json(m.rotation_stiffness)},
                              {"static_correction", m.static_correction},
                              {"static_residual_mass", to_json(Eigen::MatrixXd(m.static_residual_mass))},
                              {"static_residual_stiffness", to_json(m.static_residual_stiffness)}};
  if (!a.truncation.coupling.empty()) {
    nlohmann::json coupling = nlohmann::json::array();
    for (std::size_t n = 0; n < a.truncation.coupling.size(); ++n)
      if (a.truncation.coupling[n]) coupling.push_back(n + 1);
    results["reduced_model"]["coupling_modes"] = coupling;
    results["reduced_model"]["coupling_fraction"] = a.truncation.coupling_fraction;
  }
  if (a.coupled_modes) {
    nlohmann::json list = nlohmann::json::array();
    const CoupledModes& c = *a.coupled_modes;
    for (Eigen::Index k = 0; k < c.omega.size(); ++k) {
      const char* kind = c.kind[k] == CoupledModeKind::oscillation        ? "oscillation"
                         : c.kind[k] == CoupledModeKind::unstable          ? "unstable"
                         : c.kind[k] == CoupledModeKind::rigid_translation ? "rigid_translation"
                                                                            : "rigid_rotation";
      list.push_back({{"label", c.label[k]}, {"kind", kind}, {"omega", c.omega[k]},
                      {"frequency_hz", c.frequency_hz[k]}, {"sloshing_fraction", c.sloshing_fraction[k]}});
    }
    results["coupled_modes"] = list;
  } else {
    results["coupled_modes"] = {{"computed", false}, {"reason", a.coupled_modes_note}};
  }
  if (a.dynamic_mass) {
    const DynamicMassModel& d = *a.dynamic_mass;
    results["dynamic_mass"] = {{"reference_point", to_json(d.reference_point)},
                               {"dof_names", d.dof_names},
                               {"convention", "load the tank applies to the liquid (force at xi, moment about xi) = "
                                              "D(omega) * tank acceleration + K_s * tank displacement"},
                               {"high_frequency_mass", to_json(d.high_frequency_mass)},
                               {"low_frequency_mass", to_json(low_frequency_mass(d))},
                               {"static_stiffness", to_json(d.static_stiffness)},
                               {"pole_omega", to_json(d.pole_omega)},
                               {"csv", "dynamic_mass.csv"}};
  }
  if (a.state_space) {
    results["state_space"] = state_space_json(*a.state_space);
    results["state_space"]["mode_set"] = a.coupled_only_state_space ? "coupling" : "retained";
    results["state_space"]["mode_numbers"] = a.state_space_modes;
  }
  if (a.spring_mass && a.pendulum) {
    results["equivalent_model"] = equivalent_models_json(*a.spring_mass, *a.pendulum);
    if (a.equivalent_errors) results["equivalent_model"]["shape_error_bars"] = equivalent_error_bars_json(*a.equivalent_errors);
  } else {
    results["equivalent_model"] = {{"computed", false}, {"reason", "no sloshing modes (completely filled cavity)"}};
  }
  add_damped_model_blocks(results, a);
}

std::string modes_csv(const TankAnalysis& a) {
  const ModalQuantities& q = a.quantities;
  std::ostringstream out;
  out.precision(12);
  // One header style in every CSV: `name [unit]`.
  out << "index [-],frequency [Hz],omega [rad/s],lambda [1/m],modal_mass [kg/m^2],slosh_mass_x [kg],slosh_mass_y [kg],"
         "slosh_mass_z [kg],azimuthal_m [-],relative_error_estimate [-],zeta_estimate [-],zeta_method [-],"
         "zeta_wall_estimate [-],zeta_interior_estimate [-],zeta_stephens_correlation_estimate [-],"
         "zeta_mikishev_correlation_estimate [-],zeta_mikishev_sphere_correlation_estimate [-]\n";
  const auto optional_cell = [&](const std::optional<double>& v) {
    out << ',';
    if (v) out << *v;
  };
  for (Eigen::Index n = 0; n < q.lambda.size(); ++n) {
    out << n + 1 << ',' << q.frequency_hz[n] << ',' << q.omega[n] << ',' << q.lambda[n] << ',' << q.modal_mass[n];
    for (int j = 0; j < 3; ++j) out << ',' << q.slosh_mass(n, j);
    out << ',' << (a.modes.azimuthal ? std::to_string(a.modes.azimuthal->m[n]) : std::string()) << ',';
    if (std::isfinite(trusted_error_estimate(a, n))) out << trusted_error_estimate(a, n);
    // Damping ESTIMATES (docs/damping.md); empty without a viscosity.
    if (a.damping && std::size_t(n) < a.damping->modes.size()) {
      const ModeDampingEstimate& d = a.damping->modes[std::size_t(n)];
      out << ',' << d.zeta << ',' << d.method << ',' << d.zeta_wall << ',' << d.zeta_interior;
      optional_cell(d.stephens);
      optional_cell(d.mikishev);
      optional_cell(d.mikishev_sphere);
    } else {
      out << ",,,,,,,";
    }
    out << '\n';
  }
  return out.str();
}

std::vector<double> dynamic_mass_grid(const DynamicMassModel& model, int points) {
  const double top = model.pole_omega.maxCoeff(), bottom = model.pole_omega.minCoeff();
  const double lo = 0.1 * bottom, hi = 3.0 * top;
  std::vector<double> grid;
  for (int k = 0; k < points; ++k) {
    double w = lo * std::pow(hi / lo, double(k) / (points - 1));
    // Nudge off poles: D is singular there.
    for (Eigen::Index n = 0; n < model.pole_omega.size(); ++n)
      if (std::abs(w - model.pole_omega[n]) < 1e-6 * model.pole_omega[n]) w *= 1.0 + 1e-5;
    grid.push_back(w);
  }
  return grid;
}

PointFields mode_fields(const TankAnalysis& a) {
  PointFields fields;
  const Eigen::Index nv = a.mesh.vertices.rows();
  for (Eigen::Index n = 0; n < a.modes.lambda.size(); ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "mode%02d_potential", int(n + 1));
    fields.emplace_back(name, a.modes.potential.col(n).head(nv));
    Eigen::VectorXd elevation = Eigen::VectorXd::Zero(nv);
    for (Eigen::Index k = 0; k < a.space.surface_nodes.size(); ++k)
      if (a.space.surface_nodes[k] < nv) elevation[a.space.surface_nodes[k]] = a.modes.zeta(k, n);
    std::snprintf(name, sizeof name, "mode%02d_elevation", int(n + 1));
    fields.emplace_back(name, elevation);
  }
  return fields;
}

}  // namespace sloshfem
