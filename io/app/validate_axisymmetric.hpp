// Cross-check of the meridian path against the 3-D path (issue 13): the same tank run both ways,
// differences of the first distinct frequencies, the m = 1 slosh masses, I_l and D(omega) on the
// equivalent-model fit grid.
#pragma once
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/app/validate.hpp"

namespace sloshfem {

struct CrossCheck {
  std::string name;
  std::vector<double> frequency_difference;  // first distinct frequencies: |f_3d - f_ax| / f_ax
  std::vector<double> frequency_tolerance;   // the 3-D run's own estimate for that mode (x2), 1e-4 without one
  std::vector<char> frequency_trusted;       // whether the 3-D run trusts that estimate
  std::vector<double> frequency_3d;          // the 3-D frequencies compared (group means) [Hz]
  std::vector<double> frequency_change;      // f_3d / f_ax - 1, signed (conforming 3-D frequencies lie above)
  std::vector<double> slosh_mass_difference;  // first m = 1 modes: |m_3d - m_ax| / m_L (pair totals)
  double inertia_difference = 0.0;            // |I_3d - I_ax|_F / |I_ax|_F
  double dynamic_mass_difference = 0.0;       // max over the fit grid of |S (D_3d - D_ax) S|_F / |S D_ax S|_F
  double seconds_3d = 0.0, seconds_axisymmetric = 0.0;
};

// Runs `problem` (no body: the liquid in a moving tank) with the 3-D and the meridian methods;
// `distinct` distinct frequencies and `lateral` m = 1 modes are compared. The 3-D modes count is
// what the meridian run needs for `distinct` distinct values.
CrossCheck cross_check_methods(const std::string& name, TankProblem problem, int distinct, int lateral);

// The tanks of the issue: upright cylinder, sphere at two fills, capsule with ellipsoidal domes.
std::vector<std::pair<std::string, TankProblem>> cross_check_tanks();

// `validate` rows of the cross-checks (tolerances of the issue: the 3-D estimate or 1e-4 for the
// frequencies, 1e-3 for the slosh masses, I_l and D). `validate` without --quick adds them.
std::vector<ValidationRow> cross_check_rows(bool show_progress);

}  // namespace sloshfem
