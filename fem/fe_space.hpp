// Lagrange P1 / P2 / P3 finite-element spaces on the liquid mesh (docs/theory.md section 2: V_h),
// with optional isoparametric P2 / P3 wall nodes, plus the reference elements (basis functions and
// quadrature rules) shared by the assembly routines.
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"

namespace sloshfem {

// Local node order. Tetrahedra: vertices 0..3, then the edge nodes of the edges 01, 12, 20, 03,
// 13, 23 (P2: one mid-edge node each; P3: two each, at 1/3 and 2/3 of the way from the edge's
// first local vertex to its second), then (P3) one node per face at its centroid, face i being
// the face opposite vertex i (kTetFaces). Boundary triangles: vertices 0..2, then the edge nodes
// of the edges 01, 12, 20 in the same way, then (P3) the centroid node; for P3 this is
// lagrange_triangle_points(3) of fem/reference_tables.hpp.
// Globally, edge nodes are numbered per edge from its lower-index vertex, so two elements sharing
// an edge share its nodes whatever their local orientation.
inline constexpr std::array<std::array<int, 2>, 6> kTetEdges{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};
inline constexpr std::array<std::array<int, 3>, 4> kTetFaces{{{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}}};

// Nodes per tetrahedron / boundary triangle of a Lagrange order 1..3.
constexpr int tetrahedron_node_count(int order) { return (order + 1) * (order + 2) * (order + 3) / 6; }
constexpr int facet_node_count(int order) { return (order + 1) * (order + 2) / 2; }

struct FeSpace {
  int order = 1;                    // 1, 2 or 3
  Eigen::MatrixX3d nodes;           // #N x 3: the mesh vertices (same indices), then the edge nodes
                                    // (order - 1 per edge, edge by edge), then (P3) the face nodes
  Eigen::MatrixXi elements;         // #T x 4, 10 or 20 node indices
  Eigen::MatrixXi boundary_facets;  // #B x 3, 6 or 10, counter-clockwise seen from outside
  Eigen::VectorXi facet_tags;       // #B BoundaryTag values (1 wall, 2 free surface)
  Eigen::VectorXi surface_nodes;    // n_G sorted indices of the nodes of the Gamma0 facets (empty: filled cavity)
  bool curved = false;              // at least one edge or face node was moved onto the exact wall
  std::vector<char> element_curved;  // #T, 1 when the element map is not affine (a node was moved)
  std::vector<char> facet_curved;    // #B, 1 when the facet map is not affine
  int partially_curved_edges = 0;    // wall edges whose node stopped short of the wall (see below)
};

// Builds V_h of the given order (1, 2 or 3) on `mesh`.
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
// P3 (order 3) is isoparametric in the same way: both nodes of a wall edge go onto the wall (each
// from its own chord point; rim edges onto the rim, in the plane). A face node moves by the
// Gordon-Hall blend of its face's edges, a quarter of the sum of each edge's two node
// displacements (the edge's midpoint displacement scaled by (l_a + l_b)^2 = 4/9 at the centroid),
// so interior faces next to a curved edge follow it smoothly; on a wall facet the blended point
// is then projected onto the wall, on a free-surface facet into the plane (Gamma0 stays planar).
// P3 mean-offset shift: the cubic through equispaced wall points is off the wall by O(h^4) with a
// non-zero mean (the 3/8 rule's error), and the eigenvalues follow the enclosed volume, so they
// would converge at order 4. Both nodes of a curved edge are therefore shifted by one common
// vector that makes the edge cubic's mean offset from its wall points vanish (5-point Gauss rule;
// rim shifts stay in the plane), and a wall facet's face node by the vector that makes the cubic
// facet's integral offset from the nearest wall points vanish (degree-7 rule). The wall nodes then
// lie O(h^4) off the wall, the volume and Gamma0 area converge like h^6 and the eigenvalues at
// order 6 on curved walls as on flat ones.
FeSpace build_fe_space(const LiquidMesh& mesh, int order, const TankGeometry* geometry_for_curving);

// Quadrature rule on a reference simplex: the tetrahedron {xi >= 0, xi0 + xi1 + xi2 <= 1}
// (points #Q x 3, weights summing to 1/6) or the triangle {u, v >= 0, u + v <= 1}
// (points #Q x 2, weights summing to 1/2).
struct QuadratureRule {
  Eigen::MatrixXd points;
  Eigen::VectorXd weights;
  int degree = 0;  // polynomials of this total degree are integrated exactly
};

// Collapsed (Duffy) Gauss-Jacobi product rules with n points per direction: exact to degree 2n - 1
// (fem/reference_element.cpp).
QuadratureRule gauss_jacobi_tetrahedron(int n);
QuadratureRule gauss_jacobi_triangle(int n);
// Straight elements: 4-point degree 2 (orders 1, 2: P2 stiffness, second moments); for order 3
// the 3^3-point degree-5 rule (P3 stiffness has degree 4).
const QuadratureRule& straight_tetrahedron_rule(int order = 2);
// Curved (non-affine) elements: 4^3-point degree 7 (orders 1, 2); 5^3-point degree 9 for order 3.
const QuadratureRule& curved_tetrahedron_rule(int order = 2);
// Boundary facets: 5^2-point degree 9 (orders 1, 2: Neumann loads with x and n dS quadratic,
// masses); 7^2-point degree 13 for order 3 (x cubic, n dS quartic).
const QuadratureRule& facet_rule(int order = 2);

// Lagrange basis of `order` at a reference point, in the local node order above, with the
// barycentric coordinates l0 = 1 - sum(xi), l_k = xi_{k-1}.
// Tetrahedron: xi 3-vector, N (4, 10 or 20), dN (4, 10 or 20) x 3 reference gradients.
void tetrahedron_basis(int order, const Eigen::Vector3d& xi, Eigen::VectorXd& N, Eigen::MatrixXd& dN);
// Triangle: uv 2-vector, N (3, 6 or 10), dN (3, 6 or 10) x 2 reference gradients.
void triangle_basis(int order, const Eigen::Vector2d& uv, Eigen::VectorXd& N, Eigen::MatrixXd& dN);

}  // namespace sloshfem
