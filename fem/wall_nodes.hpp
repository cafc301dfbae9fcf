// Exact-wall positions of the isoparametric P2 mid-edge nodes (build_fe_space, fem/fe_space.hpp):
// rim chords onto the intersection of the wall and the free-surface plane, chords of smooth
// wall parts onto the wetted wall.
#pragma once
#include <Eigen/Core>
#include <optional>

#include "fem/geometry.hpp"

namespace sloshfem {

// Point of the rim (exact wall within the free-surface plane) for the point x of the rim chord
// a-b (its midpoint for P2, its thirds for P3): the zero of geometry.implicit nearest to x on the
// line through x perpendicular to the chord in the plane, at most one chord length away. It does not depend on which part of the wall is
// nearest to the chord, which near a thin liquid layer is a cap just across the layer.
// tolerance: the length below which the midpoint already counts as on the wall.
// Throws NumericalError when the bisector does not reach the wall.
Eigen::Vector3d rim_node(const TankGeometry& geometry, const SurfacePlane& plane, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& x, double tolerance);

// Point of the rim reached from x (in the plane) along +-across (in the plane): the zero of
// geometry.implicit nearest to x on that line, at most `reach` away; nullopt when there is none.
std::optional<Eigen::Vector3d> rim_crossing(const TankGeometry& geometry, const SurfacePlane& plane,
                                            const Eigen::Vector3d& x, const Eigen::Vector3d& across, double reach,
                                            double tolerance);

// Point of the wetted wall for the point x of the chord a-b (its midpoint for P2, its thirds for
// P3) of a smooth wall part whose two wall facets have the unit outward normals n1, n2: the
// nearest wall point to x when it is reached along the facet
// normals (within 45 degrees) and, with a free surface (plane non-null), lies on or below it;
// otherwise (the nearest wall point is the dry wall across a thin top layer, or another face
// of the tank across a thin layer) the zero of geometry.implicit nearest to x along
// n1 + n2, at most one chord length away (facets folded back onto each other: the nearest point).
// tolerance: the length below which two points or a height above the plane count as equal.
// Throws NumericalError when neither lies on the wetted wall.
Eigen::Vector3d smooth_wall_node(const TankGeometry& geometry, const SurfacePlane* plane, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& x, const Eigen::Vector3d& n1,
                                 const Eigen::Vector3d& n2, double tolerance);

}  // namespace sloshfem
