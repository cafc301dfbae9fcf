#include "io/app/vehicle.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "coupling/reduced_truncation.hpp"
#include "io/results/eigen_json.hpp"
#include "io/results/equivalent_export.hpp"
#include "fem/number_format.hpp"
#include "fem/errors.hpp"
#include "io/results/matlab_export.hpp"
#include "io/results/output_files.hpp"
#include "io/results/results_json.hpp"
#include "io/app/sweep.hpp"
#include "io/results/state_space_export.hpp"
#include "io/report/pages.hpp"

namespace sloshfem {
namespace {

constexpr int kVehicleFrequencies = 6;  // coupled oscillation frequencies tabulated per schedule point
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


EquivalentModelFit placed_fit(const EquivalentModelFit& fit, const TankPlacement& p) {
  EquivalentModelFit placed = fit;
  placed.model = place_equivalent_model(fit.model, p);
  placed.closed_form = place_equivalent_model(fit.closed_form, p);
  return placed;
}

void analyse_tank(VehicleTankAnalysis& t, const VehicleTank& tank, const FillSpec& fill,
                  const Eigen::Vector3d& acceleration, std::mutex* mesh_lock, std::uint64_t memory_limit) {
  TankAnalysis& a = t.analysis;
  a.memory_limit = memory_limit;
  a.problem = tank.problem;
  a.problem.fill = fill;
  a.problem.body.reset();
  a.problem.gravity = tank.placement.rotation.transpose() * acceleration;
  a.complete_coupling_modes = true;
  try {
    AnalysisRun run;
    run.mesh_lock = mesh_lock;
    run_analysis(a, Stage::coupling, run);  // analyze's mode selection
  } catch (const InputError& e) {
    throw InputError("tank " + tank.name + ": " + e.what());
  } catch (const DataError& e) {
    throw InputError("tank " + tank.name + ": " + e.what());
  }
  // The tank's own mode selection (analyze's rule), so that its modes, masses and fixed part are
  // those of `analyze` on the same tank.
  t.placed = place_coupling(truncate_coupling(a.coupling, a.reduced.num_modes), tank.placement);
  if (a.spring_mass) t.spring_mass = placed_fit(*a.spring_mass, tank.placement);
  if (a.pendulum) t.pendulum = placed_fit(*a.pendulum, tank.placement);
}

// State names "<tank>.a<k>_rel" (k counted within the tank) instead of the stacked "a<n>_rel", so a
// GNC model says which tank a state belongs to.
void prefix_state_names(StateSpaceModel& ss, const VehicleSpec& spec, const std::vector<VehicleTankAnalysis>& tanks) {
  const std::size_t N = ss.state_names.size() / 2;
  for (std::size_t t = 0; t < tanks.size(); ++t)
    for (int k = 0; k < tanks[t].block.count; ++k) {
      const std::size_t n = std::size_t(tanks[t].block.first + k);
      if (n >= N) continue;
      const std::string local = spec.tanks[t].name + ".a" + std::to_string(k + 1) + "_rel";
      ss.state_names[n] = local;
      ss.state_names[N + n] = local + "_dot";
    }
}

nlohmann::json coupled_modes_json(const CoupledModes& modes) {
  nlohmann::json list = nlohmann::json::array();
  for (Eigen::Index k = 0; k < modes.omega.size(); ++k) {
    static const char* const kKinds[] = {"rigid_translation", "rigid_rotation", "oscillation", "unstable"};
    list.push_back({{"index", k + 1},
                    {"kind", kKinds[int(modes.kind[k])]},
                    {"label", modes.label[k]},
                    {"omega_squared", modes.omega_squared(k)},
                    {"omega", modes.omega(k)},
                    {"frequency_hz", modes.frequency_hz(k)},
                    {"sloshing_fraction", modes.sloshing_fraction(k)}});
  }
  return list;
}

std::string coupled_modes_csv(const CoupledModes& modes) {
  std::string out = "index [-],kind [-],omega [rad/s],frequency [Hz],sloshing_fraction [-]\n";
  for (Eigen::Index k = 0; k < modes.omega.size(); ++k) {
    out += std::to_string(k + 1) + ",\"" + modes.label[k] + "\",";  // labels hold commas
    append_round_trip_number(out, modes.omega(k));
    out += ",";
    append_round_trip_number(out, modes.frequency_hz(k));
    out += ",";
    append_round_trip_number(out, modes.sloshing_fraction(k));
    out += "\n";
  }
  return out;
}

nlohmann::json tank_json(const VehicleTank& tank, const VehicleTankAnalysis& t) {
  const TankAnalysis& a = t.analysis;
  nlohmann::json modes = nlohmann::json::array();
  for (Eigen::Index n = 0; n < t.placed.lambda.size(); ++n) {
    const double omega = std::sqrt(t.placed.g * t.placed.lambda(n));
    const Eigen::Vector3d c = t.placed.c_alpha.row(n).transpose();
    const bool damped = a.damping && std::size_t(n) < a.damping->modes.size();
    modes.push_back({{"index", n + 1},
                     {"omega", omega},
                     {"frequency_hz", omega / (2 * std::numbers::pi)},
                     {"slosh_mass_body_axes", to_json(c.cwiseAbs2() * t.placed.lambda(n) / t.placed.density)},
                     {"zeta_estimate", damped ? nlohmann::json(a.damping->modes[std::size_t(n)].zeta) : nlohmann::json()}});
  }
  nlohmann::json j = {
      {"name", tank.name},
      {"tank_file", tank.tank_file.empty() ? nlohmann::json() : nlohmann::json(tank.tank_file)},
      {"placement", {{"position", to_json(tank.placement.position)}, {"rotation", to_json(tank.placement.rotation)}}},
      {"fill", {{"by", a.problem.fill.by_fraction ? "fraction" : "height"}, {"value", a.problem.fill.value}}},
      {"gravity_tank_frame", to_json(a.problem.gravity)},
      {"density", a.problem.density},
      {"liquid_mass", t.placed.liquid_mass},
      {"liquid_cg", to_json(t.placed.frozen_cg)},
      {"liquid_inertia_about_own_cg", to_json(t.placed.liquid_inertia)},
      {"liquid_inertia_about_reference", to_json(t.at_reference.liquid_inertia)},
      {"frozen_inertia_about_reference", to_json(t.at_reference.frozen_inertia)},
      {"ell0", to_json(t.at_reference.ell0)},
      {"mesh", {{"tetrahedra", a.mesh_summary.tetrahedra}, {"order", a.problem.mesh.order}, {"dofs", a.space.nodes.rows()}}},
      {"modal_dofs", {{"first", t.block.first + 1}, {"count", t.block.count}, {"scale", t.block.scale}}},
      {"modes", modes}};
  if (t.spring_mass && t.pendulum) j["equivalent_model"] = equivalent_models_json(*t.spring_mass, *t.pendulum);
  return j;
}

}  // namespace

std::vector<FillSpec> nominal_fills(const VehicleSpec& spec) {
  std::vector<FillSpec> fills;
  for (const VehicleTank& t : spec.tanks) fills.push_back(t.problem.fill);
  return fills;
}

VehicleAnalysis analyse_vehicle(const VehicleSpec& spec, const std::vector<FillSpec>& fills,
                                const Eigen::Vector3d& acceleration, const ProgressFunction& progress,
                                std::mutex* mesh_lock) {
  VehicleAnalysis v;
  v.acceleration = acceleration;
  v.tanks.resize(spec.tanks.size());
  std::vector<LiquidCoupling> moved;
  for (std::size_t i = 0; i < spec.tanks.size(); ++i) {
    if (progress)
      progress("tank " + spec.tanks[i].name + " (" + std::to_string(i + 1) + " of " + std::to_string(spec.tanks.size()) + ")",
               0.9 * double(i) / double(spec.tanks.size()));
    VehicleTankAnalysis& t = v.tanks[i];
    analyse_tank(t, spec.tanks[i], fills.at(i), acceleration, mesh_lock, spec.memory_limit);
    t.at_reference = move_reference_point(t.placed, spec.body.cg);
    moved.push_back(t.at_reference);
    for (const auto& [stage, seconds] : t.analysis.timings) v.timings[spec.tanks[i].name + "." + stage] = seconds;
  }
  if (progress) progress("vehicle: reduced model, coupled modes, D(omega)", 0.9);
  const auto start = std::chrono::steady_clock::now();
  std::vector<VehicleModeBlock> blocks;
  v.coupling = stack_vehicle_coupling(moved, spec.body, &blocks);
  for (std::size_t i = 0; i < blocks.size(); ++i) v.tanks[i].block = blocks[i];
  v.reduced = build_reduced_model(v.coupling, int(v.coupling.lambda.size()), true);
  v.coupled_modes = compute_coupled_modes(v.reduced);
  if (v.reduced.num_modes > 0) {
    v.dynamic_mass = dynamic_mass_model(v.reduced);
    v.state_space = build_state_space(*v.dynamic_mass);
    prefix_state_names(*v.state_space, spec, v.tanks);
    Eigen::VectorXd zeta = Eigen::VectorXd::Zero(v.reduced.num_modes);
    bool damped = false;
    for (const VehicleTankAnalysis& t : v.tanks) {
      if (!t.analysis.damping) continue;
      const Eigen::VectorXd z = t.analysis.damping->zeta();
      if (z.size() < t.block.count) throw NumericalError("vehicle damping: fewer damping ratios than modes");
      zeta.segment(t.block.first, t.block.count) = z.head(t.block.count);
      damped = true;
    }
    if (damped) {
      v.zeta = zeta;
      v.damped_state_space = build_damped_state_space(*v.dynamic_mass, zeta);
      prefix_state_names(*v.damped_state_space, spec, v.tanks);
    }
  }
  v.timings["vehicle"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

nlohmann::json vehicle_results_json(const VehicleSpec& spec, const VehicleAnalysis& v) {
  nlohmann::json tanks = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.tanks.size(); ++i) tanks.push_back(tank_json(spec.tanks[i], v.tanks[i]));
  nlohmann::json vehicle = {
      {"reference_point", to_json(spec.body.cg)},
      {"liquid_mass", v.coupling.liquid_mass},
      {"liquid_cg", to_json(v.coupling.frozen_cg)},
      {"ell0", to_json(v.coupling.ell0)},
      {"liquid_inertia", to_json(v.coupling.liquid_inertia)},
      {"frozen_inertia", to_json(v.coupling.frozen_inertia)},
      {"reduced_model",
       {{"M", to_json(v.reduced.M)}, {"K", to_json(v.reduced.K)}, {"dof_names", v.reduced.dof_names},
        {"dof_units", v.reduced.dof_units},
        {"modal_dofs", "tank after tank (tanks[].modal_dofs); a tank of density rho has b_n = a_n sqrt(rho / rho_ref), "
                       "rho_ref = density of the first tank, so that every modal stiffness is rho_ref g"}}},
      {"coupled_modes", coupled_modes_json(v.coupled_modes)}};
  if (v.dynamic_mass)
    vehicle["dynamic_mass"] = {{"reference_point", to_json(v.dynamic_mass->reference_point)},
                               {"high_frequency_mass", to_json(v.dynamic_mass->high_frequency_mass)},
                               {"low_frequency_mass", to_json(low_frequency_mass(*v.dynamic_mass))},
                               {"static_stiffness", to_json(v.dynamic_mass->static_stiffness)},
                               {"pole_omega", to_json(v.dynamic_mass->pole_omega)},
                               {"csv", "dynamic_mass.csv"}};
  if (v.state_space) vehicle["state_space"] = state_space_json(*v.state_space);
  if (v.damped_state_space) {
    add_damped_dynamic_mass(vehicle["dynamic_mass"], *v.dynamic_mass, v.zeta);
    vehicle["state_space_damped"] = damped_state_space_json(*v.damped_state_space, *v.dynamic_mass, v.zeta);
  }
  nlohmann::json damped_tanks = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.tanks.size(); ++i)
    damped_tanks.push_back({{"name", spec.tanks[i].name}, {"computed", v.tanks[i].analysis.damping.has_value()}});
  vehicle["damping"] = {{"estimate", true},
                        {"tanks", damped_tanks},
                        {"definition", "each modal dof keeps its tank's damping-ratio estimate zeta_n (2 zeta_n omega_n "
                                       "in the state space); a tank without a viscosity is undamped (docs/damping.md)"}};
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, seconds] : v.timings) timings[stage] = seconds;
  return {{"schema", "sloshfem.vehicle/1"},
          {"software", {{"name", "sloshfem"}, {"version", SLOSHFEM_VERSION}}},
          {"vehicle_file", spec.source_file},
          {"name", spec.name},
          {"body", {{"mass", spec.body.mass}, {"cg", to_json(spec.body.cg)}, {"inertia", to_json(spec.body.inertia)}}},
          {"acceleration", to_json(v.acceleration)},
          {"tanks", tanks},
          {"vehicle", vehicle},
          {"timings", timings}};
}

