// vehicle_report.html: a short self-contained page read from the vehicle's results.json, one
// section for the vehicle level and one per tank (docs/vehicle.md).
#include <cmath>
#include <cstdio>
#include <sstream>

#include "io/report/report_html.hpp"
#include "fem/number_format.hpp"
#include "io/report/pages.hpp"

namespace sloshfem {
namespace {

std::string num(const nlohmann::json& j) {
  if (!j.is_number()) return "&ndash;";
  return format_number(j.get<double>());
}

std::string vector_text(const nlohmann::json& v) {
  std::string out = "(";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v[i]);
  return out + ")";
}

std::string matrix_table(const nlohmann::json& m) {
  std::string out = "<table class=\"m\">";
  for (const auto& row : m) {
    out += "<tr>";
    for (const auto& x : row) out += "<td>" + num(x) + "</td>";
    out += "</tr>";
  }
  return out + "</table>";
}

void vehicle_section(std::ostringstream& html, const nlohmann::json& r) {
  const nlohmann::json& v = r.at("vehicle");
  html << "<h2>Vehicle</h2><table><tr><th>body mass [kg]</th><td>" << num(r["body"]["mass"])
       << "</td></tr><tr><th>reference point = body cg [m]</th><td>" << vector_text(v["reference_point"])
       << "</td></tr><tr><th>apparent acceleration (body frame) [m/s<sup>2</sup>]</th><td>"
       << vector_text(r["acceleration"]) << "</td></tr><tr><th>liquid mass [kg]</th><td>" << num(v["liquid_mass"])
       << "</td></tr><tr><th>liquid cg [m]</th><td>" << vector_text(v["liquid_cg"]) << "</td></tr></table>";
  html << "<h3>Liquid inertia I<sub>l</sub> about the reference point [kg m<sup>2</sup>]</h3>"
       << matrix_table(v["liquid_inertia"]) << "<p>Frozen (rigid) liquid inertia about it:</p>"
       << matrix_table(v["frozen_inertia"]);
  html << "<h3>Coupled modes (body + all tanks)</h3><table><tr><th>#</th><th>kind</th><th>frequency [Hz]</th>"
          "<th>&omega; [rad/s]</th><th>sloshing share</th></tr>";
  for (const auto& m : v["coupled_modes"])
    html << "<tr><td>" << m["index"] << "</td><td>" << html_escape(m["label"].get<std::string>()) << "</td><td>"
         << num(m["frequency_hz"]) << "</td><td>" << num(m["omega"]) << "</td><td>" << num(m["sloshing_fraction"])
         << "</td></tr>";
  html << "</table>";
  if (v.contains("damping")) {
    html << "<p>Damping (ESTIMATES, docs/damping.md): ";
    for (const auto& t : v["damping"]["tanks"])
      html << html_escape(t["name"].get<std::string>()) << (t["computed"].get<bool>() ? " damped" : " undamped (no viscosity)")
           << "; ";
    html << (v.contains("state_space_damped") ? "the damped state space puts 2 &zeta;<sub>n</sub> &omega;<sub>n</sub> "
                                                "on each tank's modes (results.json vehicle.state_space_damped)."
                                              : "no damped model.")
         << "</p>";
  }
  if (v.contains("dynamic_mass")) {
    html << "<h3>Dynamic mass D(&omega;) at the reference point</h3><p>Rows and columns: x, y, z, "
            "&theta;<sub>x</sub>, &theta;<sub>y</sub>, &theta;<sub>z</sub> (kg, kg m, kg m<sup>2</sup>); the full "
            "curve is in dynamic_mass.csv, the state-space realisation in state_space_*.csv.</p><p>D(0):</p>"
         << matrix_table(v["dynamic_mass"]["low_frequency_mass"]) << "<p>D(&infin;):</p>"
         << matrix_table(v["dynamic_mass"]["high_frequency_mass"]);
  }
}

void tank_section(std::ostringstream& html, const nlohmann::json& t) {
  html << "<h2>Tank " << html_escape(t["name"].get<std::string>()) << "</h2><table><tr><th>tank file</th><td>"
       << (t["tank_file"].is_string() ? html_escape(t["tank_file"].get<std::string>()) : std::string("inline"))
       << "</td></tr><tr><th>position [m]</th><td>" << vector_text(t["placement"]["position"])
       << "</td></tr><tr><th>fill</th><td>" << t["fill"]["by"].get<std::string>() << " " << num(t["fill"]["value"])
       << "</td></tr><tr><th>liquid mass [kg]</th><td>" << num(t["liquid_mass"]) << "</td></tr><tr><th>liquid cg "
       << "(body frame) [m]</th><td>" << vector_text(t["liquid_cg"]) << "</td></tr><tr><th>modal dofs of the vehicle"
       << "</th><td>" << t["modal_dofs"]["first"] << " .. "
       << t["modal_dofs"]["first"].get<int>() + t["modal_dofs"]["count"].get<int>() - 1 << "</td></tr></table>";
  html << "<p>Placement rotation (columns: tank axes in body axes):</p>" << matrix_table(t["placement"]["rotation"]);
  html << "<h3>Sloshing modes (tank fixed)</h3><table><tr><th>#</th><th>frequency [Hz]</th><th>slosh mass along "
          "body x, y, z [kg]</th><th>damping ratio &zeta; (estimate)</th></tr>";
  for (const auto& m : t["modes"])
    html << "<tr><td>" << m["index"] << "</td><td>" << num(m["frequency_hz"]) << "</td><td>"
         << vector_text(m["slosh_mass_body_axes"]) << "</td><td>" << num(m.value("zeta_estimate", nlohmann::json()))
         << "</td></tr>";
  html << "</table>";
  if (t.contains("equivalent_model")) {
    const nlohmann::json& e = t["equivalent_model"]["pendulum"];
    html << "<h3>Equivalent pendulum model (body frame)</h3><p>Fixed mass " << num(e["fixed"]["mass"])
         << " kg at " << vector_text(e["fixed"]["position"])
         << " m.</p><table><tr><th>#</th><th>direction</th><th>mass [kg]</th><th>frequency [Hz]</th><th>length [m]"
            "</th><th>hinge [m]</th></tr>";
    for (const auto& o : e["oscillators"])
      html << "<tr><td>" << o["index"] << "</td><td>" << html_escape(o["direction"].get<std::string>()) << "</td><td>"
           << num(o["mass"]) << "</td><td>" << num(o["frequency_hz"]) << "</td><td>" << num(o["length"]) << "</td><td>"
           << vector_text(o["hinge_position"]) << "</td></tr>";
    html << "</table><p>Spring-mass model and fit details: results.json, equivalent_" << html_escape(t["name"].get<std::string>())
         << "_*.csv.</p>";
  }
}

}  // namespace

std::string vehicle_report_html(const nlohmann::json& results) {
  std::ostringstream html;
  const std::string name = results.value("name", std::string("vehicle"));
  html << "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>sloshfem vehicle " << html_escape(name)
       << "</title><style>body{font-family:sans-serif;margin:2em;color:#222;max-width:60em}th{text-align:left}"
          "td,th{padding:2px 6px}table.m td{text-align:right;font-family:monospace}</style></head><body><h1>Vehicle "
       << html_escape(name) << "</h1><p>Vehicle file " << html_escape(results.value("vehicle_file", std::string()))
       << ". Each tank is analysed in its own frame; its coupling is rotated into the body frame and moved to the "
          "body cg with the change-of-point formulas, and the tanks are stacked (docs/vehicle.md).</p>";
  vehicle_section(html, results);
  for (const auto& t : results.at("tanks")) tank_section(html, t);
  html << "</body></html>\n";
  return html.str();
}

}  // namespace sloshfem
