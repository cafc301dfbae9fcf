#include "io/results/equivalent_export.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>

#include "fem/number_format.hpp"
#include "io/results/eigen_json.hpp"

namespace sloshfem {

namespace {

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

std::string modes_text(const std::vector<int>& modes, const char* sep) {
  std::string s;
  for (int n : modes) s += (s.empty() ? "" : sep) + std::to_string(n + 1);
  return s;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string fmt_opt(const char* f, const std::optional<double>& v) { return v ? fmt(f, *v) : std::string("-"); }

nlohmann::json fixed_part_json(const EquivalentModel& m) {
  nlohmann::json fixed = {{"mass", m.fixed_mass},
                          {"mass_fraction", m.fixed_mass / m.liquid_mass},
                          {"plane_mass", {m.plane_fixed_mass.x(), m.plane_fixed_mass.y()}},
                          {"position", to_json(m.fixed_position)},
                          {"height_above_cg", m.fixed_height},
                          {"height_above_bottom", opt(m.above_bottom(m.fixed_height))},
                          {"inertia", to_json(m.fixed_inertia)},
                          {"inertia_about_cg", to_json(m.fixed_inertia_about_cg)}};
  nlohmann::json planar = nlohmann::json::array();
  for (int k = 0; k < 2; ++k) {
    const PlanarFixedPart& p = m.planar_fixed[k];
    planar.push_back({{"plane", k == 0 ? "x" : "y"},
                      {"axis", to_json(p.axis)},
                      {"mass", p.mass},
                      {"mass_fraction", p.mass / m.liquid_mass},
                      {"height_above_cg", p.height},
                      {"height_above_bottom", opt(m.above_bottom(p.height))},
                      {"pitch_inertia", p.pitch_inertia}});
  }
  fixed["planar"] = planar;
  fixed["note"] =
      "planar: Dodge's m_0, z_0, I_0 per lateral plane (axis = direction of motion, I_0 about the fixed mass and the "
      "pitch axis up x axis), the primary fixed part; mass, position, height_*, inertia*: the 3-D fixed part "
      "(secondary: it counts the one-direction oscillators of both planes at once)";
  return fixed;
}

nlohmann::json oscillators_json(const EquivalentModel& m) {
  nlohmann::json osc = nlohmann::json::array();
  for (size_t i = 0; i < m.oscillators.size(); ++i) {
    const auto& o = m.oscillators[i];
    nlohmann::json modes = nlohmann::json::array();
    for (int n : o.modes) modes.push_back(n + 1);
    osc.push_back({{"index", i + 1},
                   {"direction", o.direction},
                   {"modes", modes},
                   {"axis", to_json(o.axis)},
                   {"mass", o.mass},
                   {"mass_fraction", o.mass / m.liquid_mass},
                   {"omega", o.omega},
                   {"frequency_hz", o.omega / (2.0 * std::numbers::pi)},
                   {"stiffness", o.stiffness},
                   {"length", o.length},
                   {"mass_height_above_cg", o.mass_height},
                   {"hinge_height_above_cg", o.hinge_height},
                   {"mass_height_above_bottom", opt(m.above_bottom(o.mass_height))},
                   {"hinge_height_above_bottom", opt(m.above_bottom(o.hinge_height))},
                   {"lateral_offset", o.lateral_offset},
                   {"mass_position", to_json(o.mass_position)},
                   {"hinge_position", to_json(o.hinge_position)},
                   {"omega_y", o.omega_y},
                   {"frequency_hz_y", o.omega_y / (2.0 * std::numbers::pi)},
                   {"stiffness_y", o.stiffness_y},
                   {"length_y", o.length_y},
                   {"hinge_height_y_above_cg", o.hinge_height_y},
                   {"hinge_height_y_above_bottom", opt(m.above_bottom(o.hinge_height_y))},
                   {"hinge_position_y", to_json(o.hinge_position_y)}});
    if (o.zeta) {  // damping ESTIMATES (docs/damping.md)
      osc.back()["zeta_estimate"] = *o.zeta;
      osc.back()["damper_c_estimate"] = 2.0 * *o.zeta * o.mass * o.omega;
      osc.back()["zeta_y_estimate"] = o.zeta_y.value_or(*o.zeta);
      osc.back()["damper_c_y_estimate"] = 2.0 * o.zeta_y.value_or(*o.zeta) * o.mass * o.omega_y;
    }
  }
  return osc;
}

nlohmann::json fit_summary_json(const EquivalentModelSummary& s) {
  nlohmann::json params = nlohmann::json::array();
  for (const auto& p : s.parameter_table)
    params.push_back({{"name", p.name},
                      {"unit", p.unit},
                      {"value", p.value},
                      {"closed_form", p.initial},
                      {"sensitivity", p.sensitivity},
                      {"standard_error", p.standard_error},
                      {"at_bound", p.at_bound},
                      {"held", p.held}});
  nlohmann::json dropped = nlohmann::json::array();
  for (int n : s.dropped_modes) dropped.push_back(n + 1);
  return {{"fitted", s.fitted},
              {"converged", s.converged},
              {"termination", s.termination},
              {"iterations", s.iterations},
              {"band", {s.band_low, s.band_high}},
              {"frequencies", s.frequencies},
              {"residuals", s.residuals},
              {"initial_cost", s.initial_cost},
              {"final_cost", s.final_cost},
              {"relative_residual", s.relative_residual},
              {"max_grid_error", s.max_grid_error},
              {"max_check_error", s.max_check_error},
              {"closed_form_check_error", s.closed_form_check_error},
              {"unrepresentable_fraction", s.unrepresentable_fraction},
              {"max_check_error_full", s.max_check_error_full},
              {"max_check_error_lateral_pitch", s.max_check_error_lateral_pitch},
              {"fixed_frequencies", s.fixed_frequencies},
              {"high_frequency_error", s.high_frequency_error},
              {"static_error", s.static_error},
              {"jacobian_condition", std::isfinite(s.jacobian_condition) ? nlohmann::json(s.jacobian_condition)
                                                                         : nlohmann::json(nullptr)},
              {"length_scale", s.length_scale},
              {"dropped_modes", dropped},
              {"dropped_mass", s.dropped_mass},
              {"parameters", params},
              {"warnings", s.warnings},
              {"notes", s.notes},
              {"seconds", s.seconds}};
}

}  // namespace

nlohmann::json equivalent_model_json(const EquivalentModelFit& fit) {
  const EquivalentModel& m = fit.model;
  nlohmann::json j;
  j["schema"] = "sloshfem.equivalent_model/1";
  j["type"] = to_string(m.type);
  j["units"] = {{"mass", "kg"},           {"length", "m"},          {"omega", "rad/s"}, {"frequency", "Hz"},
                {"stiffness", "N/m"},     {"inertia", "kg m^2"},    {"g", "m/s^2"}};
  j["reference"] = {
      {"heights", "along up from the liquid cg (x_F); *_above_bottom from the lowest wetted point"},
      {"moments", "D_mech and K_mech: force at load_point, moment about load_point (body axes)"},
      {"liquid_cg", to_json(m.liquid_cg)},
      {"up", to_json(m.up)},
      {"lateral_x", to_json(m.lateral_x)},
      {"lateral_y", to_json(m.lateral_y)},
      {"cg_above_bottom", opt(m.cg_above_bottom)},
      {"load_point", to_json(m.load_point)}};
  j["liquid_mass"] = m.liquid_mass;
  j["g"] = m.g;
  j["gravity_stiffness"] = m.gravity_stiffness;
  j["total_mass"] = m.total_mass();
  j["fixed"] = fixed_part_json(m);
  j["oscillators"] = oscillators_json(m);
  j["fit"] = fit_summary_json(fit.summary);
  return j;
}

nlohmann::json equivalent_models_json(const EquivalentModelFit& spring_mass, const EquivalentModelFit& pendulum) {
  return {{"spring_mass", equivalent_model_json(spring_mass)}, {"pendulum", equivalent_model_json(pendulum)}};
}

std::string equivalent_model_csv(const EquivalentModel& m, const EquivalentErrorBars* bars) {
  std::string out =
      "index [-],type [-],direction [-],modes [-],mass [kg],mass_fraction [-],omega [rad/s],frequency [Hz],"
      "stiffness [N/m],length [m],mass_height_above_cg [m],hinge_height_above_cg [m],mass_height_above_bottom [m],"
      "hinge_height_above_bottom [m],lateral_offset [m],axis_x [-],axis_y [-],axis_z [-],omega_y [rad/s],"
      "stiffness_y [N/m],length_y [m],hinge_height_y_above_cg [m],zeta_estimate [-],damper_c_estimate [N s/m],"
      "zeta_y_estimate [-],damper_c_y_estimate [N s/m],pitch_inertia [kg m^2]";
  out += bars ? ",mass_error [kg],mass_height_error [m],hinge_height_error [m],pitch_inertia_error [kg m^2]\n" : "\n";
  auto num = [&](double v) {
    out += ',';
    append_round_trip_number(out, v);
  };
  auto optnum = [&](const std::optional<double>& v) {
    if (v)
      num(*v);
    else
      out += ',';
  };
  for (size_t i = 0; i < m.oscillators.size(); ++i) {
    const auto& o = m.oscillators[i];
    out += std::to_string(i + 1) + "," + to_string(m.type) + "," + o.direction + "," + modes_text(o.modes, ";");
    num(o.mass);
    num(o.mass / m.liquid_mass);
    num(o.omega);
    num(o.omega / (2.0 * std::numbers::pi));
    num(o.stiffness);
    num(o.length);
    num(o.mass_height);
    num(o.hinge_height);
    optnum(m.above_bottom(o.mass_height));
    optnum(m.above_bottom(o.hinge_height));
    num(o.lateral_offset);
    num(o.axis.x());
    num(o.axis.y());
    num(o.axis.z());
    num(o.omega_y);
    num(o.stiffness_y);
    num(o.length_y);
    num(o.hinge_height_y);
    // Damping ESTIMATES (docs/damping.md); empty without a viscosity.
    optnum(o.zeta);
    optnum(o.zeta ? std::optional<double>(2.0 * *o.zeta * o.mass * o.omega) : std::nullopt);
    optnum(o.zeta_y);
    optnum(o.zeta_y ? std::optional<double>(2.0 * *o.zeta_y * o.mass * o.omega_y) : std::nullopt);
    out += ',';
    if (bars) {
      const OscillatorErrorBars none;
      const OscillatorErrorBars& b = i < bars->oscillators.size() ? bars->oscillators[i] : none;
      optnum(b.mass);
      optnum(b.mass_height);
      optnum(b.hinge_height);
      out += ',';
    }
    out += '\n';
  }
  // Dodge's planar fixed parts (one row per lateral plane, type "fixed"): m_0 in mass, z_0 in
  // mass_height_above_cg (and above the bottom), the plane's axis, I_0 in pitch_inertia; the
  // oscillator-only columns are empty.
  for (int k = 0; k < 2; ++k) {
    const PlanarFixedPart& f = m.planar_fixed[std::size_t(k)];
    out += std::string(k == 0 ? "fixed_x" : "fixed_y") + ",fixed," + (k == 0 ? "x" : "y") + ",";
    num(f.mass);
    num(f.mass / m.liquid_mass);
    out += ",,,,";
    num(f.height);
    out += ',';
    optnum(m.above_bottom(f.height));
    out += ",,";
    num(f.axis.x());
    num(f.axis.y());
    num(f.axis.z());
    out += ",,,,,,,,";  // omega_y .. damper_c_y_estimate
    num(f.pitch_inertia);
    if (bars) {
      const PlaneErrorBars& b = bars->planes[std::size_t(k)];
      optnum(b.mass);
      optnum(b.height);
      out += ',';
      optnum(b.pitch_inertia);
    }
    out += '\n';
  }
  return out;
}

nlohmann::json equivalent_error_bars_json(const EquivalentErrorBars& bars) {
  auto reason = [](const std::string& r) { return r.empty() ? nlohmann::json(nullptr) : nlohmann::json(r); };
  nlohmann::json j = {{"method", bars.method}, {"oscillators", nlohmann::json::array()}, {"planes", nlohmann::json::array()}};
  for (const OscillatorErrorBars& o : bars.oscillators)
    j["oscillators"].push_back({{"mass_error", opt(o.mass)},
                                {"mass_height_error", opt(o.mass_height)},
                                {"hinge_height_error", opt(o.hinge_height)},
                                {"reason", reason(o.reason)}});
  for (std::size_t k = 0; k < bars.planes.size(); ++k) {
    const PlaneErrorBars& p = bars.planes[k];
    j["planes"].push_back({{"plane", k == 0 ? "x" : "y"},
                           {"m_0_error", opt(p.mass)},
                           {"z_0_error", opt(p.height)},
                           {"I_0_error", opt(p.pitch_inertia)},
                           {"reason", reason(p.reason)}});
  }
  return j;
}

std::string equivalent_model_table(const EquivalentModel& m) {
  std::string r;
  char buf[512];
  std::snprintf(buf, sizeof buf, "Equivalent %s model: m_L = %.9g kg, g = %.6g m/s^2, %zu oscillator(s), total mass %.12g kg\n",
                to_string(m.type), m.liquid_mass, m.g, m.oscillators.size(), m.total_mass());
  r += buf;
  std::snprintf(buf, sizeof buf, "  Heights along up = (%.4g, %.4g, %.4g) from the liquid cg (%.6g, %.6g, %.6g)%s\n",
                m.up.x(), m.up.y(), m.up.z(), m.liquid_cg.x(), m.liquid_cg.y(), m.liquid_cg.z(),
                m.cg_above_bottom ? fmt("; the cg is %.6g m above the bottom", *m.cg_above_bottom).c_str() : "");
  r += buf;
  for (int k = 0; k < 2; ++k) {
    const PlanarFixedPart& p = m.planar_fixed[k];
    std::snprintf(buf, sizeof buf,
                  "  Planar fixed part (%s plane, Dodge): m_0 = %.9g kg (%.6f m_L) at z_0 = %.6g m above cg (%s above "
                  "bottom), I_0 = %.6g kg m^2\n",
                  k == 0 ? "x" : "y", p.mass, p.mass / m.liquid_mass, p.height,
                  fmt_opt("%.6g m", m.above_bottom(p.height)).c_str(), p.pitch_inertia);
    r += buf;
  }
  std::snprintf(buf, sizeof buf, "  Fixed mass m_0 (3-D, secondary) = %.9g kg (%.6f m_L) at h_0 = %.6g m above cg (%s above bottom)\n",
                m.fixed_mass, m.fixed_mass / m.liquid_mass, m.fixed_height,
                fmt_opt("%.6g m", m.above_bottom(m.fixed_height)).c_str());
  r += buf;
  const Eigen::Matrix3d& I = m.fixed_inertia;
  std::snprintf(buf, sizeof buf, "  I_0 about x_0 [kg m^2]: xx %.6g yy %.6g zz %.6g xy %.3g xz %.3g yz %.3g\n", I(0, 0),
                I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  r += buf;
  std::snprintf(buf, sizeof buf, "  %3s %-3s %-7s %12s %9s %11s %9s %12s %10s %11s %11s %10s %10s\n", "#", "dir", "modes",
                "m [kg]", "m/m_L", "omega[r/s]", "f [Hz]", "k [N/m]", "L [m]", "h_mass/cg", "h_hinge/cg", "h_mass/bot",
                "h_hinge/bot");
  r += buf;
  for (size_t i = 0; i < m.oscillators.size(); ++i) {
    const auto& o = m.oscillators[i];
    std::snprintf(buf, sizeof buf, "  %3zu %-3s %-7s %12.6g %9.6f %11.6g %9.5g %12.6g %10.6g %11.6g %11.6g %10s %10s\n",
                  i + 1, o.direction.c_str(), modes_text(o.modes, ",").c_str(), o.mass, o.mass / m.liquid_mass, o.omega,
                  o.omega / (2.0 * std::numbers::pi), o.stiffness, o.length, o.mass_height, o.hinge_height,
                  fmt_opt("%.6g", m.above_bottom(o.mass_height)).c_str(),
                  fmt_opt("%.6g", m.above_bottom(o.hinge_height)).c_str());
    r += buf;
    if (o.direction == "xy" && o.omega_y != o.omega) {
      std::snprintf(buf, sizeof buf, "  %3s %-3s %-7s %12s %9s %11.6g %9.5g %12.6g %10.6g %11s %11.6g %10s %10s\n", "", "(y)",
                    "", "", "", o.omega_y, o.omega_y / (2.0 * std::numbers::pi), o.stiffness_y, o.length_y, "",
                    o.hinge_height_y, "", fmt_opt("%.6g", m.above_bottom(o.hinge_height_y)).c_str());
      r += buf;
    }
  }
  if (m.type == EquivalentModelType::spring_mass)
    r += "  Spring-mass: mass at h_mass on spring k (L = g/omega^2 and the hinge are the equivalent pendulum's)\n";
  else
    r += "  Pendulum: rod L hinged at h_hinge, mass at h_mass = h_hinge - L (k = m g/L is the equivalent spring)\n";
  r += "  xy: one mass moving in the plane normal to up; a (y) row gives the lateral_y frequency when a mesh split "
       "the pair\n";
  return r;
}

std::string equivalent_full_report(const EquivalentModelFit& fit) {
  return fit.summary.full_report() + equivalent_model_table(fit.model);
}

}  // namespace sloshfem
