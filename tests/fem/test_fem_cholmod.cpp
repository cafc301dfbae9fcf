// CholmodFactor: solves, the fixed-tail Schur property of the trailing block, refactorisation on
// one pattern, failure modes, CHOLMOD's large blocks (populated mappings) through SuiteSparse's hooks.
#include <SuiteSparse_config.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdint>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

#include "fem/cholmod_factor.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

// 2D five-point Laplacian on an m x m grid plus `shift` I: SPD for shift > 0.
Eigen::SparseMatrix<double> grid_laplacian(int m, double shift) {
  const int n = m * m;
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const int k = i + m * j;
      t.emplace_back(k, k, 4.0 + shift);
      if (i + 1 < m) t.emplace_back(k, k + 1, -1.0), t.emplace_back(k + 1, k, -1.0);
      if (j + 1 < m) t.emplace_back(k, k + m, -1.0), t.emplace_back(k + m, k, -1.0);
    }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

TEST(FemCholmod, SolvesSeveralRightHandSides) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(15, 0.1);
  const CholmodFactor F(A);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  const Eigen::MatrixXd X = F.solve(B);
  EXPECT_EQ(F.size(), A.rows());
  EXPECT_LT((A * X - B).norm() / B.norm(), 1e-13);
  EXPECT_GT(F.factor_nonzeros(), A.nonZeros() / 2.0);
}

TEST(FemCholmod, UpperTriangleAloneGivesTheSameFactor) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(10, 0.5);
  const Eigen::SparseMatrix<double> upper = A.triangularView<Eigen::Upper>();
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
  const Eigen::VectorXd x = CholmodFactor(upper).solve(b);
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-13);
}

TEST(FemCholmod, TrailingBlockIsTheCholeskyFactorOfTheSchurComplement) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(12, 0.01);
  const int n = static_cast<int>(A.rows()), t = 40, r = n - t;
  const CholmodFactor F(A, t);
  const Eigen::MatrixXd L = F.trailing_factor();
  ASSERT_EQ(L.rows(), t);
  ASSERT_EQ(L.cols(), t);
  EXPECT_EQ(Eigen::MatrixXd(L.triangularView<Eigen::StrictlyUpper>()).norm(), 0.0);

  const Eigen::MatrixXd D(A);
  const Eigen::MatrixXd schur = D.bottomRightCorner(t, t) -
                                D.bottomLeftCorner(t, r) * D.topLeftCorner(r, r).llt().solve(D.topRightCorner(r, t));
  EXPECT_LT((L * L.transpose() - schur).norm() / schur.norm(), 1e-13);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
  EXPECT_LT((A * F.solve(b) - b).norm() / b.norm(), 1e-13);
}

TEST(FemCholmod, WholeMatrixAsTailGivesTheDenseCholeskyFactor) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(6, 1.0);
  const CholmodFactor F(A, static_cast<int>(A.rows()));
  const Eigen::MatrixXd L = Eigen::MatrixXd(A).llt().matrixL();
  EXPECT_LT((F.trailing_factor() - L).norm() / L.norm(), 1e-14);
  EXPECT_EQ(CholmodFactor(A).trailing_factor().size(), 0);
}

TEST(FemCholmod, RefactorisationOnTheSamePatternKeepsTheTailAndSolves) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(12, 0.01), B = grid_laplacian(12, 2.5);
  const int n = static_cast<int>(A.rows()), t = 30, r = n - t;
  CholmodFactor F(A, t);
  F.refactorise(B);
  const Eigen::MatrixXd D(B);
  const Eigen::MatrixXd schur = D.bottomRightCorner(t, t) -
                                D.bottomLeftCorner(t, r) * D.topLeftCorner(r, r).llt().solve(D.topRightCorner(r, t));
  const Eigen::MatrixXd L = F.trailing_factor();
  EXPECT_LT((L * L.transpose() - schur).norm() / schur.norm(), 1e-13);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  EXPECT_LT((B * F.solve(b) - b).norm() / b.norm(), 1e-13);
  EXPECT_THROW(F.refactorise(-B), NumericalError);
  EXPECT_THROW(F.refactorise(grid_laplacian(5, 1.0)), NumericalError);
}

