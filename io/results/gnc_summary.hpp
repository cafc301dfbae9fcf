// The GNC summary of an `analyze` run (docs/report.md, "GNC summary"): what a guidance and control
// team flies, gathered from the other blocks of results.json so that every consumer (report,
// gnc_summary.csv, the results.json block) shows the same numbers.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace sloshfem {

// The `gnc_summary` block from the other blocks of results.json (modes, damping, equivalent_model,
// flow_regime, method):
//   path            "3d" or "meridian" (the solve that ran);
//   oscillators[]   per spring-mass oscillator: frequency [Hz] with frequency_error [Hz], zeta and
//                   the Stephens / Mikishev correlations where they apply, slosh mass [kg], its height
//                   above the bottom [m], the pendulum length [m] with length_error [m] and the hinge
//                   height above the bottom [m];
//   planes[]        per lateral plane Dodge's fixed part m_0 [kg], z_0 above the bottom [m], I_0 [kg m^2];
//   bond_number, flags (the flow-regime warnings), error_bars (what the bars are and which are missing).
// Error bars: e = the largest relative eigenvalue error estimate of the oscillator's modes; f =
// sqrt(g lambda) / 2 pi and L = g / omega^2 = 1 / lambda give |df| = f e / 2 and |dL| = L e to first
// order. The slosh masses, heights, hinge heights and the fixed part depend on the mode shapes:
// their bars (mass_error, mass_height_error, hinge_height_error; per plane m_0_error, z_0_error,
// I_0_error) are those of equivalent_model.shape_error_bars (coupling/equivalent_error.hpp), null
// with shape_error_reason where none could be given. Without an estimate (e.g. `sweep` levels on
// the 3-D path), the bars are null too.
nlohmann::json gnc_summary_json(const nlohmann::json& results);

// gnc_summary.csv: one row per oscillator (kind "oscillator") and per plane (kind "fixed"), header
// `name [unit]`; empty cells where a value or bar does not apply.
std::string gnc_summary_csv(const nlohmann::json& summary);

}  // namespace sloshfem
