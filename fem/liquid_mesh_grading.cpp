#include "fem/liquid_mesh_grading.hpp"

#include <algorithm>
#include <cmath>

#include "fem/liquid_domain.hpp"

namespace sloshfem {

GradedEdges graded_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& singular,
                         const MeshingOptions& options, double surface_size, const SizeField& internal_bound) {
  GradedEdges g;
  const bool automatic = options.singular_edge_ratio < 0;
  g.edge_size = (automatic ? kAutomaticEdgeRatio : options.singular_edge_ratio) * surface_size;
  const double near = 1e-3 * geometry.size_scale();
  double headroom = std::numeric_limits<double>::infinity();
  for (const SingularEdge& e : singular) {
    const Eigen::Vector3d mid = 0.5 * (e.a + e.b);
    const bool on_internal = distance_to_internals(geometry, mid) < near;
    if (automatic && !(on_internal && e.exponent < 1.0)) continue;
    if (!(e.exponent < double(options.order))) continue;
    g.edges.push_back(e);
    // The grading is below the bound 2 s + r wherever its floor is below 2 s (its excess over r stays
    // under 0.02 edge_size for the exponents 1 - lambda / p of these edges).
    if (!on_internal || !internal_bound) continue;
    const double bound = internal_bound(mid);  // kInternalSizeFraction times the local thickness
    headroom = std::min(headroom, options.internal_size_scale * bound / (kEdgeSizeFloor * g.edge_size));
    // Seen from farther than its thickness a plate's rim is a slit's end (docs/axisymmetric.md, "Rims").
    const bool slit = bound / kInternalSizeFraction < kGradingReach * g.edge_size;
    g.rim_exponent = std::min(g.rim_exponent, slit ? std::min(0.5, e.exponent) : e.exponent);
  }
  g.internal_headroom = std::isfinite(headroom) ? headroom : 0.0;
  return g;
}

}  // namespace sloshfem
