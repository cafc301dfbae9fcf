// Truncation study: default number of sloshing modes on the closed-form cylinder.
#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/reduced_truncation.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

LiquidCoupling standard(int radial_modes) {
  CylinderReferenceSpec s;
  s.radial_modes = radial_modes;
  s.reference_point = Eigen::Vector3d(0, 0, 2);
  s.body_mass = 2000.0;
  s.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  return upright_cylinder_coupling(s);
}

TEST(Truncation, ChoosesTheSmallestConvergedNumberOfModes) {
  TruncationStudySummary s;
  const int N = choose_num_modes(standard(40), {}, &s);
  std::printf("%s", s.full_report().c_str());
  ASSERT_TRUE(s.converged);
  EXPECT_EQ(N, s.chosen_num_modes);
  EXPECT_EQ(s.available_modes, 80);
  for (const TruncationRow& r : s.rows) {
    EXPECT_EQ(r.num_modes % 2, 0) << "a cos/sin pair was split";
    EXPECT_EQ(r.compared_with, 2 * r.num_modes);
    EXPECT_EQ(r.omega.size(), 3);
  }
  const auto chosen = std::find_if(s.rows.begin(), s.rows.end(), [&](const TruncationRow& r) { return r.num_modes == N; });
  ASSERT_NE(chosen, s.rows.end());
  EXPECT_LT(chosen->frequency_change, 1e-6);
  for (auto it = s.rows.begin(); it != chosen; ++it) EXPECT_GE(it->frequency_change, 1e-6);
  // The changes shrink with N (modal truncation converges monotonically here).
  for (std::size_t i = 1; i < s.rows.size(); ++i)
    EXPECT_LT(s.rows[i].frequency_change, s.rows[i - 1].frequency_change);
  const std::string csv = s.csv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(s.rows.size()) + 1);
}

TEST(Truncation, ReportsWhenTheAvailableModesDoNotSuffice) {
  TruncationStudySummary s;
  const int N = choose_num_modes(standard(3), {}, &s);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(N, 6);
  ASSERT_EQ(s.rows.size(), 1u);  // N = 2 against N = 4; N = 4 has no partner within 6 modes
  EXPECT_EQ(s.rows[0].compared_with, 4);
  EXPECT_NE(s.full_report().find("not converged"), std::string::npos);

  TruncationStudyOptions bad;
  bad.num_frequencies = 0;
  EXPECT_THROW(choose_num_modes(standard(3), bad), std::invalid_argument);
  LiquidCoupling none = standard(0);
  EXPECT_THROW(choose_num_modes(none), std::invalid_argument);
}

}  // namespace
}  // namespace sloshfem
