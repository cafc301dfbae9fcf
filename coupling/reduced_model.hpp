// Reduced coupled oscillator (docs/theory.md section 2): the paper's operators `matrice-M`,
// `matrice-K`, `global-F` of `global-oscillateur` truncated to N sloshing modes plus the six
// rigid-body dofs of the tank, q_r = (a_1..a_N, xi, theta), eta = sum_n a_n zeta_n with
// zeta_n M_G-orthonormal (so a_n is in m^2: eta [m] = a_n [m^2] * zeta_n [1/m]).
//
// Sign and load conventions used by every file in coupling/ that includes this header:
// - xi, theta: small translation of the body reference point xi and small rotation vector of
//   the body (body axes), both measured from the reference motion.
// - The apparent gravity load (m_S + m_L) g0 and the static torque m_L ell0 x g0 are balanced
//   by the reference motion (docs/theory.md section 2); F_r only carries the perturbation force R.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "coupling/liquid_coupling.hpp"

namespace sloshfem {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// The reduced model and the blocks it is made of (kept so that the frequency-domain and
// state-space code reads them instead of re-slicing M and K).
struct ReducedModel {
  int num_modes = 0;                      // N; the rigid dofs start at index N
  bool gravity_stiffness = false;         // K_tt = gravity Hessian (true) or 0 (paper's choice)
  Eigen::MatrixXd M;                      // (N+6) x (N+6) mass, symmetric
  Eigen::MatrixXd K;                      // (N+6) x (N+6) stiffness, symmetric
  std::vector<std::string> dof_names;     // "a1".."aN", "xi_x".."xi_z", "theta_x".."theta_z"
  std::vector<std::string> dof_units;     // "m^2" for a_n, "m", "rad"

  Eigen::VectorXd modal_mass;             // N, mu_n = rho_L / lambda_n [kg/m^2]
  Eigen::VectorXd omega;                  // N, fixed-tank omega_n = sqrt(g lambda_n) [rad/s]
  double modal_stiffness = 0.0;           // rho_L g, the same for every mode [kg/(m^2 s^2)]
  Eigen::MatrixXd c_alpha;                // N x 3 [kg/m], rho_L zeta_n^T M_G alpha_j
  Eigen::MatrixXd c_beta;                 // N x 3 [kg], rho_L zeta_n^T M_G beta_j
  Eigen::MatrixXd c_tilde;                // N x 3 [m^2], zeta_n^T M_G alpha~_j
  Matrix6d liquid_rigid_mass = Matrix6d::Zero();  // [[m_L I, -m_L [ell0 x]], [m_L [ell0 x], I_l]] + static_residual_mass
  Matrix6d body_mass = Matrix6d::Zero();          // diag(m_S I, I_S)
  Eigen::Matrix3d rotation_stiffness = Eigen::Matrix3d::Zero();  // K_tt + static_residual_stiffness [N m/rad]
  // Static correction of the modes beyond N (zero without exact surface moments or when switched
  // off): what the omitted modes add to D(0) and to the free-surface stiffness, from the exact
  // moments of LiquidCoupling::surface_moments minus the truncated modal sums:
  //   dM_theta,xi = C_tilde^T C_alpha - P,   dM_theta,theta = T_N - T,   dK = rho g C_tilde^T C_tilde - g S,
  //   T_N = C_tilde^T C_beta + C_beta^T C_tilde - C_tilde^T diag(mu) C_tilde,
  // so that D(0) and K_s of coupling/dynamic_mass.hpp are exact for every N (mode-acceleration
  // method: the omitted modes, all far above the band, follow the tank quasi-statically).
  Matrix6d static_residual_mass = Matrix6d::Zero();
  Eigen::Matrix3d static_residual_stiffness = Eigen::Matrix3d::Zero();
  bool static_correction = false;  // the residual above was applied

  double density = 0.0, g = 0.0, liquid_mass = 0.0;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();    // reference point (moments are about it)
  Eigen::Vector3d ell0 = Eigen::Vector3d::Zero();  // x_F - xi (`f-zero`)
};

// [v x]: the matrix with [v x] w = v x w.
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v);

