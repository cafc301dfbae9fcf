// vertex_graph_ordering: a permutation in which every mid-edge node follows its earlier vertex,
// as good as CHOLMOD's own ordering of the P2 graph, and a factor that solves the same problems.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/cholmod_factor.hpp"
#include "fem/fe_space.hpp"
#include "fem/neumann.hpp"
#include "fem/ordering.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

constexpr int kEdgeVertices[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

TEST(FemOrdering, MidEdgeNodesFollowTheirEarlierVertex) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.6, 6, 5, 4), 2, nullptr);
  const Eigen::VectorXi perm = vertex_graph_ordering(space);
  const Eigen::Index n = space.nodes.rows();
  ASSERT_EQ(perm.size(), n);
  std::vector<int> position(n, -1);
  for (Eigen::Index k = 0; k < n; ++k) {
    ASSERT_GE(perm(k), 0);
    ASSERT_LT(perm(k), n);
    ASSERT_EQ(position[perm(k)], -1) << "node " << perm(k) << " appears twice";
    position[perm(k)] = int(k);
  }
  const int vertices = space.elements.rightCols(6).minCoeff();
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t)
    for (int e = 0; e < 6; ++e) {
      const int a = position[space.elements(t, kEdgeVertices[e][0])];
      const int b = position[space.elements(t, kEdgeVertices[e][1])];
      const int node = position[space.elements(t, 4 + e)];
      EXPECT_GT(node, std::min(a, b));
      // No vertex lies between the earlier vertex and its mid-edge nodes.
      for (int k = std::min(a, b) + 1; k < node; ++k) EXPECT_GE(perm(k), vertices);
    }
}

TEST(FemOrdering, FactorIsAsSparseAsCholmodsOwnAndSolvesTheSameProblem) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 1.0, 1.0, 8, 8, 8), 2, nullptr);
  Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 1e-2;  // SPD
  const CholmodFactor own(A);
  const CholmodFactor given(A, vertex_graph_ordering(space));
  // 1.01 on a 75k-dof curved cylinder (fem/neumann.cpp); the structured box is harder for the
  // expanded ordering, so a margin.
  EXPECT_LT(given.factor_nonzeros(), 1.3 * own.factor_nonzeros());
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 2);
  const Eigen::MatrixXd X = given.solve(B);
  EXPECT_LT((A * X - B).norm() / B.norm(), 1e-12);
  EXPECT_LT((X - own.solve(B)).norm() / X.norm(), 1e-12);
}

TEST(FemOrdering, RejectsAnOrderThatIsNotAPermutation) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 1.0, 1.0, 2, 2, 2), 2, nullptr);
  Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 1.0;
  Eigen::VectorXi perm = vertex_graph_ordering(space);
  perm(1) = perm(0);
  EXPECT_THROW(CholmodFactor(A, perm), std::invalid_argument);
  EXPECT_THROW(CholmodFactor(A, perm.head(3)), std::invalid_argument);
}

// METIS's random generator is process-wide: the error estimate's coarse solve ordering at the same
// time as the fine one interleaved their draws, and a ring-baffled tank's results.json then
// differed from run to run in the last bits (eigenvalues 1.1e-15, slosh masses 4.2e-11 of their
// scale). Orderings made by two threads at once must equal the one made alone.
TEST(FemOrdering, ConcurrentOrderingsEqualTheSequentialOne) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 1.0, 1.0, 14, 14, 14), 1, nullptr);
  const Eigen::VectorXi alone = vertex_graph_ordering(space);
  std::atomic<int> differing{0};
  auto order_repeatedly = [&] {
    for (int k = 0; k < 10; ++k)
      if (vertex_graph_ordering(space) != alone) ++differing;
  };
  std::thread first(order_repeatedly), second(order_repeatedly);
  first.join();
  second.join();
  EXPECT_EQ(differing.load(), 0) << "of 20 concurrent orderings";
}

}  // namespace
}  // namespace sloshfem
