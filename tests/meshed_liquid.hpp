// A meshed liquid with its FE space, stiffness matrix and factorised Neumann solver: the common
// start of the tests that compute fields on a real tank mesh (CGAL meshing, then assembly).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "fem/assembly.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/neumann.hpp"

namespace sloshfem::test_support {

struct MeshedLiquid {
  std::unique_ptr<TankGeometry> geometry;
  SurfacePlane plane;
  LiquidMesh mesh;
  FeSpace space;
  Eigen::SparseMatrix<double> A;
  std::unique_ptr<NeumannSolver> solver;
};

// Fills `l` for `shape` filled by `fill` under `gravity`: edge length `size`, Lagrange `order`,
// wall nodes on the exact wall when `curved`. A filled tank is meshed without a free surface.
inline void mesh_and_factor(MeshedLiquid& l, const TankShape& shape, const Eigen::Vector3d& gravity,
                            const FillSpec& fill, double size, int order, bool curved = true) {
  l.geometry = TankGeometry::create(shape);
  l.plane = free_surface_plane(*l.geometry, gravity, fill);
  const bool has_free_surface = l.plane.offset < l.geometry->support_max(l.plane.up);
  MeshingOptions options;
  options.size = size;
  MeshingSummary summary;
  l.mesh = mesh_liquid(*l.geometry, l.plane, has_free_surface, options, summary);
  l.space = build_fe_space(l.mesh, order, curved ? l.geometry.get() : nullptr);
  l.A = stiffness_matrix(l.space);
  l.solver = std::make_unique<NeumannSolver>(l.space, l.A);
}

}  // namespace sloshfem::test_support
