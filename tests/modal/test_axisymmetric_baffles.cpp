// Internals of revolution on the meridian path (issue 26): ring baffles, discs and tubes are holes
// of the section. Their faces are tagged, their rims are found as 270-degree corners and graded,
// the revolved section has the liquid's exact volume, a free surface crossing a tube is two
// intervals, `auto` takes the meridian path for the bundled baffled cylinder and keeps solids on
// the 3-D path, and on a ring baffle the order-raised estimate is within a factor 3 of the true
// error (against a meridian reference at 1e-10) with the request met.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fem/meridian_fe.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "tests/meridian_effectivity.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Upright cylinder R = 1 filled to 1, with a ring baffle of width w and thickness t whose
// mid-plane is `depth` below the free surface.
TankProblem ring_tank(double depth, double width, double thickness, double accuracy, int modes) {
  TankProblem p;
  p.source_file = "test";
  p.shape = test_support::cylinder(1.0, 2.0);
  p.fill = {false, 1.0};
  p.mesh = MeshOptions{0.0, 0, true, true, 0.0, accuracy};
  p.modes = modes;
  p.internals.push_back(test_support::ring_baffle(1.0, depth, width, thickness));
  return p;
}

// A tube 0.3 <= r <= 0.35 from 0.4 up through the free surface at 1.
TankProblem tube_tank(double accuracy, int modes) {
  TankProblem p = ring_tank(0.5, 0.3, 0.02, accuracy, modes);
  p.internals[0].kind = InternalKind::tube;
  p.internals[0].inner_radius = 0.3;
  p.internals[0].outer_radius = 0.35;
  p.internals[0].bottom = 0.4;
  p.internals[0].top = kInf;
  return p;
}

TankAnalysis run(TankProblem p, Stage stage, AnalysisMethod method = AnalysisMethod::axisymmetric) {
  TankAnalysis a;
  p.method = method;
  a.problem = p;
  a.picture_mesh = false;
  run_analysis(a, stage);
  return a;
}

// The area-weighted volume 2 pi int r dA of the section's straight triangles (vertices only: the
// cylinder's section is polygonal).
double revolved_volume(const MeridianMesh& mesh) {
  double v = 0.0;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector2d a = mesh.nodes.row(mesh.triangles(t, 0)), b = mesh.nodes.row(mesh.triangles(t, 1)),
                          c = mesh.nodes.row(mesh.triangles(t, 2));
    const double area = 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    v += 2 * std::numbers::pi * area * (a.x() + b.x() + c.x()) / 3.0;
  }
  return v;
}

TEST(MeridianInternals, RingFacesRimsAndVolume) {
  const double depth = 0.15, width = 0.3, t = 0.02;
  const TankAnalysis a = run(ring_tank(depth, width, t, 1e-4, 6), Stage::mesh);
  ASSERT_EQ(a.method, AnalysisMethod::axisymmetric) << a.method_reason;
  const MeridianMesh& mesh = a.meridian->mesh;
  const double z0 = 1.0 - depth - 0.5 * t, z1 = 1.0 - depth + 0.5 * t, tol = 1e-12;
  int internal = 0;
  for (Eigen::Index e = 0; e < mesh.boundary_edges.rows(); ++e) {
    const Eigen::Vector2d p = mesh.nodes.row(mesh.boundary_edges(e, 0)), q = mesh.nodes.row(mesh.boundary_edges(e, 1));
    const Eigen::Vector2d m = 0.5 * (p + q);
    switch (MeridianEdgeTag(mesh.edge_tags[e])) {
      case MeridianEdgeTag::internal:
        ++internal;
        EXPECT_TRUE(std::abs(m.y() - z0) < tol || std::abs(m.y() - z1) < tol || std::abs(m.x() - (1 - width)) < tol)
            << "internal edge at " << m.transpose();
        EXPECT_TRUE(m.y() > z0 - tol && m.y() < z1 + tol && m.x() > 1 - width - tol) << m.transpose();
        break;
      case MeridianEdgeTag::wall:
        EXPECT_TRUE(std::abs(m.x() - 1.0) < tol || std::abs(m.y()) < tol) << "wall edge at " << m.transpose();
        EXPECT_FALSE(std::abs(m.x() - 1.0) < tol && m.y() > z0 && m.y() < z1) << "wall under the ring " << m.y();
        break;
      default:
        break;
    }
  }
  EXPECT_GT(internal, 3);
  int rims = 0;
  for (const MeridianCorner& c : mesh.corners)
    if (c.kind == "rim") {
      ++rims;
      EXPECT_NEAR(c.point.x(), 1 - width, tol);
      EXPECT_TRUE(std::abs(c.point.y() - z0) < tol || std::abs(c.point.y() - z1) < tol);
      EXPECT_NEAR(c.angle, 1.5 * std::numbers::pi, 1e-12);
      EXPECT_DOUBLE_EQ(c.grading_exponent, 0.5);  // a plate thinner than the grading zone: a slit's end
    }
  EXPECT_EQ(rims, 2);
  const double ring = std::numbers::pi * (1.0 - (1 - width) * (1 - width)) * t;
  EXPECT_NEAR(revolved_volume(mesh), std::numbers::pi * 1.0 - ring, 1e-12);
}

