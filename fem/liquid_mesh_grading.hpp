// Helpers of fem/liquid_mesh.cpp for the singular edges of internals: which edges the mesh is graded
// towards, and whether the estimate's coarser mesh is graded alike there.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "fem/liquid_mesh.hpp"
#include "fem/singular_edges.hpp"

namespace sloshfem {

// The singular edges the mesh is graded towards (MeshingOptions::singular_edge_ratio), their edge size,
// and for those on internals the headroom of MeshingSummary::internal_grading_headroom (0: none graded).
struct GradedEdges {
  std::vector<SingularEdge> edges;
  double edge_size = 0.0, internal_headroom = 0.0;
  double rim_exponent = std::numeric_limits<double>::infinity();
};
GradedEdges graded_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& singular,
                         const MeshingOptions& options, double surface_size, const SizeField& internal_bound);

}  // namespace sloshfem
