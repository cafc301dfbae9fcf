// The 3-D FE space of a tank of revolution built by revolving its graded meridian triangulation
// (fem/meridian_mesh.hpp) over equal sectors: near an internal's rim or the contact line the
// triangles are tiny in (r, z) and the sectors long in theta, so the tetrahedra are the
// anisotropic edge elements the singular edges need (fine across the edge, long along it),
// conforming by construction. Every node lies on the exact revolution map of its tetrahedron.
#pragma once
#include <Eigen/Core>

#include "fem/fe_space.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/meridian_mesh.hpp"

namespace sloshfem {

struct RevolvedSpace {
  LiquidMesh mesh;  // the straight P1 tetrahedra (revolve_meridian_mesh)
  FeSpace space;    // order 1..3, every element and facet marked curved
  int sectors = 0;
  double min_jacobian_ratio = 0.0;  // smallest det J over its element's largest, at the curved rule's points
};

// V_h of `order` on the meridian mesh revolved over `sectors` equal angles (at least 3). A node at
// barycentric coordinates lambda of a tetrahedron is placed at (r, z) = F_T(u, v), F_T the
// meridian triangle's own (isoparametric) map and (u, v) the sums of lambda over the vertices of
// each meridian corner, and at theta = the lambda-weighted mean angle of the tetrahedron's vertices
// off the axis (an axis vertex has no angle, and r = 0 there). The map depends only on the vertices
// of the face or edge a node lies on, so shared nodes agree; Gamma0 stays planar, wall nodes lie on
// the revolved meridian wall. Throws NumericalError when an element's Jacobian determinant is not
// positive at a point of curved_tetrahedron_rule(order), std::invalid_argument on a bad order.
RevolvedSpace revolved_fe_space(const MeridianMesh& meridian, const SurfacePlane& plane, int sectors, int order);

}  // namespace sloshfem
