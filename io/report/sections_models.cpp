#include <numbers>
#include <set>

#include "io/report/format.hpp"
#include "io/report/html.hpp"
#include "io/report/json_view.hpp"
#include "io/report/plots.hpp"
#include "io/report/sections.hpp"
#include "io/report/sketch.hpp"

namespace sloshfem::report {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string model_title(const std::string& type) {
  if (type == "spring_mass") return "Spring&ndash;mass model";
  if (type == "pendulum") return "Pendulum model";
  return html_escape(type);
}

std::string equivalent_tables(const json& m, const std::string& type) {
  std::string s;
  std::vector<Row> rows = field_rows(&m, {
      {"liquid mass m<sub>L</sub>", "liquid_mass", "kg"},
      {"total mass of the model", "total_mass", "kg"},
      {"g", "g", "m/s&sup2;"},
      {"gravity stiffness", "gravity_stiffness"}
  });
  add_row(rows, "liquid cg (heights measured from it)", at_path(&m, {"reference", "liquid_cg"}), "m");
  add_row(rows, "cg above bottom", at_path(&m, {"reference", "cg_above_bottom"}), "m");
  s += kv_table(rows);
  if (const json* f = at(&m, "fixed")) {
    std::vector<Row> fr = field_rows(f, {
        {"fixed mass m<sub>0</sub>", "mass", "kg"},
        {"m<sub>0</sub> / m<sub>L</sub>", "mass_fraction"},
        {"height above cg h<sub>0</sub>", "height_above_cg", "m"},
        {"height above bottom", "height_above_bottom", "m"},
        {"position x<sub>0</sub>", "position", "m"},
        {"inertia I<sub>0</sub> about x<sub>0</sub>", "inertia", "kg m&sup2;"}
    });
    s += "<h4>Fixed part</h4>\n" + kv_table(fr);
  }
  const json* osc = at(&m, "oscillators");
  if (osc && osc->is_array() && !osc->empty()) {
    const bool pendulum = type == "pendulum";
    s += "<h4>Oscillators</h4>\n<table class=\"data\"><tr><th>#</th><th>direction</th><th>modes</th><th>mass [kg]</th>"
         "<th>m<sub>n</sub>/m<sub>L</sub></th><th>f [Hz]</th>" +
         std::string(pendulum ? "<th>length L [m]</th><th>hinge above cg [m]</th><th>mass above cg [m]</th>"
                              : "<th>stiffness k [N/m]</th><th>mass above cg [m]</th><th>(equiv. length [m])</th>") +
         "<th>above bottom [m]</th></tr>\n";
    for (const json& o : *osc) {
      s += "<tr><td>" + num_cell(at(&o, "index")) + "</td><td class=\"t\">" + num_cell(at(&o, "direction")) + "</td><td>" +
           value_html(at(&o, "modes") ? *at(&o, "modes") : json()) + "</td><td>" + num_cell(at(&o, "mass")) + "</td><td>" +
           num_cell(at(&o, "mass_fraction")) + "</td><td>" + num_cell(at(&o, "frequency_hz")) + "</td>";
      if (pendulum)
        s += "<td>" + num_cell(at(&o, "length")) + "</td><td>" + num_cell(at(&o, "hinge_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "mass_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "hinge_height_above_bottom")) + " (hinge)</td>";
      else
        s += "<td>" + num_cell(at(&o, "stiffness")) + "</td><td>" + num_cell(at(&o, "mass_height_above_cg")) + "</td><td>" +
             num_cell(at(&o, "length")) + "</td><td>" + num_cell(at(&o, "mass_height_above_bottom")) + "</td>";
      s += "</tr>\n";
    }
    s += "</table>\n";
  } else {
    s += "<p class=\"missing\">No oscillators.</p>\n";
  }
  if (const json* fit = at(&m, "fit")) {
    std::vector<Row> fr = field_rows(fit, {
        {"fitted (Ceres)", "fitted"},
        {"converged", "converged"},
        {"iterations", "iterations"},
        {"relative residual", "relative_residual"},
        {"max error on the fit grid", "max_grid_error"},
        {"max error at check frequencies (representable part of D)", "max_check_error"},
        {"part of D not representable by point masses", "unrepresentable_fraction"},
        {"max error against D, all entries", "max_check_error_full"},
        {"max error against D, lateral and pitch entries", "max_check_error_lateral_pitch"},
        {"high-frequency error", "high_frequency_error"},
        {"static error", "static_error"},
        {"termination", "termination"}
    });
    s += "<h4>Fit of D<sub>mech</sub>(&omega;) to D(&omega;)</h4>\n" + kv_table(fr);
    for (const char* key : {"warnings", "notes"}) {
      const auto list = strings(at(fit, key));
      if (list.empty()) continue;
      s += std::string("<ul class=\"") + (std::string(key) == "warnings" ? "warn" : "notes") + "\">";
      for (const auto& w : list) s += "<li>" + html_escape(w) + "</li>";
      s += "</ul>\n";
    }
  }
  return s;
}

}  // namespace

