// 3-D pictures of meridian solutions: the meridian mesh revolved into tetrahedra, and point
// evaluation of meridian fields (for mesh.vtu / modes.vtu and the report of the axisymmetric path).
#pragma once
#include <Eigen/Core>

#include "fem/liquid_mesh.hpp"
#include "fem/meridian_mesh.hpp"

namespace sloshfem {

// Revolved mesh: each vertex of `mesh` (its P1 corners) copied at `sectors` equal angles (axis
// vertices once), each triangle x sector split into tetrahedra (degenerate ones at the axis
// dropped), boundary facets tagged wall / free surface. meridian_point #V x 2 gives (r, z) of
// each 3-D vertex and theta #V its angle.
struct RevolvedMesh {
  LiquidMesh mesh;
  Eigen::MatrixX2d meridian_point;
  Eigen::VectorXd theta;
};
RevolvedMesh revolve_meridian_mesh(const MeridianMesh& mesh, const SurfacePlane& plane, int sectors);

// Values #P x K of the nodal fields (the mesh's order) u (#N x K of `mesh`) at points #P x 2 (r, z), through the
// straight-sided map of the containing triangle; a point outside every triangle (beyond a chord
// of the curved wall) takes the value at the closest point of the nearest triangle.
Eigen::MatrixXd evaluate_meridian_fields(const MeridianMesh& mesh, const Eigen::MatrixXd& u, const Eigen::MatrixX2d& points);

}  // namespace sloshfem
