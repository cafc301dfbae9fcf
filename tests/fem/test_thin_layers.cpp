// Thin liquid layers next to a dry wall (issue 14): a free surface just below a cap, where the
// nearest wall point of a rim chord or rim vertex is the cap, not the wall the liquid wets.
// Curved P2 must put rim and wall nodes on the wetted wall, and the sloshing eigenvalues stay
// those of the liquid (k tanh(k h) for an upright cylinder).
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <vector>
#include <string>

#include "fem/fe_space.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/thin_layer.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/formats/tank_file.hpp"
#include "tests/fem_test_meshes.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::Vector3d;

// Structured upright cylinder of liquid, radius 1 and depth 1.998, inside the production
// cylinder of length 2: the cap 0.002 above the free surface is nearer to the rim chords'
// midpoints (sagitta 0.015) than the side wall.
TEST(ThinLayers, RimAndWallNodesOfACylinderJustBelowItsCapLieOnTheWettedWall) {
  const double R = 1.0, H = 1.998;
  const LiquidMesh mesh = test::cylinder_mesh(R, H, 3, 4);
  const auto tank = TankGeometry::create(test_support::cylinder(R, 2.0));
  const FeSpace space = build_fe_space(mesh, 2, tank.get());
  ASSERT_TRUE(space.curved);
  int rim = 0;
  for (Eigen::Index f = 0; f < space.boundary_facets.rows(); ++f) {
    if (space.facet_tags(f) != static_cast<int>(BoundaryTag::wall)) continue;
    for (int e = 3; e < 6; ++e) {
      const Vector3d x = space.nodes.row(space.boundary_facets(f, e));
      EXPECT_LE(x(2), H + 1e-12);
      if (x(2) > 1e-12) {
        EXPECT_NEAR(x.head<2>().norm(), R, 1e-12) << x.transpose();
      }
      rim += x(2) == H;
    }
  }
  EXPECT_EQ(rim, 6 * 3);  // each rim node seen from its one wall facet
}

// Boundary vertices of the CGAL mesh shared by the wall and the free surface lie on the exact
// rim: alternating projections used to stall 0.002 inside it under a cap 2e-4 above.
TEST(ThinLayers, RimVerticesUnderACapLieOnTheRim) {
  const auto tank = TankGeometry::create(test_support::cylinder(1.0, 2.0));
  const SurfacePlane plane = free_surface_plane(*tank, Vector3d(0, 0, -9.81), FillSpec{true, 0.9999});
  MeshingOptions options;
  options.size = 0.25;
  MeshingSummary summary;
  const LiquidMesh mesh = mesh_liquid(*tank, plane, true, options, summary);
  std::vector<int> wall(mesh.vertices.rows(), 0), surface(mesh.vertices.rows(), 0);
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      (mesh.facet_tags(f) == static_cast<int>(BoundaryTag::free_surface) ? surface : wall)[mesh.facets(f, k)] = 1;
  int rim = 0;
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v) {
    if (!wall[v] || !surface[v]) continue;
    ++rim;
    EXPECT_NEAR(mesh.vertices.row(v).head<2>().norm(), 1.0, 1e-9) << mesh.vertices.row(v);
    EXPECT_NEAR(mesh.vertices(v, 2), plane.offset, 1e-12);
  }
  EXPECT_GT(rim, 20);
}

double first_eigenvalue(const std::string& tank_text) {
  TankAnalysis a;
  a.problem = parse_tank_text("thin.yaml", tank_text);
  run_analysis(a, Stage::modes);
  for (Eigen::Index k = 0; k < a.modes.lambda.size(); ++k) EXPECT_TRUE(std::isfinite(a.modes.lambda(k)));
  return a.modes.lambda(0);
}

// The sloshfem analyze case of the issue (fill fraction 0.999, --size 0.25), which failed with
// "a rim mid-edge node ... could not be placed": lambda_11 = k tanh(k h), J_1'(k) = 0.
TEST(ThinLayers, CylinderFilledTo999PerMilleSloshesAsItsLiquid) {
  const double k = 1.8411837813406593, h = 1.998;
  const double lambda = first_eigenvalue(
      "tank: {shape: cylinder, radius: 1, length: 2}\nfill: {fraction: 0.999}\nliquid: {density: 1000}\n"
      "mesh: {size: 0.25, order: 2, curved: true}\nanalysis: {modes: 4, method: 3d}\n");
  EXPECT_NEAR(lambda / (k * std::tanh(k * h)) - 1.0, 0.0, 1e-3) << lambda;
}

