// The damping and flat-surface blocks of results.json (docs/damping.md). Every damping value is
// marked as an estimate.
#include <algorithm>
#include <cmath>
#include <complex>
#include <nlohmann/json.hpp>
#include <vector>

#include "coupling/damping.hpp"
#include "io/results/equivalent_export.hpp"
#include "coupling/flow_regime.hpp"
#include "coupling/state_space.hpp"
#include "io/results/results_json.hpp"
#include "io/results/state_space_export.hpp"

namespace sloshfem {

namespace {

template <class T>
nlohmann::json opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

constexpr const char* kEstimateNote =
    "ESTIMATE: laminar boundary-layer theory on the inviscid modes (docs/damping.md); real tanks (baffles, "
    "contaminated surfaces, contact lines, large amplitudes) usually damp more";

nlohmann::json flow_regime_json(const FlowRegime& f, const TankProblem& p) {
  return {{"length", f.length},
          {"length_definition", "L = sqrt(free-surface area / pi) (the radius for an upright cylinder)"},
          {"surface_tension", opt(p.surface_tension)},
          {"kinematic_viscosity", opt(p.kinematic_viscosity)},
          {"bond_number", opt(f.bond_number)},
          {"bond_definition", "Bo = rho g L^2 / sigma"},
          {"bond_thresholds", {{"questionable", kBondWarning}, {"invalid", kBondInvalid}}},
          {"capillary_length", opt(f.capillary_length)},
          {"capillary_frequency_shift", opt(f.capillary_frequency_shift)},
          {"galilei_number", opt(f.galilei_number)},
          {"froude_frequency", to_json(f.froude_frequency)},
          {"froude_definition", "omega_n^2 L / g per mode"},
          {"warnings", f.warnings}};
}

nlohmann::json damping_json(const DampingEstimate& d) {
  nlohmann::json modes = nlohmann::json::array();
  for (size_t n = 0; n < d.modes.size(); ++n) {
    const ModeDampingEstimate& m = d.modes[n];
    modes.push_back({{"index", n + 1},
                     {"zeta", m.zeta},
                     {"zeta_wall", m.zeta_wall},
                     {"zeta_interior", m.zeta_interior},
                     {"zeta_surface_film", m.zeta_surface_film},
                     {"method", m.method},
                     {"interior_method", m.interior_method},
                     {"boundary_layer_thickness", m.boundary_layer_thickness},
                     {"stephens", opt(m.stephens)},
                     {"mikishev", opt(m.mikishev)},
                     {"mikishev_sphere", opt(m.mikishev_sphere)},
                     {"ring_baffle", opt(m.ring_baffle)}});
  }
  return {{"estimate", true},
          {"note", kEstimateNote},
          {"kinematic_viscosity", d.kinematic_viscosity},
          {"liquid_name", d.liquid_name.empty() ? nlohmann::json(nullptr) : nlohmann::json(d.liquid_name)},
          {"contaminated_surface", d.contaminated_surface},
          {"galilei_number", d.galilei_number},
          {"zeta_definition", "zeta = zeta_wall + zeta_interior (clean free surface); zeta_surface_film is the extra "
                              "term of an inextensible (contaminated) surface"},
          {"validity", d.validity},
          {"notes", d.notes},
          {"modes", modes}};
}

}  // namespace

void add_damping_blocks(nlohmann::json& results, const TankAnalysis& a) {
  if (a.flow_regime) results["flow_regime"] = flow_regime_json(*a.flow_regime, a.problem);
  if (a.damping)
    results["damping"] = damping_json(*a.damping);
  else
    results["damping"] = {{"computed", false}, {"estimate", true},
                          {"reason", "no liquid.kinematic_viscosity (or liquid.name) in the tank file"}};
}

namespace {

// Where results.json samples the damped D: 0, half the lowest pole, a mid frequency, the pole of the
// most damped mode (finite only with damping) and twice the highest pole.
std::vector<double> damped_sample_frequencies(const DynamicMassModel& model, const Eigen::VectorXd& zeta) {
  const Eigen::VectorXd& w = model.pole_omega;
  Eigen::Index most_damped = 0;
  zeta.maxCoeff(&most_damped);
  std::vector<double> omegas = {0.0, 0.5 * w.minCoeff(), std::sqrt(w.minCoeff() * w.maxCoeff()), w(most_damped),
                                2.0 * w.maxCoeff()};
  // D is singular at the poles of undamped modes (a tank without a viscosity): step off them.
  for (std::size_t k = 1; k < omegas.size(); ++k)
    for (Eigen::Index n = 0; n < w.size(); ++n)
      if (!(zeta(n) > 0.0) && std::abs(omegas[k] - w(n)) < 1e-3 * w(n)) omegas[k] = w(n) * (1.0 + 2e-3);
  return omegas;
}

}  // namespace

void add_damped_dynamic_mass(nlohmann::json& block, const DynamicMassModel& model, const Eigen::VectorXd& zeta) {
  block["damping_ratio"] = to_json(zeta);
  block["damped_convention"] =
      "ESTIMATE: D(omega) = D_inf + sum_n (w_n w_n^T / mu_n) (omega_n^2 + 2 i zeta_n omega_n omega) / "
      "(omega_n^2 - omega^2 + 2 i zeta_n omega_n omega) (docs/damping.md)";
  nlohmann::json omegas = nlohmann::json::array(), re = nlohmann::json::array(), im = nlohmann::json::array();
  for (const double omega : damped_sample_frequencies(model, zeta)) {
    const Eigen::Matrix<std::complex<double>, 6, 6> D = damped_dynamic_mass(model, zeta, omega);
    omegas.push_back(omega);
    re.push_back(to_json(Eigen::MatrixXd(D.real())));
    im.push_back(to_json(Eigen::MatrixXd(D.imag())));
  }
  block["damped_samples"] = {{"estimate", true}, {"omega", omegas}, {"D_real", re}, {"D_imag", im}};
}

nlohmann::json damped_state_space_json(const StateSpaceModel& damped, const DynamicMassModel& model,
                                       const Eigen::VectorXd& zeta) {
  nlohmann::json ss = state_space_json(damped);
  ss["estimate"] = true;
  ss["note"] = kEstimateNote;
  ss["damping_ratio"] = to_json(zeta);
  nlohmann::json poles = nlohmann::json::array();
  for (Eigen::Index n = 0; n < zeta.size(); ++n) {
    const double w = model.pole_omega(n), z = zeta(n), im = w * std::sqrt(std::max(0.0, 1.0 - z * z));
    poles.push_back({-z * w, im});
    poles.push_back({-z * w, -im});
  }
  ss["poles"] = poles;
  ss["poles_definition"] = "[re, im] per pole, -zeta_n omega_n +- i omega_n sqrt(1 - zeta_n^2), two per mode";
  return ss;
}

void add_damped_model_blocks(nlohmann::json& results, const TankAnalysis& a) {
  if (!a.damping || !a.dynamic_mass) return;
  const Eigen::VectorXd zeta = a.damping->zeta().head(a.dynamic_mass->pole_omega.size());
  add_damped_dynamic_mass(results["dynamic_mass"], *a.dynamic_mass, zeta);
  if (a.damped_state_space)
    results["state_space_damped"] = damped_state_space_json(*a.damped_state_space, *a.dynamic_mass, zeta);
  for (const auto& [key, fit] : {std::pair{"spring_mass", &a.spring_mass}, std::pair{"pendulum", &a.pendulum}}) {
    if (!*fit || !results.contains("equivalent_model") || !results["equivalent_model"].contains(key)) continue;
    nlohmann::json list = nlohmann::json::array();
    const std::vector<OscillatorDamper> dampers = oscillator_dampers((*fit)->model, zeta);
    for (size_t i = 0; i < dampers.size(); ++i)
      list.push_back({{"index", i + 1}, {"zeta", dampers[i].zeta}, {"c", dampers[i].c}, {"zeta_y", dampers[i].zeta_y},
                      {"c_y", dampers[i].c_y}});
    results["equivalent_model"][key]["dampers"] = {
        {"estimate", true},
        {"unit", "N s/m"},
        {"definition", "dashpot parallel to each oscillator's spring (pendulum: on the mass's lateral velocity "
                       "relative to the tank), c = 2 zeta m omega per direction"},
        {"oscillators", list}};
  }
}

}  // namespace sloshfem
