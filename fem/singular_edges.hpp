// Edges of the liquid boundary where the velocity potential is singular, found on a tessellation
// of the boundary, and the local order of the eigenvalue error they impose (docs/theory.md,
// "Singular edges").
//
// Near an edge where the liquid's interior dihedral angle is omega, the potential behaves like
// r^(pi/omega) cos(pi theta/omega) (Neumann on both faces: the Steklov condition on Gamma0 is of
// lower order there). It is smooth when pi/omega is an integer (omega = pi, pi/2, pi/3...) and
// singular otherwise: the rims and corners of internals (omega = 3 pi/2 at a plate's square rim,
// 2 pi at a knife edge), re-entrant edges of surface files, and the contact line where the wall
// meets Gamma0 at an interior angle above 90 degrees (a sphere filled above its equator). With
// elements of order p the energy error there falls like h^min(p, pi/omega), the eigenvalue error
// like h^(2 min(p, pi/omega)), below the smooth order 2p.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "fem/cgal_mesher.hpp"

namespace sloshfem {

struct SingularEdge {
  Eigen::Vector3d a, b;       // end points of the tessellation edge
  double angle = 0.0;         // the liquid's interior dihedral angle omega [rad]
  double exponent = 0.0;      // pi / omega
  bool contact_line = false;  // the wall meets Gamma0 here
};

// Tessellation edges of the closed liquid boundary `boundary` (outward, with the planar cap on
// Gamma0 when has_free_surface) whose interior angle makes the potential singular, with at most
// `max_depth` below the plane (deeper ones are not felt by the sloshing modes, which decay like
// exp(-k d)). Wall edges within kSmoothWallTurn of flat are the faceting of a smooth wall, not edges.
inline constexpr double kSmoothWallTurn = 0.26;  // rad, 15 degrees
// Depth felt, in units of 1 / k_1 (first mode's wavenumber): its amplitude exp(-k_1 d) is 0.1 there.
inline constexpr double kFeltDepthWavelengths = 2.3;
std::vector<SingularEdge> find_singular_edges(const TriangleSurface& boundary, const SurfacePlane& plane,
                                              bool has_free_surface, double max_depth, double tol);

// Smallest singular exponent pi / omega of the edges; +infinity when there are none.
double smallest_singular_exponent(const std::vector<SingularEdge>& edges);

// Order of the eigenvalue error of elements of order `order` near an edge of singular exponent
// `exponent`: 2 min(order, exponent).
double singular_eigenvalue_order(int order, double exponent);

// Size field graded towards the singular edges so that elements of order p keep their rate
// (docs/performance.md, "Singular-edge grading"): at distance r from an edge of exponent lambda,
// h(r) = edge_size (r / reach)^(1 - lambda / p) for r below reach, never below `floor` (kEdgeSizeFloor
// by default) times edge_size, and infinite beyond reach (the caller's field governs there). reach =
// kGradingReach edge sizes. Empty when `edges` is empty.
inline constexpr double kGradingReach = 3.0;
// Edge size of the automatic grading of internals' rims, in surface sizes (MeshingOptions).
inline constexpr double kAutomaticEdgeRatio = 0.5;
inline constexpr double kEdgeSizeFloor = 0.25;
SizeField singular_edge_size_field(const std::vector<SingularEdge>& edges, double edge_size, int order,
                                   double floor = kEdgeSizeFloor);

}  // namespace sloshfem
