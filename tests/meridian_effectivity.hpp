// Checks shared by the meridian-path tests of the error estimate against a reference run.
#pragma once
#include <gtest/gtest.h>

#include <cmath>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem::test_support {

// Eigenvalue of the family (m, radial index) in `modes`; NaN when it has none.
inline double family(const MeridianModes& modes, int m, int radial) {
  for (Eigen::Index k = 0; k < modes.m.size(); ++k)
    if (modes.m[k] == m && modes.radial_index[k] == radial) return modes.lambda[k];
  return std::nan("");
}

// Each mode of `a` against the same (m, radial index) family of `reference`: trusted, within
// `request`, and, where its error is above `floor` (what the reference resolves), an estimate within
// a factor 3 of it. require_resolved: an error at or below the floor fails instead of being skipped.
inline void expect_request_and_effectivity(const TankAnalysis& a, const TankAnalysis& reference, double request,
                                           double floor, bool require_resolved) {
  const MeridianModes& mm = a.meridian->modes;
  for (Eigen::Index k = 0; k < mm.lambda.size(); ++k) {
    const double truth = family(reference.meridian->modes, mm.m[k], mm.radial_index[k]);
    ASSERT_TRUE(std::isfinite(truth)) << "mode " << k;
    const double error = std::abs(mm.lambda[k] / truth - 1.0), estimate = a.meridian->estimate.relative_error[k];
    ASSERT_TRUE(a.meridian->estimate.trusted[std::size_t(k)]) << a.meridian->estimate.reason[std::size_t(k)];
    EXPECT_LE(error, request) << "request " << request << ", mode " << k << " (m = " << mm.m[k] << ")";
    if (require_resolved) {
      ASSERT_GT(error, floor) << "mode " << k << ": the reference does not resolve the error";
    }
    if (error > floor) {
      EXPECT_GT(estimate, error / 3) << "request " << request << ", mode " << k << " (m = " << mm.m[k] << ")";
      EXPECT_LT(estimate, 3 * error) << "request " << request << ", mode " << k << " (m = " << mm.m[k] << ")";
    }
  }
}

}  // namespace sloshfem::test_support
