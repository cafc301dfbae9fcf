#include "coupling/flow_regime.hpp"

#include <cmath>
#include <cstdio>

#include "fem/errors.hpp"

namespace sloshfem {

FlowRegime flow_regime(double density, double g, double free_surface_area, const Eigen::VectorXd& lambda,
                       std::optional<double> surface_tension, std::optional<double> kinematic_viscosity) {
  if (!(g > 0.0)) throw std::invalid_argument("flow regime: the apparent acceleration must be > 0");
  if (surface_tension && !(*surface_tension > 0.0)) throw std::invalid_argument("flow regime: surface tension must be > 0");
  if (kinematic_viscosity && !(*kinematic_viscosity > 0.0))
    throw std::invalid_argument("flow regime: kinematic viscosity must be > 0");
  FlowRegime f;
  f.length = std::sqrt(free_surface_area / M_PI);
  f.froude_frequency = lambda * f.length;
  if (kinematic_viscosity) f.galilei_number = std::sqrt(g * f.length * f.length * f.length) / *kinematic_viscosity;
  if (!surface_tension) return f;
  const double bo = density * g * f.length * f.length / *surface_tension;
  f.bond_number = bo;
  f.capillary_length = std::sqrt(*surface_tension / (density * g));
  if (lambda.size() > 0) f.capillary_frequency_shift = lambda(0) * lambda(0) * f.length * f.length / bo;
  char buf[400];
  if (bo < kBondInvalid) {
    std::snprintf(buf, sizeof buf,
                  "Bond number %.3g < %g: surface tension is comparable with the apparent acceleration; the flat "
                  "free surface and the gravity-wave modes do not hold (capillary length %.3g m, L = %.3g m)",
                  bo, kBondInvalid, *f.capillary_length, f.length);
    f.warnings.push_back(buf);
  } else if (bo < kBondWarning) {
    std::snprintf(buf, sizeof buf,
                  "Bond number %.3g < %g: the flat free surface is questionable (meniscus band %.3g m against L = "
                  "%.3g m; capillarity changes omega_1^2 by about %.2g %%)",
                  bo, kBondWarning, *f.capillary_length, f.length,
                  100.0 * f.capillary_frequency_shift.value_or(0.0));
    f.warnings.push_back(buf);
  }
  return f;
}

}  // namespace sloshfem
