// Free-surface Schur complement S, the Neumann-to-Dirichlet operator W (Proposition 3) and the
// classical sloshing eigenvalues of a box and an upright cylinder (docs/validation.md).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/fe_space.hpp"
#include "fem/neumann.hpp"
#include "fem/schur.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = std::numbers::pi;

// A_GG - A_GI A_II^-1 A_IG with dense algebra.
Eigen::MatrixXd naive_schur(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& G) {
  const Eigen::MatrixXd D(A);
  std::vector<char> on_surface(D.rows(), 0);
  for (Eigen::Index k = 0; k < G.size(); ++k) on_surface[G(k)] = 1;
  std::vector<int> interior;
  for (int i = 0; i < D.rows(); ++i)
    if (!on_surface[i]) interior.push_back(i);
  const Eigen::VectorXi I = Eigen::Map<Eigen::VectorXi>(interior.data(), static_cast<Eigen::Index>(interior.size()));
  const Eigen::MatrixXd AII = D(I, I), AIG = D(I, G);
  return D(G, G) - AIG.transpose() * AII.llt().solve(AIG);
}

// Sloshing eigenvalues S z = lambda M_GG z (sloshing-classique), ascending; lambda_0 = 0.
Eigen::VectorXd sloshing_eigenvalues(const Eigen::MatrixXd& S, const Eigen::SparseMatrix<double>& MGG) {
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::MatrixXd(MGG));
  return eig.eigenvalues();
}

struct Case {
  std::string name;
  FeSpace space;
};

std::vector<Case> cases() {
  static const test::ExactCylinder cylinder(1.0, 2.0);
  std::vector<Case> c;
  c.push_back({"box P1", build_fe_space(test::box_mesh(1.0, 0.8, 0.5, 3, 3, 3), 1, nullptr)});
  c.push_back({"box P2", build_fe_space(test::box_mesh(1.0, 0.8, 0.5, 2, 2, 2), 2, nullptr)});
  c.push_back({"curved cylinder P2", build_fe_space(test::cylinder_mesh(1.0, 0.7, 2, 2), 2, &cylinder)});
  return c;
}

TEST(FemSchur, MatchesTheDenseSchurComplementAndSatisfiesProposition3) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Eigen::SparseMatrix<double> A = stiffness_matrix(c.space);
    const Eigen::MatrixXd S = free_surface_schur(A, c.space.surface_nodes);
    const Eigen::MatrixXd reference = naive_schur(A, c.space.surface_nodes);
    EXPECT_LT((S - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_EQ((S - S.transpose()).norm(), 0.0);
    EXPECT_LT((S * Eigen::VectorXd::Ones(S.rows())).cwiseAbs().maxCoeff(), 1e-12 * S.cwiseAbs().maxCoeff());
    const Proposition3Check check = check_proposition3(S);
    EXPECT_TRUE(check.holds()) << "asymmetry " << check.asymmetry << " lambda0 " << check.smallest_eigenvalue
                               << " lambda1 " << check.second_eigenvalue << " defect " << check.null_vector_defect;
  }
}

TEST(FemSchur, NeumannToDirichletIsPsiOnGamma0) {
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.name);
    const Eigen::SparseMatrix<double> A = stiffness_matrix(c.space);
    const NeumannSolver solver(c.space, A);
    const Eigen::MatrixXd S = solver.free_surface_schur();
    EXPECT_LT((S - free_surface_schur(A, c.space.surface_nodes)).norm(), 1e-12 * S.norm());
    const NeumannToDirichlet W(S, solver.surface_mass());
    const Eigen::SparseMatrix<double>& M = solver.surface_mass();
    const Eigen::Index nG = c.space.surface_nodes.size();

    Eigen::MatrixXd eta(nG, 2);
    for (Eigen::Index k = 0; k < nG; ++k) {
      const Eigen::Vector3d x = c.space.nodes.row(c.space.surface_nodes(k));
      eta(k, 0) = x(0) - 0.3 * x(1) * x(1);
      eta(k, 1) = std::sin(2.0 * x(1)) + x(0) * x(1);
    }
    const Eigen::VectorXd m = M * Eigen::VectorXd::Ones(nG);
    for (int j = 0; j < 2; ++j) eta.col(j).array() -= m.dot(eta.col(j)) / m.sum();

    // W eta from S (def-W) equals the trace of the full Neumann solve psi[eta] (pb-psi, jauge-psi).
    const Eigen::MatrixXd zeta = W.apply(eta);
    const Eigen::MatrixXd psi = solver.solve_psi(eta);
    const Eigen::MatrixXd trace = psi(c.space.surface_nodes, Eigen::all);
    EXPECT_LT((zeta - trace).cwiseAbs().maxCoeff() / trace.cwiseAbs().maxCoeff(), 1e-10);
    // W-is-positive: (eta, W eta) = int grad psi . grad psi.
    const double energy = eta.col(0).dot(M * zeta.col(0));
    EXPECT_NEAR(energy, psi.col(0).dot(A * psi.col(0)), 1e-12 * energy);

    const Eigen::MatrixXd Wd = W.dense();
    EXPECT_LT((Wd * eta - zeta).norm(), 1e-12 * zeta.norm());
    EXPECT_LT((Wd * Eigen::VectorXd::Ones(nG)).norm(), 1e-12 * Wd.norm());
    const Proposition3Check check = check_proposition3(W.energy_matrix());
    EXPECT_TRUE(check.holds()) << "asymmetry " << check.asymmetry << " lambda0 " << check.smallest_eigenvalue
                               << " lambda1 " << check.second_eigenvalue << " defect " << check.null_vector_defect;

    Eigen::VectorXd biased = eta.col(0);
    biased.array() += 1.0;
    EXPECT_THROW(W.apply(biased), NumericalError);
  }
}

