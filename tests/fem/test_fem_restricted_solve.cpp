// RestrictedSolver: solutions on a subset of the unknowns from the supernodal factor, against
// CHOLMOD's full solve, and independence of the thread count.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <stdexcept>
#include <vector>

#include "fem/cholmod_factor.hpp"
#include "fem/restricted_solve.hpp"

namespace sloshfem {
namespace {

// Seven-point Laplacian on an m^3 grid plus shift I (SPD), numbered x fastest, z slowest.
Eigen::SparseMatrix<double> grid_laplacian_3d(int m, double shift) {
  const int n = m * m * m;
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [m](int i, int j, int k) { return i + m * (j + m * k); };
  for (int k = 0; k < m; ++k)
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const int p = id(i, j, k);
        t.emplace_back(p, p, 6.0 + shift);
        if (i + 1 < m) t.emplace_back(p, id(i + 1, j, k), -1.0), t.emplace_back(id(i + 1, j, k), p, -1.0);
        if (j + 1 < m) t.emplace_back(p, id(i, j + 1, k), -1.0), t.emplace_back(id(i, j + 1, k), p, -1.0);
        if (k + 1 < m) t.emplace_back(p, id(i, j, k + 1), -1.0), t.emplace_back(id(i, j, k + 1), p, -1.0);
      }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

// The top face z = m - 1, like Gamma0 of a box.
Eigen::VectorXi top_face(int m) {
  Eigen::VectorXi face(m * m);
  for (int p = 0; p < m * m; ++p) face(p) = p + m * m * (m - 1);
  return face;
}

Eigen::MatrixXd full_solution_on(const CholmodFactor& factor, const Eigen::VectorXi& unknowns, const Eigen::MatrixXd& B) {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(factor.size(), B.cols());
  for (Eigen::Index i = 0; i < unknowns.size(); ++i) rhs.row(unknowns(i)) = B.row(i);
  const Eigen::MatrixXd X = factor.solve(rhs);
  Eigen::MatrixXd on(unknowns.size(), B.cols());
  for (Eigen::Index i = 0; i < unknowns.size(); ++i) on.row(i) = X.row(unknowns(i));
  return on;
}

TEST(FemRestrictedSolve, MatchesTheFullSolveOnTheUnknowns) {
  const int m = 18;
  const Eigen::SparseMatrix<double> A = grid_laplacian_3d(m, 0.05);
  const CholmodFactor factor(A);
  const Eigen::VectorXi face = top_face(m);
  const RestrictedSolver solver(factor, face, 2);
  EXPECT_GE(solver.parts(), 2);
  EXPECT_GT(solver.visited_fraction(), 0.0);
  EXPECT_LT(solver.visited_fraction(), 1.0);
  for (const int k : {1, 3, 8}) {
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(face.size(), k);
    const Eigen::MatrixXd expected = full_solution_on(factor, face, B);
    const Eigen::MatrixXd X = solver.solve(B);
    ASSERT_EQ(X.rows(), face.size());
    ASSERT_EQ(X.cols(), k);
    EXPECT_LT((X - expected).norm() / expected.norm(), 1e-13) << k << " right-hand sides";
  }
}

TEST(FemRestrictedSolve, ThreadCountDoesNotChangeABit) {
  const int m = 18;
  const Eigen::SparseMatrix<double> A = grid_laplacian_3d(m, 0.05);
  const CholmodFactor factor(A);
  const Eigen::VectorXi face = top_face(m);
  const RestrictedSolver one(factor, face, 1), two(factor, face, 2);
  ASSERT_GE(two.parts(), 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(face.size(), 8);
  EXPECT_EQ((one.solve(B) - two.solve(B)).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((two.solve(B) - two.solve(B)).cwiseAbs().maxCoeff(), 0.0);
}

TEST(FemRestrictedSolve, OneUnknownVisitsOnlyItsPathToTheRoot) {
  const int m = 14;
  const Eigen::SparseMatrix<double> A = grid_laplacian_3d(m, 0.2);
  const CholmodFactor factor(A);
  const Eigen::VectorXi corner = Eigen::VectorXi::Constant(1, 0);
  const RestrictedSolver solver(factor, corner);
  EXPECT_LT(solver.visited_fraction(), 0.5);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Constant(1, 1, 2.0);
  EXPECT_NEAR(solver.solve(B)(0, 0), full_solution_on(factor, corner, B)(0, 0), 1e-14);
}

TEST(FemRestrictedSolve, RejectsUnknownsOutsideTheMatrixAndMisshapedLoads) {
  const Eigen::SparseMatrix<double> A = grid_laplacian_3d(6, 0.5);
  const CholmodFactor factor(A);
  EXPECT_THROW(RestrictedSolver(factor, Eigen::VectorXi::Constant(1, int(A.rows()))), std::invalid_argument);
  EXPECT_THROW(RestrictedSolver(factor, Eigen::VectorXi::Constant(2, 3)), std::invalid_argument);
  const RestrictedSolver solver(factor, top_face(6));
  EXPECT_THROW(solver.solve(Eigen::MatrixXd::Zero(5, 1)), std::invalid_argument);
  EXPECT_EQ(solver.solve(Eigen::MatrixXd::Zero(36, 0)).cols(), 0);
}

}  // namespace
}  // namespace sloshfem
