// The `body:` block of tank and vehicle files (docs/file-formats.md, docs/vehicle.md), parsed
// here once for both: {mass, cg, inertia}, mass > 0 within the supported range, cg a point, inertia
// about the cg a symmetric (to 1e-9 relative) positive definite 3x3 matrix whose entries are within
// the supported range. A vehicle's body is its dry structure, which has a mass: the same rule.
#pragma once
#include <yaml-cpp/yaml.h>

#include "fem/tank.hpp"
#include "io/formats/yaml_reader.hpp"

namespace sloshfem {

// The block at `node`, errors named by `reader`'s file and the key path body.*.
RigidBody read_body_block(const yaml::Reader& reader, const YAML::Node& node);

}  // namespace sloshfem
