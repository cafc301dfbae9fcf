// Files of the state-space model (coupling/state_space.hpp): one CSV per matrix and the
// `state_space` block of results.json.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "coupling/state_space.hpp"

namespace sloshfem {

enum class StateSpaceMatrix { A, B, C, D };

// One matrix as CSV text: header "row,<column names>", then "<row name>,<values>" per row.
std::string state_space_csv(const StateSpaceModel& ss, StateSpaceMatrix which);

// {"schema": "sloshfem.state_space/1", "A".."D" (arrays of rows), "static_stiffness",
//  "reference_point", names and units of states, inputs and outputs, and definitions}.
nlohmann::json state_space_json(const StateSpaceModel& ss);

}  // namespace sloshfem
