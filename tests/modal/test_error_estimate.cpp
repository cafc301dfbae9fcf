// Per-mode eigenvalue error estimates (Richardson against a coarser mesh) and the accuracy-driven
// sizing: the estimates are honest on analytic tanks (estimate / true error in [1/3, 3] for the
// first six distinct modes wherever the true error is above 1e-8), the default accuracy holds, and
// asking for more modes does not change the mesh of the first ones.
// ctest label: slow
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "fem/mesh_sizing.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/pipeline.hpp"
#include "modal/analytic_modes.hpp"
#include "modal/error_estimate.hpp"

namespace sloshfem {
namespace {

TEST(RichardsonEstimate, RecoversTheErrorOfAPowerLaw) {
  // lambda_h = lambda (1 + c h^4): the estimate from h and 2h is exactly c h^4 / (1 + c h^4).
  const Eigen::VectorXd exact = (Eigen::VectorXd(4) << 1.0, 2.0, 2.0, 5.0).finished();
  const Eigen::VectorXd c = (Eigen::VectorXd(4) << 1e-3, 2e-3, 2e-3, 4e-2).finished();
  const double h = 0.1;
  const Eigen::VectorXd fine = exact.array() * (1 + c.array() * std::pow(h, 4));
  const Eigen::VectorXd coarse = exact.array() * (1 + c.array() * std::pow(2 * h, 4));
  const Eigen::VectorXi group = (Eigen::VectorXi(4) << 0, 1, 1, 2).finished();
  const Eigen::VectorXd estimate = richardson_error_estimates(fine, group, coarse, 2.0, 4.0);
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(estimate(n), std::abs(fine(n) - exact(n)) / fine(n), 1e-14);
}

TEST(RichardsonEstimate, ModesCloserThanTheShiftsShareOneEstimate) {
  // Two distinct modes 1e-4 apart that the coarse mesh orders the other way round.
  const Eigen::VectorXd fine = (Eigen::VectorXd(3) << 1.0, 3.0, 3.0003).finished();
  const Eigen::VectorXd coarse = (Eigen::VectorXd(3) << 1.001, 3.0045, 3.0150).finished();
  const Eigen::VectorXi group = (Eigen::VectorXi(3) << 0, 1, 2).finished();
  const Eigen::VectorXd estimate = richardson_error_estimates(fine, group, coarse, 2.0, 4.0);
  EXPECT_NEAR(estimate(0), 1e-3 / 15.0, 1e-15);
  EXPECT_EQ(estimate(1), estimate(2));
  EXPECT_NEAR(estimate(1), (0.5 * (3.0045 + 3.0150) - 3.00015) / 15.0 / 3.00015, 1e-15);
}

TEST(SplitEstimate, RecoversTheEdgesAndTheBulkPartsWhicheverDominates) {
  // lambda_h = lambda (1 + A s + B h^4), s the edges' size, h the bulk's: mode 0 edge-dominated,
  // mode 1 bulk-dominated, mode 2 even. Meshes: fine (s, h), coarse (2.05 s, 2 h), third (1.03 s, 1.97 h).
  const Eigen::VectorXd exact = (Eigen::VectorXd(3) << 1.0, 2.0, 4.0).finished();
  const Eigen::VectorXd A = (Eigen::VectorXd(3) << 2e-3, 1e-6, 1e-4).finished();
  const Eigen::VectorXd B = (Eigen::VectorXd(3) << 1e-3, 5e-1, 2e-2).finished();
  const double s = 0.1, h = 0.1;
  const auto eigenvalues = [&](double edge, double bulk) {
    return Eigen::VectorXd(exact.array() * (1 + A.array() * edge + B.array() * std::pow(bulk, 4)));
  };
  const Eigen::VectorXd fine = eigenvalues(s, h), coarse = eigenvalues(2.05 * s, 2 * h);
  const Eigen::VectorXd third = eigenvalues(1.03 * s, 1.97 * h);
  const Eigen::VectorXi group = (Eigen::VectorXi(3) << 0, 1, 2).finished();
  const Eigen::VectorXd estimate = split_error_estimates(fine, group, coarse, 2.0, 2.05, third, 1.97, 1.03, 1.0, 4.0);
  const Eigen::VectorXd single = richardson_error_estimates(fine, group, coarse, 2.0, 1.0);
  for (int n = 0; n < 3; ++n) EXPECT_NEAR(estimate(n) / (std::abs(fine(n) - exact(n)) / fine(n)), 1.0, 1e-9) << n;
  // The one-order estimate (the rims' order) is loose where the bulk dominates.
  EXPECT_GT(single(1) / (std::abs(fine(1) - exact(1)) / fine(1)), 10.0);
  // A third mesh whose edges are as coarse as the coarse mesh's separates nothing.
  EXPECT_THROW(split_error_estimates(fine, group, coarse, 2.0, 2.05, third, 1.97, 2.0, 1.0, 4.0), std::invalid_argument);
}

TEST(PartnerGroupSpread, MeasuresTheOtherMeshsSplitOfADegenerateGroupAgainstItsShift) {
  // A pair (group 1) and two single modes; the other mesh splits the pair by 2e-4 around a shift of 1e-3.
  const Eigen::VectorXd fine = (Eigen::VectorXd(4) << 1.0, 2.0, 2.0, 3.0).finished();
  const Eigen::VectorXi group = (Eigen::VectorXi(4) << 0, 1, 1, 2).finished();
  const Eigen::VectorXd coarse = (Eigen::VectorXd(5) << 1.001, 2.0009, 2.0011, 3.002, 4.0).finished();
  const Eigen::VectorXd spread = partner_group_spread(fine, group, coarse);
  EXPECT_EQ(spread(0), 0.0);
  EXPECT_NEAR(spread(1), 0.2, 1e-9);
  EXPECT_NEAR(spread(2), 0.2, 1e-9);
  EXPECT_EQ(spread(3), 0.0);
  // Split by more than the shift: beyond the trust limit.
  const Eigen::VectorXd noisy = (Eigen::VectorXd(5) << 1.001, 2.0002, 2.0018, 3.002, 4.0).finished();
  EXPECT_GT(partner_group_spread(fine, group, noisy)(1), kPartnerSpreadLimit);
}

TEST(RevolvedEstimate, AddsTheSectionsPartToTheSectorsPartOfThePartner) {
  // lambda_h = lambda (1 + A h^6 + B d^5.5), h the section's size and d the sectors' angle; the
  // partner has both 1.6 times larger. Given the section's part and the partner's section shift
  // (found on the section alone), the estimate is the whole error, whichever part dominates.
  const Eigen::VectorXd exact = (Eigen::VectorXd(3) << 1.0, 2.0, 2.0).finished();
  const Eigen::VectorXd A = (Eigen::VectorXd(3) << 5e-2, 1e-3, 1e-3).finished();
  const Eigen::VectorXd B = (Eigen::VectorXd(3) << 1e-6, 4e-3, 4e-3).finished();
  const double h = 0.2, d = 0.3, r = 1.6;
  const auto eigenvalues = [&](double section, double sectors) {
    return Eigen::VectorXd(exact.array() * (1 + A.array() * std::pow(section, 6) + B.array() * std::pow(sectors, 5.5)));
  };
  const Eigen::VectorXd fine = eigenvalues(h, d), coarse = eigenvalues(r * h, r * d);
  const Eigen::VectorXd section = (exact.array() * A.array() * std::pow(h, 6) / fine.array()).matrix();
  const Eigen::VectorXd shift = (exact.array() * A.array() * (std::pow(r * h, 6) - std::pow(h, 6)) / fine.array()).matrix();
  const Eigen::VectorXi group = (Eigen::VectorXi(3) << 0, 1, 1).finished();
  const Eigen::VectorXd estimate = revolved_error_estimates(fine, group, coarse, section, shift, r, 5.5);
  for (int n = 0; n < 3; ++n) EXPECT_NEAR(estimate(n) / ((fine(n) - exact(n)) / fine(n)), 1.0, 1e-9) << n;
  EXPECT_THROW(revolved_error_estimates(fine, group, coarse, section.head(2), shift, r, 5.5), std::invalid_argument);
}

TEST(RichardsonEstimate, RejectsTooFewCoarseModes) {
  const Eigen::VectorXd two = Eigen::VectorXd::Ones(2);
  EXPECT_THROW(richardson_error_estimates(two, Eigen::VectorXi::Zero(2), Eigen::VectorXd::Ones(1), 2.0, 4.0),
               std::invalid_argument);
  EXPECT_THROW(richardson_error_estimates(two, Eigen::VectorXi::Zero(2), two, 1.0, 4.0), std::invalid_argument);
}

TankProblem upright_cylinder(double radius, double depth, int modes) {
  TankProblem p;
  p.source_file = "cylinder R=" + std::to_string(radius) + " h=" + std::to_string(depth);
  p.shape.kind = ShapeKind::cylinder;
  p.shape.radius = radius;
  p.shape.length = depth * 1.5;
  p.fill = {false, depth};
  p.mesh.size = 0.0;
  p.mesh.graded = true;
  p.mesh.surface_size = 0.0;
  p.modes = modes;
  return p;
}

TankProblem box_tank(double a, double b, double depth, int modes) {
  TankProblem p = upright_cylinder(1.0, depth, modes);
  p.source_file = "box";
  p.shape.kind = ShapeKind::box;
  p.shape.size = Eigen::Vector3d(a, b, depth * 1.5);
  return p;
}

TankAnalysis modes_of(const TankProblem& problem) {
  TankAnalysis a;
  a.problem = problem;
  a.estimate_errors = true;
  a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(a, Stage::modes);
  return a;
}

// Group means of the computed eigenvalues and the group's largest estimate, first `count` groups.
struct DistinctMode {
  double lambda = 0.0, estimate = 0.0;
};
std::vector<DistinctMode> distinct_modes(const TankAnalysis& a, std::size_t count) {
  std::vector<DistinctMode> out;
  for (Eigen::Index begin = 0; begin < a.modes.lambda.size() && out.size() < count;) {
    Eigen::Index end = begin + 1;
    while (end < a.modes.lambda.size() && a.modes.group(end) == a.modes.group(begin)) ++end;
    out.push_back({a.modes.lambda.segment(begin, end - begin).mean(),
                   a.lambda_error_estimate.segment(begin, end - begin).maxCoeff()});
    begin = end;
  }
  return out;
}

void expect_honest(const std::string& name, const TankAnalysis& a, const std::vector<double>& exact) {
  ASSERT_EQ(a.lambda_error_estimate.size(), a.modes.lambda.size()) << name;
  const std::vector<DistinctMode> computed = distinct_modes(a, exact.size());
  ASSERT_EQ(computed.size(), exact.size()) << name;
  for (std::size_t n = 0; n < exact.size(); ++n) {
    const double error = std::abs(computed[n].lambda - exact[n]) / exact[n];
    std::printf("%s: distinct mode %zu lambda %.10f exact %.10f error %.2e estimate %.2e ratio %.2f\n", name.c_str(),
                n + 1, computed[n].lambda, exact[n], error, computed[n].estimate, computed[n].estimate / error);
    EXPECT_LT(error, kDefaultAccuracy) << name << " distinct mode " << n + 1;
    if (error > 1e-8) {
      EXPECT_GE(computed[n].estimate / error, 1.0 / 3.0) << name << " distinct mode " << n + 1;
      EXPECT_LE(computed[n].estimate / error, 3.0) << name << " distinct mode " << n + 1;
    }
  }
}

// Distinct lambda = (k/R) tanh(k h / R) of the upright cylinder, k the zeros of J_m', ascending.
std::vector<double> cylinder_distinct(double radius, double depth, std::size_t count) {
  std::vector<double> values;
  for (int m = 0; m <= 10; ++m)
    for (int n = 1; n <= 4; ++n) values.push_back(cylinder_lambda(m, n, radius, depth));
  std::sort(values.begin(), values.end());
  values.resize(count);
  return values;
}

class CylinderEffectivity : public ::testing::TestWithParam<double> {};

TEST_P(CylinderEffectivity, EstimateWithinAFactorThreeOfTheTrueError) {
  const double depth = GetParam();
  const TankAnalysis a = modes_of(upright_cylinder(1.0, depth, 10));
  expect_honest("cylinder h/R=" + std::to_string(depth), a, cylinder_distinct(1.0, depth, 6));
}

INSTANTIATE_TEST_SUITE_P(DepthOverRadius, CylinderEffectivity, ::testing::Values(0.5, 1.0, 2.0));

// Curved P3 on the cylinder R = h = 1 at 1e-5 (30k dofs): every trusted estimate within a factor
// three of its mode's true error. The lowest pair's error (-4.7e-8, 200 times below the request) comes
// from the deep, coarse cells, and the second mesh splits that pair by 1.4 times its shift: its
// estimate was 0.25 of the error and trusted. It is now flagged, and the other modes hold.
TEST(P3CylinderEffectivity, EveryTrustedEstimateWithinAFactorThreeOfItsMode) {
  TankProblem p = upright_cylinder(1.0, 1.0, 10);
  p.shape.length = 2.0;
  p.mesh.order = 3;
  p.mesh.accuracy = 1e-5;
  const TankAnalysis a = modes_of(p);
  std::vector<double> exact;
  for (int m = 0; m <= 10; ++m)
    for (int n = 1; n <= 4; ++n) {
      exact.push_back(cylinder_lambda(m, n, 1.0, 1.0));
      if (m > 0) exact.push_back(exact.back());  // the cos / sin pair
    }
  std::sort(exact.begin(), exact.end());
  int trusted = 0;
  for (Eigen::Index n = 0; n < a.modes.lambda.size(); ++n) {
    const double error = std::abs(a.modes.lambda(n) - exact[std::size_t(n)]) / exact[std::size_t(n)];
    const bool mode_trusted = a.lambda_error_trusted[std::size_t(n)];
    std::printf("P3 cylinder mode %ld: error %.2e estimate %.2e%s\n", long(n + 1), error, a.lambda_error_estimate(n),
                mode_trusted ? "" : " (not trusted)");
    EXPECT_LT(error, 1e-5) << "mode " << n + 1;
    if (!mode_trusted || error < 1e-8) continue;
    ++trusted;
    EXPECT_GE(a.lambda_error_estimate(n) / error, 1.0 / 3.0) << "mode " << n + 1;
    EXPECT_LE(a.lambda_error_estimate(n) / error, 3.0) << "mode " << n + 1;
  }
  // The flag is for the modes whose second mesh is out of its asymptotic range, not for all.
  EXPECT_GE(trusted, 6);
  if (trusted < int(a.modes.lambda.size())) {
    EXPECT_NE(a.lambda_error_note.find("degenerate group"), std::string::npos);
  }
}

// Curved P3 on the bundled capsule (R = 1.5, ellipsoidal domes, 60 % full) at 1e-5 (39k dofs), against
// the meridian path at 1e-9: the second mesh's error is 18 to 60 times the first's, not 2^6 = 64 (the
// curved wall's zero-mean offset errs at order 5), and with order 6 the estimates read 0.29 to 0.92
// of the errors. With order 5 (curved_wall_error_order) every estimate is within a factor three.
TEST(P3CapsuleEffectivity, CurvedWallsAreExtrapolatedWithOrderFive) {
  TankProblem p = read_tank_file(std::string(SLOSHFEM_SOURCE_DIR) + "/data/tanks/capsule.yaml");
  p.mesh = MeshOptions{};
  p.mesh.graded = true;
  p.mesh.size = 0.0;
  p.mesh.order = 0;
  p.mesh.accuracy = 1e-9;
  p.modes = 20;
  TankAnalysis reference;
  reference.problem = p;
  reference.problem.method = AnalysisMethod::axisymmetric;
  run_analysis(reference, Stage::modes);
  p.mesh.order = 3;
  p.mesh.accuracy = 1e-5;
  p.modes = 10;
  const TankAnalysis a = modes_of(p);
  EXPECT_DOUBLE_EQ(a.lambda_error_order, 5.0);
  for (Eigen::Index n = 0; n < a.modes.lambda.size() && n < p.modes; ++n) {
    const double exact = reference.modes.lambda(n), error = std::abs(a.modes.lambda(n) - exact) / exact;
    std::printf("P3 capsule mode %ld: error %.2e estimate %.2e\n", long(n + 1), error, a.lambda_error_estimate(n));
    ASSERT_TRUE(a.lambda_error_trusted[std::size_t(n)]) << "mode " << n + 1 << ": " << a.lambda_error_note;
    EXPECT_LT(error, 1e-5) << "mode " << n + 1;
    EXPECT_GE(a.lambda_error_estimate(n) / error, 1.0 / 3.0) << "mode " << n + 1;
    EXPECT_LE(a.lambda_error_estimate(n) / error, 3.0) << "mode " << n + 1;
  }
}

TEST(BoxEffectivity, EstimateWithinAFactorThreeOfTheTrueError) {
  const double a = 1.3, b = 0.7, depth = 0.4;
  std::vector<double> exact;
  for (int i = 0; i <= 8; ++i)
    for (int j = 0; j <= 8; ++j) {
      if (i == 0 && j == 0) continue;
      const double k = std::numbers::pi * std::hypot(i / a, j / b);
      exact.push_back(k * std::tanh(k * depth));
    }
  std::sort(exact.begin(), exact.end());
  exact.resize(6);
  expect_honest("box 1.3 x 0.7 h=0.4", modes_of(box_tank(a, b, depth, 8)), exact);
}

TEST(AccuracySizing, MoreModesDoNotRefineTheMesh) {
  TankAnalysis few, many;
  few.problem = upright_cylinder(1.0, 1.0, 4);
  many.problem = upright_cylinder(1.0, 1.0, 24);
  few.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(few, Stage::mesh);
  many.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(many, Stage::mesh);
  EXPECT_EQ(few.mesh.tetrahedra.rows(), many.mesh.tetrahedra.rows());
  EXPECT_EQ(few.mesh.vertices, many.mesh.vertices);
}

TEST(AccuracySizing, TighterAccuracyGivesAFinerMesh) {
  TankAnalysis loose, tight;
  loose.problem = upright_cylinder(1.0, 1.0, 6);
  tight.problem = upright_cylinder(1.0, 1.0, 6);
  loose.problem.mesh.accuracy = 1e-3;
  tight.problem.mesh.accuracy = 1e-4;
  loose.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(loose, Stage::mesh);
  tight.problem.method = AnalysisMethod::three_d;  // the 3-D engine
  run_analysis(tight, Stage::mesh);
  EXPECT_LT(tight.mesh_summary.surface_size, 0.6 * loose.mesh_summary.surface_size);
  EXPECT_GT(tight.mesh.tetrahedra.rows(), loose.mesh.tetrahedra.rows());
}

TEST(MeshEstimate, PredictsTheMeshWithinAThird) {
  for (const double accuracy : {1e-3, 1e-4}) {
    TankAnalysis a;
    a.problem = upright_cylinder(1.0, 1.0, 6);
    a.problem.mesh.accuracy = accuracy;
    a.problem.method = AnalysisMethod::three_d;  // the 3-D engine
    run_analysis(a, Stage::fe);
    MeshingOptions options;
    options.size = a.problem.mesh.size;
    options.graded_modes = kAccuracyModes;
    options.accuracy = accuracy;
    const MeshEstimate e = estimate_mesh(*a.geometry, a.plane, true, options, 2);
    const double tets = double(a.mesh.tetrahedra.rows()), dofs = double(a.space.nodes.rows());
    const double surface = double(a.space.surface_nodes.size());
    std::printf("accuracy %g: tets %.0f (estimate %.0f), dofs %.0f (%.0f), n_G %.0f (%.0f)\n", accuracy, tets,
                e.tetrahedra, dofs, e.dofs, surface, e.surface_dofs);
    EXPECT_NEAR(e.tetrahedra / tets, 1.0, 0.34);
    EXPECT_NEAR(e.dofs / dofs, 1.0, 0.34);
    EXPECT_NEAR(e.surface_dofs / surface, 1.0, 0.34);
  }
}

}  // namespace
}  // namespace sloshfem
