// Validation status of an `analyze` run whose tank is an analytic case (DESIGN.md section 6): an
// upright circular cylinder (flat bottom, gravity along the axis) or a rectangular box (gravity
// along its c edge). The rows compare the computed modes, slosh mass and equivalent models with
// the closed forms, so the report can say how far this mesh is from them.
#pragma once
#include <nlohmann/json.hpp>
#include <vector>

#include "io/pipeline.hpp"
#include "io/validate.hpp"

namespace sloshfem {

// Rows for the first six distinct modes (identified by shape), the (1,1) slosh mass and, for the
// cylinder, the equivalent models' (1,n) oscillators against Dodge's closed forms; the tolerances
// are the accuracy targets of the default mesh (data/tanks/cylinder.yaml). Empty when the tank is
// not an analytic case or has no free surface.
std::vector<ValidationRow> analytic_case_rows(const TankAnalysis& analysis);

// The `validation` block: [{case, quantity, exact, computed, relative_error, tolerance, passed}].
nlohmann::json validation_json(const std::vector<ValidationRow>& rows);

}  // namespace sloshfem
