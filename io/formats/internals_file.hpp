// The `internals:` list of a tank file (docs/geometry.md, "Internal hardware"): ring baffles,
// discs, tubes and closed solids from surface files, parsed strictly into fem Internals.
#pragma once
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fem/tank.hpp"

namespace sloshfem {

// Parses the list under `internals` of tank file `file` (relative solid files are read from its
// directory). Throws InputError "<file>: internals[i].<field>: <problem> (expected <what>)".
std::vector<Internal> parse_internals(const YAML::Node& node, const std::string& file);

// Tank-file key of internal `index` ("internals[2]"; "internals" for index -1), for fem's InternalError.
std::string internal_key(int index);

}  // namespace sloshfem
