// sloshfem_model.m: the models of a run as a MATLAB / GNU Octave script, loaded with one line,
// run('DIR/sloshfem_model.m'). Conventions (frames, signs, units, reference point): docs/conventions.md.
//
// analyze: A, B, C, D of the state-space model of coupling/state_space.hpp exactly as the
// StateSpaceModel holds them (with whatever damping it carries), their state, input and output
// names and units as cell arrays, K_s and the reference point; `sys` = ss(...) with those names when
// a control toolbox provides ss (MATLAB, or Octave after `pkg load control`), else []; and the
// struct `sloshfem` with the sloshing modes and the equivalent models (results.json's
// `equivalent_model` block, field for field).
// sweep: the parameter tables versus fill level as the struct `sweep` (one column vector per table
// column, the fill variable first) for interp1 lookups, with their units; vehicle and schedule:
// the same for `sloshfem vehicle` (see below).
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "coupling/state_space.hpp"
#include "io/results/sweep_tables.hpp"

namespace sloshfem {

// The analyze script. `results` is the run's results.json document (its modes, liquid and
// equivalent_model blocks are exported when present). With a state_space_damped block, A, B, C, D
// are the damped model (an ESTIMATE) and A_undamped, C_undamped the inviscid ss.
std::string matlab_model_script(const StateSpaceModel& ss, const nlohmann::json& results);

// The `sloshfem vehicle` script: the same state-space part for the vehicle (ss and the vehicle
// block of `results`, the vehicle results.json), and the struct `sloshfem` with the body, each
// tank (placement, modes, equivalent models in the body frame) and the coupled modes.
std::string matlab_vehicle_script(const StateSpaceModel& ss, const nlohmann::json& results);

// The sweep script.
std::string matlab_sweep_script(const SweepTable& table, const TankProblem& base, const SweepOptions& options);

// The `vehicle --schedule` script: the schedule table as lookup tables, schedule.time,
// schedule.<tank>.<column>, schedule.vehicle.<column>, with schedule_units.
std::string matlab_schedule_script(const SweepTable& table, const std::string& vehicle_file);

// One MATLAB expression for a JSON value: numbers with 17 significant digits (null: NaN), a list of
// numbers as a row vector, a list of equal rows as a matrix, a list of strings as a cell row,
// objects as struct(...) with their keys made valid identifiers, other lists as cell rows.
std::string matlab_value(const nlohmann::json& value);

}  // namespace sloshfem
