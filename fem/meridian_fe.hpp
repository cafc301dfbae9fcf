// Weak forms of the azimuthal Fourier components on the meridian mesh (Lagrange of the mesh's
// order, isoparametric). A
// field u(r, z) cos(m theta) (or sin) of the 3-D problem has energy pi a_m(u, u) (2 pi for m = 0):
//   a_m(u, v) = int (u_r v_r + u_z v_z + m^2 u v / r^2) r dr dz,
// free-surface mass int_Gamma0 u v r dr and Neumann loads int_boundary g v r ds. Quadrature
// points are interior (Gauss-Jacobi), so 1/r is never evaluated on the axis. For m >= 1 the
// axis nodes carry u = 0; for m = 0 the axis condition is natural.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

#include "fem/meridian_mesh.hpp"

namespace sloshfem {

// a_m = gradient + m^2 azimuthal: int (u_r v_r + u_z v_z) r dr dz and int u v / r dr dz on all
// nodes, #N x #N each, assembled once for every m. Both are compressed on the same pattern, the
// element pattern (every pair of nodes of a triangle, explicit zeros kept).
struct MeridianStiffnessParts {
  Eigen::SparseMatrix<double> gradient, azimuthal;
  Eigen::SparseMatrix<double> of(int m) const { return m == 0 ? gradient : Eigen::SparseMatrix<double>(gradient + double(m) * m * azimuthal); }
};
MeridianStiffnessParts meridian_stiffness_parts(const MeridianMesh& mesh);

// a_m on all nodes, #N x #N (both triangles stored). Rows/columns of axis nodes are kept; drop
// them with meridian_free_nodes for m >= 1.
Eigen::SparseMatrix<double> meridian_stiffness(const MeridianMesh& mesh, int m);

// Free-surface mass int_Gamma0 u v r dr on all nodes, #N x #N (zero off the surface nodes).
Eigen::SparseMatrix<double> meridian_surface_mass(const MeridianMesh& mesh);

// Nodes carrying unknowns for azimuthal number m: all for m = 0, all off the axis for m >= 1
// (ascending indices).
Eigen::VectorXi meridian_free_nodes(const MeridianMesh& mesh, int m);

// Neumann load int_boundary g(r, z, n_r, n_z) v r ds over the wall and the free surface (the axis
// is not a boundary of the 3-D domain), #N.
Eigen::VectorXd meridian_neumann_load(const MeridianMesh& mesh,
                                      const std::function<double(double r, double z, double n_r, double n_z)>& g);

// Integrals over the meridian section of a nodal field u (#N), on the isoparametric domain:
// (int u_r r, int u_z r, int u) dr dz.
Eigen::Vector3d meridian_gradient_integrals(const MeridianMesh& mesh, const Eigen::VectorXd& u);

// Moments over the section: (int r, int r z, int r z^2, int r^3) dr dz. The 3-D volume is
// 2 pi int r, and int_Omega x x^T has int X^2 = pi int r^3, int Z^2 = 2 pi int r z^2.
Eigen::Vector4d meridian_moments(const MeridianMesh& mesh);

// int_Gamma0 u r^p dr for a nodal field u (#N), exact for p <= 3 (straight Gamma0).
double meridian_surface_moment(const MeridianMesh& mesh, const Eigen::VectorXd& u, int p);

}  // namespace sloshfem
