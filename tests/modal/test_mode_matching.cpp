// Matching the modes of two meshes for the shape-dependent error bars (modal/error_estimate.hpp
// match_modes_by_rank): by rank inside one degenerate group, by azimuthal number where a cluster
// holds several groups, and -1 with the reason where nothing tells the members apart.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "modal/error_estimate.hpp"

namespace sloshfem {
namespace {

TEST(ModeMatching, ClustersFollowTheRichardsonEstimate) {
  const Eigen::VectorXd fine = (Eigen::VectorXd(4) << 1.0, 1.0, 2.0, 2.001).finished();
  const Eigen::VectorXd coarse = (Eigen::VectorXd(5) << 1.01, 1.01, 2.02, 2.0, 9.0).finished();
  const Eigen::VectorXi group = (Eigen::VectorXi(4) << 0, 0, 1, 2).finished();
  const Eigen::VectorXi cluster = richardson_clusters(fine, group, coarse);
  EXPECT_EQ(cluster, (Eigen::VectorXi(4) << 0, 0, 1, 1).finished());  // 2 and 2.001: closer than their shifts
}

TEST(ModeMatching, ByRankInAGroupByAzimuthalNumberInAMixedClusterElseAmbiguous) {
  // A pair (m = 1), then an m = 4 pair and an m = 0 singleton the coarse mesh orders the other way.
  const Eigen::VectorXd fine = (Eigen::VectorXd(5) << 1.0, 1.0, 5.0, 5.0, 5.002).finished();
  const Eigen::VectorXd coarse = (Eigen::VectorXd(5) << 1.01, 1.01, 5.01, 5.03, 5.03).finished();
  const Eigen::VectorXi group = (Eigen::VectorXi(5) << 0, 0, 1, 1, 2).finished();
  const Eigen::VectorXi fine_m = (Eigen::VectorXi(5) << 1, 1, 4, 4, 0).finished();
  const Eigen::VectorXi coarse_m = (Eigen::VectorXi(5) << 1, 1, 0, 4, 4).finished();
  std::string reason;
  const std::vector<int> map = match_modes_by_rank(fine, group, coarse, fine_m, coarse_m, &reason);
  EXPECT_EQ(map, (std::vector<int>{0, 1, 3, 4, 2}));
  EXPECT_TRUE(reason.empty());
  const std::vector<int> blind = match_modes_by_rank(fine, group, coarse, {}, {}, &reason);
  EXPECT_EQ(blind, (std::vector<int>{0, 1, -1, -1, -1}));
  EXPECT_NE(reason.find("modes 3..5"), std::string::npos) << reason;
  // Different counts of one azimuthal number in the cluster: those modes stay unmatched.
  const Eigen::VectorXi odd_m = (Eigen::VectorXi(5) << 1, 1, 0, 0, 4).finished();
  const std::vector<int> partial = match_modes_by_rank(fine, group, coarse, fine_m, odd_m, nullptr);
  EXPECT_EQ(partial, (std::vector<int>{0, 1, -1, -1, -1}));
}

}  // namespace
}  // namespace sloshfem
