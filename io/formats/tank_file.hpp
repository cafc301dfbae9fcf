// Tank-file parser (docs/file-formats.md): strict validation of the YAML schema into a TankProblem.
#pragma once
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/formats/simulation_file.hpp"

namespace sloshfem {

// Reads and validates the tank file at `path`; unknown keys, wrong types, missing or
// out-of-range values are errors. Defaults: origin [0, 0, 0], axis [0, 0, 1] (normalised),
// gravity [0, 0, -9.81], mesh {accuracy: 1e-4, graded, order: 2, curved: true}, analysis {modes: 10}, no
// body; a capsule dome (or the whole `domes` map) left out is flat. For shape `surface`,
// `tank.file` is resolved relative to the YAML file's directory and read with
// read_surface_file. Whether the fill fits in the tank needs the exact geometry and is checked
// by free_surface_plane. Throws InputError with one line
// "<file>: <key path>: <problem> (expected <what>)".
// The file must be a regular file of at most limits::kMaxTankFileBytes, and every physical value
// within its supported range (io/formats/input_limits.hpp, docs/hardening.md).
TankProblem read_tank_file(const std::string& path);

// read_tank_file on the text of a file already read: `path` names it in messages and is the base
// of a relative tank.file.
TankProblem parse_tank_text(const std::string& path, const std::string& text);

// Reads the whole tank file (as read_tank_file) and returns its `excitation` / `simulation` blocks.
SimulationSpec read_simulation_spec(const std::string& path);

}  // namespace sloshfem