std::string section_reduced(const json& r) {
  std::string s = h2("reduced");
  const json* rm = at(r, "reduced_model");
  if (!rm) s += not_computed("the reduced coupled model (run <code>sloshfem analyze</code>)");
  else {
    const auto names = strings(at(rm, "dof_names"));
    const auto M = mat(at(rm, "M")), K = mat(at(rm, "K"));
    const auto units = strings(at(rm, "dof_units"));
    const long size = M ? long(M->rows()) : long(names.size());
    std::vector<Row> rows;
    rows.push_back({"size", size > 0 ? fmt_int(size) + (size >= 6 ? " (" + fmt_int(size - 6) + " sloshing modes + 6 rigid dofs)" : "")
                                     : std::string(kDash), ""});
    add_row(rows, "gravity stiffness K<sub>&theta;&theta;</sub>", at(rm, "gravity_stiffness"));
    add_row(rows, "sloshing modes retained N", at(rm, "num_modes"));
    add_row(rows, "sloshing modes available", at(rm, "available_modes"));
    add_row(rows, "choice of N", at(rm, "truncation"));
    s += kv_table(rows);
    if (!names.empty()) {
      const bool diag = M && K && M->rows() == long(names.size()) && K->rows() == M->rows() && M->cols() == M->rows() &&
                        K->cols() == K->rows();
      s += "<table class=\"data\"><tr><th>dof</th>" + std::string(units.size() == names.size() ? "<th>unit</th>" : "") +
           (diag ? "<th>M<sub>ii</sub></th><th>K<sub>ii</sub></th>" : "") + "</tr>\n";
      for (std::size_t i = 0; i < names.size(); ++i) {
        s += "<tr><td class=\"t\">" + html_escape(names[i]) + "</td>";
        if (units.size() == names.size()) s += "<td class=\"t\">" + html_escape(units[i]) + "</td>";
        if (diag) s += "<td>" + fmt((*M)(long(i), long(i))) + "</td><td>" + fmt((*K)(long(i), long(i))) + "</td>";
        s += "</tr>\n";
      }
      s += "</table>\n";
    }
  }
  s += "<h3>Coupled modes (tank free, liquid and body together)</h3>\n";
  const json* cm = at(r, "coupled_modes");
  const json* list = cm;  // the list, or {computed: false, reason}
  if (!list || !list->is_array() || list->empty()) {
    if (const auto note = str(at(cm, "reason")))
      s += "<p class=\"missing\">Not computed: " + html_escape(*note) + "</p>\n";
    else s += not_computed("coupled modes (they need a <code>body</code> block and <code>analyze</code>)");
  } else {
    s += "<table class=\"data\"><tr><th>#</th><th>kind</th><th>label</th><th>&omega; [rad/s]</th><th>f [Hz]</th>"
         "<th>sloshing fraction</th></tr>\n";
    int k = 0;
    for (const json& m : *list)
      s += "<tr><td>" + fmt_int(++k) + "</td><td class=\"t\">" + num_cell(at(&m, "kind")) + "</td><td class=\"t\">" +
           num_cell(at(&m, "label")) +
           "</td><td>" + num_cell(at(&m, "omega")) + "</td><td>" + num_cell(at(&m, "frequency_hz")) + "</td><td>" +
           num_cell(at(&m, "sloshing_fraction")) + "</td></tr>\n";
    s += "</table>\n";
  }
  return s + "</section>\n";
}

