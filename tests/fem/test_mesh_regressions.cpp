// Regressions of the liquid mesher found while building it.
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "fem/cgal_mesher.hpp"
#include "fem/fe_space.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

// Mesh size 0.06 on the unit cylinder filled to 1 m: two cut edges met the plane at the same
// rounded point, the clipped surface had zero-length edges and Mesh_3 aborted on a
// zero-length feature segment (CGAL assertion in Mesh_domain_with_polyline_features_3).
TEST(MeshRegression, ClipLeavesNoZeroLengthEdges) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const auto geometry = TankGeometry::create(shape);
  const SurfacePlane plane{Eigen::Vector3d::UnitZ(), 1.0};
  TriangleSurface wall;
  geometry->tessellate(0.03, wall.V, wall.F);
  const TriangleSurface clipped = clip_below_plane(wall, plane);
  double shortest = 1e300;
  for (Eigen::Index f = 0; f < clipped.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      shortest = std::min(shortest, (clipped.V.row(clipped.F(f, k)) - clipped.V.row(clipped.F(f, (k + 1) % 3))).norm());
  EXPECT_GT(shortest, 1e-9);

  MeshingOptions options;
  options.size = 0.06;
  MeshingSummary summary;
  const LiquidMesh mesh = mesh_liquid(*geometry, plane, true, options, summary);
  EXPECT_GT(summary.free_surface_facets, 0);
  EXPECT_GE(summary.min_dihedral_deg, 10.0);
}

// The optimisers ran without time_limit = 0, so CGAL bounded them by the refinement's wall time:
// two runs of a filled cylinder at size 0.4 gave 978 and 979 tetrahedra, and at size 0.3 the
// curved P2 space had folded elements.
TEST(MeshRegression, OptimisedMeshIsDeterministicAndCurvable) {
  TankShape shape = test_support::cylinder(1.0, 2.0);
  const auto geometry = TankGeometry::create(shape);
  const SurfacePlane plane = free_surface_plane(*geometry, {0, 0, -9.81}, FillSpec{true, 1.0});
  for (double size : {0.4, 0.3}) {
    MeshingOptions options;
    options.size = size;
    MeshingSummary first_summary, second_summary;
    const LiquidMesh first = mesh_liquid(*geometry, plane, false, options, first_summary);
    const LiquidMesh second = mesh_liquid(*geometry, plane, false, options, second_summary);
    ASSERT_EQ(first.tetrahedra.rows(), second.tetrahedra.rows()) << "size " << size;
    EXPECT_TRUE(first.tetrahedra == second.tetrahedra) << "size " << size;
    EXPECT_TRUE(first.vertices == second.vertices) << "size " << size;
    EXPECT_NO_THROW(build_fe_space(first, 2, geometry.get())) << "size " << size;
  }
}

// On the half-full torus tank many slivers cannot be removed, and Mesh_3's last-resort random
// perturbation (100 trial moves per vertex) failed 219 times on a 5,615-vertex mesh, retrying the
// same vertices at each sliver bound: 19 s of a 23 s mesh, 43 s of `analyze
// data/tanks/torus.yaml`. Its failure budget (1.5 % of the vertices, at least 50) now binds there,
// and stays clear of the cylinder, whose mesh therefore did not change.
TEST(MeshRegression, RandomSliverPerturbationStaysWithinItsBudget) {
  TankShape torus;
  torus.kind = ShapeKind::torus;
  torus.major_radius = 1.2;
  torus.minor_semi_axes = {0.3, 0.3};
  TankShape cylinder = test_support::cylinder(1.0, 2.0);
  for (const auto& [shape, size, binds] : {std::tuple{torus, 0.075, true}, std::tuple{cylinder, 0.1, false}}) {
    const auto geometry = TankGeometry::create(shape);
    const SurfacePlane plane = free_surface_plane(*geometry, {0, 0, -9.81}, FillSpec{true, 0.5});
    MeshingOptions options;
    options.size = size;
    MeshingSummary summary;
    mesh_liquid(*geometry, plane, true, options, summary);
    // The budget counts the triangulation's vertices before the optimisers, within a few of these.
    EXPECT_NEAR(summary.random_perturbation_budget, std::max(50.0, 0.015 * summary.vertices), 3.0)
        << summary.vertices << " vertices";
    EXPECT_LE(summary.failed_random_perturbations, summary.random_perturbation_budget);
    if (binds)
      EXPECT_EQ(summary.failed_random_perturbations, summary.random_perturbation_budget);
    else
      EXPECT_LT(summary.failed_random_perturbations, summary.random_perturbation_budget);
    EXPECT_GE(summary.min_dihedral_deg, binds ? 5.0 : 10.0);
  }
}

}  // namespace
}  // namespace sloshfem