// A tube through the free surface: Gamma0 is the two intervals [0, 0.3] and [0.35, 1], the
// tube's lower rims are corners, and the modes come out with trusted estimates.
TEST(MeridianInternals, FreeSurfaceCrossingATube) {
  const TankAnalysis a = run(tube_tank(1e-5, 6), Stage::modes);
  const MeridianMesh& mesh = a.meridian->mesh;
  double left = 0.0, right = 1.0;
  for (Eigen::Index k = 0; k < mesh.surface_nodes.size(); ++k) {
    const double r = mesh.nodes(mesh.surface_nodes[k], 0);
    EXPECT_FALSE(r > 0.3 + 1e-12 && r < 0.35 - 1e-12) << "surface node inside the tube at r = " << r;
    if (r <= 0.3 + 1e-12) left = std::max(left, r);
    if (r >= 0.35 - 1e-12) right = std::min(right, r);
  }
  EXPECT_NEAR(left, 0.3, 1e-12);
  EXPECT_NEAR(right, 0.35, 1e-12);
  // The tube's wall, 0.4 <= z <= 1, is cut out exactly.
  EXPECT_NEAR(revolved_volume(mesh), std::numbers::pi * (1.0 - (0.35 * 0.35 - 0.3 * 0.3) * 0.6), 1e-12);
  int rims = 0;
  for (const MeridianCorner& c : mesh.corners) rims += c.kind == "rim";
  EXPECT_EQ(rims, 2);
  ASSERT_GE(a.meridian->modes.lambda.size(), 3);
  for (std::size_t k = 0; k < a.meridian->estimate.trusted.size(); ++k)
    EXPECT_TRUE(a.meridian->estimate.trusted[k]) << a.meridian->estimate.reason[k];
}

// Smallest spacing of consecutive free-surface nodes.
double smallest_surface_spacing(const MeridianMesh& mesh) {
  double h = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 1; k < mesh.surface_nodes.size(); ++k)
    h = std::min(h, mesh.nodes(mesh.surface_nodes[k], 0) - mesh.nodes(mesh.surface_nodes[k - 1], 0));
  return h;
}

// Where a tube's faces end on Gamma0 or on the bottom, the boundary's split points are its ends
// exactly. At P2 and 1e-7, Gamma0 of the tube above is split in tenths, and 1 - 7/10 fell a
// rounding error beside the tube's inner face at 0.3: Mesh_2 refined Gamma0 there down to
// spacings of 1e-17 and the m = 0 problem lost its zero eigenvalue (exit 3). The rims lie far
// below Gamma0, so no surface edge is graded.
TEST(MeridianInternals, TubeFacesEndingOnTheBoundaryLeaveNoSlivers) {
  TankProblem through_surface = tube_tank(1e-7, 8), through_bottom = tube_tank(1e-7, 8);
  through_surface.mesh.order = through_bottom.mesh.order = 2;
  through_bottom.internals[0].bottom = -kInf;
  through_bottom.internals[0].top = 0.6;
  for (const TankProblem& p : {through_surface, through_bottom}) {
    const TankAnalysis a = run(p, Stage::mesh);
    const MeridianMesh& mesh = a.meridian->mesh;
    EXPECT_GT(smallest_surface_spacing(mesh), 1e-3 * mesh.surface_size);
    double bottom_edge = std::numeric_limits<double>::infinity();
    for (Eigen::Index k = 0; k < mesh.boundary_edges.rows(); ++k) {
      const Eigen::Vector2d a = mesh.nodes.row(mesh.boundary_edges(k, 0)), b = mesh.nodes.row(mesh.boundary_edges(k, 1));
      if (std::abs(a.y()) < 1e-12 && std::abs(b.y()) < 1e-12) bottom_edge = std::min(bottom_edge, (b - a).norm());
    }
    EXPECT_GT(bottom_edge, 1e-3 * mesh.surface_size);
  }
}

