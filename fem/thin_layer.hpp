// Layered meshes of thin liquid layers (issue 29). A shallow fill under a wide free surface (a
// draining tank) has a depth D far below the edge length h_s its sloshing modes need on the free
// surface, and an isotropic tetrahedral mesh fine enough to be several cells deep there has
// (h_s / D)^3 times the cells the modes need: a box 2 x 1 m at fill 0.01 did not finish meshing.
//
// When the liquid is a vertical graph over its free surface (every vertical line from the free
// surface meets the wall once below it) and D < kThinLayerDepthRatio h_s, the free surface is
// triangulated at h_s and extruded down to the wall in N = 2 ceil(D / (2 h_s)) layers (even, so that
// the error estimate's twice coarser mesh has N / 2 of twice the thickness) of prisms, each
// split into three tetrahedra (columns of zero depth, where a sloping wall meets the free surface,
// collapse). Bottom and rim vertices lie on the exact wall; curved P2 then works as elsewhere.
// Vertical resolution: P2 layers of thickness t resolve the modes' vertical profile cosh(k (z + d))
// to a relative eigenvalue error of about (k t)^4 / 720 (the 1-D P2 error), a sixth of the
// horizontal kErrorCoefficient (k h_s)^4 at t = h_s. Flat prisms satisfy the maximum-angle
// condition, so their aspect ratio costs no accuracy for the Laplacian.
#pragma once
#include <optional>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"

namespace sloshfem {

// The layered mesher takes a layer thinner than this many free-surface edge lengths h_s. Below 4 the
// isotropic mesher's depth-bounded size (automatic_bulk_size: a quarter of the depth) is finer than
// the free surface needs; up to 8 Mesh_3 still failed on the shallow wedge at the rim of a sphere
// filled to 0.01 (depth 5.3 h_s: "a non-manifold vertex"), which the columns mesh. (Taking Mesh_3
// between 4 and 8 h_s at steep walls, where it is cheaper, made a box sweep level fail in CGAL's
// edge protection: not pursued.)
inline constexpr double kThinLayerDepthRatio = 8.0;

struct ThinLayerPlan {
  double depth = 0.0;         // largest depth D along gravity
  double surface_size = 0.0;  // edge length h_s on the free surface
  int layers = 1;             // N
  double area = 0.0;          // free-surface area
};

// The plan for the liquid below `plane` with these options, or nothing when the liquid is not a
// thin layer (no free surface, or D >= kThinLayerDepthRatio h_s). Whether the liquid is a vertical
// graph is only known once the free surface is triangulated: mesh_thin_layer tells.
std::optional<ThinLayerPlan> thin_layer_plan(const TankGeometry& geometry, const SurfacePlane& plane,
                                             bool has_free_surface, const MeshingOptions& options);

// Automatic bulk size (mesh.size unset): automatic_bulk_size, except that a layer thinner than
// kThinLayerDepthRatio free-surface edge lengths of the uncapped size keeps the uncapped size.
double automatic_liquid_size(const TankGeometry& geometry, const SurfacePlane& plane, int graded_modes,
                             double accuracy);

// Layered mesh of the plan, or nothing when the liquid is not a vertical graph over its free
// surface (the caller meshes it isotropically). The summary is filled as mesh_liquid's.
std::optional<LiquidMesh> mesh_thin_layer(const TankGeometry& geometry, const SurfacePlane& plane,
                                          const ThinLayerPlan& plan, const MeshingOptions& options,
                                          MeshingSummary& summary);

// Predicted size of the layered mesh of the plan (counts of fem/cgal_plane_mesher.cpp's
// triangulations, measured: see docs/hardening.md, "Thin liquid layers").
MeshEstimate estimate_thin_layer(const ThinLayerPlan& plan, int order);

}  // namespace sloshfem