TEST(FemCholmod, IndefiniteMatrixThrowsNamingTheColumn) {
  Eigen::SparseMatrix<double> A = grid_laplacian(5, 0.0);
  A.coeffRef(7, 7) = -3.0;
  try {
    const CholmodFactor F(A);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite at column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CholmodFactor(-grid_laplacian(5, 0.0), 3), NumericalError);
}

// The pinned-Neumann factorisation adds its rank-one term through DiagonalShift instead of a
// shifted copy of A: the factor must be the one of the shifted copy, bit for bit, and a shift off
// the pattern must be refused rather than dropped.
TEST(FemCholmod, DiagonalShiftFactorisesTheShiftedMatrix) {
  const Eigen::SparseMatrix<double> A = grid_laplacian(9, 0.0);
  const int n = int(A.rows()), pinned = 17;
  Eigen::VectorXi order(n);
  for (int k = 0; k < n; ++k) order(k) = n - 1 - k;
  Eigen::SparseMatrix<double> shifted = A;
  shifted.coeffRef(pinned, pinned) += 3.5;
  const CholmodFactor F(A, order, DiagonalShift{pinned, 3.5}), G(shifted, order);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
  const Eigen::MatrixXd X = F.solve(B);
  EXPECT_TRUE(X == G.solve(B));
  EXPECT_LE((shifted * X - B).norm(), 1e-10 * B.norm());
  EXPECT_FALSE(X == CholmodFactor(A, order).solve(B));
  Eigen::SparseMatrix<double> hole = shifted;
  hole.coeffRef(pinned, pinned) = 0.0;
  hole.prune(0.0);
  EXPECT_THROW(CholmodFactor(hole, order, DiagonalShift{pinned, 1.0}), NumericalError);
}

// Blocks of 256 MiB and more come from populated mappings (fem/cholmod_factor.cpp) instead of
// malloc, through SuiteSparse's hooks: calloc must still give zeros, realloc keep the contents in
// both directions across the bound, and free release either kind.
TEST(FemCholmod, LargeBlocksAreZeroedKeptOnReallocAndFreed) {
  const std::size_t small = 1000, large = (std::size_t(256) << 20) / sizeof(double) + 1;
  auto* zeros = static_cast<double*>(SuiteSparse_calloc(large, sizeof(double)));
  ASSERT_NE(zeros, nullptr);
  for (std::size_t i = 0; i < large; i += 4096) ASSERT_EQ(zeros[i], 0.0) << i;
  EXPECT_EQ(zeros[large - 1], 0.0);
  EXPECT_EQ(SuiteSparse_free(zeros), nullptr);
  auto* x = static_cast<double*>(SuiteSparse_malloc(small, sizeof(double)));
  ASSERT_NE(x, nullptr);
  for (std::size_t i = 0; i < small; ++i) x[i] = double(i);
  int ok = 0;
  x = static_cast<double*>(SuiteSparse_realloc(large, small, sizeof(double), x, &ok));
  ASSERT_TRUE(ok);
  for (std::size_t i = 0; i < small; ++i) ASSERT_EQ(x[i], double(i)) << i;
  x[large - 1] = 7.0;
  EXPECT_EQ(x[large - 1], 7.0);
  x = static_cast<double*>(SuiteSparse_realloc(small, large, sizeof(double), x, &ok));
  ASSERT_TRUE(ok);
  for (std::size_t i = 0; i < small; ++i) ASSERT_EQ(x[i], double(i)) << i;
  EXPECT_EQ(SuiteSparse_free(x), nullptr);
}

}  // namespace
}  // namespace sloshfem