// The bundled baffled cylinder takes the meridian path under auto (its file sets no method).
TEST(MeridianInternals, BundledBaffledCylinderTakesTheMeridianPath) {
  TankProblem p = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/baffled_cylinder.yaml");
  ASSERT_EQ(p.method, AnalysisMethod::automatic);
  const TankAnalysis a = run(p, Stage::mesh, AnalysisMethod::automatic);
  EXPECT_EQ(a.method, AnalysisMethod::axisymmetric) << a.method_reason;
  int rims = 0;
  for (const MeridianCorner& c : a.meridian->mesh.corners) rims += c.kind == "rim";
  EXPECT_EQ(rims, 4);
}

// Damping of the bundled baffled cylinder (water) on the meridian path: Miles' ring term as on the
// 3-D path, and a total that does not grow with the refinement. Before, the FE Hessian integral,
// divergent at the rims, made the interior term 7.4e-3 at the default accuracy and 6.7e-2 at 1e-8
// (3-D, coarse: 8.6e-6); now the interior term is Lamb's estimate there.
TEST(MeridianInternals, BaffleDampingDoesNotGrowWithTheRefinement) {
  TankProblem p = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/baffled_cylinder.yaml");
  p.modes = 2;
  double zeta[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    p.mesh.accuracy = k == 0 ? 1e-3 : 1e-6;
    const TankAnalysis a = run(p, Stage::modes);
    ASSERT_TRUE(a.damping.has_value());
    ASSERT_FALSE(a.damping->modes.empty());
    const auto& d = a.damping->modes[0];
    EXPECT_EQ(d.interior_method, "lamb_deep_water");
    ASSERT_TRUE(d.ring_baffle.has_value());
    EXPECT_GT(*d.ring_baffle, 0.0);
    zeta[k] = d.zeta;
  }
  EXPECT_NEAR(zeta[1], zeta[0], 1e-3 * zeta[0]);
}

// A ring R/50 thick, 0.3 R wide, 0.15 R below the surface: against P4 at 1e-10, the request is
// met and every estimate is within a factor 3 of the true error. Before the corner element was
// held to a hundredth of the request the rim's error hardly fell with the order and the estimate
// read 0.42 of it.
TEST(MeridianInternals, EffectivityOnARingBaffle) {
  TankProblem reference_problem = ring_tank(0.15, 0.3, 0.02, 1e-10, 8);
  reference_problem.mesh.order = 4;
  const TankAnalysis reference = run(reference_problem, Stage::modes);
  const double floor = 3 * reference.meridian->estimate.relative_error.maxCoeff();
  for (double request : {1e-4, 1e-6})
    test_support::expect_request_and_effectivity(run(ring_tank(0.15, 0.3, 0.02, request, 6), Stage::modes),
                                                 reference, request, floor, false);
}

// The bundled baffled cylinder at its own request (1e-3, 10 modes): the bulk size caps the mesh far
// below what the request needs, so the rims' grading zone shrinks with the request (2702 P4
// triangles before, 731 now); against the same tank at 1e-8 the request is met and every estimate
// is within a factor 3 of the true error (0.49 measured where the rims' singular part dominates).
TEST(MeridianInternals, RimZoneFollowsTheRequestWhereTheBulkSizeCapsTheMesh) {
  TankProblem p = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/baffled_cylinder.yaml");
  p.modes = 10;
  const TankAnalysis a = run(p, Stage::modes);
  p.mesh.accuracy = 1e-8;
  const TankAnalysis reference = run(p, Stage::modes);
  EXPECT_LT(a.meridian->mesh.triangles.rows(), 1200);
  const double floor = 3 * reference.meridian->estimate.relative_error.maxCoeff();
  test_support::expect_request_and_effectivity(a, reference, 1e-3, floor, true);
}

}  // namespace
}  // namespace sloshfem
