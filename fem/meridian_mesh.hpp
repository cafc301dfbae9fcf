// Meridian half-section {(r, z) : r >= 0} of the liquid in a tank of revolution whose axis is
// along the apparent gravity, meshed with CGAL's 2-D constrained Delaunay mesher (Mesh_2) into
// Lagrange triangles of order 2 to 6, isoparametric on the curved wall, graded towards the
// singular corners of the section. Body-frame points are
// x = origin + r (cos(theta) e1 + sin(theta) e2) + z up.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {

// Cylindrical frame of the meridian problems: origin on the axis, (e1, e2, up) right-handed
// orthonormal, up = -gravity / |gravity|; e1 is the body axis most normal to up, projected.
struct MeridianFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e2 = Eigen::Vector3d::UnitY(), up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d point(double r, double theta, double z) const;
};

// Frame of a tank of revolution whose axis (through geometry.axis_origin()) is along plane.up.
MeridianFrame meridian_frame(const TankGeometry& geometry, const Eigen::Vector3d& up);

// internal: a face of an internal of revolution (a wall for the potential, straight, never moved
// onto the tank wall).
enum class MeridianEdgeTag : int { wall = 1, free_surface = 2, axis = 3, internal = 4 };

// Cross-section of an internal coaxial with the tank (ring baffle, disc, tube) in the frame: the
// rectangle r_inner <= r <= r_outer, z_bottom <= z <= z_top. r_outer infinite: it reaches the tank
// wall; an infinite end: it runs through that end of the tank (which must then be flat and wider
// than r_outer). The liquid section is the tank's minus these rectangles.
struct MeridianHole {
  double r_inner = 0.0, r_outer = 0.0, z_bottom = 0.0, z_top = 0.0;
};

// A corner of the section where the potential is singular, like rho^exponent at distance rho
// (exponent = pi / interior angle, not an integer): the mesh is graded towards it.
struct MeridianCorner {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  double angle = 0.0;     // interior angle [rad]
  double exponent = 0.0;  // pi / angle
  std::string kind;       // "contact" (Gamma0 meets the wall), "wall" (a corner of the wall), "rim" (an internal's edge)
  // Exponent the grading uses: `exponent`, or 1/2 at the rim of a plate thinner than the grading
  // zone (seen from farther than its thickness the rim is the end of a slit, rho^(1/2)).
  double grading_exponent = 0.0;
};

struct MeridianMesh {
  MeridianFrame frame;
  int order = 2;                   // Lagrange order of the triangles
  Eigen::MatrixX2d nodes;          // #N x 2 (r, z): the vertices (indices < vertex_count), then edge, then interior nodes
  int vertex_count = 0;
  Eigen::MatrixXi triangles;       // #T x (p+1)(p+2)/2 in the node order of fem/reference_tables.hpp, vertices counter-clockwise
  Eigen::MatrixXi boundary_edges;  // #E x (p + 1): end nodes (domain on the left going 0 -> 1), then the edge's
                                   // nodes at t = k / p from end 0
  Eigen::VectorXi edge_tags;       // #E MeridianEdgeTag values
  std::vector<char> element_curved;  // #T, 1 when a node was moved onto the exact wall
  std::vector<MeridianCorner> corners;  // singular corners the mesh is graded towards
  Eigen::VectorXi surface_nodes;   // n_G nodes on Gamma0 ordered by r (empty: filled cavity)
  double surface_level = 0.0;      // z of Gamma0 (the top of the liquid when filled)
  bool has_free_surface = true;
  double surface_size = 0.0, bulk_size = 0.0;
  double min_angle_deg = 0.0;      // smallest triangle angle (straight corners)
};

