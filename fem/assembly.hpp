// Assembly on a FeSpace (docs/theory.md section 2): stiffness A, free-surface mass M_G, exact
// Neumann loads and the volume / surface integrals of discrete fields. Straight elements use
// exact rules (straight_tetrahedron_rule), curved ones the isoparametric map with a per-point
// Jacobian (curved_tetrahedron_rule), boundary facets facet_rule().
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

#include "fem/fe_space.hpp"
#include "fem/geometry.hpp"

namespace sloshfem {

// Stiffness (energy form a(u, v) = int_Omega0 grad u . grad v of docs/theory.md section 2), exact on
// straight elements, degree-7 (P3: degree-9) quadrature of the rational integrand on curved ones.
// Output: A  #N x #N sparse symmetric PSD, A_ij = int_Omega0 grad phi_i . grad phi_j; A 1 = 0.
Eigen::SparseMatrix<double> stiffness_matrix(const FeSpace& space);

// Free-surface mass M_G on all nodes.
// Output: M_G  #N x #N sparse, (M_G)_ij = int_Gamma0 phi_i phi_j, nonzero only on surface_nodes.
Eigen::SparseMatrix<double> free_surface_mass(const FeSpace& space);

// The same mass restricted to Gamma0 (used as M_GG in S zeta = lambda M_GG zeta).
// Output: M_GG  n_G x n_G sparse SPD, row / column k <-> node space.surface_nodes(k).
Eigen::SparseMatrix<double> free_surface_mass_restricted(const FeSpace& space);

enum class FacetSelection { wall, free_surface, all };

// Neumann datum g(x, n_dS): x a boundary point, n_dS = x_u x x_v the outward AREA-WEIGHTED
// normal of the (possibly curved) facet map per unit reference area. g must be linear in
// n_dS (e.g. n_j -> n_dS(j), ((x - xi) x n)_j -> ((x - xi).cross(n_dS))(j)); a scalar density
// h(x) is passed as h(x) * n_dS.norm().
using NeumannData = std::function<double(const Eigen::Vector3d& x, const Eigen::Vector3d& n_dS)>;

// Neumann load b_i = int_{facets in `selection`} g phi_i dS (b_alpha_j, b_beta_j of
// docs/theory.md section 2). The degree-9 facet rule makes it exact for data linear in n whose coefficients
// are polynomials in x of degree <= 2 on curved P2 facets (x and n dS quadratic there) and
// degree <= 7 on straight facets; P3 uses the degree-13 rule (quadratic data on curved P3 facets).
// Output: b  #N load vector.
Eigen::VectorXd neumann_load(const FeSpace& space, FacetSelection selection, const NeumannData& g);

// Moments of the discrete (possibly curved) liquid domain: volume, int x, int x x^T. This and
// the integrals below are exact on the discrete domain: on a curved P2 element det J is cubic in
// the reference coordinates and the integrands have degree <= 7 (curved_tetrahedron_rule); on a
// curved P3 element det J has degree 6 and second moments degree 12: the degree-9 rule is then
// accurate to O(h^10) relative, not exact.
Moments volume_moments(const FeSpace& space);

// Output: w  #N, w_i = int_Omega0 phi_i, so that w . u = int_Omega0 u (volume gauge).
Eigen::VectorXd volume_weights(const FeSpace& space);

// Inputs: u  #N nodal values. Output: int_Omega0 grad u (3-vector).
Eigen::Vector3d integrate_gradient(const FeSpace& space, const Eigen::VectorXd& u);

// Inputs: u  #N nodal values, xi  reference point. Output: int_Omega0 (x - xi) x grad u.
Eigen::Vector3d integrate_cross_gradient(const FeSpace& space, const Eigen::VectorXd& u,
                                         const Eigen::Vector3d& xi);

// The same for every column of U (#N x k) in one pass over the elements: 3 x k.
Eigen::Matrix3Xd integrate_gradients(const FeSpace& space, const Eigen::MatrixXd& U);
Eigen::Matrix3Xd integrate_cross_gradients(const FeSpace& space, const Eigen::MatrixXd& U, const Eigen::Vector3d& xi);

// Inputs: u  #N nodal values. Output: int_Gamma0 u (the gauge functional of `jauge-psi`).
double surface_integral(const FeSpace& space, const Eigen::VectorXd& u);

}  // namespace sloshfem