// A nearly full sphere and horizontal cylinder: the wall meets the free surface at a shallow
// angle, the dry wall above is near every rim chord.
TEST(ThinLayers, NearlyFullSphereAndHorizontalCylinderSolve) {
  const double sphere = first_eigenvalue(
      "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.999}\nliquid: {density: 1000}\n"
      "mesh: {size: 0.25, order: 2, curved: true}\nanalysis: {modes: 4, method: 3d}\n");
  EXPECT_GT(sphere, 5.0);  // the free surface is a disk of radius 0.27: lambda ~ 2 / 0.27 and above
  const double horizontal = first_eigenvalue(
      "tank: {shape: cylinder, radius: 0.5, length: 2, origin: [-1, 0, 0], axis: [1, 0, 0]}\n"
      "fill: {fraction: 0.999}\nliquid: {density: 1000}\n"
      "mesh: {size: 0.125, order: 2, curved: true}\nanalysis: {modes: 4, method: 3d}\n");
  EXPECT_GT(horizontal, 1.0);
}


TankAnalysis solved(const std::string& tank_text) {
  TankAnalysis a;
  a.problem = parse_tank_text("shallow.yaml", tank_text);
  run_analysis(a, Stage::modes);
  return a;
}

// Issue 29: the box 2 x 1 x 1 m at fill fraction 0.01 (depth 0.01 m) under the default graded mesh
// did not finish meshing; the layered mesher extrudes the free surface in prisms and the first
// modes meet the default accuracy against k tanh(k h), k = pi sqrt((i/2)^2 + j^2).
TEST(ThinLayers, ShallowBoxIsMeshedInLayersAndSloshesAsKTanhKh) {
  const double h = 0.01;
  const TankAnalysis a = solved("tank: {shape: box, size: [2, 1, 1]}\nfill: {fraction: 0.01}\n"
                                "liquid: {density: 1000}\nmesh: {order: 2}\nanalysis: {modes: 4, method: 3d}\n");
  EXPECT_GT(a.mesh_summary.thin_layer_layers, 0);
  EXPECT_LT(a.mesh_summary.tetrahedra, 200000);
  std::vector<double> k;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j)
      if (i + j > 0) k.push_back(std::numbers::pi * std::hypot(i / 2.0, double(j)));
  std::sort(k.begin(), k.end());
  for (int n = 0; n < 4; ++n)
    EXPECT_NEAR(a.modes.lambda(n) / (k[n] * std::tanh(k[n] * h)) - 1.0, 0.0, 1e-4) << "mode " << n + 1;
}

// The error estimate on a layered mesh: its second mesh has half the layers at twice the edge length
// (fem/thin_layer.cpp keeps the count even), so the layer thickness scales as Richardson assumes.
// With one layer on both meshes (the count as it was) the box at fill 0.06 got estimates of 0.14
// of the true error.
TEST(ThinLayers, ErrorEstimateOfALayeredBoxIsWithinAFactorThree) {
  const double h = 0.06;
  TankAnalysis a;
  a.problem = parse_tank_text("shallow.yaml", "tank: {shape: box, size: [2, 1, 1]}\nfill: {fraction: 0.06}\n"
                                              "liquid: {density: 1000}\nmesh: {order: 2, accuracy: 1e-3}\n"
                                              "analysis: {modes: 6, method: 3d}\n");
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  ASSERT_GT(a.mesh_summary.thin_layer_layers, 0);
  EXPECT_EQ(a.mesh_summary.thin_layer_layers % 2, 0);
  std::vector<double> k;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j)
      if (i + j > 0) k.push_back(std::numbers::pi * std::hypot(i / 2.0, double(j)));
  std::sort(k.begin(), k.end());
  ASSERT_EQ(a.lambda_error_estimate.size(), a.modes.lambda.size());
  for (int n = 0; n < 6; ++n) {
    const double exact = k[n] * std::tanh(k[n] * h);
    const double error = std::abs(a.modes.lambda(n) - exact) / exact;
    const double effectivity = a.lambda_error_estimate(n) / error;
    std::printf("mode %d: error %.2e estimate %.2e effectivity %.2f\n", n + 1, error, a.lambda_error_estimate(n),
                effectivity);
    EXPECT_GE(effectivity, 1.0 / 3.0) << "mode " << n + 1;
    EXPECT_LE(effectivity, 3.0) << "mode " << n + 1;
  }
}

