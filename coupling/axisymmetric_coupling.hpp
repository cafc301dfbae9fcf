// Stokes-Zhukovsky quantities and the modal coupling of a tank of revolution with its axis
// along gravity, from the meridian problems (docs/axisymmetric.md). About an
// axis point xi_a the rotation fields are beta_1 = b(r, z) sin(theta), beta_2 = -b(r, z) cos(theta),
// beta_3 = 0 in the frame (e1, e2, up), with b the m = 1 Neumann solution of `pb-beta`:
//   a_1(b, v) = int_boundary (r n_z - (z - z_xi) n_r) v r ds.
// Any other reference point xi follows from the change of point beta[xi] = beta[xi_a] + (xi_a - xi) x alpha,
// alpha = X exactly, so I_l, c_beta and the identities are closed-form in b (theta integrated analytically).
#pragma once
#include <Eigen/Core>
#include <optional>

#include "coupling/liquid_coupling.hpp"
#include "coupling/stokes_zhukovsky.hpp"
#include "fem/meridian_mesh.hpp"
#include "fem/tank.hpp"
#include "modal/axisymmetric_modes.hpp"

namespace sloshfem {

struct MeridianStokesZhukovsky {
  StokesZhukovsky sz;  // every scalar and tensor; the nodal fields alpha, beta, alpha~ are left empty
  Eigen::VectorXd b;   // #N meridian nodes: the m = 1 rotation potential about xi_axis
  Eigen::Vector3d xi_axis = Eigen::Vector3d::Zero();  // projection of xi on the axis
  double energy = 0.0;  // a_1(b, b)
  // a_1(p, p) of the m = 1 potential p with Neumann data r on Gamma0 and 0 on the wall: psi[alpha~_1]
  // = p sin(theta), psi[alpha~_2] = -p cos(theta) (exact free-surface rotation moment, FreeSurfaceMoments).
  double surface_psi_energy = 0.0;
};

// Solves the m = 1 Neumann problems for alpha (check: alpha_h = r, residual alpha_deviation) and
// beta about the point of the axis level with xi, and assembles I_l (`inertie-liquide`), the
// frozen inertia, x0, x_F, ell0 (`f-zero`) and the `tech-prop-i` residual (rotation_momentum).
// Throws NumericalError when the alpha check fails beyond 1e-8 of the tank size.
// m1_solutions, when given, are the solutions of a_1(u, v) = f(v) for the columns f of
// meridian_rotation_loads(mesh) (MeridianModes::m1_solutions: from the m = 1 factor of the
// eigen-solve); otherwise a_1 is assembled and factorised here.
MeridianStokesZhukovsky meridian_stokes_zhukovsky(const MeridianMesh& mesh, double rho, const Eigen::Vector3d& xi,
                                                  const Eigen::MatrixXd* m1_solutions = nullptr);

// The three m = 1 Neumann loads of meridian_stokes_zhukovsky, #N x 3: int v n_r r ds (alpha),
// int v (r n_z - z n_r) r ds (beta about the frame origin's height; about height z_xi add z_xi
// times the first) and int_Gamma0 v r r dr (the surface potential p; zero without a free surface).
Eigen::MatrixXd meridian_rotation_loads(const MeridianMesh& mesh);

// LiquidCoupling (docs/theory.md, section 2) of the expanded meridian modes: c_alpha from the modal
// quantities, c_beta = rho int zeta beta_j (m = 1 modes: the axis part plus (xi_a - xi) x c_alpha),
// c_tilde = c_alpha x up / rho. body as for make_liquid_coupling (cg = xi). With a free surface the
// exact moments of the level disc (FreeSurfaceMoments): I_Gamma = pi int r^3 dr,
//   S = rho I_Gamma (I - up up^T),  P = -rho I_Gamma [up x], and the rotation moment
//   T = rho pi (2 int_Gamma0 b r^2 dr - a_1(p, p)) (I - up up^T) + P D^T + D P^T, D = [(xi_a - xi) x]
//   (p: surface_psi_energy's potential), checked against the 3-D free_surface_moments.
LiquidCoupling meridian_liquid_coupling(const MeridianStokesZhukovsky& msz, const MeridianModes& modes,
                                        const MeridianModeExpansion& expansion, const MeridianMesh& mesh, double g,
                                        const std::optional<RigidBody>& body);

}  // namespace sloshfem
