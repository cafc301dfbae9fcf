// Closed-form LiquidCoupling of an upright circular cylinder (verification ladder rung 2): every
// quantity the reduced oscillator needs, exact, so that coupling/ can be tested without a mesh and
// the FE side has targets for c_beta and I_l, which have no elementary closed form in general.
// Body frame: flat bottom at z = 0, axis = up = e_z, free surface z = h.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "coupling/liquid_coupling.hpp"
#include "modal/analytic_references.hpp"

namespace sloshfem {

struct CylinderReferenceSpec {
  double radius = 1.0;             // R [m]
  double depth = 1.0;              // h [m]
  double density = 1000.0;         // rho_L [kg/m^3]
  double g = 9.81;                 // [m/s^2]
  int radial_modes = 3;            // roots k_s of J1' kept; gives 2 * radial_modes modes
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  // xi [m]
  double body_mass = 0.0;
  Eigen::Matrix3d body_inertia = Eigen::Matrix3d::Zero();  // about xi
  // Also the exact free-surface moments of the level disc (FreeSurfaceMoments tilt and translation,
  // I_Gamma = pi R^4 / 4): S = rho I_Gamma (I - e_z e_z^T), P = -rho I_Gamma [e_z x]; the rotation
  // moment has no elementary closed form and stays unset [false].
  bool surface_moments = false;
};

// The coupling of the azimuthal-order-1 modes only: modes of order m != 1 have c_alpha = c_beta =
// c_tilde = 0 in an upright cylinder (orthogonal in the azimuth to the rigid-motion data), so they
// are uncoupled oscillators that change nothing in the coupled model. Mode 2s-1 is the x member
// zeta ~ J1(k r/R) cos(phi), mode 2s the y member (sin(phi)), k = k_s:
//   lambda  = (k/R) tanh(k h/R)                                     (`sloshing-classique`)
//   m_s     = 2 rho pi R^3 tanh(k h/R) / (k (k^2 - 1)) = c_alpha^2 / mu,  mu = rho / lambda
//   c_alpha = sqrt(m_s mu) e_x (x member), e_y (y member)
//   c_beta  = (x_s - xi) x c_alpha,  x_s = z_s e_z,  z_s = h - (2R/k) tanh(k h/(2R))
//             (rho a(beta_j, psi[zeta]) integrated in closed form; z_s is the classical slosh-mass
//              height of the spring-mass analogue)
//   c_tilde = (c_alpha / rho) x up                                   (alpha~ = (x - x0) x up)
// and the Stokes-Zhukovsky inertia (`inertie-liquide`), horizontal axes about the liquid cg,
//   I_l^c = rho R^5 pi [ H^3/12 - 3H/4 + 16 sum_s tanh(k_s H/2) / (k_s^3 (k_s^2 - 1)) ],  H = h/R,
// from beta = x z' + (Bessel series correcting the top and bottom data), shifted to xi by the
// parallel-axis rule (valid for I_l because rho int grad beta(x_F) = 0, `tech-prop-i`); about the
// axis through x_F, I_l = 0 exactly (beta_z is constant: an irrotational liquid in a body of
// revolution does not turn with it), so with xi on the axis I_l is only semidefinite and M_r
// needs a body inertia about z.
LiquidCoupling upright_cylinder_coupling(const CylinderReferenceSpec& spec);

}  // namespace sloshfem
