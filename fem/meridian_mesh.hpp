// Meridian half-section {(r, z) : r >= 0} of the liquid in a tank of revolution whose axis is
// along the apparent gravity, meshed with CGAL's 2-D constrained Delaunay mesher (Mesh_2) into
// P2 triangles, isoparametric on the curved wall. Body-frame points are
// x = origin + r (cos(theta) e1 + sin(theta) e2) + z up.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/mesh_sizing.hpp"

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

enum class MeridianEdgeTag : int { wall = 1, free_surface = 2, axis = 3 };

struct MeridianMesh {
  MeridianFrame frame;
  Eigen::MatrixX2d nodes;          // #N x 2 (r, z): the vertices (indices < vertex_count), then one node per edge
  int vertex_count = 0;
  Eigen::MatrixXi triangles;       // #T x 6: vertices 0..2 counter-clockwise, mid-edge nodes of 01, 12, 20
  Eigen::MatrixX3i boundary_edges; // #E x 3: end nodes (domain on the left going 0 -> 1) and mid-edge node
  Eigen::VectorXi edge_tags;       // #E MeridianEdgeTag values
  std::vector<char> element_curved;  // #T, 1 when a mid-edge node was moved onto the exact wall
  Eigen::VectorXi surface_nodes;   // n_G nodes on Gamma0 ordered by r (empty: filled cavity)
  double surface_level = 0.0;      // z of Gamma0 (the top of the liquid when filled)
  bool has_free_surface = true;
  double surface_size = 0.0, bulk_size = 0.0;
  double min_angle_deg = 0.0;      // smallest triangle angle (straight corners)
};

// Meshing options (defaults in brackets). The edge length at depth d below Gamma0 is
// graded_size(grading, d) (fem/mesh_sizing.hpp): the 3-D law, with the meridian's own sizes.
struct MeridianMeshOptions {
  DepthGrading grading;
  double aspect_bound = 0.125;  // Mesh_2 bound on the squared sine of the smallest angle [0.125: 20.7 deg]
  // Largest turning of the wall tangent across one wall edge [rad; 0: no bound], so that a curved
  // wall gets edges of at most about wall_turning times its local radius of curvature.
  double wall_turning = 0.0;
};

// Meshes the liquid {x in tank : up . x <= offset} in the half-plane theta = 0 of `frame`. The
// wall is traced as r = R(z) with the geometry's implicit function (one crossing per height);
// boundary vertices and the mid-edge nodes of wall edges land on the exact wall
// (project_to_wall). Throws DataError when the section is not of that form (the axis leaves the
// liquid), NumericalError when Mesh_2 gives a degenerate mesh.
MeridianMesh mesh_meridian(const TankGeometry& geometry, const MeridianFrame& frame, const SurfacePlane& plane,
                           bool has_free_surface, const MeridianMeshOptions& options);

// Radius of the wall at height z (frame coordinates) on the ray theta = 0, by bisection of the
// implicit function between the axis (inside) and the bounding radius; throws DataError (no file
// or key: io adds them) when the axis point is not inside the tank or the ray crosses the wall
// more than once.
double meridian_wall_radius(const TankGeometry& geometry, const MeridianFrame& frame, double z);

}  // namespace sloshfem