std::string section_equivalent(const json& r, const ReportGeometry& g) {
  std::string s = h2("equivalent");
  const json* em = at(r, "equivalent_model");
  if (!em || !em->is_object())
    return s + not_computed("equivalent mechanical models (run <code>sloshfem analyze</code>)") + "</section>\n";
  std::vector<std::string> types;
  for (const char* t : {"spring_mass", "pendulum"})
    if (at(em, t) && at(em, t)->is_object()) types.push_back(t);
  s += "<p>Fixed mass m<sub>0</sub> plus one oscillator per lateral mode or degenerate pair (NASA SP-106 / Dodge form); "
       "its dynamic mass D<sub>mech</sub>(&omega;) reproduces D(&omega;) of the reduced model. Heights are measured "
       "along up from the liquid cg.</p>\n";
  for (const char* key : {"warnings", "notes"}) {
    const auto list = strings(at(em, key));
    if (list.empty()) continue;
    s += "<ul class=\"warn\">";
    for (const auto& w : list) s += "<li>" + html_escape(w) + "</li>";
    s += "</ul>\n";
  }
  if (types.empty()) {
    if (const auto reason = str(at(em, "reason"))) return s + not_computed(html_escape(*reason)) + "</section>\n";
    return s + not_computed("neither a spring&ndash;mass nor a pendulum model is present") + "</section>\n";
  }
  for (const auto& type : types) {
    s += "<h3>" + model_title(type) + "</h3>\n" + equivalent_tables(*at(em, type), type);
  }
  s += "<h3>Sketch (to scale)</h3>\n<div class=\"figures\">\n";
  const bool profile = g.tank_profile.rows() >= 3;
  for (const auto& type : types) {
    const json& m = *at(em, type);
    const std::string& t = type;
    std::vector<std::string> off;
    const std::string svg = sketch_svg(m, t, g, r, off);
    if (svg.empty()) continue;
    std::string note;
    for (std::size_t i = 0; i < off.size(); ++i) note += (i ? "; " : "") + html_escape(off[i]);
    s += "<figure>" + svg + "<figcaption>" + model_title(t) +
         ": tank section, liquid (blue), fixed mass (square), slosh masses (discs, area &prop; mass)" +
         (t == "pendulum" ? ", hinges (triangles)" : ", springs to the wall") +
         (note.empty() ? std::string() : ". Outside the sketch (lateral, up): " + note) + ".</figcaption></figure>\n";
  }
  s += "</div>\n";
  if (!profile) s += "<p class=\"missing\">Tank outline not available: masses drawn without the tank.</p>\n";
  return s + "</section>\n";
}

std::string section_dynamic_mass(const json& r) {
  std::string s = h2("dynamic-mass");
  const auto curves = dynamic_mass_curves(r);
  if (!curves) s += not_computed("the dynamic mass D(&omega;) (run <code>sloshfem analyze</code>)");
  else {
    s += "<p>Load the tank applies to the liquid per unit prescribed acceleration, L = D(&omega;) u&Prime; + K<sub>s</sub> u "
         "(force at &xi;, moment about &xi;, body axes); log magnitude versus frequency, from the " + curves->source +
         ". Dashed red lines: sloshing poles &omega;<sub>n</sub>/2&pi;.</p>\n<div class=\"figures\">\n";
    for (std::size_t k = 0; k < curves->series.size(); ++k)
      s += "<figure>" +
           log_plot_svg(curves->f, curves->series[k].second, curves->poles_hz, curves->series[k].first,
                        k < curves->units.size() ? curves->units[k] : "", int(k)) +
           "<figcaption>" + curves->series[k].first + (k == 0 && curves->series.size() == 2 ? " (lateral)" : "") +
           (k == 1 && curves->series.size() == 2 ? " (pitch)" : "") + "</figcaption></figure>\n";
    s += "</div>\n";
    if (const json* dm = at(r, "dynamic_mass")) {
      std::vector<Row> rows;
      add_row(rows, "reference point &xi;", at(dm, "reference_point"), "m");
      add_row(rows, "convention", at(dm, "convention"));
      const std::vector<std::string> dofs = strings(at(dm, "dof_names"));
      const std::vector<std::string>& names = dofs.size() == 6 ? dofs : std::vector<std::string>{};
      if (const auto pw = vec(at(dm, "pole_omega")); pw && pw->size() > 0) {
        std::string poles;
        for (Eigen::Index n = 0; n < pw->size(); ++n) poles += (n ? ", " : "") + fmt((*pw)[n] / kTwoPi);
        rows.push_back({"poles &omega;<sub>n</sub>/2&pi;", poles, "Hz"});
      }
      for (const auto& [key, label] : std::vector<std::pair<const char*, const char*>>{
               {"high_frequency_mass", "D(&infin;), the rigid (impulsive) part"},
               {"low_frequency_mass", "D(0)"},
               {"static_stiffness", "K<sub>s</sub> (hydrostatic stiffness)"}})
        if (const auto D = mat(at(dm, key)); D && D->rows() == 6 && D->cols() == 6)
          rows.push_back({label, matrix_html(*D, names, names), ""});
      add_row(rows, "table", at(dm, "csv"));
      if (!rows.empty()) s += kv_table(rows);
    }
  }
  s += "<h3>State-space model</h3>\n";
  const json* ss = at(r, "state_space");
  if (!ss) s += not_computed("the state-space model (run <code>sloshfem analyze</code>)");
  else {
    std::vector<Row> rows;
    for (const char* k : {"A", "B", "C", "D"})
      if (const auto m = mat(at(ss, k)))
        rows.push_back({k, fmt_int(m->rows()) + " &times; " + fmt_int(m->cols()), ""});
    for (const auto& [label, key] : std::vector<std::pair<const char*, const char*>>{
             {"states", "state_names"}, {"inputs", "input_names"}, {"outputs", "output_names"}})
      add_row(rows, label, at(ss, key));
    add_row(rows, "reference point", at(ss, "reference_point"), "m");
    s += "<p>x&prime; = A x + B u, y = C x + D u with u the tank accelerations and y the load (force at &xi;, moment "
         "about &xi;); add K<sub>s</sub> (&xi;, &theta;) for the hydrostatic part.</p>\n" + kv_table(rows);
  }
  return s + "</section>\n";
}

