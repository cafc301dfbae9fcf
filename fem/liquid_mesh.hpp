// Tetrahedral mesh of the frozen liquid domain Omega0 (CGAL Mesh_3), with the
// free surface Gamma0 exactly planar and every boundary facet tagged.
#pragma once
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "fem/geometry.hpp"
#include "fem/mesh_sizing.hpp"

namespace sloshfem {

enum class BoundaryTag : int { wall = 1, free_surface = 2 };

struct LiquidMesh {
  Eigen::MatrixX3d vertices;     // #V x 3 body-frame positions
  Eigen::MatrixX4i tetrahedra;   // #T x 4, positively oriented (det > 0)
  Eigen::MatrixX3i facets;       // #B x 3 boundary triangles, counter-clockwise seen from outside
  Eigen::VectorXi facet_tags;    // #B, BoundaryTag values
  bool has_free_surface = true;  // false for a completely filled cavity
  SurfacePlane plane;            // Gamma0 = {up . x = offset}
};

// Meshing options (defaults in brackets) and what the run reports back.
struct MeshingOptions {
  double size = 0.1;                 // target edge length h, the largest when graded [from mesh.size]
  // > 0: grade the size from the free surface for the first `graded_modes` sloshing modes
  // (fem/mesh_sizing.hpp); 0: uniform `size`. No effect without a free surface.
  int graded_modes = 0;
  double surface_size = 0.0;         // graded: edge length on Gamma0, 0 automatic [from mesh.surface_size]
  double accuracy = kDefaultAccuracy; // graded, automatic surface size: eigenvalue target [from mesh.accuracy]
  double facet_distance_ratio = 0.02; // surface approximation bound as a fraction of h [0.02]
  double radius_edge_ratio = 2.0;    // cell shape bound [2]
  int seed = 0;                      // CGAL random seed, fixed for determinism [0]
  bool optimise = true;              // perturb + exude [true]
  // > 0: the mesh is graded towards the singular edges of the liquid boundary (fem/singular_edges.hpp)
  // from an edge size of this many surface sizes (the uniform size without grading), for elements of
  // `order`; 0: no singular-edge grading; < 0 (automatic): the re-entrant edges on internals (their
  // rims) are graded from kAutomaticEdgeRatio surface sizes down to -singular_edge_ratio times
  // kEdgeSizeFloor of that (-1: the default), the others not. A coarser mesh of the same options
  // scales it with its surface size, as the error estimate's second mesh needs; its third mesh
  // (io/pipeline/route_3d.cpp) divides it by its ratio, so that its rims' smallest size is the analysis
  // mesh's inside a coarser bulk.
  double singular_edge_ratio = 0.0;
  int order = 2;
  // Multiplies the edge-length bound near internals (internals_size_field) [1].
  double internal_size_scale = 1.0;
  // layered: the layered mesher whenever the liquid is a thin-layer candidate at any depth ratio
  // (a vertical graph without internals); isotropic: never (fem/tank.hpp).
  MeshStrategy strategy = MeshStrategy::automatic;
  int thin_layer_layers = 0;  // > 0: the layered mesher's layer count (fem/thin_layer.hpp); 0: its own
  std::function<void(const std::string&)> progress;  // stage messages (may be empty)
  // Raised by another thread to stop meshing at its next check point (between the steps, inside
  // Mesh_3's refinement) with Cancelled (fem/cancellation.hpp); null: never.
  const std::atomic<bool>* cancel = nullptr;
};

struct MeshingSummary {
  double seconds = 0.0;
  double surface_size = 0.0, bulk_size = 0.0;  // edge lengths used on Gamma0 and in the bulk (equal: uniform)
  int tetrahedra = 0, vertices = 0, boundary_facets = 0, free_surface_facets = 0;
  double min_dihedral_deg = 0.0, max_dihedral_deg = 0.0;
  double max_plane_deviation = 0.0;   // max |up.x - offset| over Gamma0 vertices (after snapping)
  int connected_components = 0;       // of the liquid volume
  int boundary_components = 0;
  int first_betti_number = 0;         // > 0: multiply connected liquid domain (tunnels)
  bool simply_connected = true;
  // Failed searches of Mesh_3's random sliver perturbation (the costly last resort), and their
  // budget (fem/cgal_mesher.cpp).
  int failed_random_perturbations = 0, random_perturbation_budget = 0;
  // Wall vertices left short of the exact wall so that no tetrahedron inverts (coarse meshes on
  // strongly curved walls; fem/liquid_mesh.cpp).
  int partially_snapped_wall_vertices = 0;
  // Singular edges of the liquid boundary felt by the modes (fem/singular_edges.hpp): their number
  // in the boundary tessellation, total length and smallest exponent pi / omega (+inf: none).
  int singular_edges = 0;
  double singular_edge_length = 0.0;
  double smallest_singular_exponent = std::numeric_limits<double>::infinity();
  bool singular_edges_on_internals = false;  // some lie on an internal's surface
  // Singular edges on internals graded (singular_edge_ratio), and the largest factor by which the
  // grading's sizes may grow (a coarser mesh of the same options) while they stay below the internals'
  // own size bound near those edges, so that the grading, not the thickness bound, sets the sizes there.
  bool internal_edges_graded = false;
  double internal_grading_headroom = 0.0;
  // Exponent that sets the convergence at the graded internals' rims: 1/2 (a slit's end) where the
  // grading reaches farther than the plate is thick, +infinity when none is graded.
  double internal_rim_exponent = std::numeric_limits<double>::infinity();
  double internal_rim_edge_size = 0.0;  // the grading's smallest size there [m] (0: none graded)
  // Smallest exponent of the singular edges whose order the mesh keeps (+infinity: none): those left
  // ungraded and those graded at sizes that follow the surface size (internals' rims apart, in
  // internal_rim_exponent); contact lines graded to restore the rate (fem/contact_line_grading.hpp)
  // are left out. All when none is graded.
  double ungraded_singular_exponent = std::numeric_limits<double>::infinity();
  // > 0: a layered mesh of a thin liquid layer with this many layers (fem/thin_layer.hpp).
  int thin_layer_layers = 0;
};

// Meshes the liquid {x in tank : up . x <= offset} of `geometry`: in layers of prisms when it is a thin
// layer (fem/thin_layer.hpp), else with Mesh_3. Throws NumericalError when
// CGAL fails or a boundary facet cannot be classified.
LiquidMesh mesh_liquid(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                       const MeshingOptions& options, MeshingSummary& summary);

// Predicted size of the mesh that mesh_liquid would build with the same arguments, from its size
// field integrated over the liquid volume and the free surface, with densities measured on Mesh_3
// meshes (see fem/liquid_mesh.cpp), plus the refinement near internals (internals_refinement_integral).
// Costs a coarse tessellation and a few dozen clipped volumes, so a run that cannot fit in memory is
// refused before meshing. Within about 30 %, within a factor 2 with internals (docs/geometry.md).
struct MeshEstimate {
  double tetrahedra = 0.0;
  double dofs = 0.0;          // Lagrange nodes of the given order
  double surface_dofs = 0.0;  // of them on Gamma0
  double surface_size = 0.0, bulk_size = 0.0;
  bool thin_layer = false;  // the layered mesher of fem/thin_layer.hpp will mesh it
  int thin_layer_layers = 0;  // and with this many layers
};
MeshEstimate estimate_mesh(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                           const MeshingOptions& options, int order);

// Throws NumericalError unless the boundary facets of `mesh` form a closed, oriented 2-manifold
// (every edge in two facets of opposite directions, one fan of facets around every vertex). The
// message says the liquid is probably thinner than the mesh edges and asks for a mesh.size below
// its thinnest part (mesh_liquid checks Mesh_3's output with it).
void check_boundary_manifold(const LiquidMesh& mesh);

// Connected components, boundary components and first Betti number of the mesh, into the summary.
void mesh_topology(const LiquidMesh& mesh, MeshingSummary& summary);

// Six times the signed volume of tetrahedron t of the vertices V (positive when positively oriented).
double tet_volume6(const Eigen::MatrixX3d& V, const Eigen::Vector4i& t);
// Volume moments of the tetrahedral mesh (exact for the straight-sided tets).
Moments mesh_moments(const LiquidMesh& mesh);
// Area and centroid of the tagged free-surface facets.
SectionProperties mesh_free_surface_section(const LiquidMesh& mesh);
// Min / max dihedral angle over all tetrahedra, in degrees.
std::pair<double, double> dihedral_angle_range(const LiquidMesh& mesh);

}  // namespace sloshfem