// Meshing options (defaults in brackets). The edge length at depth d below Gamma0 is
// meridian_graded_size(options, d): the 3-D law of fem/mesh_sizing.hpp with the meridian's own
// sizes and growth.
struct MeridianMeshOptions {
  DepthGrading grading;
  // The size grows like exp(growth k d) with depth d for wavenumber k: 1/4 for P2 (error density
  // h^4 exp(-2 k d), fem/mesh_sizing.hpp), 1/(2p) for order p, so that the integrated error stays
  // at twice the uniform-h_s value [0.25].
  double growth = 0.25;
  double aspect_bound = 0.125;  // Mesh_2 bound on the squared sine of the smallest angle [0.125: 20.7 deg]
  // Largest turning of the wall tangent across one wall edge [rad; 0: no bound], so that a curved
  // wall gets edges of at most about wall_turning times its local radius of curvature.
  double wall_turning = 0.0;
  int order = 2;  // Lagrange order of the triangles, 2..kMaxTriangleOrder [2]
  // Grading towards the singular corners: within corner_zone of a corner of exponent mu < order,
  // the size is h_c (rho / corner_zone)^(1 - mu / order) (h_c the depth-graded size at the corner),
  // never below h_c (h_c / corner_zone)^(order / mu - 1) [0: no corner grading].
  double corner_zone = 0.0;
  int corner_order = 0;  // order the corner grading aims at [0: `order`]
  // Re-entrant corners (exponent below 1): the element touching the corner is at most
  // corner_zone corner_accuracy^(1 / (2 mu)), so that its own error, about (size / zone)^(2 mu)
  // relative, stays below this [0: the power law's floor only].
  double corner_accuracy = 0.0;
  // Surface size the request alone asks for (before the bulk and mesh.surface_size caps)
  // [0: the zone is corner_zone]. Where the size at a corner, h_c, is below it, the smooth error
  // there is (h_c / corner_request_size)^(2 order) of the request's, and the zone shrinks by
  // (h_c / corner_request_size)^(order / (order - mu)) (never below h_c): the singular part on
  // elements of size h_c beyond the zone errs like (h_c / zone)^(2 order) (k zone)^(2 mu), which
  // that keeps where it is at corner_zone and h_c = corner_request_size.
  double corner_request_size = 0.0;
  std::vector<MeridianHole> holes;  // internals of revolution cut out of the section [none]
};

// Edge length at depth d >= 0 below Gamma0: min(bulk, min over k in [k_min, k_max] of
// surface_size (k_max / k) exp(growth k d)); graded_size of fem/mesh_sizing.hpp for growth 1/4.
double meridian_graded_size(const MeridianMeshOptions& options, double depth);

// Meshes the liquid {x in tank : up . x <= offset} minus options.holes in the half-plane theta = 0
// of `frame` (`geometry` is the bare tank, without its internals). The
// wall is traced as r = R(z) with the geometry's implicit function (one crossing per height);
// boundary vertices and the nodes of wall edges land on the exact wall (project_to_wall); the
// interior nodes of a curved triangle follow the blend of its curved edges' displacements
// (each edge's displacement times the sum of its two barycentric coordinates), a smooth map
// that keeps the order's rate. Corners where the potential is singular (the contact of Gamma0
// with a wall at an interior angle other than 90 degrees, corners of the wall, the liquid-side
// corners of the holes, 270 degrees) are listed in
// `corners` and graded as options.corner_zone says. Throws DataError (no file or key: io adds them) when the section is not of that
// form (the axis leaves the liquid), NumericalError when Mesh_2 gives a degenerate mesh.
MeridianMesh mesh_meridian(const TankGeometry& geometry, const MeridianFrame& frame, const SurfacePlane& plane,
                           bool has_free_surface, const MeridianMeshOptions& options);

// The same triangulation (vertices, triangles, boundary edges) with nodes of another order,
// isoparametric on the wall like mesh_meridian's: the order-raised solve of the error estimate.
MeridianMesh meridian_mesh_of_order(const TankGeometry& geometry, const MeridianMesh& mesh, int order);

// Radius of the wall at height z (frame coordinates) on the ray theta = 0, by bisection of the
// implicit function between the axis (inside) and the bounding radius; throws DataError (no file
// or key: io adds them) when the axis point is not inside the tank or the ray crosses the wall
// more than once.
double meridian_wall_radius(const TankGeometry& geometry, const MeridianFrame& frame, double z);

}  // namespace sloshfem
