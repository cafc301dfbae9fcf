// `sloshfem validate --quick` is part of the suite: every analytic row must pass, and the modes
// must be matched by shape (the (4,1)/(1,2) pair is only 0.26 % apart).
// ctest label: slow
#include <gtest/gtest.h>

#include <sstream>

#include "io/app/validate.hpp"

namespace sloshfem {
namespace {

TEST(ValidateQuick, AllAnalyticCasesPass) {
  const auto rows = run_validation(true, false);
  std::ostringstream table;
  print_validation_table(rows, table);
  std::cout << table.str();
  ASSERT_GE(rows.size(), 27u);
  for (const auto& r : rows) EXPECT_TRUE(r.passed()) << r.case_name << " " << r.quantity << " " << r.relative_error;
}

TEST(ValidateQuick, ShapeMatchingTellsCloseModesApart) {
  const auto rows = run_validation(true, false);
  // (4,1) and (1,2) of the unit-depth cylinder must be different computed modes.
  std::string four_one, one_two;
  for (const auto& r : rows) {
    if (r.case_name != "cylinder h/R=1") continue;
    if (r.quantity.rfind("lambda(4,1)", 0) == 0) four_one = r.quantity.substr(r.quantity.find("[mode"));
    if (r.quantity.rfind("lambda(1,2)", 0) == 0) one_two = r.quantity.substr(r.quantity.find("[mode"));
  }
  ASSERT_FALSE(four_one.empty());
  ASSERT_FALSE(one_two.empty());
  EXPECT_NE(four_one.substr(0, 9), one_two.substr(0, 9));
}

}  // namespace
}  // namespace sloshfem
