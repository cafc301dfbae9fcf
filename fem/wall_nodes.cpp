#include "fem/wall_nodes.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

// A chord of a smooth wall is reached along its facet normals to within about h / (radius of
// curvature); 45 degrees off means the nearest wall point belongs to another part of the wall.
constexpr double kAlongNormalCosine = 0.70710678118654752;
constexpr int kBracketSteps = 16;
constexpr int kMaxBisections = 200;

std::string point_string(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v(0) << ", " << v(1) << ", " << v(2) << ")";
  return os.str();
}

// Zero of geometry.implicit on x + s dir (dir unit, |s| <= reach) nearest to s = 0: the first
// sign change met in steps of reach / kBracketSteps on both sides alternately, bisected down
// to adjacent doubles. Marching outwards from the chord, rather than taking the nearest wall
// point, keeps to the part of the wall the chord approximates.
std::optional<Eigen::Vector3d> nearest_wall_crossing(const TankGeometry& geometry, const Eigen::Vector3d& x,
                                                     const Eigen::Vector3d& dir, double reach, double tolerance) {
  const double f0 = geometry.implicit(x);
  if (std::abs(f0) <= tolerance) return x;
  const bool inside = f0 < 0.0;
  const auto crossed = [&](double s) {
    const double f = geometry.implicit(x + s * dir);
    return f == 0.0 || (f < 0.0) != inside;
  };
  for (int k = 1; k <= kBracketSteps; ++k)
    for (const double side : {1.0, -1.0}) {
      double far = side * reach * k / kBracketSteps;
      if (!crossed(far)) continue;
      double near = side * reach * (k - 1) / kBracketSteps;
      for (int i = 0; i < kMaxBisections; ++i) {
        const double middle = 0.5 * (near + far);
        if (middle == near || middle == far) break;
        (crossed(middle) ? far : near) = middle;
      }
      const Eigen::Vector3d p_near = x + near * dir, p_far = x + far * dir;
      return std::abs(geometry.implicit(p_near)) < std::abs(geometry.implicit(p_far)) ? p_near : p_far;
    }
  return std::nullopt;
}

}  // namespace

std::optional<Eigen::Vector3d> rim_crossing(const TankGeometry& geometry, const SurfacePlane& plane,
                                            const Eigen::Vector3d& x, const Eigen::Vector3d& across, double reach,
                                            double tolerance) {
  const Eigen::Vector3d in_plane = across - across.dot(plane.up) * plane.up;
  if (!(in_plane.norm() > 0.0)) return std::nullopt;
  std::optional<Eigen::Vector3d> p = nearest_wall_crossing(geometry, x, in_plane.normalized(), reach, tolerance);
  if (p) *p -= (plane.up.dot(*p) - plane.offset) * plane.up;
  return p;
}

Eigen::Vector3d rim_node(const TankGeometry& geometry, const SurfacePlane& plane, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, const Eigen::Vector3d& x, double tolerance) {
  const std::optional<Eigen::Vector3d> p =
      rim_crossing(geometry, plane, x, plane.up.cross(b - a), (b - a).norm(), tolerance);
  if (!p)
    throw NumericalError("build_fe_space: the edge node of the rim edge " + point_string(a) + " - " +
                         point_string(b) + " could not be placed on the intersection of the wall and the free-surface plane "
                         "(no wall within one chord length of it in the plane)");
  return *p;
}

Eigen::Vector3d smooth_wall_node(const TankGeometry& geometry, const SurfacePlane* plane, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& x, const Eigen::Vector3d& n1,
                                 const Eigen::Vector3d& n2, double tolerance) {
  const auto wetted = [&](const Eigen::Vector3d& p) {
    return !plane || plane->up.dot(p) - plane->offset <= tolerance;
  };
  const Eigen::Vector3d& mid = x;
  // Facets folded onto each other (a knife edge of the wall) have no common normal direction.
  const Eigen::Vector3d normal_sum = n1 + n2;
  const bool has_normal = normal_sum.norm() > 1e-3;
  const Eigen::Vector3d normal = has_normal ? Eigen::Vector3d(normal_sum.normalized()) : n1;
  const Eigen::Vector3d nearest = geometry.project_to_wall(mid);
  const Eigen::Vector3d step = nearest - mid;
  const double distance = step.norm();
  const bool along_normal =
      !has_normal || distance <= tolerance || std::abs(step.dot(normal)) >= kAlongNormalCosine * distance;
  if (along_normal && wetted(nearest)) return nearest;
  std::optional<Eigen::Vector3d> p;
  if (has_normal) p = nearest_wall_crossing(geometry, mid, normal, (b - a).norm(), tolerance);
  if (!p || !wetted(*p))
    throw NumericalError("build_fe_space: the edge node of the wall edge " + point_string(a) + " - " +
                         point_string(b) +
                         " could not be placed on the wetted wall (the nearest wall point " +
                         point_string(nearest) + " lies " + (wetted(nearest) ? "off the facet normals" : "above the free surface") +
                         " and no wall lies along the facet normals within one edge length)");
  return *p;
}

}  // namespace sloshfem
