// Integrals of discrete fields that the viscous damping estimates need (docs/damping.md): the
// tangential-gradient energy of a potential on boundary facets (the slip velocity under a Stokes
// boundary layer) and the Hessian energy in the volume (Lamb's dissipation integral of an
// irrotational flow).
#pragma once
#include <Eigen/Core>

#include "fem/assembly.hpp"
#include "fem/fe_space.hpp"

namespace sloshfem {

// Inputs: U  #N x K nodal values of K fields (columns). Output: K-vector, column k
// int_{facets in selection} |grad_Gamma u_k|^2 dS, the surface gradient of the trace of u_k on the
// (possibly curved) facets, by the facet rule of the order (fe_space.hpp). On the wall, where du/dn = 0, this is the
// squared slip velocity of the inviscid flow integrated over the wetted surface.
Eigen::VectorXd boundary_gradient_energies(const FeSpace& space, FacetSelection selection, const Eigen::MatrixXd& U);

// Inputs: U  #N x K nodal values. Output: K-vector, int_Omega0 |grad grad u_k|_F^2 dV, for order 2
// or 3 (P1 fields have no element Hessian; throws std::invalid_argument). Each element's Hessian is
// taken with its vertex (affine) map: on curved elements this neglects the O(h) map curvature,
// an error well below that of the boundary-layer model the integral feeds.
Eigen::VectorXd hessian_energies(const FeSpace& space, const Eigen::MatrixXd& U);

}  // namespace sloshfem
