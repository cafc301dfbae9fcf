// Liquid dynamic mass for a prescribed harmonic tank motion u = (xi, theta) ~ e^{i omega t}
// (docs/theory.md section 2). Eliminating the modes of the reduced model (the rows a_n of M_r, K_r
// with the tank motion given) leaves the load L the tank must apply to the liquid, a force at xi
// and a moment about xi (6-vector, body axes):
//
//   L = D(omega) u'' + K_s u,
//   D(omega) = D_inf + sum_n (w_n w_n^T / mu_n) omega_n^2 / (omega_n^2 - omega^2)     [rank 1 per mode]
//   D_inf    = M_LL - sum_n b_n b_n^T / mu_n,     M_LL = [[m_L I, -m_L [ell0 x]], [m_L [ell0 x], I_l]]
//   K_s      = [[0, 0], [0, K_tt - rho g C_tilde^T C_tilde]]   (K_tt of the model: 0 without
//              gravity stiffness, leaving only the destabilising free-surface effect)
// M_LL and K_tt here are the reduced model's, which carry the static residual of the omitted modes
// when the coupling has exact surface moments (ReducedModel::static_residual_mass): then
//   K_s(theta, theta) = K_tt - g S = K_tt - rho g int_Gamma0 alpha~ alpha~^T  (-rho g I_Gamma per
//   horizontal axis of a level surface, not the truncated modal sum), and D(0) is exact for every N:
//   translation m_L I, D(0)(theta, xi) = m_L [ell0 x] - P (rho I_Gamma per horizontal axis about
//   the surface centroid level), D(0)(theta, theta) = I_l - T (FreeSurfaceMoments).
//   b_n = (c_alpha_n, c_beta_n),  w_n = (c_alpha_n, c_beta_n - mu_n c_tilde_n).
//
// D is the inertial part (kg, kg m, kg m^2 blocks): the gravity terms of the rotation entries,
// which would make L / u'' grow like 1/omega^2, are all in the constant K_s (hydrostatic
// stiffness: the frozen-liquid K_tt minus the free-surface effect rho g C_tilde^T C_tilde).
// The liquid's load on the tank is -L. In the time domain, with a~_n = a_n + c_tilde_n . theta
// (free surface measured from the level plane), mu_n a~_n'' + rho g a~_n = -w_n . u'' and
// L = D_inf u'' - sum_n omega_n^2 w_n a~_n + K_s u (the realisation used by state_space.hpp).
//
// Limits. omega -> infinity: D -> D_inf, the fixed (impulsive) part: the modes respond in
// antiphase and carry their slosh masses away; its translation block is m_L - sum_n m_n, the
// fixed mass m_0 when all modes are kept (with N modes it exceeds m_0 by the unretained slosh
// mass). It is not M_LL: M_LL is the rigid-lid block of M_r. omega -> 0: D(0) = D_inf + sum_n
// w_n w_n^T / mu_n; its translation block is m_L I exactly for every N (the liquid translates with
// a slowly moving tank). Its rotation entries are NOT the frozen inertia: with all modes D(0) is
// rho times the Gram matrix in a(.,.) of (alpha_j, beta_j - psi[alpha~_j]), the flow that keeps
// the free surface level while the tank tilts slowly, and about up it is I_l (an irrotational
// liquid does not spin up: 0 for a body of revolution about its axis, where the frozen liquid
// has m_L R^2/2). In the spring-mass picture each slosh mass acts at its pendulum hinge
// x_n + up / lambda_n at low frequency, at x_n at high frequency.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "coupling/reduced_model.hpp"

namespace sloshfem {

struct DynamicMassModel {
  Matrix6d high_frequency_mass = Matrix6d::Zero();  // D_inf
  Matrix6d static_stiffness = Matrix6d::Zero();     // K_s [N/m, N, N m/rad blocks]
  Eigen::VectorXd pole_omega;                       // N, omega_n [rad/s] (fixed-tank sloshing)
  Eigen::VectorXd modal_mass;                       // N, mu_n [kg/m^2]
  Eigen::MatrixXd pole_vectors;                     // 6 x N, w_n
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  // xi: force at it, moments about it
  std::vector<std::string> dof_names;               // xi_x, xi_y, xi_z, theta_x, theta_y, theta_z
  std::vector<std::string> dof_units;               // m, m, m, rad, rad, rad
};

// Poles, residues and limits of D from the blocks of the reduced model.
DynamicMassModel dynamic_mass_model(const ReducedModel& model);

// D(omega) (6 x 6, symmetric). Throws NumericalError within 1e-12 (relative, in omega^2) of a
// pole omega_n, std::invalid_argument for non-finite omega.
Matrix6d dynamic_mass(const DynamicMassModel& model, double omega);

// D(0).
Matrix6d low_frequency_mass(const DynamicMassModel& model);

// CSV text: columns "omega [rad/s]", "f [Hz]", then the 36 entries "D(row|col) [unit]" row-major
// (units kg, kg m, kg m^2); one line per omega. K_s is constant and not repeated.
std::string dynamic_mass_csv(const DynamicMassModel& model, const std::vector<double>& omegas);

}  // namespace sloshfem