TEST(FemSchur, BoxSloshingEigenvalueMatchesTheory) {
  // Box a x b, depth c: lambda = k tanh(k c), smallest k = pi / max(a, b) (docs/validation.md).
  const double a = 1.0, b = 0.6, c = 0.5, k = kPi / a, exact = k * std::tanh(k * c);
  const FeSpace space = build_fe_space(test::box_mesh(a, b, c, 6, 3, 3), 2, nullptr);
  const Eigen::MatrixXd S = free_surface_schur(stiffness_matrix(space), space.surface_nodes);
  const Eigen::VectorXd lambda = sloshing_eigenvalues(S, free_surface_mass_restricted(space));
  EXPECT_NEAR(lambda(0), 0.0, 1e-10);
  const double error = std::abs(lambda(1) - exact) / exact;
  std::printf("box %gx%gx%g P2 6x3x3: lambda1 = %.10f, exact %.10f, rel. error %.2e\n", a, b, c, lambda(1), exact, error);
  EXPECT_LT(error, 1e-3);
  // The next modes (0, 1), (1, 1), (2, 0): k = pi sqrt((i / a)^2 + (j / b)^2), sorted.
  std::vector<double> higher;
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{1, 1}, std::pair{2, 0}}) {
    const double kij = kPi * std::hypot(i / a, j / b);
    higher.push_back(kij * std::tanh(kij * c));
  }
  std::sort(higher.begin(), higher.end());
  for (int n = 0; n < 3; ++n) EXPECT_LT(std::abs(lambda(n + 2) - higher[n]) / higher[n], 2e-2) << "mode " << n + 2;
}

TEST(FemSchur, CurvedCylinderSloshingConvergesAtFourthOrder) {
  // Upright cylinder R, depth h: lambda = (k / R) tanh(k h / R), k = 1.841184 (docs/validation.md).
  const double R = 1.0, h = 1.0, k = 1.841184, exact = k / R * std::tanh(k * h / R);
  double errors[2][2];
  for (int level = 0; level < 2; ++level) {
    const int n = 3 + 2 * level;
    const test::ExactCylinder cylinder(R, 2.0 * h);
    const LiquidMesh mesh = test::cylinder_mesh(R, h, n, n);
    for (int curved = 0; curved < 2; ++curved) {
      const FeSpace space = build_fe_space(mesh, 2, curved ? &cylinder : nullptr);
      const Eigen::MatrixXd S = free_surface_schur(stiffness_matrix(space), space.surface_nodes);
      const Eigen::VectorXd lambda = sloshing_eigenvalues(S, free_surface_mass_restricted(space));
      errors[level][curved] = std::abs(lambda(1) - exact) / exact;
      std::printf("cylinder P2 %s %d rings: lambda1,2 = %.8f %.8f, exact %.8f, rel. error %.2e\n",
                  curved ? "curved  " : "straight", n, lambda(1), lambda(2), exact, errors[level][curved]);
      // The m = 1 pair is degenerate up to the mesh's lack of rotational symmetry.
      EXPECT_LT(std::abs(lambda(2) - lambda(1)) / exact, 1e-3);
    }
  }
  const double h_ratio = std::log(5.0 / 3.0);
  EXPECT_GT(std::log(errors[0][1] / errors[1][1]) / h_ratio, 3.5);
  EXPECT_LT(errors[1][1], 0.05 * errors[1][0]);
  EXPECT_LT(errors[1][1], 2e-4);
}

TEST(FemSchur, TimingsOnTheLargestTestMesh) {
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const LiquidMesh mesh = test::box_mesh(1.0, 1.0, 0.6, 12, 12, 7);
  auto t0 = Clock::now();
  const FeSpace space = build_fe_space(mesh, 2, nullptr);
  const double t_space = seconds(t0);
  t0 = Clock::now();
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  const Eigen::SparseMatrix<double> MGG = free_surface_mass_restricted(space);
  const double t_assembly = seconds(t0);
  t0 = Clock::now();
  const NeumannSolver solver(space, A);
  const double t_factor = seconds(t0);
  t0 = Clock::now();
  const Eigen::MatrixXd S = solver.free_surface_schur();
  const double t_schur = seconds(t0);
  std::printf("box 12x12x7 P2: %ld nodes, n_G = %ld, nnz(A) = %ld, nnz(L) = %.3g; space %.3f s, assembly %.3f s, "
              "factorisation %.3f s, S = L_GG L_GG^T %.3f s\n",
              static_cast<long>(space.nodes.rows()), static_cast<long>(S.rows()), static_cast<long>(A.nonZeros()),
              solver.factor().factor().factor_nonzeros(), t_space, t_assembly, t_factor, t_schur);
  EXPECT_LT((S * Eigen::VectorXd::Ones(S.rows())).cwiseAbs().maxCoeff(), 1e-11 * S.cwiseAbs().maxCoeff());
  EXPECT_EQ(MGG.rows(), S.rows());
}

}  // namespace
}  // namespace sloshfem