// Gravity stiffness of the frozen liquid rotating rigidly about xi (3 x 3, symmetric):
//   K_tt = m_L [ (g0 . ell0) I - (g0 ell0^T + ell0 g0^T) / 2 ],  g0 = -g up.
// It is the Hessian at theta = 0 of V(theta) = -m_L g0 . (xi + R(theta) ell0) (`exte-1011` with
// ell0 rotating, `f-zero`): R(theta) ell0 = ell0 + theta x ell0 + theta x (theta x ell0) / 2 + O(3)
// gives V = V0 - theta . (m_L ell0 x g0) + (m_L/2)[(g0.ell0)|theta|^2 - (g0.theta)(ell0.theta)].
// Sign: liquid cg below xi (ell0 = -d up, d > 0) gives theta^T K_tt theta = m_L g d |theta|^2 > 0
// for horizontal theta (hanging pendulum, stable) and 0 about up (no gravity restoring in yaw).
// The paper keeps m_L ell0(theta) x g0 in F; its linearisation m_L[(g0.ell0) I - ell0 g0^T] differs
// from K_tt by the skew part (1/2)[tau0 x], tau0 = m_L ell0 x g0, i.e. it is the same stiffness
// whenever the reference is a rotational equilibrium (ell0 parallel to up). With ell0 not parallel
// to up, K_tt is indefinite (one negative eigenvalue in the plane of up and ell0): the static
// torque tau0 is then assumed balanced by the reference motion and only its Hessian is kept.
Eigen::Matrix3d gravity_rotation_stiffness(double liquid_mass, const Eigen::Vector3d& g0,
                                           const Eigen::Vector3d& ell0);

// Eigen-truncation of `matrice-M` / `matrice-K` to the first `num_modes` modes of `coupling` (in
// the order delivered; the fem/modal side sorts them ascending), plus, with static_correction and
// coupling.surface_moments, the static residual of the omitted modes (ReducedModel fields above)
// added to the rigid mass block and to K_tt:
//   M_r = [ diag(mu)   C_alpha         C_beta        ]   K_r = [ rho g I  0  rho g C_tilde ]
//         [ C_alpha^T  (m_S+m_L) I     -m_L [ell0 x] ]         [ 0        0  0             ]
//         [ C_beta^T   m_L [ell0 x]    I_S + I_l     ]         [ sym.     0  K_tt          ]
// K_tt = gravity_rotation_stiffness(...) if gravity_stiffness, else 0. The rho g C_tilde block is
// `matrice-K`'s rho_L g alpha~ projected on the modes, alpha~ = (x - x0) x up (paper: alpha x eps3).
// M_r is only positive semidefinite when I_S + I_l is singular (e.g. no body and an axisymmetric
// cavity, whose I_l vanishes about its axis); consumers that invert M_r check it.
// Throws std::invalid_argument if num_modes is outside [0, number of modes], NumericalError if the coupling
// is inconsistent (sizes, non-finite entries, lambda <= 0, asymmetric inertia, ell0 != x_F - xi).
ReducedModel build_reduced_model(const LiquidCoupling& coupling, int num_modes, bool gravity_stiffness,
                                 bool static_correction = true);

// F_r of `global-F` without the balanced gravity terms, for a force R [N] applied at the body
// point x_A: (0 for the modes, R, (x_A - xi) x R). F_r . q' = R . u_A, u_A = xi' + theta' x (x_A - xi).
Eigen::VectorXd reduced_force(const ReducedModel& model, const Eigen::Vector3d& force,
                              const Eigen::Vector3d& point);

// Load the liquid exerts on the tank (force, then moment about xi) for state q, acceleration
// q'' (both N+6): minus the liquid part of the rigid rows of M_r q'' + K_r q, i.e.
//   f = -(m_L xi'' - m_L ell0 x theta'' + C_alpha^T a''),
//   m = -(m_L ell0 x xi'' + I_l theta'' + C_beta^T a'' + rho g C_tilde^T a + K_tt theta),
// so that the body obeys m_S xi'' = R + f and I_S theta'' = (x_A - xi) x R + m.
Vector6d liquid_load_on_tank(const ReducedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdd);

// Energies of `kinetic-1011` / `poten-1011` / `exte-1011` on the reduced model (perturbation
// parts; the constant and linear gravity terms are balanced by the reference motion):
// T = q'^T M_r q' / 2, U = rho g |a|^2 / 2 + rho g a^T C_tilde theta, V = theta^T K_tt theta / 2,
// so that U + V = q^T K_r q / 2.
struct ReducedEnergies {
  double kinetic = 0.0;      // T [J]
  double interaction = 0.0;  // U [J]
  double gravity = 0.0;      // V [J]
  double total() const { return kinetic + interaction + gravity; }
};
ReducedEnergies reduced_energies(const ReducedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

}  // namespace sloshfem