void write_vehicle_outputs(OutputDirectory& out, const VehicleSpec& spec, const VehicleAnalysis& v) {
  const nlohmann::json results = vehicle_results_json(spec, v);
  out.write("coupled_modes.csv", coupled_modes_csv(v.coupled_modes));
  if (v.dynamic_mass)
    out.write("dynamic_mass.csv", dynamic_mass_csv(*v.dynamic_mass, dynamic_mass_grid(*v.dynamic_mass, 400)));
  if (v.state_space) {
    const std::pair<const char*, StateSpaceMatrix> matrices[] = {
        {"state_space_A.csv", StateSpaceMatrix::A}, {"state_space_B.csv", StateSpaceMatrix::B},
        {"state_space_C.csv", StateSpaceMatrix::C}, {"state_space_D.csv", StateSpaceMatrix::D}};
    for (const auto& [name, which] : matrices) out.write(name, state_space_csv(*v.state_space, which));
  }
  for (std::size_t i = 0; i < spec.tanks.size(); ++i) {
    const std::string stem = "equivalent_" + spec.tanks[i].name;
    // The bars of the tank's own fits: placing a model moves and turns it whole, so its heights,
    // masses and planes (their axes turned with it) keep their bars.
    const auto& bars = v.tanks[i].analysis.equivalent_errors;
    const EquivalentErrorBars* errors = bars ? &*bars : nullptr;
    if (v.tanks[i].spring_mass)
      out.write(stem + "_spring_mass.csv", equivalent_model_csv(v.tanks[i].spring_mass->model, errors));
    if (v.tanks[i].pendulum) out.write(stem + "_pendulum.csv", equivalent_model_csv(v.tanks[i].pendulum->model, errors));
  }
  if (v.state_space) out.write("sloshfem_model.m", matlab_vehicle_script(*v.state_space, results));
  out.write("vehicle_report.html", vehicle_report_html(results));
  out.write("results.json", json_text(results));
}

