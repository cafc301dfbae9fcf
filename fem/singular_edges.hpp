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

class TankGeometry;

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
// With `exact` (the tank whose wall was tessellated), a contact line's angle is pi/2 + asin(n . up),
// n the exact wall's outward normal at the edge: the tessellation's faces there are clipped by the
// plane and pushed off it, and their normals missed the contact line of a sphere filled to 1.6 R at
// the surface size of 1e-4 (order 4 instead of 2.84).
inline constexpr double kSmoothWallTurn = 0.26;  // rad, 15 degrees
// Depth felt, in units of 1 / k_1 (first mode's wavenumber): its amplitude exp(-k_1 d) is 0.1 there.
inline constexpr double kFeltDepthWavelengths = 2.3;
std::vector<SingularEdge> find_singular_edges(const TriangleSurface& boundary, const SurfacePlane& plane,
                                              bool has_free_surface, double max_depth, double tol,
                                              const TankGeometry* exact = nullptr);

// The liquid's interior angle [rad] at a contact line through `mid`, from the exact wall's outward
// normal (the implicit function's gradient at the wall point nearest `mid`) and the plane's outward
// normal `up`: pi - the angle between them (pi/2 on a vertical wall, above it on an overhanging one).
double exact_contact_angle(const TankGeometry& tank, const Eigen::Vector3d& mid, const Eigen::Vector3d& up);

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

// Size field that restores the rate of elements of order p at the contact lines among `edges` (those
// of exponent lambda < p): at distance r below `zone`, h(r) = corner_size (r / zone)^(1 - lambda / p),
// never below corner_size (corner_size / zone)^(p / lambda - 1) (where h reaches r), infinite beyond
// the zone. The classical grading (docs/performance.md, "Contact lines above a dome's equator"): with
// a zone fixed by the modes, the edge's part of the eigenvalue error falls like corner_size^(2p), as
// the smooth part does. Empty when no contact line is singular or the zone is not above corner_size.
SizeField contact_line_size_field(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order);
// Zone of that grading, in units of 1 / k_N (k_N the highest graded mode's wavenumber), at most half
// the liquid's depth. The singular part left beyond a zone Z errs like (k_N Z)^(2 lambda - 2p) times
// the smooth part (docs/axisymmetric.md, "Corners"). On the sphere filled to 1.6 R at 1e-4 (P2) the
// largest error was 1.53e-4 ungraded, 1.07e-4 / 8.0e-5 / 6.1e-5 with zones 1 / 2 / 3 (73,657 /
// 118,465 / 193,766 dofs against 61,143): 2 meets the request with the cylinder's margin.
inline constexpr double kContactZoneWavelengths = 2.0;
// Integral of r (h^-3 - outer^-3) dr dtheta over the zone around each contact line that
// contact_line_size_field grades (h its size, bounded by `outer`), times the line's length: the cells
// the grading adds to a mesh of size field `outer` are this times the mesher's density (estimate_mesh).
double contact_line_grading_integral(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order,
                                     const SizeField& outer);
// Whether contact_line_size_field grades the contact lines among `edges` with these sizes.
bool contact_lines_graded(const std::vector<SingularEdge>& edges, double corner_size, double zone, int order);

}  // namespace sloshfem
