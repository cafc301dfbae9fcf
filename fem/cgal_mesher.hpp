// Thin boundary to CGAL (Polygon_mesh_processing clip, Mesh_3 polyhedral domain). All CGAL
// code lives in fem/cgal_mesher.cpp, one translation unit, because Mesh_3 is slow to compile.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "fem/liquid_mesh.hpp"

namespace sloshfem {

// Closed triangle surface: V #V x 3, F #F x 3 counter-clockwise seen from outside.
struct TriangleSurface {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

// Tetrahedra and boundary facets straight out of Mesh_3, before classification.
struct RawTetMesh {
  Eigen::MatrixX3d V;   // #V x 3
  Eigen::MatrixX4i T;   // #T x 4 positively oriented
  Eigen::MatrixX3i F;   // #B x 3 boundary facets, outward
  // Failed searches of Mesh_3's random sliver perturbation, and their budget.
  int failed_random_perturbations = 0, random_perturbation_budget = 0;
};

// Part of the closed surface below {up . x = offset}, closed by the planar cap.
TriangleSurface clip_below_plane(const TriangleSurface& surface, const SurfacePlane& plane);

// Target edge length at a point.
using SizeField = std::function<double(const Eigen::Vector3d&)>;

// Tetrahedral mesh of the volume bounded by the closed surface with the polylines protected
// as 1D features (each polyline a list of points; closed ones repeat their first point). Edge,
// facet and cell sizes follow `size` when it is set, else the uniform options.size.
RawTetMesh mesh_polyhedral_volume(const TriangleSurface& surface,
                                  const std::vector<std::vector<Eigen::Vector3d>>& features,
                                  const MeshingOptions& options, const SizeField& size);

}  // namespace sloshfem
