// Dimensionless numbers that say whether the linear flat-surface model holds (docs/damping.md):
// Bond number Bo = rho g L^2 / sigma, Galilei number Ga = sqrt(g L^3) / nu and the Froude-scaled
// frequencies omega_n^2 L / g, with L = sqrt(A_Gamma0 / pi).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace sloshfem {

struct FlowRegime {
  double length = 0.0;                   // L = sqrt(free-surface area / pi) [m]
  std::optional<double> bond_number;     // with the surface tension
  std::optional<double> capillary_length;  // sqrt(sigma / (rho g)) [m]
  std::optional<double> capillary_frequency_shift;  // (lambda_1 L)^2 / Bo: relative change of omega_1^2
  std::optional<double> galilei_number;  // with the kinematic viscosity
  Eigen::VectorXd froude_frequency;      // N, omega_n^2 L / g = lambda_n L
  std::vector<std::string> warnings;     // low Bond number
};

// Bond-number thresholds (docs/damping.md): below the first the flat surface is questionable,
// below the second it does not hold.
inline constexpr double kBondWarning = 100.0;
inline constexpr double kBondInvalid = 10.0;

// density rho [kg/m^3], g > 0 [m/s^2], free-surface area [m^2], lambda N eigenvalues [1/m];
// surface_tension sigma [N/m] and kinematic_viscosity nu [m^2/s] when known. Throws
// std::invalid_argument for g <= 0 or a non-positive sigma / nu (io checks them first).
FlowRegime flow_regime(double density, double g, double free_surface_area, const Eigen::VectorXd& lambda,
                       std::optional<double> surface_tension, std::optional<double> kinematic_viscosity);

}  // namespace sloshfem
