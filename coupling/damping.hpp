// Viscous damping ESTIMATES of the sloshing modes (docs/damping.md) and the damped forms of the
// GNC models: the state-space model with 2 zeta_n omega_n on each modal coordinate, D(omega) with
// damping, and the dashpots c_n of the equivalent oscillators. Every value here is an estimate
// (laminar boundary-layer theory or an empirical correlation), never a measurement.
#pragma once
#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "coupling/dynamic_mass.hpp"
#include "coupling/equivalent_model.hpp"
#include "coupling/state_space.hpp"

namespace sloshfem {

// Per-mode FE integrals of the mode potential u_n (any normalisation, the ratios are used):
// energy = int_Omega0 |grad u_n|^2, wall = int_Sigma |grad_t u_n|^2 dS, surface = the same on
// Gamma0, hessian = int_Omega0 |grad grad u_n|^2 (empty when not computed: P1).
struct ModeDissipationIntegrals {
  Eigen::VectorXd omega, lambda;  // N [rad/s], [1/m]
  Eigen::VectorXd energy, wall, surface;
  Eigen::VectorXd hessian;
};

struct ModeDampingEstimate {
  double zeta = 0.0;            // damping ratio of the estimate used by the damped models [-]
  double zeta_wall = 0.0;       // Stokes layer on the wetted wall (Case & Parkinson; Miles 1967)
  double zeta_interior = 0.0;   // irrotational bulk dissipation (Lamb's dissipation integral)
  double zeta_surface_film = 0.0;  // extra Stokes layer under an inextensible (contaminated) free surface
  std::string method;           // "boundary_layer"
  std::string interior_method;  // "fe_hessian" (P2) or "lamb_deep_water" (P1, or a meridian section with re-entrant corners: 2 nu lambda^2 / omega)
  double boundary_layer_thickness = 0.0;  // delta = sqrt(2 nu / omega) [m]
  std::optional<double> stephens;  // Stephens et al. (1962) correlation, upright cylinders, m = 1 first mode
  std::optional<double> mikishev;  // Mikishev & Dorozhkin (1961), upright cylinders, deep liquid, first mode
  std::optional<double> mikishev_sphere;  // Mikishev & Dorozhkin sphere form (SP-106 ch. 4), first lateral pair
  // Ring baffles (Miles 1958, coupling/baffle_damping.hpp), upright cylinders, first lateral mode;
  // added to zeta.
  std::optional<double> ring_baffle;
};

struct DampingEstimate {
  double kinematic_viscosity = 0.0;   // nu [m^2/s]
  std::string liquid_name;            // when given in the tank file
  bool contaminated_surface = false;  // zeta includes the surface-film term
  double galilei_number = 0.0;        // Ga = sqrt(g L^3) / nu with the free-surface length L (Re of SP-106)
  double length = 0.0;                // L [m]
  std::vector<ModeDampingEstimate> modes;
  std::string validity;               // where the boundary-layer estimate holds
  std::vector<std::string> notes;
  Eigen::VectorXd zeta() const;       // N, modes[n].zeta
};

// Boundary-layer damping of each mode (docs/damping.md, eq. (D3)-(D5)):
//   zeta_wall     = (1/2) sqrt(nu / (2 omega)) wall / energy,
//   zeta_film     = (1/2) sqrt(nu / (2 omega)) surface / energy,
//   zeta_interior = nu hessian / (omega energy)   (or 2 nu lambda^2 / omega without a hessian),
//   zeta = zeta_wall + zeta_interior (+ zeta_film when contaminated_surface).
// length: the free-surface length L of the Galilei number. Throws std::invalid_argument for nu <= 0 (io checks the viscosity).
DampingEstimate boundary_layer_damping(const ModeDissipationIntegrals& integrals, double kinematic_viscosity,
                                       double g, double length, bool contaminated_surface);

// Stephens, Leonard & Perry (1962, NASA TN D-1367), the first lateral mode of an upright
// flat-bottomed cylinder of radius R at depth h (as quoted in SP-106 ch. 4 and Dodge 2000):
//   zeta = 0.79 sqrt(nu) R^{-3/4} g^{-1/4} [1 + 0.318/sinh(1.84 h/R) (1 + (1 - h/R)/cosh(1.84 h/R))].
double stephens_damping_ratio(double nu, double radius, double depth, double g);
// Mikishev & Dorozhkin (1961), the same mode in deep liquid (h/R >= 1; as quoted in SP-106 ch. 4):
//   zeta = 0.83 sqrt(nu) R^{-3/4} g^{-1/4}   (log decrement 5.23 sqrt(nu) R^{-3/4} g^{-1/4}).
double mikishev_damping_ratio(double nu, double radius, double g);
// Mikishev & Dorozhkin (1961), the first lateral mode of a sphere of radius R at depth h (0 < h < 2R),
// as quoted in SP-106 ch. 4 (docs/damping.md, eq. (D6)): logarithmic decrement
//   delta = 0.131 B^0.359 f(h/R),  B = 10^4 nu / (g^{1/2} (2R)^{3/2}),
//   f = R/h (h <= R),  f = (1 + 0.46 (2 - h/R)) / (1.46 (2 - h/R)) (h >= R);  zeta = delta / (2 pi).
// Throws std::invalid_argument outside 0 < h < 2R.
double mikishev_sphere_damping_ratio(double nu, double radius, double depth, double g);

// Damping convention (docs/damping.md): the modal damping force acts on the mode's motion
// relative to the tank, like a dashpot between the tank and the slosh mass, so the tank feels it:
//   mu_n (a~_n'' + 2 zeta_n omega_n a~_n' + omega_n^2 a~_n) = -w_n . u'',
//   L = D_inf u'' - sum_n w_n (omega_n^2 a~_n + 2 zeta_n omega_n a~_n') + K_s u.
// D(omega) with damping (zeta: N ratios; zero gives dynamic_mass):
//   D_inf + sum_n (w_n w_n^T / mu_n) (omega_n^2 + 2 i zeta_n omega_n omega) / (omega_n^2 - omega^2 + 2 i zeta_n omega_n omega);
// D(0) is unchanged (m_L in translation). Finite at every real omega when all zeta_n > 0.
Eigen::Matrix<std::complex<double>, 6, 6> damped_dynamic_mass(const DynamicMassModel& model,
                                                             const Eigen::VectorXd& zeta, double omega);

// The state-space model of state_space.hpp with that damping: A = [[0, I], [-diag(omega_n^2),
// -diag(2 zeta_n omega_n)]], C = [-omega_n^2 w_n ..., -2 zeta_n omega_n w_n ...]; B, D unchanged.
// Its frequency response is damped_dynamic_mass; its poles -zeta_n omega_n +- i omega_n sqrt(1 - zeta_n^2).
StateSpaceModel build_damped_state_space(const DynamicMassModel& model, const Eigen::VectorXd& zeta);

// Dashpot of each equivalent oscillator, parallel to its spring (pendulum: on the mass's lateral
// velocity relative to the tank): c = 2 zeta m omega [N s/m] per direction, zeta the damping ratio
// of the mode the direction stands for (zeta indexed by reduced-model mode). With these the pole
// term m omega_n^2 / (omega_n^2 - omega^2) of D_mech becomes
// m (omega_n^2 + 2 i zeta omega_n omega) / (omega_n^2 - omega^2 + 2 i zeta omega_n omega), the damped D above.
struct OscillatorDamper {
  double zeta = 0.0, c = 0.0;      // first direction (axis, or lateral_x of an "xy" oscillator)
  double zeta_y = 0.0, c_y = 0.0;  // "xy": lateral_y; one-direction: copies
};
std::vector<OscillatorDamper> oscillator_dampers(const EquivalentModel& model, const Eigen::VectorXd& zeta);
// Sets zeta, zeta_y of every oscillator from oscillator_dampers (exports carry them with the model).
void attach_oscillator_damping(EquivalentModel& model, const Eigen::VectorXd& zeta);

// D_mech(omega) about `point` with the dampers (one per oscillator, as oscillator_dampers returns).
Eigen::Matrix<std::complex<double>, 6, 6> damped_mechanical_dynamic_mass(const EquivalentModel& model,
                                                                        const std::vector<OscillatorDamper>& dampers,
                                                                        double omega, const Eigen::Vector3d& point);

}  // namespace sloshfem
