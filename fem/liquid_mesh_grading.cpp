#include "fem/liquid_mesh_grading.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fem/cgal_mesher.hpp"
#include "fem/liquid_domain.hpp"

namespace sloshfem {

GradedEdges graded_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& singular,
                         const MeshingOptions& options, double surface_size, const SizeField& internal_bound) {
  GradedEdges g;
  const bool automatic = options.singular_edge_ratio < 0;
  g.edge_size = (automatic ? kAutomaticEdgeRatio : options.singular_edge_ratio) * surface_size;
  // Automatic: -singular_edge_ratio scales the floor (1 by default; the estimate's third mesh keeps the
  // analysis mesh's smallest rim size inside a coarser bulk with 1 / its ratio).
  if (automatic) g.floor = -options.singular_edge_ratio * kEdgeSizeFloor;
  const double near = 1e-3 * geometry.size_scale();
  double headroom = std::numeric_limits<double>::infinity();
  for (const SingularEdge& e : singular) {
    const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
    const bool on_internal = distance_to_internals(geometry, mid) < near;
    // Automatic: a singular contact line gets contact_line_size_field instead, which restores the rate.
    if (automatic && e.contact_line && e.exponent < double(options.order)) continue;
    if ((automatic && !(on_internal && e.exponent < 1.0)) || !(e.exponent < double(options.order))) {
      g.ungraded_exponent = std::min(g.ungraded_exponent, e.exponent);
      continue;
    }
    g.edges.push_back(e);
    // This grading keeps an edge's order (it follows the surface size): internals' rims count in
    // rim_exponent, the other edges here.
    if (!on_internal) g.ungraded_exponent = std::min(g.ungraded_exponent, e.exponent);
    // The grading is below the bound 2 s + r wherever its floor is below 2 s (its excess over r stays
    // under 0.02 edge_size for the exponents 1 - lambda / p of these edges).
    if (!on_internal || !internal_bound) continue;
    const double bound = internal_bound(mid);  // kInternalSizeFraction times the local thickness
    headroom = std::min(headroom, options.internal_size_scale * bound / (g.floor * g.edge_size));
    // Seen from farther than its thickness a plate's rim is a slit's end (docs/axisymmetric.md, "Rims").
    const bool slit = bound / kInternalSizeFraction < kGradingReach * g.edge_size;
    g.rim_exponent = std::min(g.rim_exponent, slit ? std::min(0.5, e.exponent) : e.exponent);
  }
  g.internal_headroom = std::isfinite(headroom) ? headroom : 0.0;
  return g;
}

double rim_grading_cells(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                         const MeshingOptions& options, double surface_size, double felt_depth, const SizeField& outer) {
  constexpr double kTetrahedraPerCube = 4.47;  // estimate_mesh's density of Mesh_3 meshes
  const double rims = options.singular_edge_ratio < 0 ? std::min(1.0, -options.singular_edge_ratio) : 1.0;
  TriangleSurface boundary;
  geometry.tessellate(rims * surface_size, boundary.V, boundary.F);
  if (has_free_surface) boundary = clip_below_plane(boundary, plane);
  const double tol = 1e-9 * geometry.size_scale();
  const std::vector<SingularEdge> singular = find_singular_edges(boundary, plane, has_free_surface, felt_depth, tol);
  const SizeField near = internals_size_field(geometry, plane, has_free_surface);
  const GradedEdges g = graded_edges(geometry, singular, options, surface_size, near);
  if (g.edges.empty() || !(g.edge_size > 0)) return 0.0;
  const double reach = kGradingReach * g.edge_size;
  double cells = 0.0;
  for (const SingularEdge& e : g.edges) {
    const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
    const double h_out = outer ? outer(mid) : std::numeric_limits<double>::infinity();
    const double power = 1.0 - e.exponent / options.order;
    // Midpoint rule on 64 shells in r; the innermost ones lie inside the floor's core.
    constexpr int kShells = 64;
    double excess = 0.0;
    for (int i = 0; i < kShells; ++i) {
      const double r = reach * (i + 0.5) / kShells;
      const double h = std::min(h_out, g.edge_size * std::max(g.floor, std::pow(r / reach, power)));
      excess += r * (std::pow(h, -3.0) - std::pow(h_out, -3.0));
    }
    cells += kTetrahedraPerCube * e.angle * (e.b - e.a).norm() * excess * reach / kShells;
  }
  return cells;
}

void record_singular_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& edges,
                           MeshingSummary& summary) {
  summary.singular_edges = int(edges.size());
  summary.singular_edge_length = 0.0;
  summary.singular_edges_on_internals = false;
  const double near = 1e-3 * geometry.size_scale();
  for (const SingularEdge& e : edges) {
    summary.singular_edge_length += (e.b - e.a).norm();
    if (distance_to_internals(geometry, 0.5 * (e.a + e.b)) < near) summary.singular_edges_on_internals = true;
  }
  summary.smallest_singular_exponent = smallest_singular_exponent(edges);
}

}  // namespace sloshfem
