// Helpers of fem/liquid_mesh.cpp for the singular edges of internals: which edges the mesh is graded
// towards, and whether the estimate's coarser mesh is graded alike there.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "fem/liquid_mesh.hpp"
#include "fem/singular_edges.hpp"

namespace sloshfem {

// The singular edges the mesh is graded towards (MeshingOptions::singular_edge_ratio), their edge size and floor,
// and for those on internals the headroom of MeshingSummary::internal_grading_headroom (0: none graded).
struct GradedEdges {
  std::vector<SingularEdge> edges;
  double edge_size = 0.0, internal_headroom = 0.0;
  double floor = kEdgeSizeFloor;  // the grading's smallest size, in edge sizes
  double rim_exponent = std::numeric_limits<double>::infinity();
  // Smallest exponent of the edges whose order the mesh keeps: not graded, or graded here but not on an
  // internal (the internals' rims count in rim_exponent). The automatic mode leaves singular contact
  // lines out: contact_line_size_field restores their rate.
  double ungraded_exponent = std::numeric_limits<double>::infinity();
};
GradedEdges graded_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& singular,
                         const MeshingOptions& options, double surface_size, const SizeField& internal_bound);

// For estimate_mesh: the tetrahedra the rims' grading adds to a mesh of size field `outer` (already
// bounded near internals), 4.47 / h^3 of the graded field over the liquid's angle around each graded
// edge, less the same of `outer` there; the edges found on the boundary tessellated as mesh_liquid
// does (spacing: the surface size, or finer for the estimate's third mesh), felt down to felt_depth.
double rim_grading_cells(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                         const MeshingOptions& options, double surface_size, double felt_depth, const SizeField& outer);

// MeshingSummary's singular-edge fields from the edges found: their count and total length,
// whether one lies on an internal, and their smallest exponent.
void record_singular_edges(const TankGeometry& geometry, const std::vector<SingularEdge>& edges,
                           MeshingSummary& summary);

}  // namespace sloshfem
