// Higher-order meridian elements, corner grading and the order-raised error estimate (issue 26):
// the Lagrange tables reproduce polynomials; P3 and P4 converge at their order on the cylinder;
// the contact corner of a sphere filled above its equator and the shoulder of a cone are found
// with their angles; on that sphere the estimates are within a factor 3 of the true errors and
// the request is met (the Richardson estimate of three nested P2 meshes gave 0.29 to 0.70 of the
// true error there, and 1.5e-5 for a request of 1e-6); orders on the command line and in tank
// files.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "coupling/axisymmetric_coupling.hpp"
#include "fem/errors.hpp"
#include "fem/reference_tables.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/formats/tank_file.hpp"
#include "modal/analytic_modes.hpp"
#include "tests/cli_harness.hpp"
#include "tests/meridian_effectivity.hpp"
#include "tests/temp_dir.hpp"

namespace sloshfem {
namespace {

TankAnalysis modes_of(TankProblem p) {
  TankAnalysis a;
  p.method = AnalysisMethod::axisymmetric;
  p.source_file = "test";
  a.problem = p;
  a.picture_mesh = false;
  run_analysis(a, Stage::modes);
  return a;
}

TankProblem sphere(double fill, int order, double accuracy, int modes) {
  TankProblem p;
  p.shape.kind = ShapeKind::sphere;
  p.shape.radius = 1.0;
  p.fill = {false, fill};
  p.mesh = MeshOptions{0.0, order, true, true, 0.0, accuracy};
  p.modes = modes;
  return p;
}


// Every basis of order 1..6 sums to one, interpolates u^a v^b of degree <= p exactly (values,
// gradients and Hessians) at a point inside the triangle, and is nodal.
TEST(MeridianOrders, LagrangeTablesReproducePolynomials) {
  const Eigen::Vector2d x(0.23, 0.41);
  for (int p = 1; p <= kMaxTriangleOrder; ++p) {
    const Eigen::MatrixX2d nodes = lagrange_triangle_points(p);
    ASSERT_EQ(nodes.rows(), triangle_node_count(p));
    Eigen::VectorXd N;
    Eigen::MatrixXd dN, d2N;
    lagrange_triangle_basis(p, x, N, dN, &d2N);
    EXPECT_NEAR(N.sum(), 1.0, 1e-12) << "p = " << p;
    for (int a = 0; a <= p; ++a)
      for (int b = 0; a + b <= p; ++b) {
        Eigen::VectorXd f(nodes.rows());
        for (Eigen::Index i = 0; i < nodes.rows(); ++i) f[i] = std::pow(nodes(i, 0), a) * std::pow(nodes(i, 1), b);
        const double u = x.x(), v = x.y();
        EXPECT_NEAR(N.dot(f), std::pow(u, a) * std::pow(v, b), 1e-11) << "p = " << p << ", u^" << a << " v^" << b;
        EXPECT_NEAR(dN.col(0).dot(f), a ? a * std::pow(u, a - 1) * std::pow(v, b) : 0.0, 1e-9);
        EXPECT_NEAR(d2N.col(1).dot(f), a && b ? a * b * std::pow(u, a - 1) * std::pow(v, b - 1) : 0.0, 1e-8);
      }
    Eigen::VectorXd Ni;
    lagrange_triangle_basis(p, nodes.row(nodes.rows() - 1).transpose(), Ni, dN);
    EXPECT_NEAR(Ni[nodes.rows() - 1], 1.0, 1e-12) << "p = " << p;
    EXPECT_NEAR(Ni.cwiseAbs().sum(), 1.0, 1e-11) << "p = " << p;
  }
}

// The upright cylinder R = 1, depth 1, on two uniform sections (edges h and h / 2 below the
// default bulk size, so the explicit sizes set the mesh: 0.1 for P3, 0.16 for P4): the first
// m = 0, 1, 2 eigenvalues converge like h^(2p) against k tanh(k h) (observed order at least
// 2p - 1 between the two sections, which are not nested; measured 5.7 to 6.1 for P3, about 8 for
// P4), wherever the coarser error is above 1e-10 (P4's m = 1 error is at round-off already).
TEST(MeridianOrders, P3AndP4ConvergeAtTheirOrder) {
  for (int order : {3, 4}) {
    double error[2][3];
    for (int level = 0; level < 2; ++level) {
      TankProblem p;
      p.shape.kind = ShapeKind::cylinder;
      p.shape.radius = 1.0;
      p.shape.length = 3.0;
      p.fill = {false, 1.0};
      const double h = (order == 3 ? 0.1 : 0.16) / (1 << level);
      p.mesh = MeshOptions{h, order, true, true, h, 0.1};
      p.modes = 6;
      const TankAnalysis a = modes_of(p);
      ASSERT_EQ(a.meridian->mesh.order, order);
      for (int m = 0; m < 3; ++m) {
        const double lambda = test_support::family(a.meridian->modes, m, 0);
        error[level][m] = std::abs(lambda / cylinder_lambda(m, 1, 1.0, 1.0) - 1.0);
      }
    }
    for (int m = 0; m < 3; ++m) {
      if (error[0][m] < 1e-10) continue;
      const double observed = std::log2(error[0][m] / error[1][m]);
      EXPECT_GT(observed, 2 * order - 1) << "P" << order << ", m = " << m << ": " << error[0][m] << " -> " << error[1][m];
      EXPECT_LT(error[1][m], 1e-9) << "P" << order << ", m = " << m;
    }
  }
}

// The corners of the section: the contact of Gamma0 with a sphere filled to 1.75 R meets the wall
// at 90 + asin(0.75) degrees; the shoulder of the bundled conical bulkhead (cone of slope 0.6 to
// a vertical barrel) at 180 - atan2(1, 0.6) degrees; a half-full sphere and the cylinder have none.
TEST(MeridianOrders, SingularCornersAreFoundWithTheirAngles) {
  const TankAnalysis high = modes_of(sphere(1.75, 2, 1e-4, 6));
  ASSERT_EQ(high.meridian->mesh.corners.size(), 1u);
  const MeridianCorner& c = high.meridian->mesh.corners[0];
  EXPECT_EQ(c.kind, "contact");
  EXPECT_NEAR(c.angle, M_PI / 2 + std::asin(0.75), 1e-6);
  EXPECT_NEAR(c.exponent, M_PI / c.angle, 1e-12);
  EXPECT_TRUE(modes_of(sphere(1.0, 2, 1e-4, 6)).meridian->mesh.corners.empty());
  TankProblem cone = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/conical_bulkhead.yaml");
  cone.modes = 6;
  const TankAnalysis shoulder = modes_of(cone);
  bool found = false;
  for (const MeridianCorner& k : shoulder.meridian->mesh.corners)
    if (k.kind == "wall" && std::abs(k.point.y() - shoulder.meridian->mesh.nodes.col(1).minCoeff() - 0.6) < 1e-9) {
      found = true;
      EXPECT_NEAR(k.angle, M_PI - std::atan2(1.0, 0.6), 1e-5);
    }
  EXPECT_TRUE(found) << "the aft shoulder of data/tanks/conical_bulkhead.yaml";
}

// Sphere R = 1 filled to 1.75 R (contact corner of 138.6 degrees, potential like rho^1.30), 12
// modes: at requests 1e-4, 1e-6 and 1e-7 every true error (against P4 at 1e-9) is within the
// request and every estimate within a factor 3 of it (1e-8 and 1e-9 with 40 modes:
// benchmarks/meridian_convergence.cpp). Before the change (P2 and the Richardson estimate of three
// nested meshes), 20 modes at 1e-6: true errors up to 6.2e-6, estimates 0.29 to 0.55 of them.
TEST(MeridianOrders, EffectivityOnASphereFilledAboveTheEquator) {
  const TankAnalysis reference = modes_of(sphere(1.75, 4, 1e-9, 16));
  for (double request : {1e-4, 1e-6, 1e-7}) {
    test_support::expect_request_and_effectivity(modes_of(sphere(1.75, 0, request, 12)), reference, request, 1e-11,
                                                 false);
  }
}

// The Stokes-Zhukovsky m = 1 problems solved with the m = 1 factor of the eigen-solve (shifted by
// sigma B on Gamma0, undone through the Schur complement on Gamma0) give what a factorisation of
// a_1 itself gives, on the P4 section and on the P5 one of the estimate, about an off-axis point.
TEST(MeridianOrders, StokesZhukovskyFromTheEigenSolveFactorMatchesItsOwnFactorisation) {
  const TankAnalysis a = modes_of(sphere(1.75, 4, 1e-5, 10));
  const MeridianAnalysis& m = *a.meridian;
  const Eigen::Vector3d xi = m.mesh.frame.point(0.3, 0.0, 0.2);
  for (const auto& [mesh, modes] : {std::pair{&m.mesh, &m.modes}, std::pair{&m.estimate.raised, &m.estimate.raised_modes}}) {
    ASSERT_EQ(modes->m1_solutions.cols(), 3);
    const MeridianStokesZhukovsky shared = meridian_stokes_zhukovsky(*mesh, 1000.0, xi, &modes->m1_solutions);
    const MeridianStokesZhukovsky own = meridian_stokes_zhukovsky(*mesh, 1000.0, xi);
    EXPECT_LT((shared.b - own.b).cwiseAbs().maxCoeff(), 1e-10 * own.b.cwiseAbs().maxCoeff());
    EXPECT_NEAR(shared.energy, own.energy, 1e-11 * own.energy);
    EXPECT_NEAR(shared.surface_psi_energy, own.surface_psi_energy, 1e-11 * own.surface_psi_energy);
    EXPECT_LT((shared.sz.liquid_inertia - own.sz.liquid_inertia).norm(), 1e-11 * own.sz.liquid_inertia.norm());
    EXPECT_LT(shared.sz.residuals.alpha_deviation, 1e-10);
  }
}

// mesh.order: auto, 2, 3 and 4 run on the meridian path (auto resolved in results.json); order 3
// on a tank that takes the 3-D path is refused with exit code 2 naming the field.
TEST(MeridianOrders, OrdersFromTheTankFileAndTheCommandLine) {
  const test_support::TempDir tmp("sloshfem_orders");
  const std::string cylinder = "tank: {shape: cylinder, radius: 1.0, length: 2.0}\nfill: {height: 1.0}\n"
                               "liquid: {density: 1000.0}\ngravity: [0, 0, -9.81]\n";
  for (const std::string order : {"auto", "2", "3", "4"}) {
    const std::string tank = tmp.write("c" + order + ".yaml", cylinder + "mesh: {order: " + order + "}\n");
    ASSERT_EQ(test_support::run_sloshfem({"modes", tank, "--quiet", "--out", tmp.file("o" + order)}, tmp).code, 0)
        << order;
    const nlohmann::json r = nlohmann::json::parse(test_support::slurp(tmp.file("o" + order) + "/results.json"));
    EXPECT_EQ(r.at("meridian").at("order_chosen"), order == "auto" ? "auto" : "mesh.order");
    if (order != "auto") {
      EXPECT_EQ(r.at("meridian").at("order"), std::stoi(order));
    }
    EXPECT_EQ(r.at("meridian").at("error_estimate").at("order"), r.at("meridian").at("order").get<int>() + 1);
    for (const auto& mode : r.at("modes")) EXPECT_TRUE(mode.at("error_estimate_trusted").get<bool>());
  }
  const std::string box = tmp.write("box.yaml", "tank: {shape: box, size: [1, 1, 1]}\nfill: {height: 0.5}\n"
                                                "liquid: {density: 1000.0}\nmesh: {order: 4}\n");
  const test_support::CliOutcome refused = test_support::run_sloshfem({"mesh", box, "--quiet", "--out", tmp.file("b")}, tmp);
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("mesh.order: 4 runs on the meridian path only"), std::string::npos) << refused.err;
}

}  // namespace
}  // namespace sloshfem
