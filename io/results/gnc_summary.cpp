#include "io/results/gnc_summary.hpp"

#include <algorithm>
#include <cmath>

#include "fem/number_format.hpp"

namespace sloshfem {
namespace {

using json = nlohmann::json;

const json* find(const json& j, std::initializer_list<const char*> path) {
  const json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
  }
  return at;
}

json value_or_null(const json* j) { return j ? *j : json(); }

// The largest relative eigenvalue error estimate of the (1-based) modes, null without one.
json largest_estimate(const json& results, const json& modes) {
  const json* list = find(results, {"modes"});
  if (!list || !list->is_array()) return json();
  double worst = -1.0;
  for (const json& n : modes) {
    const std::size_t i = n.get<std::size_t>();
    if (i < 1 || i > list->size()) return json();
    const json* e = find((*list)[i - 1], {"relative_error_estimate"});
    if (!e || !e->is_number()) return json();
    worst = std::max(worst, e->get<double>());
  }
  return worst >= 0.0 ? json(worst) : json();
}

// Damping of the oscillator's first mode (ESTIMATES, docs/damping.md).
json mode_damping(const json& results, const json& modes, const char* key) {
  const json* list = find(results, {"damping", "modes"});
  if (!list || !list->is_array() || modes.empty()) return json();
  const std::size_t i = modes.front().get<std::size_t>();
  if (i < 1 || i > list->size()) return json();
  return value_or_null(find((*list)[i - 1], {key}));
}

// The shape-dependent bars of oscillator k (equivalent_model.shape_error_bars), null without them.
json shape_bar(const json& results, std::size_t k, const char* key) {
  const json* list = find(results, {"equivalent_model", "shape_error_bars", "oscillators"});
  if (!list || !list->is_array() || k >= list->size()) return json();
  return value_or_null(find((*list)[k], {key}));
}

json oscillator_row(const json& results, std::size_t k, const json& spring, const json* pendulum) {
  const json modes = value_or_null(find(spring, {"modes"}));
  const json estimate = modes.is_array() ? largest_estimate(results, modes) : json();
  const double f = spring.at("frequency_hz").get<double>();
  json row = {{"modes", modes},
              {"direction", value_or_null(find(spring, {"direction"}))},
              {"frequency", f},
              {"frequency_error", estimate.is_number() ? json(0.5 * f * estimate.get<double>()) : json()},
              {"relative_eigenvalue_error", estimate},
              {"zeta", modes.is_array() ? mode_damping(results, modes, "zeta") : json()},
              {"zeta_stephens", modes.is_array() ? mode_damping(results, modes, "stephens") : json()},
              {"zeta_mikishev", modes.is_array() ? mode_damping(results, modes, "mikishev") : json()},
              {"mass", spring.at("mass")},
              {"mass_error", shape_bar(results, k, "mass_error")},
              {"mass_height_above_bottom", value_or_null(find(spring, {"mass_height_above_bottom"}))},
              {"mass_height_error", shape_bar(results, k, "mass_height_error")},
              {"shape_error_reason", shape_bar(results, k, "reason")}};
  const json* length = pendulum ? find(*pendulum, {"length"}) : nullptr;
  row["pendulum_length"] = value_or_null(length);
  row["pendulum_length_error"] =
      length && estimate.is_number() ? json(length->get<double>() * estimate.get<double>()) : json();
  row["hinge_height_above_bottom"] = pendulum ? value_or_null(find(*pendulum, {"hinge_height_above_bottom"})) : json();
  row["hinge_height_error"] = shape_bar(results, k, "hinge_height_error");
  return row;
}

}  // namespace

