// Helpers of fem/liquid_mesh.cpp for the singular edges of internals: which edges the mesh is graded
// towards (and whether the estimate's coarser mesh is graded alike there), and the vertices on an
// internal put onto its exact surface.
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

// Newton steps onto the zero set of the liquid's implicit function from a point on an internal's
// tessellation (a chord of a curved face or rim, inside the liquid by at most its sagitta), with a
// central-difference gradient; x itself when it does not get within tol in a few steps or would move
// farther than `reach`. The eigenvalues follow the internals' exact shape closely (on a ring 0.3 R
// wide, 0.15 R deep, moving its rim by 7e-4 R moves the first eigenvalue by 1.7e-3, meridian path),
// so the tessellation's sagitta (about 1e-3 R on an R/50 ring) is an error that no mesh refinement
// removes and the error estimate does not see.
Eigen::Vector3d onto_internal(const TankGeometry& geometry, const Eigen::Vector3d& x, double reach, double tol);

}  // namespace sloshfem
