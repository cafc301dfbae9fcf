// The report's first section, the GNC summary (results.json gnc_summary, io/results/gnc_summary.hpp),
// and the Damping section (results.json damping: ESTIMATES, docs/damping.md).
#include <algorithm>
#include <string>
#include <vector>

#include "io/report/format.hpp"
#include "io/report/html.hpp"
#include "io/report/json_view.hpp"
#include "io/report/sections.hpp"

namespace sloshfem::report {
namespace {

// "x &plusmn; e", or "x&dagger;" when the bar is null (the footnote says why): an error bar is a
// promise, so a missing one is marked, never shown as zero.
std::string with_bar(const json* value, const json* bar) {
  const auto v = num(value);
  if (!v) return kDash;
  if (const auto e = num(bar)) return fmt(*v) + " &plusmn; " + fmt(*e, 2);
  return fmt(*v) + "<sup>&dagger;</sup>";
}

std::string cell(const json* value) {
  const auto v = num(value);
  return v ? fmt(*v) : std::string(kDash);
}

std::string th(const std::string& name, const std::string& unit) {
  return "<th>" + name + (unit.empty() ? "" : " [" + unit + "]") + "</th>";
}

// " (modes 1, 2)": the 1-based sloshing modes an oscillator stands for (its row number is not a mode number).
std::string modes_of(const json& oscillator) {
  const json* modes = at(oscillator, "modes");
  if (!modes || !modes->is_array() || modes->empty()) return "";
  std::string list;
  for (const json& n : *modes) list += (list.empty() ? "" : ", ") + (n.is_number_integer() ? std::to_string(n.get<long>()) : "?");
  return " (mode" + std::string(modes->size() > 1 ? "s " : " ") + list + ")";
}

// The distinct reasons of the null shape bars, oscillators first, each once.
std::vector<std::string> missing_bar_reasons(const json& g) {
  std::vector<std::string> out;
  for (const char* list : {"oscillators", "planes"})
    if (const json* rows = at(g, list); rows && rows->is_array())
      for (const json& row : *rows)
        if (const auto r = str(at(row, "shape_error_reason")); r && std::find(out.begin(), out.end(), *r) == out.end())
          out.push_back(*r);
  return out;
}

}  // namespace

std::string section_gnc(const json& r) {
  std::string s = h2("gnc");
  const json* g = at(r, "gnc_summary");
  if (!g || !g->is_object()) return s + not_computed("the <code>gnc_summary</code> block is missing") + "</section>\n";
  const auto path = str(at(g, "path"));
  s += "<p>Solved on the <b>" + std::string(path && *path == "meridian" ? "meridian" : "3-D") +
       "</b> path. Heights above the tank's lowest wetted point along up; damping ratios are ESTIMATES "
       "(<a href=\"#damping\">Damping</a>); gnc_summary.csv holds this table.</p>\n";
  s += "<table><tr><th>oscillator (modes)</th>" + th("f", "Hz") + th("&zeta;", "-") + th("&zeta; Stephens", "-") +
       th("&zeta; Mikishev", "-") + th("m<sub>n</sub>", "kg") + th("h<sub>n</sub> above bottom", "m") +
       th("L<sub>n</sub>", "m") + th("hinge above bottom", "m") + "</tr>\n";
  int k = 0;
  if (const json* list = at(g, "oscillators"); list && list->is_array())
    for (const json& o : *list) {
      s += "<tr><td>" + std::to_string(++k) + modes_of(o) + "</td><td>" + with_bar(at(o, "frequency"), at(o, "frequency_error")) +
           "</td><td>" + cell(at(o, "zeta")) + "</td><td>" + cell(at(o, "zeta_stephens")) + "</td><td>" +
           cell(at(o, "zeta_mikishev")) + "</td><td>" + with_bar(at(o, "mass"), at(o, "mass_error")) + "</td><td>" +
           with_bar(at(o, "mass_height_above_bottom"), at(o, "mass_height_error")) + "</td><td>" +
           with_bar(at(o, "pendulum_length"), at(o, "pendulum_length_error")) + "</td><td>" +
           with_bar(at(o, "hinge_height_above_bottom"), at(o, "hinge_height_error")) + "</td></tr>\n";
    }
  s += "</table>\n<table><tr><th>plane</th>" + th("m<sub>0</sub>", "kg") + th("z<sub>0</sub> above bottom", "m") +
       th("I<sub>0</sub>", "kg m<sup>2</sup>") + "</tr>\n";
  if (const json* planes = at(g, "planes"); planes && planes->is_array())
    for (const json& p : *planes)
      s += "<tr><td>" + html_escape(str(at(p, "plane")).value_or("?")) + "</td><td>" +
           with_bar(at(p, "m_0"), at(p, "m_0_error")) + "</td><td>" +
           with_bar(at(p, "z_0_above_bottom"), at(p, "z_0_error")) + "</td><td>" + with_bar(at(p, "I_0"), at(p, "I_0_error")) +
           "</td></tr>\n";
  s += "</table>\n";
  std::vector<Row> rows;
  if (const auto bo = num(at(g, "bond_number"))) rows.push_back({"Bond number Bo = &rho; g L<sup>2</sup> / &sigma;", fmt(*bo), "-"});
  std::string flags;
  if (const json* f = at(g, "flags"); f && f->is_array())
    for (const json& w : *f) flags += (flags.empty() ? "" : "; ") + html_escape(w.is_string() ? w.get<std::string>() : w.dump());
  rows.push_back({"validity flags", flags.empty() ? "none (capillarity negligible, inviscid modes valid)" : flags, ""});
  if (const auto d = str(at_path(g, {"error_bars", "definition"}))) rows.push_back({"error bars", html_escape(*d), ""});
  if (const auto m = str(at_path(g, {"error_bars", "shape_method"})))
    rows.push_back({"shape-dependent bars (m<sub>n</sub>, h<sub>n</sub>, hinge, m<sub>0</sub>, z<sub>0</sub>, I<sub>0</sub>)",
                    html_escape(*m), ""});
  if (const auto m = str(at_path(g, {"error_bars", "missing"}))) rows.push_back({"&dagger; no error bar", html_escape(*m), ""});
  for (const std::string& reason : missing_bar_reasons(*g)) rows.push_back({"&dagger; reason", html_escape(reason), ""});
  return s + kv_table(rows) + "</section>\n";
}

std::string section_damping(const json& r) {
  std::string s = h2("damping");
  const json* d = at(r, "damping");
  if (!d || !d->is_object())
    return s + not_computed("no viscosity: give liquid.viscosity or a liquid name from the table (docs/damping.md)") +
           "</section>\n";
  // The note says ESTIMATE itself; a missing one still gets the word.
  const std::string note = str(at(d, "note")).value_or("");
  s += "<p>" + std::string(note.rfind("ESTIMATE", 0) == 0 ? "" : "ESTIMATES: ") + html_escape(note) + "</p>\n";
  s += "<table><tr><th>mode</th>" + th("&zeta;", "-") + "<th>method</th>" + th("&zeta; wall", "-") +
       th("&zeta; interior", "-") + th("&zeta; ring baffle", "-") + th("&zeta; Stephens", "-") + th("&zeta; Mikishev", "-") +
       th("Stokes layer &delta;", "m") + "</tr>\n";
  if (const json* modes = at(d, "modes"); modes && modes->is_array())
    for (const json& m : *modes)
      s += "<tr><td>" + cell(at(m, "index")) + "</td><td>" + cell(at(m, "zeta")) + "</td><td>" +
           html_escape(str(at(m, "method")).value_or("")) + "</td><td>" + cell(at(m, "zeta_wall")) + "</td><td>" +
           cell(at(m, "zeta_interior")) + "</td><td>" + cell(at(m, "ring_baffle")) + "</td><td>" +
           cell(at(m, "stephens")) + "</td><td>" + cell(at(m, "mikishev")) + "</td><td>" +
           cell(at(m, "boundary_layer_thickness")) + "</td></tr>\n";
  s += "</table>\n";
  std::vector<Row> rows = field_rows(d, {{"liquid", "liquid_name"},
                                         {"kinematic viscosity &nu;", "kinematic_viscosity", "m<sup>2</sup>/s"},
                                         {"Galilei number", "galilei_number", "-"},
                                         {"&zeta; definition", "zeta_definition"},
                                         {"validity", "validity"}});
  if (const json* notes = at(d, "notes"); notes && notes->is_array())
    for (const json& n : *notes) rows.push_back({"note", html_escape(n.is_string() ? n.get<std::string>() : n.dump()), ""});
  return s + kv_table(rows) + "</section>\n";
}

}  // namespace sloshfem::report