nlohmann::json schedule_point_json(const VehicleSpec& spec, const VehicleAnalysis& v, const SchedulePoint& point) {
  nlohmann::json tanks = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.tanks.size(); ++i)
    tanks.push_back(sweep_level_json(sweep_level_of(v.tanks[i].analysis, point.fills[i].value)));
  std::vector<double> frequencies;
  for (Eigen::Index k = 0; k < v.coupled_modes.omega.size(); ++k)
    if (v.coupled_modes.kind[k] == CoupledModeKind::oscillation && int(frequencies.size()) < kVehicleFrequencies)
      frequencies.push_back(v.coupled_modes.frequency_hz(k));
  frequencies.resize(kVehicleFrequencies, kNaN);
  nlohmann::json f = nlohmann::json::array();
  for (double x : frequencies) f.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json());
  return {{"time", point.time},
          {"acceleration", to_json(point.acceleration)},
          {"tanks", tanks},
          {"vehicle",
           {{"liquid_mass", v.coupling.liquid_mass}, {"liquid_cg", to_json(v.coupling.frozen_cg)}, {"coupled_frequencies", f}}}};
}

nlohmann::json schedule_context(const VehicleSpec& spec) {
  nlohmann::json tanks = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.tanks.size(); ++i)
    tanks.push_back({{"name", spec.tanks[i].name}, {"by_fraction", spec.schedule.front().fills[i].by_fraction}});
  nlohmann::json times = nlohmann::json::array();
  for (const SchedulePoint& p : spec.schedule) times.push_back(p.time);
  const nlohmann::json body = {{"mass", spec.body.mass},
                               {"cg", to_json(spec.body.cg)},
                               {"inertia", to_json(spec.body.inertia)}};
  return {{"vehicle_file", spec.source_file}, {"name", spec.name}, {"tanks", tanks}, {"times", times}, {"body", body}};
}

}  // namespace sloshfem
