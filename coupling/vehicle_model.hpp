// Several tanks on one rigid body (docs/vehicle.md): each tank's LiquidCoupling, computed once in
// its own frame, is placed in the body frame, moved to the vehicle reference point with the
// change-of-point formulas that follow from `pb-beta`, `tech-prop-i` and `inertie-liquide`, and
// the tanks are stacked into one LiquidCoupling whose reduced model has the structure of
// `matrice-M` / `matrice-K`: one diagonal modal block per tank, rigid blocks summed.
//
// Change of point from xi to xi' (d = xi - xi'), exact on the discrete fields because the
// Neumann data of `pb-beta` are linear in xi and alpha_h = X_j:
//   beta'  = beta + d x alpha             (fields, componentwise in j)
//   c_beta'[n] = c_beta[n] + d x c_alpha[n],   c_alpha, c_tilde, lambda unchanged
//   ell0'  = ell0 + d                     (`f-zero`)
//   I_l'   = I_l + m_L ([ell0 x]^2 - [ell0' x]^2)   (same for the frozen inertia)
// The last line is rho a(beta', beta') expanded with rho a(alpha_k, beta_j) = m_L [ell0 x]_jk
// (`tech-prop-i`); it is the rigid 6 x 6 block transformed by u = T u', T = [[I, -[d x]], [0, I]].
#pragma once
#include <Eigen/Core>
#include <vector>

#include "coupling/equivalent_model.hpp"
#include "coupling/liquid_coupling.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// Placement of a tank frame in the body frame: x_body = position + rotation * x_tank.
struct TankPlacement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // proper rotation (columns: tank axes in body axes)
};

// The coupling of a tank expressed in the body frame: points move by the placement, vectors,
// the coupling rows (c_alpha, c_beta, c_tilde) and the tensors (I R I^T) rotate; lambda unchanged.
LiquidCoupling place_coupling(const LiquidCoupling& tank, const TankPlacement& placement);

// The coupling with its reference point moved to xi_new (formulas in the file comment).
LiquidCoupling move_reference_point(const LiquidCoupling& coupling, const Eigen::Vector3d& xi_new);

// Rows of the vehicle's modal dofs that belong to one tank, and the scale of those dofs.
struct VehicleModeBlock {
  int first = 0;       // index of the tank's first mode in the stacked modes
  int count = 0;       // number of modes of this tank
  double scale = 1.0;  // s = sqrt(rho_ref / rho_tank): vehicle dof b_n = a_n / s
};

// Stacks tanks whose couplings are all in the body frame about the same reference point xi (the
// body cg) and under the same apparent acceleration into one coupling:
//   lambda, c_alpha, c_beta, c_tilde stacked (tank after tank), m_L, I_l, frozen inertia summed,
//   x_F = mass-weighted cg of the liquids, ell0 = x_F - xi, body mass and inertia from `body`.
// The reduced model carries one density; a tank of density rho gets modal dofs b_n = a_n / s,
// s = sqrt(rho_ref / rho), rho_ref = density of the first tank, so that its modal mass and
// stiffness become rho_ref / lambda_n and rho_ref g as the model expects (c_alpha, c_beta scale
// by s, c_tilde by 1/s): a congruence of M_r and K_r, so D(omega), the coupled frequencies and
// the state space are those of the unscaled model. surface_centroid is that of the first tank.
// Throws std::invalid_argument when the tanks disagree in xi, g or up, or the list is empty.
LiquidCoupling stack_vehicle_coupling(const std::vector<LiquidCoupling>& tanks, const RigidBody& body,
                                      std::vector<VehicleModeBlock>* blocks = nullptr);

// An equivalent model (positions, axes, inertias) carried from the tank frame to the body frame.
EquivalentModel place_equivalent_model(const EquivalentModel& model, const TankPlacement& placement);

// 6 x 6 map u_from = T u_to of the rigid dofs (translation of a point, rotation) of one rigid
// motion seen at two points: T = [[I, -[(from - to) x]], [0, I]]. A 6 x 6 dynamic mass about
// `from` (force at it, moment about it) is T^T D T about `to`.
Matrix6d change_of_point(const Eigen::Vector3d& from, const Eigen::Vector3d& to);

}  // namespace sloshfem
