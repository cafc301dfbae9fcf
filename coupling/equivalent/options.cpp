// EquivalentModelOptions::is_valid: the documented ranges of the fit's options.
#include <cmath>
#include <string>

#include "coupling/equivalent_model.hpp"

namespace sloshfem {

bool EquivalentModelOptions::is_valid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (num_oscillators < -1) return fail("num_oscillators must be >= -1");
  if (points_per_interval < 1) return fail("points_per_interval must be >= 1");
  if (!(band_high > 1.0) || !(band_low >= 0.0) || !(band_low < 1.0))
    return fail("band_low must be in [0, 1) and band_high > 1");
  if (!(degenerate_tolerance >= 0.0)) return fail("degenerate_tolerance must be >= 0");
  if (!(pair_tolerance >= 0.0)) return fail("pair_tolerance must be >= 0");
  if (!mode_error_estimate.allFinite()) return fail("mode_error_estimate must be finite");
  if (!(min_interval >= 0.0)) return fail("min_interval must be >= 0");
  if (check_points < 0) return fail("check_points must be >= 0");
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  if (!(min_mass_fraction > 0.0) || !(min_mass_fraction < 1.0)) return fail("min_mass_fraction must be in (0, 1)");
  if (!std::isfinite(initial_perturbation)) return fail("initial_perturbation must be finite");
  if (num_modes < -1) return fail("num_modes must be >= -1");
  return true;
}

}  // namespace sloshfem
