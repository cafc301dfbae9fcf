// Everything the reduced coupled oscillator needs from the finite-element side: the
// Stokes-Zhukovsky quantities and the modal coupling vectors (docs/theory.md section 2).
// All vectors and tensors in body-frame components, SI units.
#pragma once
#include <Eigen/Core>
#include <optional>

namespace sloshfem {

// Exact moments of the free surface Gamma0 (not modal sums), rho-weighted, body frame, alpha~ =
// (x - x0) x up. They are the limits, with ALL modes of the discrete problem, of the modal sums
// the reduced model truncates (zeta_n M_G-orthonormal span the zero-mean surface functions and
// alpha~ has zero mean):
//   tilt        S = rho int_Gamma0 alpha~ alpha~^T           = sum_n rho c_tilde_n c_tilde_n^T            [kg m]
//   translation P = rho int_Gamma0 alpha~ (x - x0)^T         = sum_n c_tilde_n c_alpha_n^T               [kg]
//   rotation    T = rho int_Gamma0 (alpha~ beta^T + beta alpha~^T) - rho a(psi[alpha~], psi[alpha~])
//                 = sum_n (c_tilde_n c_beta_n^T + c_beta_n c_tilde_n^T - mu_n c_tilde_n c_tilde_n^T)   [kg m^2]
// (beta about xi). For a level disc of second moment I_Gamma about a horizontal axis e, e^T S e =
// rho I_Gamma: the exact free-surface stiffness -rho g I_Gamma of K_s (coupling/dynamic_mass.hpp).
struct FreeSurfaceMoments {
  Eigen::Matrix3d tilt = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d translation = Eigen::Matrix3d::Zero();
  std::optional<Eigen::Matrix3d> rotation;  // unset: not computed on this path (the modal sum stands)
};

struct LiquidCoupling {
  double density = 0.0;                                    // rho_L
  double g = 0.0;                                          // |apparent acceleration|
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();           // eps3 = -g0 / g
  double liquid_mass = 0.0;                                // m_L (discrete volume * rho_L)
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();            // reference point: body cg (or liquid cg without body)
  Eigen::Vector3d frozen_cg = Eigen::Vector3d::Zero();     // x_F (`f-zero`)
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();  // x0
  Eigen::Vector3d ell0 = Eigen::Vector3d::Zero();          // x_F - xi
  Eigen::Matrix3d liquid_inertia = Eigen::Matrix3d::Zero();  // I_l about xi (`inertie-liquide`)
  Eigen::Matrix3d frozen_inertia = Eigen::Matrix3d::Zero();  // rigid liquid about xi
  // Per sloshing mode n (rows) and axis j (columns), zeta_n M_G-orthonormal:
  Eigen::VectorXd lambda;   // N, lambda_n = omega_n^2 / g
  Eigen::MatrixXd c_alpha;  // N x 3, rho_L zeta_n^T M_G alpha_j
  Eigen::MatrixXd c_beta;   // N x 3, rho_L zeta_n^T M_G beta_j
  Eigen::MatrixXd c_tilde;  // N x 3, zeta_n^T M_G alpha~_j, alpha~ = (x - x0) x up on Gamma0
  // Exact free-surface moments; unset (e.g. hand-made couplings): the modal sums stand.
  std::optional<FreeSurfaceMoments> surface_moments;
  // Rigid solid S (zero mass and inertia when the tank file has no body).
  double body_mass = 0.0;
  Eigen::Matrix3d body_inertia = Eigen::Matrix3d::Zero();  // I_S about xi
};

}  // namespace sloshfem
