// The lateral axes of a tank under apparent gravity, one definition for the modal solve (the
// cos/sin partners of a pair), the equivalent models (lateral_x, lateral_y) and the report's plots.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sloshfem {

// lateral_x: body x projected normal to `up` (unit), or body y projected when x lies within 30
// degrees of up (the projection of x is then shorter than 1/2, i.e. |up.x| > sqrt(3)/2: a shorter
// one would make the axis swing with small changes of up). `up` must be a unit vector.
inline Eigen::Vector3d lateral_axis(const Eigen::Vector3d& up) {
  Eigen::Vector3d ex = Eigen::Vector3d::UnitX() - up.x() * up;
  if (ex.norm() < 0.5) ex = Eigen::Vector3d::UnitY() - up.y() * up;
  return ex.normalized();
}

// lateral_y = up x lateral_x, so (lateral_x, lateral_y, up) is right-handed.
inline Eigen::Vector3d lateral_axis_y(const Eigen::Vector3d& up) { return up.cross(lateral_axis(up)); }

}  // namespace sloshfem
