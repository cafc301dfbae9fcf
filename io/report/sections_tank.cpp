#include <algorithm>
#include <cmath>
#include <map>

#include "io/report/format.hpp"
#include "io/report/html.hpp"
#include "io/report/json_view.hpp"
#include "io/report/plots.hpp"
#include "io/report/sections.hpp"

namespace sloshfem::report {

const std::vector<Section>& sections() {
  static const std::vector<Section> list = {
      {"gnc", "GNC summary"},
      {"inputs", "Inputs"},
      {"liquid", "Liquid and free surface"},
      {"mesh", "Mesh summary and quality"},
      {"modes", "Sloshing modes"},
      {"elevation", "Free-surface elevation of the first modes"},
      {"inertia", "Liquid inertia: I<sub>l</sub> versus the frozen inertia (Lomen)"},
      {"reduced", "Reduced coupled model"},
      {"equivalent", "Equivalent mechanical models"},
      {"damping", "Damping (estimates)"},
      {"dynamic-mass", "Dynamic mass D(&omega;) and state space"},
      {"validation", "Validation"},
      {"timings", "Timings and software"},
  };
  return list;
}

std::string h2(const std::string& id) {
  for (const auto& s : sections())
    if (s.id == id) return "<section id=\"" + id + "\">\n<h2>" + s.title + "</h2>\n";
  return "<section>\n";
}

namespace {

std::string flatten_label(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}
}  // namespace

std::optional<double> liquid_mass_of(const json& r) {
  if (const auto m = num(at_path(&r, {"stokes_zhukovsky", "liquid_mass"}))) return m;
  return num(at_path(&r, {"liquid", "mass"}));
}

void flatten(const json& j, const std::string& prefix, std::vector<Row>& rows, int depth) {
  if (j.is_object() && depth < 3) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), flatten_label(prefix, it.key()), rows, depth + 1);
    return;
  }
  rows.push_back({html_escape(prefix), value_html(j, 2), ""});
}

std::string section_inputs(const json& r) {
  std::string s = h2("inputs");
  const json* input = at(r, "input");
  if (!input || !input->is_object()) return s + not_computed("the <code>input</code> block is missing") + "</section>\n";
  std::vector<Row> rows;
  const std::map<std::string, std::string> units = {{"density", "kg/m&sup3;"}, {"gravity", "m/s&sup2;"},
                                                    {"mesh.size", "m"},       {"fill.height", "m"},
                                                    {"mesh.surface_size", "m"},
                                                    {"origin", "m"},          {"radius", "m"},
                                                    {"length", "m"},
                                                    {"liquid.kinematic_viscosity", "m&sup2;/s"},
                                                    {"liquid.surface_tension", "N/m"},
                                                    {"body.mass", "kg"},
                                                    {"body.cg", "m"},
                                                    {"body.inertia", "kg m&sup2;"},
                                                    {"modes", "-"}};
  flatten(*input, "", rows);
  for (auto& row : rows) {
    const auto it = units.find(row.label);
    if (it != units.end()) row.unit = it->second;
  }
  s += "<p>The tank file as read, after the command-line overrides (body frame, SI units).</p>\n" + kv_table(rows);
  return s + "</section>\n";
}