std::string section_validation(const json& r) {
  std::string s = h2("validation");
  const json* v = at(r, "validation");
  const json* list = v;
  if (!list || !list->is_array() || list->empty())
    return s + not_computed("no <code>validation</code> block (analyze adds one when the tank is an analytic case: upright cylinder, rectangular box)") +
           "</section>\n";
  int passed = 0, total = 0;
  std::string rows;
  for (const json& row : *list) {
    std::optional<bool> ok = boolean(at(&row, "passed"));
    const auto err = num(at(&row, "relative_error")), tol = num(at(&row, "tolerance"));
    if (!ok && err && tol) ok = *err <= *tol;
    ++total;
    if (ok.value_or(false)) ++passed;
    rows += "<tr><td class=\"t\">" + num_cell(at(&row, "case")) + "</td><td class=\"t\">" +
            num_cell(at(&row, "quantity")) +
            "</td><td>" + num_cell(at(&row, "exact")) + "</td><td>" + num_cell(at(&row, "computed")) + "</td><td>" +
            num_cell(at(&row, "relative_error")) + "</td><td>" + num_cell(at(&row, "tolerance")) + "</td><td class=\"" +
            (ok ? (*ok ? "pass\">PASS" : "fail\">FAIL") : "\">&mdash;") + "</td></tr>\n";
  }
  s += "<p class=\"" + std::string(passed == total ? "pass" : "fail") + "\">" + fmt_int(passed) + " of " + fmt_int(total) +
       " checks passed.</p>\n<table class=\"data\"><tr><th>case</th><th>quantity</th><th>exact</th><th>computed</th>"
       "<th>relative error</th><th>tolerance</th><th>status</th></tr>\n" + rows + "</table>\n";
  return s + "</section>\n";
}

std::string section_timings(const json& r) {
  std::string s = h2("timings");
  const json* t = at(r, "timings");
  if (!t || !t->is_object() || t->empty()) s += not_computed("timings");
  else {
    std::vector<Row> rows;
    double total = 0.0;
    for (auto it = t->begin(); it != t->end(); ++it) {
      if (it.value().is_number()) total += it.value().get<double>();
      rows.push_back({html_escape(it.key()), value_html(it.value()), it.value().is_number() ? "s" : ""});
    }
    if (!t->contains("total")) rows.push_back({"<em>sum of the stages</em>", fmt(total), "s"});
    s += kv_table(rows);
    s += "<p>total: wall clock of the whole run. error_estimate: the time the run waited for the coarser "
         "solve of the error estimate, which runs concurrently from the mesh stage on (its own work overlaps "
         "the other stages). reduced_model includes mode selection, coupled modes, D(&omega;), the state space "
         "and equivalent_fits; the damping estimates are inside modes.</p>\n";
  }
  s += "<h3>Software</h3>\n";
  std::vector<Row> rows;
  if (const json* sw = at(r, "software"); sw && sw->is_object()) flatten(*sw, "", rows);
  add_row(rows, "results schema", at(r, "schema"));
  s += rows.empty() ? not_computed("software versions") : kv_table(rows);
  return s + "</section>\n";
}

std::string section_other(const json& r) {
  static const std::set<std::string> known = {
      "schema",      "software",        "input",         "liquid",         "free_surface",     "mesh",
      "modes",       "modal_solver",    "timings",       "liquid_inertia", "stokes_zhukovsky", "reduced_model",
      "coupled_modes", "dynamic_mass",  "state_space",   "equivalent_model", "validation", "gnc_summary", "damping"};
  std::vector<Row> rows;
  if (r.is_object())
    for (auto it = r.begin(); it != r.end(); ++it)
      if (!known.count(it.key())) rows.push_back({html_escape(it.key()), value_html(it.value(), 1), ""});
  if (rows.empty()) return "";
  return "<section id=\"other\">\n<h2>Other results</h2>\n" + kv_table(rows) + "</section>\n";
}

}  // namespace sloshfem::report
