// Files and text for the equivalent mechanical models (coupling/equivalent_model.hpp): the
// `equivalent_model` block of results.json, a CSV with one row per oscillator, and the report text.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "coupling/equivalent_error.hpp"
#include "coupling/equivalent_model.hpp"

namespace sloshfem {

// One model: {"schema": "sloshfem.equivalent_model/1", "type", "units", "reference" (what heights
// and moments are measured from: liquid_cg, up, lateral_x/y, cg_above_bottom or null, load_point),
// "liquid_mass", "g", "gravity_stiffness", "total_mass", "fixed" (mass, mass_fraction, position,
// height_above_cg, height_above_bottom, inertia about its position, inertia_about_cg),
// "oscillators" (list: index, direction, modes (1-based), axis, mass, mass_fraction, omega,
// frequency_hz, stiffness, length, mass_height_above_cg, hinge_height_above_cg, ..._above_bottom,
// lateral_offset, mass_position, hinge_position), "fit" (fitted, converged, termination,
// iterations, band, frequencies, relative_residual, max_grid_error, max_check_error,
// closed_form_check_error, fixed_frequencies, high_frequency_error, static_error,
// jacobian_condition, parameters with closed-form values and sensitivities, warnings, notes)}. Heights above the bottom are null when the bottom is not known.
nlohmann::json equivalent_model_json(const EquivalentModelFit& fit);

// Both types: {"spring_mass": ..., "pendulum": ...} (the results.json `equivalent_model` block).
nlohmann::json equivalent_models_json(const EquivalentModelFit& spring_mass, const EquivalentModelFit& pendulum);

// CSV text, header then one row per oscillator: index, type, direction, modes (1-based, ';'-separated),
// mass [kg], mass_fraction, omega [rad/s], frequency [Hz], stiffness [N/m], length [m],
// mass_height_above_cg [m], hinge_height_above_cg [m], mass_height_above_bottom [m],
// hinge_height_above_bottom [m] (empty when the bottom is unknown), lateral_offset [m], axis_x..z,
// the y-motion columns, then the damping ESTIMATES zeta, c, zeta_y, c_y (empty without a viscosity).
// With `bars` (the fits' shape-dependent error bars, coupling/equivalent_error.hpp), four more
// columns: mass_error [kg], mass_height_error [m], hinge_height_error [m] on the oscillator rows and
// m_0, z_0 and I_0 bars (mass_error, mass_height_error, pitch_inertia_error [kg m^2]) on the fixed
// rows; empty cells where a bar is null.
std::string equivalent_model_csv(const EquivalentModel& model, const EquivalentErrorBars* bars = nullptr);
// The results.json `equivalent_model.shape_error_bars` block: method, per oscillator and plane the
// bars ([kg], [m], [kg m^2]; null with a reason where none can be given).
nlohmann::json equivalent_error_bars_json(const EquivalentErrorBars& bars);

// Human-readable tables: fixed part and oscillators (heights above the cg and the bottom).
std::string equivalent_model_table(const EquivalentModel& model);

// summary.full_report() followed by equivalent_model_table(model).
std::string equivalent_full_report(const EquivalentModelFit& fit);

}  // namespace sloshfem