// The layered free surface has Mesh_3's triangle density at the same surface size, and the mesh
// estimate counts it (issue 29: at the 2-D mesher's edge bound h_s it had 3.1 times Mesh_3's
// triangles, which made the box sweep's layered levels cost 4.5 times the isotropic level past the
// switch, and the estimate read 2.2 times too few tetrahedra).
TEST(ThinLayers, LayeredFreeSurfaceHasTheIsotropicDensity) {
  const auto meshed = [](const char* fill) {
    TankAnalysis a;
    a.problem = parse_tank_text("box.yaml", std::string("tank: {shape: box, size: [2, 1, 1]}\nfill: {fraction: ") + fill +
                                                "}\nliquid: {density: 1000}\nmesh: {order: 2, accuracy: 1e-3}\n"
                                                "analysis: {modes: 6, method: 3d}\n");
    run_analysis(a, Stage::mesh);
    return a;
  };
  const TankAnalysis layered = meshed("0.06"), isotropic = meshed("0.9");
  const MeshingSummary& l = layered.mesh_summary;
  ASSERT_GT(l.thin_layer_layers, 0);
  ASSERT_EQ(isotropic.mesh_summary.thin_layer_layers, 0);
  EXPECT_NEAR(l.surface_size / isotropic.mesh_summary.surface_size, 1.0, 1e-9);
  const double ratio = double(l.free_surface_facets) / isotropic.mesh_summary.free_surface_facets;
  EXPECT_GT(ratio, 0.75) << l.free_surface_facets << " layered, " << isotropic.mesh_summary.free_surface_facets;
  EXPECT_LT(ratio, 1.33) << l.free_surface_facets << " layered, " << isotropic.mesh_summary.free_surface_facets;
  MeshingOptions options;
  options.size = layered.problem.mesh.size;
  options.graded_modes = kAccuracyModes;
  options.accuracy = 1e-3;
  options.order = 2;
  const std::optional<ThinLayerPlan> plan = thin_layer_plan(*layered.geometry, layered.plane, true, options);
  ASSERT_TRUE(plan.has_value());
  EXPECT_EQ(plan->layers, l.thin_layer_layers);
  const double predicted = estimate_thin_layer(*plan, 2).tetrahedra;
  EXPECT_NEAR(predicted / l.tetrahedra, 1.0, 0.2) << predicted << " predicted, " << l.tetrahedra << " meshed";
}

// A sloping wall meets the free surface at the rim of a shallow sphere: those columns collapse, and
// the layered 3-D mesh's first eigenvalue (a degenerate pair) agrees with the meridian path's.
TEST(ThinLayers, ShallowSphereColumnsCollapseAtTheRimAndMatchTheMeridianPath) {
  const std::string sphere = "tank: {shape: sphere, radius: 1}\nfill: {fraction: 0.01}\nliquid: {density: 1000}\n"
                             "mesh: {surface_size: 0.05, order: 2, curved: true}\n";
  const TankAnalysis a = solved(sphere + "analysis: {modes: 4, method: 3d}\n");
  EXPECT_GT(a.mesh_summary.thin_layer_layers, 0);
  const TankAnalysis meridian = solved(sphere + "analysis: {modes: 4, method: axisymmetric}\n");
  EXPECT_NEAR(a.modes.lambda(0) / meridian.modes.lambda(0), 1.0, 2e-3);
  EXPECT_NEAR(a.modes.lambda(1) / meridian.modes.lambda(0), 1.0, 2e-3);
}

// A liquid that is not a vertical graph over its free surface (a wall overhanging it) keeps the
// isotropic mesher: the columns would miss the liquid under the overhang.
TEST(ThinLayers, OverhangingWallKeepsTheIsotropicMesher) {
  const auto tank = TankGeometry::create(test_support::sphere(1.0));
  const SurfacePlane plane = free_surface_plane(*tank, Vector3d(0, 0, -9.81), FillSpec{true, 0.9});
  MeshingOptions options;
  options.size = options.surface_size = 0.5;  // the 1.7 m deep liquid is "thin" for a 0.5 m graded mesh
  options.graded_modes = kAccuracyModes;
  const auto plan = thin_layer_plan(*tank, plane, true, options);
  ASSERT_TRUE(plan);
  MeshingSummary summary;
  EXPECT_FALSE(mesh_thin_layer(*tank, plane, *plan, options, summary));
}

}  // namespace
}  // namespace sloshfem