std::string section_liquid(const json& r) {
  std::string s = h2("liquid");
  const json* liquid = at(r, "liquid");
  if (!liquid) s += not_computed("the <code>liquid</code> block is missing");
  else {
    std::vector<Row> rows;
    // The models (Stokes-Zhukovsky, reduced, equivalent) integrate over the curved geometry; the
    // straight-sided mesh is what the volume error below measures.
    const json* sz = at(r, "stokes_zhukovsky");
    const json* mass = at(sz, "liquid_mass") ? at(sz, "liquid_mass") : at(liquid, "mass");
    const json* volume = at(sz, "volume") ? at(sz, "volume") : at(liquid, "volume");
    add_row(rows, "mass m<sub>L</sub>", mass, "kg");
    add_row(rows, "volume", volume, "m&sup3;");
    if (mass != at(liquid, "mass")) {
      add_row(rows, "mass of the straight-sided mesh", at(liquid, "mass"), "kg");
      add_row(rows, "volume of the straight-sided mesh", at(liquid, "volume"), "m&sup3;");
    }
    add_row(rows, "density", at(liquid, "density"), "kg/m&sup3;");
    add_row(rows, "centre of gravity x<sub>F</sub>", at(liquid, "cg"), "m");
    add_row(rows, "fill height", at(liquid, "fill_height"), "m");
    add_row(rows, "fill fraction", at(liquid, "fill_fraction"), "");
    add_row(rows, "volume relative error (mesh vs exact)", at(liquid, "volume_relative_error"), "");
    add_row(rows, "exact volume", at_path(liquid, {"exact", "volume"}), "m&sup3;");
    add_row(rows, "exact cg", at_path(liquid, {"exact", "cg"}), "m");
    s += kv_table(rows);
    if (const auto I = mat(at(liquid, "frozen_inertia")); I && I->rows() == 3 && I->cols() == 3)
      s += "<p>Frozen (rigid) inertia of the liquid about its cg [kg m&sup2;]:</p>" + matrix_html(*I, {"x", "y", "z"}, {"x", "y", "z"}) + "\n";
  }
  const json* fs = at(r, "free_surface");
  s += "<h3>Free surface &Gamma;<sub>0</sub></h3>\n";
  if (!fs) s += not_computed("the <code>free_surface</code> block is missing");
  else if (boolean(at(fs, "present")) == false) s += "<p>No free surface: the cavity is completely filled.</p>\n";
  else {
    std::vector<Row> rows = field_rows(fs, {
        {"area", "area", "m&sup2;"},
        {"centroid x<sub>0</sub>", "centroid", "m"},
        {"normal (up)", "normal", ""},
        {"plane offset (up &middot; x)", "offset", "m"},
        {"area relative error (mesh vs exact)", "area_relative_error", ""}
    });
    s += kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_mesh(const json& r) {
  std::string s = h2("mesh");
  const json* mesh = at(r, "mesh");
  if (!mesh) return s + not_computed("the <code>mesh</code> block is missing") + "</section>\n";
  // A meridian run solved a 2-D section: that mesh first, the revolved tetrahedra are only its picture.
  if (const json* m = at(r, "meridian"); m && m->is_object()) {
    s += "<p>Solved on the <b>meridian</b> section (axisymmetric path, azimuthal Fourier modes): the mesh "
         "that ran is the section below; the tetrahedral mesh after it is the revolved picture for the "
         "plots and mesh.vtu.</p>\n";
    s += kv_table(field_rows(m, {{"section triangles", "triangles"},
                                 {"section nodes", "nodes"},
                                 {"element order", "order"},
                                 {"curved", "curved"},
                                 {"degrees of freedom per azimuthal number", "dofs"},
                                 {"free-surface dofs", "free_surface_dofs"},
                                 {"bulk size", "bulk_size", "m"},
                                 {"size on the free surface", "surface_size", "m"},
                                 {"min angle", "min_angle_deg", "deg"},
                                 {"error-estimate section triangles", "error_estimate_triangles"}}));
    s += "<h3>Revolved picture mesh (not solved)</h3>\n";
  }
  std::vector<Row> rows = field_rows(mesh, {
      {"tetrahedra", "tetrahedra"},
      {"vertices", "vertices"},
      {"boundary facets", "boundary_facets"},
      {"free-surface facets", "free_surface_facets"},
      {"target size h (bulk)", "size", "m"},
      {"size on the free surface", "surface_size", "m"},
      {"element order", "order"},
      {"curved (isoparametric)", "curved"},
      {"degrees of freedom", "dofs"},
      {"free-surface dofs", "free_surface_dofs"},
      {"min dihedral angle", "min_dihedral_deg", "deg"},
      {"max dihedral angle", "max_dihedral_deg", "deg"},
      {"volume relative error (straight-sided tetrahedra)", "volume_relative_error"},
      {"volume relative error (FE model)", "fe_volume_relative_error"},
      {"free-surface max plane deviation", "free_surface_max_plane_deviation", "m"},
      {"connected components", "connected_components"},
      {"boundary components", "boundary_components"},
      {"first Betti number", "first_betti_number"},
      {"simply connected", "simply_connected"}
  });
  s += kv_table(rows);
  const json* strategy = at(mesh, "strategy");
  const bool anisotropic = strategy && strategy->is_string() && strategy->get<std::string>() == "revolved meridian";
  // A revolved section's elements are thin across a rim and long around the axis by design; what
  // bounds their interpolation error is the largest angle (the maximum-angle condition), not the smallest.
  if (const auto d = num(at(mesh, "min_dihedral_deg")); d && *d < 5.0)
    s += anisotropic ? "<p>The smallest dihedral angle is that of the revolved section's anisotropic elements (thin "
                       "across the rims, long around the axis); the largest angle is the one that bounds their "
                       "interpolation error.</p>\n"
                     : "<p class=\"warn\">The smallest dihedral angle is below 5&deg;: expect degraded accuracy.</p>\n";
  return s + "</section>\n";
}

// The mode's error estimate, or "not trusted" where results.json says it cannot be trusted.
std::string estimate_cell(const json& mode) {
  const json* trusted = at(&mode, "error_estimate_trusted");
  if (trusted && trusted->is_boolean() && !trusted->get<bool>()) return "not trusted";
  return num_cell(at(&mode, "relative_error_estimate"));
}

std::string section_modes(const json& r) {
  std::string s = h2("modes");
  const json* modes = at(r, "modes");
  if (!modes || !modes->is_array() || modes->empty())
    return s + not_computed("sloshing modes (run <code>sloshfem modes</code> or <code>analyze</code>)") + "</section>\n";
  bool azimuthal = false;
  for (const json& m : *modes) azimuthal = azimuthal || at(&m, "azimuthal_m");
  s += "<table class=\"data\">\n<tr><th>#</th><th>f [Hz]</th><th>error estimate of &lambda;</th><th>&omega; [rad/s]</th>"
       "<th>&lambda; [1/m]</th>"
       "<th>modal mass &mu; [kg/m&sup2;]</th><th>slosh mass x [kg]</th><th>slosh mass y [kg]</th><th>slosh mass z [kg]</th>";
  if (azimuthal) s += "<th>azimuthal m</th><th>radial index</th><th>purity</th>";
  s += "<th>group</th></tr>\n";
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  const double liquid_mass = liquid_mass_of(r).value_or(0.0);
  for (const json& m : *modes) {
    s += "<tr><td>" + num_cell(at(&m, "index")) + "</td><td>" + num_cell(at(&m, "frequency_hz")) + "</td><td>" +
         estimate_cell(m) + "</td><td>" + num_cell(at(&m, "omega")) + "</td><td>" +
         num_cell(at(&m, "lambda")) + "</td><td>" +
         num_cell(at(&m, "modal_mass")) + "</td>";
    const auto sm = vec3(at(&m, "slosh_mass"));
    for (int j = 0; j < 3; ++j) {
      s += "<td>" + (sm ? fmt_chop((*sm)[j], liquid_mass) : std::string(kDash)) + "</td>";
      if (sm && std::isfinite((*sm)[j])) total[j] += (*sm)[j];
    }
    if (azimuthal)
      s += "<td>" + num_cell(at(&m, "azimuthal_m")) + "</td><td>" + num_cell(at(&m, "radial_index")) + "</td><td>" +
           num_cell(at(&m, "azimuthal_purity")) + "</td>";
    s += "<td>" + num_cell(at(&m, "group")) + "</td></tr>\n";
  }
  s += "</table>\n";
  if (const auto mL = liquid_mass_of(r); mL && *mL > 0)
    s += "<p>Sum of the slosh masses of the listed modes: x " + fmt(total[0] / *mL * 100.0, 4) + "&thinsp;%, y " +
         fmt(total[1] / *mL * 100.0, 4) + "&thinsp;%, z " + fmt(total[2] / *mL * 100.0, 4) +
         "&thinsp;% of the liquid mass (the rest moves with the tank).</p>\n";
  s += "<p>The error estimate is the relative error |&lambda;<sub>h</sub> &minus; &lambda;| / &lambda; estimated by "
       "Richardson extrapolation against a mesh twice as coarse (the frequency error is half of it).</p>\n";
  if (const json* note = at(r, "error_estimate")) {
    if (const json* text = at(note, "note"); text && text->is_string())
      s += "<p>Error estimate: " + html_escape(text->get<std::string>()) + ".</p>\n";
  }
  s += "<p>&lambda; = &omega;&sup2;/g; the slosh mass of mode n along axis j is |c<sub>&alpha;,n,j</sub>|&sup2;/&mu;<sub>n</sub>. "
       "Modes of one degenerate group share a frequency (pairs of a tank of revolution).</p>\n";
  if (const json* solver = at(r, "modal_solver")) {
    std::vector<Row> rows = field_rows(solver, {
        {"method", "method"},
        {"max relative residual", "max_relative_residual"},
        {"max orthonormality error", "max_orthonormality_error"},
        {"block Krylov solves", "block_steps"},
        {"vectors per solve", "block_size"},
        {"operator applications", "operator_applications"},
        {"factorisation", "factor_seconds", "s"},
        {"eigen-solve", "eigen_seconds", "s"}
    });
    s += "<h3>Modal solver</h3>\n" + kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_elevation(const json& r, const ReportGeometry& g) {
  std::string s = h2("elevation");
  const json* modes = at(r, "modes");
  const bool have_geometry = g.surface_points.rows() >= 3 && g.surface_triangles.rows() > 0 &&
                             g.surface_elevation.rows() == g.surface_points.rows() && g.surface_elevation.cols() > 0 &&
                             g.surface_points.allFinite();
  if (!have_geometry) {
    if (!modes || !modes->is_array() || modes->empty()) return s + not_computed("sloshing modes") + "</section>\n";
    return s + "<p class=\"missing\">Not available: no free-surface geometry was passed to the report.</p>\n</section>\n";
  }
  const Eigen::Index count = std::min<Eigen::Index>(4, g.surface_elevation.cols());
  s += "<p>Elevation &eta; of the free surface (mode shapes, each scaled by its own maximum, arbitrary sign), "
       "seen from above; horizontal axis body " + html_escape(vec_text(g.surface_axes.col(0))) + ", vertical axis body " +
       html_escape(vec_text(g.surface_axes.col(1))) + ". Blue: trough, red: crest, white: nodal line.</p>\n"
       "<div class=\"figures\">\n";
  for (Eigen::Index k = 0; k < count; ++k) {
    std::string caption = "Mode " + fmt_int(k + 1);
    if (modes && modes->is_array() && std::size_t(k) < modes->size()) {
      const json& m = (*modes)[std::size_t(k)];
      if (const auto f = num(at(&m, "frequency_hz"))) caption += ": " + fmt(*f) + " Hz";
      if (at(&m, "azimuthal_m")) caption += ", m = " + num_cell(at(&m, "azimuthal_m"));
    }
    s += "<figure>" + elevation_svg(g, k, int(k)) + "<figcaption>" + caption + "</figcaption></figure>\n";
  }
  return s + "</div>\n</section>\n";
}

std::string section_inertia(const json& r) {
  std::string s = h2("inertia");
  s += "<p class=\"explain\">Lomen&rsquo;s hypothesis of a flow irrotational relative to the tank makes the liquid "
       "respond to a tank rotation like a frozen rigid body, with the frozen inertia. The liquid of the paper is "
       "irrotational in the Galilean frame and has the smaller inertia I<sub>l</sub> = &rho;<sub>L</sub> &int; "
       "&nabla;&beta;<sub>j</sub>&middot;&nabla;&beta;<sub>k</sub>; the difference matters for attitude control, "
       "since it is the rotational inertia the liquid adds to the vehicle.</p>\n";
  const json* li = at(r, "liquid_inertia");
  if (!li) return s + not_computed("the liquid inertia I<sub>l</sub> (run <code>sloshfem analyze</code>)") + "</section>\n";
  const auto Il = mat(at(li, "I_l"));
  const auto If = mat(at(li, "frozen_inertia"));
  const bool il_ok = Il && Il->rows() == 3 && Il->cols() == 3, if_ok = If && If->rows() == 3 && If->cols() == 3;
  std::vector<Row> rows;
  add_row(rows, "reference point &xi; (moments about it)", at(li, "reference_point"), "m");
  if (const auto ref = str(at(li, "reference"))) rows.push_back({"reference", html_escape(*ref), ""});
  add_row(rows, "|I<sub>l</sub>|<sub>F</sub> / |frozen|<sub>F</sub>", at(li, "ratio"));
  s += kv_table(rows);
  s += "<div class=\"figures\">";
  const std::vector<std::string> axes = {"x", "y", "z"};
  s += "<figure><figcaption>I<sub>l</sub> [kg m&sup2;]</figcaption>" +
       (il_ok ? matrix_html(*Il, axes, axes) : std::string(not_computed("I_l"))) + "</figure>";
  s += "<figure><figcaption>frozen inertia about &xi; [kg m&sup2;]</figcaption>" +
       (if_ok ? matrix_html(*If, axes, axes) : std::string(not_computed("frozen inertia"))) + "</figure></div>\n";
  if (il_ok && if_ok) {
    s += "<table class=\"data\"><tr><th>axis</th><th>I<sub>l</sub> [kg m&sup2;]</th><th>frozen [kg m&sup2;]</th>"
         "<th>I<sub>l</sub> / frozen</th></tr>\n";
    for (int j = 0; j < 3; ++j) {
      const double a = (*Il)(j, j), b = (*If)(j, j);
      s += "<tr><td>" + axes[std::size_t(j)] + "</td><td>" + fmt(a) + "</td><td>" + fmt(b) + "</td><td>" +
           (std::abs(b) > 0 ? fmt(a / b, 4) : std::string(kDash)) + "</td></tr>\n";
    }
    s += "</table>\n";
  }
  if (const json* sz = at(r, "stokes_zhukovsky")) {
    std::vector<Row> zr;
    add_row(zr, "free-surface centroid x<sub>0</sub>", at(sz, "x0"), "m");
    add_row(zr, "frozen-liquid cg x<sub>F</sub>", at(sz, "x_F"), "m");
    add_row(zr, "&ell;<sub>0</sub> = x<sub>F</sub> &minus; &xi;", at(sz, "ell0"), "m");
    s += "<h3>Stokes&ndash;Zhukovsky quantities</h3>\n" + kv_table(zr);
    if (const json* res = at(sz, "residuals"); res && res->is_object()) {
      std::vector<Row> rr;
      for (auto it = res->begin(); it != res->end(); ++it) rr.push_back({html_escape(it.key()), value_html(it.value()), ""});
      s += "<p>Discrete identities of the paper (dimensionless residuals, rounding level expected):</p>\n" + kv_table(rr);
    }
  }
  return s + "</section>\n";
}

}  // namespace sloshfem::report
