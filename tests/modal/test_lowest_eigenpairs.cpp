// The partial dense symmetric eigensolver of the meridian surface problems against Eigen's full one.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "modal/lowest_eigenpairs.hpp"

namespace sloshfem {
namespace {

// A symmetric matrix with a spread spectrum, like the reduced surface problems.
Eigen::MatrixXd spread_symmetric(int n) {
  std::srand(7);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd a = x * x.transpose();
  a.diagonal().array() += Eigen::ArrayXd::LinSpaced(n, 0.0, 50.0 * n);
  return a;
}

TEST(LowestEigenpairs, MatchTheFullSolverOnTheLowestAndFixTheSign) {
  const int n = 120, count = 17;
  const Eigen::MatrixXd a = spread_symmetric(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> full(a);
  Eigen::MatrixXd lower = a.triangularView<Eigen::Lower>();  // the upper triangle is not read
  const DenseEigenpairs p = lowest_eigenpairs(lower, count);
  ASSERT_EQ(p.values.size(), count);
  ASSERT_EQ(p.vectors.rows(), n);
  ASSERT_EQ(p.vectors.cols(), count);
  const double scale = full.eigenvalues().cwiseAbs().maxCoeff();
  for (int j = 0; j < count; ++j) {
    EXPECT_NEAR(p.values[j], full.eigenvalues()[j], 1e-13 * scale) << j;
    EXPECT_NEAR(std::abs(p.vectors.col(j).dot(full.eigenvectors().col(j))), 1.0, 1e-10) << j;
    EXPECT_LT((a * p.vectors.col(j) - p.values[j] * p.vectors.col(j)).norm(), 1e-12 * scale) << j;
    Eigen::Index largest = 0;
    p.vectors.col(j).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(p.vectors(largest, j), 0.0) << j;
  }
  EXPECT_LT((p.vectors.transpose() * p.vectors - Eigen::MatrixXd::Identity(count, count)).norm(), 1e-12);
}

TEST(LowestEigenpairs, ValuesOnlyAndClampedCounts) {
  const int n = 40;
  const Eigen::MatrixXd a = spread_symmetric(n);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> full(a, Eigen::EigenvaluesOnly);
  Eigen::MatrixXd copy = a;
  const DenseEigenpairs all = lowest_eigenpairs(copy, n + 5, false);
  ASSERT_EQ(all.values.size(), n);
  EXPECT_EQ(all.vectors.size(), 0);
  EXPECT_LT((all.values - full.eigenvalues()).norm(), 1e-12 * full.eigenvalues().norm());
  copy = a;
  const DenseEigenpairs none = lowest_eigenpairs(copy, 0);
  EXPECT_EQ(none.values.size(), 0);
  EXPECT_EQ(none.vectors.cols(), 0);
}

}  // namespace
}  // namespace sloshfem
