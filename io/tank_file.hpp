// Tank-file parser (DESIGN.md section 5): strict validation of the YAML schema into a TankProblem.
#pragma once
#include <string>

#include "fem/tank.hpp"

namespace sloshfem {

// Reads and validates the tank file at `path`; unknown keys, wrong types, missing or
// out-of-range values are errors. Defaults: origin [0, 0, 0], axis [0, 0, 1] (normalised),
// gravity [0, 0, -9.81], mesh {size: 0.1, order: 2, curved: true}, analysis {modes: 10}, no
// body; a capsule dome (or the whole `domes` map) left out is flat. For shape `surface`,
// `tank.file` is resolved relative to the YAML file's directory and read with
// read_surface_file. Whether the fill fits in the tank needs the exact geometry and is checked
// by free_surface_plane. Throws InputError with one line
// "<file>: <key path>: <problem> (expected <what>)".
TankProblem read_tank_file(const std::string& path);

}  // namespace sloshfem
