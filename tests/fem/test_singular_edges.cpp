// Singular edges of the liquid boundary (fem/singular_edges.hpp) and the error estimate near them:
// found on internals' rims and on a contact line above a dome's equator, not on smooth or
// right-angled tanks; the estimate of a baffled tank is not the 20-400 times too small number the
// smooth order gave (issue 27).
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "fem/cgal_mesher.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/singular_edges.hpp"
#include "io/pipeline/pipeline.hpp"
#include "modal/error_estimate.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TankProblem cylinder_problem(double fill) {
  TankProblem p;
  p.source_file = "cylinder";
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = 1.0;
  p.shape.length = 2.0;
  p.fill = {false, fill};
  p.mesh.size = 0.0;
  p.mesh.graded = true;
  p.mesh.accuracy = 1e-2;
  p.modes = 6;
  p.method = AnalysisMethod::three_d;
  return p;
}

// Cylinder R = 1 filled to 1.2 with a ring baffle `width` wide and `thickness` thick, `depth` below the surface.
TankProblem baffled_problem(double depth, double width, double thickness) {
  TankProblem p = cylinder_problem(1.2);
  p.internals.push_back(test_support::ring_baffle(1.2, depth, width, thickness));
  return p;
}

MeshingSummary meshed(const TankProblem& problem) {
  TankAnalysis a;
  a.problem = problem;
  run_analysis(a, Stage::mesh);
  return a.mesh_summary;
}

