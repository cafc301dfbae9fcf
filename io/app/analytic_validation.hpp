// Validation status of an `analyze` run whose tank is an analytic case (docs/validation.md): an
// upright circular cylinder (flat bottom, gravity along the axis) or a rectangular box (gravity
// along its c edge). The rows compare the computed modes, slosh mass and equivalent models with
// the closed forms of modal/analytic_references.hpp, so the report can say how far this mesh is
// from them; `sloshfem validate` builds its mode rows with the same functions.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/pipeline/pipeline.hpp"
#include "io/app/validate.hpp"
#include "modal/analytic_references.hpp"

namespace sloshfem {

// Rows for the first six distinct modes (identified by shape), the (1,1) slosh mass and, for the
// cylinder, the equivalent models' (1,n) oscillators against Dodge's closed forms; the tolerances
// are analytic_tolerances(false). Empty when the tank is not an analytic case (a bare upright
// cylinder or box: internals change every mode) or has no free surface.
std::vector<ValidationRow> analytic_case_rows(const TankAnalysis& analysis);

// Appends the eigenvalue rows of kCylinderModeFamilies and the (1,1) slosh-mass ratio (against
// liquid_mass) for an upright cylinder of liquid depth `depth` in analysis `a` (modes solved).
// list_unmatched: every family gets a row, its quantity naming the match fraction (validate);
// otherwise families with a match below 0.9 (not among the computed modes) are left out.
void cylinder_mode_rows(const TankAnalysis& a, const std::string& case_name, double depth, double liquid_mass,
                        const AnalyticTolerances& tol, bool list_unmatched, std::vector<ValidationRow>& rows);

// The same for the eigenvalues of kBoxModeFamilies in an upright box.
void box_mode_rows(const TankAnalysis& a, const std::string& case_name, double depth, const AnalyticTolerances& tol,
                   bool list_unmatched, std::vector<ValidationRow>& rows);

// Static limits of an upright cylinder's reduced model (analysis `a` with its coupling stage run)
// against closed forms (coupling/dynamic_mass.hpp): K_s about lateral_x = K_tt - rho g pi R^4 / 4,
// the DC gain D(0) lateral = m_L = rho pi R^2 h and D(0)(pitch, lateral) = m_L p.(ell0 x e) + rho I_Gamma.
void cylinder_static_rows(const TankAnalysis& a, const std::string& case_name, double depth, double tolerance,
                          std::vector<ValidationRow>& rows);

// The `validation` block: [{case, quantity, exact, computed, relative_error, tolerance, passed}].
nlohmann::json validation_json(const std::vector<ValidationRow>& rows);

}  // namespace sloshfem
