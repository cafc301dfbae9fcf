// Lagrange P1 / P2 finite-element spaces on the liquid mesh (docs/theory.md section 2: V_h), with
// optional isoparametric P2 wall edges, plus the reference elements (basis functions and
// quadrature rules) shared by the assembly routines.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"

namespace sloshfem {

// Local node order. Tetrahedra: vertices 0..3, then (P2) the mid-edge nodes of the edges
// 01, 12, 20, 03, 13, 23. Boundary triangles: vertices 0..2, then (P2) edges 01, 12, 20.
struct FeSpace {
  int order = 1;                    // 1 or 2
  Eigen::MatrixX3d nodes;           // #N x 3: the mesh vertices (same indices), then for P2 one node per edge
  Eigen::MatrixXi elements;         // #T x 4 (P1) or #T x 10 (P2) node indices
  Eigen::MatrixXi boundary_facets;  // #B x 3 (P1) or #B x 6 (P2), counter-clockwise seen from outside
  Eigen::VectorXi facet_tags;       // #B BoundaryTag values (1 wall, 2 free surface)
  Eigen::VectorXi surface_nodes;    // n_G sorted indices of the nodes of the Gamma0 facets (empty: filled cavity)
  bool curved = false;              // at least one mid-edge node was moved onto the exact wall
  std::vector<char> element_curved;  // #T, 1 when the element map is not affine (a node was moved)
  std::vector<char> facet_curved;    // #B, 1 when the facet map is not affine
  int partially_curved_edges = 0;    // wall edges whose node stopped short of the wall (see below)
};

// Builds V_h of the given order (1 or 2) on `mesh`.
// geometry_for_curving: when non-null and order == 2, P2 is isoparametric at the wall:
//  - the mid-edge node of every wall edge (edge of a wall facet not lying in the free-surface
//    plane, including the edges touching Gamma0 at one end point) is moved onto the exact wall
//    (smooth_wall_node: onto the wetted wall, fem/wall_nodes.hpp; the chord of a sharp edge of
//    the tank, where the two wall facets meet at more than 45 degrees, onto that edge);
//  - the mid-edge node of every rim edge (shared by a wall facet and a free-surface facet) is
//    moved inside the free-surface plane onto the exact rim (wall and plane intersection,
//    rim_node), so Gamma0 stays flat while its boundary follows the tank; edges inside Gamma0
//    stay straight.
// Where a moved node folds an element (a non-positive Jacobian determinant at a quadrature point
// of curved_tetrahedron_rule()), the element's moved nodes are pulled back towards their chord
// midpoints until none folds; a wall edge none of whose chord points has a wetted wall point
// stays straight. Both are counted in partially_curved_edges. Throws std::invalid_argument on an
// inconsistent mesh.
FeSpace build_fe_space(const LiquidMesh& mesh, int order, const TankGeometry* geometry_for_curving);

// Quadrature rule on a reference simplex: the tetrahedron {xi >= 0, xi0 + xi1 + xi2 <= 1}
// (points #Q x 3, weights summing to 1/6) or the triangle {u, v >= 0, u + v <= 1}
// (points #Q x 2, weights summing to 1/2).
struct QuadratureRule {
  Eigen::MatrixXd points;
  Eigen::VectorXd weights;
  int degree = 0;  // polynomials of this total degree are integrated exactly
};

// Collapsed (Duffy) Gauss-Jacobi product rules with n points per direction: exact to degree 2n - 1.
QuadratureRule gauss_jacobi_tetrahedron(int n);
QuadratureRule gauss_jacobi_triangle(int n);
// 4-point degree-2 rule: straight elements (P2 stiffness, second moments).
const QuadratureRule& straight_tetrahedron_rule();
// 4^3-point degree-7 collapsed Gauss-Jacobi rule: curved (non-affine) elements.
const QuadratureRule& curved_tetrahedron_rule();
// 5^2-point degree-9 rule: boundary facets (Neumann loads with x and n dS quadratic, masses).
const QuadratureRule& facet_rule();

// Lagrange basis of `order` at a reference point, in the local node order above, with the
// barycentric coordinates l0 = 1 - sum(xi), l_k = xi_{k-1}.
// Tetrahedron: xi 3-vector, N (4 or 10), dN (4 or 10) x 3 reference gradients.
void tetrahedron_basis(int order, const Eigen::Vector3d& xi, Eigen::VectorXd& N, Eigen::MatrixXd& dN);
// Triangle: uv 2-vector, N (3 or 6), dN (3 or 6) x 2 reference gradients.
void triangle_basis(int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN);

}  // namespace sloshfem