TEST(SingularEdges, OrderOfTheEigenvalueError) {
  EXPECT_DOUBLE_EQ(singular_eigenvalue_order(2, 2.0 / 3.0), 4.0 / 3.0);
  EXPECT_DOUBLE_EQ(singular_eigenvalue_order(1, 1.5), 2.0);
  EXPECT_DOUBLE_EQ(eigenvalue_error_order(2, true, kInf), 4.0);
  EXPECT_DOUBLE_EQ(eigenvalue_error_order(2, true, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(eigenvalue_error_order(2, false, 1.9), 3.0);
}

TEST(SingularEdges, NoneOnAnUprightCylinderOrABox) {
  EXPECT_EQ(meshed(cylinder_problem(1.0)).singular_edges, 0);
  TankProblem box = cylinder_problem(0.5);
  box.shape.kind = ShapeKind::box;
  box.shape.size = Eigen::Vector3d(1.2, 0.8, 1.0);
  EXPECT_EQ(meshed(box).singular_edges, 0);
}

// At the default accuracy the boundary tessellation has needle faces at the cap, one of them folded
// over its neighbour: five cap edges read as knife edges (exponent 0.5) and the estimate of a plain
// cylinder extrapolated with order 1, 13 to 15 times the true error.
TEST(SingularEdges, NoneOnTheDefaultCylinderMesh) {
  TankProblem p = cylinder_problem(1.0);
  p.mesh.accuracy = 1e-4;
  EXPECT_EQ(meshed(p).singular_edges, 0);
}

TEST(SingularEdges, TheSquareRimsOfARingBaffle) {
  const MeshingSummary s = meshed(baffled_problem(0.15, 0.3, 0.05));
  EXPECT_GT(s.singular_edges, 0);
  EXPECT_TRUE(s.singular_edges_on_internals);
  EXPECT_NEAR(s.smallest_singular_exponent, 2.0 / 3.0, 0.03);  // omega = 3 pi / 2
  // Two rims of radius 0.7 (the tessellation's chords are a little shorter).
  EXPECT_NEAR(s.singular_edge_length, 2 * 2 * std::numbers::pi * 0.7, 0.2);
}

TEST(SingularEdges, TheContactLineAboveASphereEquator) {
  TankProblem p = cylinder_problem(0.0);
  p.shape.kind = ShapeKind::sphere;
  p.fill = {false, 1.6};  // 0.6 R above the centre: the wall meets the surface at 90 + 36.9 degrees
  const MeshingSummary s = meshed(p);
  EXPECT_GT(s.singular_edges, 0);
  EXPECT_FALSE(s.singular_edges_on_internals);
  EXPECT_NEAR(s.smallest_singular_exponent, 180.0 / (90.0 + std::asin(0.6) * 180.0 / std::numbers::pi), 0.05);
  p.fill = {false, 0.7};  // below the equator the angle is acute: smooth
  EXPECT_EQ(meshed(p).singular_edges, 0);
}

// Largest deviation of the contact-line edges' angles found on the tessellation of `tank` at
// `spacing`, clipped by `plane`, from the exact angle pi/2 + asin(n . up) at their midpoints (`normal`:
// the wall's outward normal there); sets `length` to their total length (0 when none is found).
template <class Normal>
double contact_angle_error(const TankGeometry& tank, const SurfacePlane& plane, double spacing, const TankGeometry* exact,
                           Normal&& normal, double& length) {
  TriangleSurface wall;
  tank.tessellate(spacing, wall.V, wall.F);
  const TriangleSurface liquid = clip_below_plane(wall, plane);
  const std::vector<SingularEdge> edges =
      find_singular_edges(liquid, plane, true, kInf, 1e-9 * tank.size_scale(), exact);
  double worst = 0.0;
  length = 0.0;
  for (const SingularEdge& e : edges) {
    if (!e.contact_line) continue;
    length += (e.b - e.a).norm();
    const double truth = 0.5 * std::numbers::pi + std::asin(normal(0.5 * (e.a + e.b)).normalized().dot(plane.up));
    worst = std::max(worst, std::abs(e.angle - truth));
  }
  return worst;
}

// The contact line above a dome's equator is found, with its angle, on every tessellation: on the faces
// next to the plane, clipped and thin, the tessellation's normals missed it on the sphere filled to
// 1.6 R at the surface size of 1e-4 (order 4 instead of 2.84, errors 1.5 times the request). Here a
// sphere and an ellipsoid under tilted gravity (the angle varies along the line, from 99 to 152 degrees).
TEST(SingularEdges, TheContactLineAndItsAngleOnEveryTessellation) {
  const auto sphere = TankGeometry::create(test_support::sphere(1.0));
  const SurfacePlane level{Eigen::Vector3d::UnitZ(), 0.6};
  const Eigen::Vector3d semi(1.0, 0.8, 0.6);
  const auto ellipsoid = TankGeometry::create(test_support::ellipsoid(semi));
  const SurfacePlane tilted{Eigen::Vector3d(0.3, 0.2, 1.0).normalized(), 0.35};
  const auto sphere_normal = [](const Eigen::Vector3d& x) { return x; };
  const auto ellipsoid_normal = [&semi](const Eigen::Vector3d& x) { return Eigen::Vector3d(x.cwiseQuotient(semi.cwiseAbs2())); };
  for (const double spacing : {0.2, 0.12, 0.08, 0.05, 0.035, 0.025}) {
    double length = 0.0;
    const double error = contact_angle_error(*sphere, level, spacing, sphere.get(), sphere_normal, length);
    std::printf("spacing %.3f: sphere %.3f m, angle error %.4f rad", spacing, length, error);
    EXPECT_NEAR(length, 2 * std::numbers::pi * 0.8, 0.05) << "sphere, spacing " << spacing;
    EXPECT_LT(error, 0.01) << "sphere, spacing " << spacing;
    const double tilted_error =
        contact_angle_error(*ellipsoid, tilted, spacing, ellipsoid.get(), ellipsoid_normal, length);
    std::printf("; tilted ellipsoid %.3f m, angle error %.4f rad\n", length, tilted_error);
    EXPECT_GT(length, 3.0) << "ellipsoid, spacing " << spacing;
    EXPECT_LT(tilted_error, 0.01) << "ellipsoid, spacing " << spacing;
  }
}

TankAnalysis modes_with_estimate(TankProblem problem, double edge_ratio) {
  problem.mesh.singular_edge_ratio = edge_ratio;
  TankAnalysis a;
  a.problem = problem;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  return a;
}

// The conforming eigenvalue errors are positive, so lambda_h - lambda_graded (the same sizing with
// the mesh graded towards the rims, which lowers it) is a lower bound of the true error of lambda_h.
// Before the change the default mesh's estimate of this ring's first pair was a number (order 4,
// from a second mesh as fine at the rims) far below that bound; now it is either at least a third
// of the bound or marked as not trusted.
TEST(SingularEdgeEstimate, ABaffledTankGetsNoTooSmallEstimate) {
  TankProblem problem = baffled_problem(0.15, 0.3, 0.04);
  problem.mesh.accuracy = 3e-3;
  const TankAnalysis plain = modes_with_estimate(problem, 0.0);
  const TankAnalysis graded = modes_with_estimate(problem, 0.5);
  ASSERT_GE(plain.modes.lambda.size(), 2);
  ASSERT_EQ(plain.lambda_error_trusted.size(), std::size_t(plain.modes.lambda.size()));
  EXPECT_LT(plain.lambda_error_order, 1.5);
  const double lambda = 0.5 * (plain.modes.lambda[0] + plain.modes.lambda[1]);
  const double better = 0.5 * (graded.modes.lambda[0] + graded.modes.lambda[1]);
  const double bound = (lambda - better) / lambda;
  std::printf("first pair: %.10f, graded %.10f, error >= %.2e, estimate %.2e (%s); graded estimate %.2e (%s)\n",
              lambda, better, bound, plain.lambda_error_estimate[0],
              plain.lambda_error_trusted[0] ? "trusted" : "not trusted", graded.lambda_error_estimate[0],
              graded.lambda_error_trusted[0] ? "trusted" : "not trusted");
  ASSERT_GT(bound, 0.0);
  if (plain.lambda_error_trusted[0]) {
    EXPECT_GE(plain.lambda_error_estimate[0], bound / 3.0);
  }
  EXPECT_FALSE(plain.lambda_error_trusted[0]);
  EXPECT_TRUE(graded.lambda_error_trusted[0]);
}

// The default 3-D analysis of a ring baffle (the rims graded automatically) against the meridian
// path: every estimate of the first modes is trusted, the errors are within the request and the
// estimates within a factor 3 of them. Returns the estimate's note.
std::string expect_honest_estimates(TankProblem problem, double accuracy) {
  problem.mesh = MeshOptions{};
  problem.mesh.size = 0.0;
  problem.mesh.graded = true;
  problem.mesh.accuracy = accuracy;
  TankAnalysis a;
  a.problem = problem;
  a.estimate_errors = true;
  run_analysis(a, Stage::modes);
  TankProblem reference_problem = problem;
  reference_problem.method = AnalysisMethod::axisymmetric;
  reference_problem.mesh.order = 0;
  reference_problem.mesh.accuracy = 1e-8;
  TankAnalysis reference;
  reference.problem = reference_problem;
  reference.picture_mesh = false;
  run_analysis(reference, Stage::modes);
  EXPECT_GE(reference.modes.lambda.size(), problem.modes);
  EXPECT_GE(a.modes.lambda.size(), problem.modes);
  EXPECT_GE(a.lambda_error_trusted.size(), std::size_t(problem.modes));
  if (reference.modes.lambda.size() < problem.modes || a.lambda_error_trusted.size() < std::size_t(problem.modes))
    return a.lambda_error_note;
  std::printf("%s\n", a.lambda_error_note.c_str());
  for (int n = 0; n < problem.modes; ++n) {
    const double error = std::abs(a.modes.lambda[n] / reference.modes.lambda[n] - 1.0);
    const double estimate = a.lambda_error_estimate[n];
    std::printf("mode %d: 3-D %.8f, meridian %.8f, error %.2e, estimate %.2e, effectivity %.2f (%s)\n", n + 1,
                a.modes.lambda[n], reference.modes.lambda[n], error, estimate, estimate / error,
                a.lambda_error_trusted[std::size_t(n)] ? "trusted" : "not trusted");
    EXPECT_TRUE(a.lambda_error_trusted[std::size_t(n)]) << "mode " << n + 1;
    EXPECT_LE(error, problem.mesh.accuracy) << "mode " << n + 1;
    EXPECT_GE(estimate / error, 1.0 / 3.0) << "mode " << n + 1;
    EXPECT_LE(estimate / error, 3.0) << "mode " << n + 1;
  }
  return a.lambda_error_note;
}

// Before the change the rims were not graded and every estimate was "not trusted".
TEST(SingularEdgeEstimate, ABaffledTankHasEffectivityWithinAFactorThree) {
  expect_honest_estimates(baffled_problem(0.15, 0.3, 0.04), 3e-3);
}

// A deep ring, where the bulk carries much of the error: the two-mesh estimate with the rims' order
// (1) read up to 15 times the error there; the third mesh separates the rims' part from the bulk's.
TEST(SingularEdgeEstimate, ADeepRingHasEffectivityWithinAFactorThree) {
  const std::string note = expect_honest_estimates(baffled_problem(0.5, 0.3, 0.04), 3e-3);
  EXPECT_NE(note.find("third mesh"), std::string::npos) << note;
}

TankProblem sphere_problem(double fill) {
  TankProblem p = cylinder_problem(0.0);
  p.shape.kind = ShapeKind::sphere;
  p.fill = {false, fill};
  p.modes = 10;
  return p;
}

// A sphere filled to 1.6 R (contact line at 126.9 degrees, exponent 1.42): before the contact line was
// graded its largest error at 1e-3 was 1.24e-3 (the line's part of the error falls like h^2.84 only);
// graded towards it with the rate-restoring law, its estimate extrapolated with the smooth order 4.
TEST(SingularEdgeEstimate, ASphereFilledAboveItsEquatorMeetsTheRequest) {
  const std::string note = expect_honest_estimates(sphere_problem(1.6), 1e-3);
  EXPECT_NE(note.find("contact lines are graded"), std::string::npos) << note;
}

// The guards' P2 tetrahedron count for the analysed tank's meshing options, with its singular
// edges graded as the analysis did and with the grading off.
std::pair<double, double> graded_and_ungraded_mesh_estimates(const TankAnalysis& a) {
  MeshingOptions options;
  options.size = a.problem.mesh.size;
  options.graded_modes = kAccuracyModes;
  options.accuracy = a.problem.mesh.accuracy;
  options.singular_edge_ratio = a.problem.mesh.singular_edge_ratio;
  const double graded = estimate_mesh(*a.geometry, a.plane, true, options, 2).tetrahedra;
  options.singular_edge_ratio = 0.0;
  return {graded, estimate_mesh(*a.geometry, a.plane, true, options, 2).tetrahedra};
}

// The guards' mesh estimate counts the contact line's grading: without it, it read the sphere filled
// to 1.6 R at 1e-3 at about half its tetrahedra.
TEST(SingularEdgeEstimate, TheMeshEstimateCountsTheContactLinesGrading) {
  TankAnalysis a;
  a.problem = sphere_problem(1.6);
  a.problem.mesh.accuracy = 1e-3;
  run_analysis(a, Stage::mesh);
  const auto [estimate, without] = graded_and_ungraded_mesh_estimates(a);
  const double tets = double(a.mesh.tetrahedra.rows());
  std::printf("tetrahedra %.0f, estimate %.0f (without the contact line's grading %.0f)\n", tets, estimate, without);
  EXPECT_GT(estimate / tets, 0.67);
  EXPECT_LT(estimate / tets, 1.5);
  EXPECT_LT(without / tets, 0.67);
}

// The memory and time guards' mesh estimate counts the rims' grading: before, it read only the
// near-internals refinement and predicted graded baffled meshes 1.3 to 2.7 times too small (what it
// still gives with the grading off, the last expectation).
TEST(SingularEdgeEstimate, TheMeshEstimateCountsTheRimsGrading) {
  TankAnalysis a;
  a.problem = baffled_problem(0.15, 0.3, 0.04);
  a.problem.mesh.accuracy = 3e-3;
  a.problem.method = AnalysisMethod::three_d;
  run_analysis(a, Stage::mesh);
  const auto [estimate, without] = graded_and_ungraded_mesh_estimates(a);
  const double tets = double(a.mesh.tetrahedra.rows());
  std::printf("tetrahedra %.0f, estimate %.0f (without the rims' grading %.0f)\n", tets, estimate, without);
  EXPECT_TRUE(a.mesh_summary.internal_edges_graded);
  EXPECT_GT(estimate / tets, 0.67);
  EXPECT_LT(estimate / tets, 1.5);
  EXPECT_LT(without / tets, 0.67);
}

}  // namespace
}  // namespace sloshfem
