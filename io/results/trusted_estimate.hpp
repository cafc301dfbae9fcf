// A mode's error estimate as the tables print it: the number where it can be trusted, NaN (no
// number) where TankAnalysis::lambda_error_trusted says it cannot (docs/performance.md, "Error
// estimates near singular edges").
#pragma once
#include <cstddef>
#include <limits>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

inline double trusted_error_estimate(const TankAnalysis& a, Eigen::Index n) {
  const bool trusted = std::size_t(n) >= a.lambda_error_trusted.size() || a.lambda_error_trusted[std::size_t(n)];
  return n < a.lambda_error_estimate.size() && trusted ? a.lambda_error_estimate[n]
                                                        : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace sloshfem
