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

json oscillator_row(const json& results, const json& spring, const json* pendulum) {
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
              {"mass_error", json()},
              {"mass_height_above_bottom", value_or_null(find(spring, {"mass_height_above_bottom"}))},
              {"mass_height_error", json()}};
  const json* length = pendulum ? find(*pendulum, {"length"}) : nullptr;
  row["pendulum_length"] = value_or_null(length);
  row["pendulum_length_error"] =
      length && estimate.is_number() ? json(length->get<double>() * estimate.get<double>()) : json();
  row["hinge_height_above_bottom"] = pendulum ? value_or_null(find(*pendulum, {"hinge_height_above_bottom"})) : json();
  row["hinge_height_error"] = json();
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
      s["oscillators"].push_back(oscillator_row(results, (*springs)[k], p));
    }
  if (const json* planes = find(results, {"equivalent_model", "spring_mass", "fixed", "planar"}); planes && planes->is_array())
    for (const json& p : *planes)
      s["planes"].push_back({{"plane", value_or_null(find(p, {"plane"}))},
                             {"axis", value_or_null(find(p, {"axis"}))},
                             {"m_0", value_or_null(find(p, {"mass"}))},
                             {"z_0_above_bottom", value_or_null(find(p, {"height_above_bottom"}))},
                             {"I_0", value_or_null(find(p, {"pitch_inertia"}))},
                             {"error", json()}});
  s["bond_number"] = value_or_null(find(results, {"flow_regime", "bond_number"}));
  s["flags"] = find(results, {"flow_regime", "warnings"}) ? *find(results, {"flow_regime", "warnings"}) : json::array();
  s["error_bars"] = {
      {"definition", "frequency_error = f e / 2 and pendulum_length_error = L e, e = the largest relative eigenvalue "
                     "error estimate of the oscillator's modes (first-order sensitivity of f = sqrt(g lambda) / 2 pi "
                     "and L = 1 / lambda)"},
      {"missing", "slosh masses, heights, hinge heights and the fixed part (m_0, z_0, I_0) also depend on the mode "
                  "shapes, whose error is not estimated: their bars are null, not zero"}};
  s["units"] = {{"frequency", "Hz"}, {"mass", "kg"}, {"height", "m"}, {"length", "m"}, {"I_0", "kg m^2"},
                {"zeta", "-"}, {"bond_number", "-"}};
  return s;
}

std::string gnc_summary_csv(const nlohmann::json& summary) {
  std::string out =
      "kind [-],name [-],frequency [Hz],frequency_error [Hz],zeta [-],zeta_stephens [-],zeta_mikishev [-],mass [kg],"
      "mass_height_above_bottom [m],pendulum_length [m],pendulum_length_error [m],hinge_height_above_bottom [m],"
      "I_0 [kg m^2]\n";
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
    out += ",\n";
  }
  for (const json& p : summary.at("planes")) {
    const json* plane = find(p, {"plane"});
    out += "fixed,plane_" + (plane && plane->is_string() ? plane->get<std::string>() : std::string("?")) + ",,,,,";
    cell(find(p, {"m_0"}));
    cell(find(p, {"z_0_above_bottom"}));
    out += ",,,";
    cell(find(p, {"I_0"}));
    out += '\n';
  }
  return out;
}

}  // namespace sloshfem
