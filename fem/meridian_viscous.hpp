// The integrals of the viscous damping estimates (docs/damping.md, (D3)-(D5); the 3-D versions are
// in fem/viscous_integrals.hpp) for 3-D fields phi = u(r, z) cos(m theta) (or sin) given by their
// meridian part u on the meridian mesh (any order), with the theta integrals done analytically
// (Theta_m = int cos^2(m theta) dtheta = 2 pi for m = 0, pi for m >= 1; docs/axisymmetric.md).
#pragma once
#include <Eigen/Core>

#include "fem/meridian_mesh.hpp"

namespace sloshfem {

// Column k of each vector belongs to the field U.col(k) with azimuthal number m[k]:
//   energy  = Theta_m int (u_r^2 + u_z^2 + m^2 u^2 / r^2) r dr dz          (= int_Omega |grad phi|^2),
//   wall    = Theta_m int_wall (u_s^2 + m^2 u^2 / r^2) r ds                 (= int_Sigma |grad_t phi|^2 dS),
//   surface = Theta_m int_Gamma0 (u_r^2 + m^2 u^2 / r^2) r dr               (= int_Gamma0 |grad_t phi|^2 dS),
//   hessian = Theta_m int [u_rr^2 + u_zz^2 + 2 u_rz^2 + (u_r/r - m^2 u/r^2)^2
//                          + 2 m^2 (u_r/r - u/r^2)^2 + 2 m^2 u_z^2/r^2] r dr dz  (= int_Omega |grad grad phi|^2),
// u_s the derivative along the wall curve (the axis is no wall). The Hessian is that of the
// isoparametric field, with the second derivatives of the curved element maps. Quadrature points
// are interior, so 1/r is never evaluated on the axis. Throws std::invalid_argument when U and
// m do not match the mesh, NumericalError for a triangle with a non-positive Jacobian.
struct MeridianDissipationIntegrals {
  Eigen::VectorXd energy, wall, surface, hessian;
};
MeridianDissipationIntegrals meridian_dissipation_integrals(const MeridianMesh& mesh, const Eigen::MatrixXd& U,
                                                            const Eigen::VectorXi& m);

}  // namespace sloshfem