nlohmann::json gnc_summary_json(const nlohmann::json& results) {
  json s = json::object();
  const json* method = find(results, {"method"});
  s["path"] = method && method->is_string() && method->get<std::string>() == "axisymmetric" ? "meridian" : "3d";
  s["oscillators"] = json::array();
  s["planes"] = json::array();
  const json* springs = find(results, {"equivalent_model", "spring_mass", "oscillators"});
  const json* pendulums = find(results, {"equivalent_model", "pendulum", "oscillators"});
  if (springs && springs->is_array())
    for (std::size_t k = 0; k < springs->size(); ++k) {
      const json* p = pendulums && pendulums->is_array() && k < pendulums->size() ? &(*pendulums)[k] : nullptr;
      s["oscillators"].push_back(oscillator_row(results, k, (*springs)[k], p));
    }
  const json* plane_bars = find(results, {"equivalent_model", "shape_error_bars", "planes"});
  if (const json* planes = find(results, {"equivalent_model", "spring_mass", "fixed", "planar"}); planes && planes->is_array())
    for (std::size_t k = 0; k < planes->size(); ++k) {
      const json& p = (*planes)[k];
      const json* bar = plane_bars && plane_bars->is_array() && k < plane_bars->size() ? &(*plane_bars)[k] : nullptr;
      auto bar_of = [&](const char* key) { return bar ? value_or_null(find(*bar, {key})) : json(); };
      s["planes"].push_back({{"plane", value_or_null(find(p, {"plane"}))},
                             {"axis", value_or_null(find(p, {"axis"}))},
                             {"m_0", value_or_null(find(p, {"mass"}))},
                             {"m_0_error", bar_of("m_0_error")},
                             {"z_0_above_bottom", value_or_null(find(p, {"height_above_bottom"}))},
                             {"z_0_error", bar_of("z_0_error")},
                             {"I_0", value_or_null(find(p, {"pitch_inertia"}))},
                             {"I_0_error", bar_of("I_0_error")},
                             {"shape_error_reason", bar ? bar_of("reason") : json("no shape error estimate in this run")}});
    }
  s["bond_number"] = value_or_null(find(results, {"flow_regime", "bond_number"}));
  s["flags"] = find(results, {"flow_regime", "warnings"}) ? *find(results, {"flow_regime", "warnings"}) : json::array();
  const json* method_used = find(results, {"equivalent_model", "shape_error_bars", "method"});
  s["error_bars"] = {
      {"definition", "frequency_error = f e / 2 and pendulum_length_error = L e, e = the largest relative eigenvalue "
                     "error estimate of the oscillator's modes (first-order sensitivity of f = sqrt(g lambda) / 2 pi "
                     "and L = 1 / lambda); the slosh mass, its height, the hinge height and m_0, z_0, I_0 depend on "
                     "the mode shapes: their bars compare the closed-form models of this discretisation and of the "
                     "error estimate's second one (shape_method)"},
      {"shape_method", method_used && method_used->is_string() ? *method_used : json()},
      {"missing", "a null bar is not zero: shape_error_reason says why it could not be given (no second "
                  "discretisation, an untrusted eigenvalue estimate, or modes the two discretisations match ambiguously)"}};
  s["units"] = {{"frequency", "Hz"}, {"mass", "kg"}, {"height", "m"}, {"length", "m"}, {"I_0", "kg m^2"},
                {"zeta", "-"}, {"bond_number", "-"}};
  return s;
}

std::string gnc_summary_csv(const nlohmann::json& summary) {
  std::string out =
      "kind [-],name [-],frequency [Hz],frequency_error [Hz],zeta [-],zeta_stephens [-],zeta_mikishev [-],mass [kg],"
      "mass_height_above_bottom [m],pendulum_length [m],pendulum_length_error [m],hinge_height_above_bottom [m],"
      "I_0 [kg m^2],mass_error [kg],mass_height_error [m],hinge_height_error [m],I_0_error [kg m^2]\n";
  auto cell = [&](const json* j) {
    out += ',';
    if (j && j->is_number()) append_round_trip_number(out, j->get<double>());
  };
  int k = 0;
  for (const json& o : summary.at("oscillators")) {
    out += "oscillator,mode" + std::to_string(++k);
    for (const char* key : {"frequency", "frequency_error", "zeta", "zeta_stephens", "zeta_mikishev", "mass",
                            "mass_height_above_bottom", "pendulum_length", "pendulum_length_error",
                            "hinge_height_above_bottom"})
      cell(find(o, {key}));
    out += ',';
    for (const char* key : {"mass_error", "mass_height_error", "hinge_height_error"}) cell(find(o, {key}));
    out += ",\n";
  }
  for (const json& p : summary.at("planes")) {
    const json* plane = find(p, {"plane"});
    out += "fixed,plane_" + (plane && plane->is_string() ? plane->get<std::string>() : std::string("?")) + ",,,,,";
    cell(find(p, {"m_0"}));
    cell(find(p, {"z_0_above_bottom"}));
    out += ",,,";
    cell(find(p, {"I_0"}));
    cell(find(p, {"m_0_error"}));
    cell(find(p, {"z_0_error"}));
    out += ',';
    cell(find(p, {"I_0_error"}));
    out += '\n';
  }
  return out;
}

}  // namespace sloshfem
