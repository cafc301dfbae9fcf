#include "fem/contact_line_grading.hpp"

#include <algorithm>

namespace sloshfem {

double contact_line_zone(const TankGeometry& geometry, const SurfacePlane& plane, double k_max) {
  const double depth = plane.offset - geometry.support_min(plane.up);
  return std::min(kContactZoneWavelengths / k_max, 0.5 * depth);
}

void grade_contact_lines(const TankGeometry& geometry, const SurfacePlane& plane, const std::vector<SingularEdge>& edges,
                         double k_max, const MeshingOptions& options, SizeField& size, MeshingSummary& summary) {
  const double zone = contact_line_zone(geometry, plane, k_max);
  if (const SizeField contact = contact_line_size_field(edges, summary.surface_size, zone, options.order)) {
    size = [outer = std::move(size), contact, bulk = options.size](const Eigen::Vector3d& x) {
      return std::min(outer ? outer(x) : bulk, contact(x));
    };
    return;
  }
  for (const SingularEdge& e : edges)
    if (e.contact_line) summary.ungraded_singular_exponent = std::min(summary.ungraded_singular_exponent, e.exponent);
}

double contact_grading_integral(const TankGeometry& geometry, const SurfacePlane& plane, double spacing, double k_max,
                                int order, double surface_size, const SizeField& outer) {
  TriangleSurface wall;
  geometry.tessellate(spacing, wall.V, wall.F);
  const double tol = 1e-9 * geometry.size_scale();
  const std::vector<SingularEdge> edges =
      find_singular_edges(clip_below_plane(wall, plane), plane, true, tol, tol, &geometry);
  return contact_line_grading_integral(edges, surface_size, contact_line_zone(geometry, plane, k_max), order, outer);
}

}  // namespace sloshfem
