// Leading modes of a larger meridian solve (io/pipeline/meridian_pool.hpp).
#include "io/pipeline/meridian_pool.hpp"

namespace sloshfem {

std::vector<Eigen::Index> leading_meridian_columns(const MeridianModes& modes, int count) {
  std::vector<Eigen::Index> columns;
  int total = 0;
  for (Eigen::Index k = 0; k < modes.lambda.size() && total < count; ++k) {
    columns.push_back(k);
    total += modes.m[k] == 0 ? 1 : 2;
  }
  return columns;
}

MeridianModes meridian_columns(const MeridianModes& modes, const std::vector<Eigen::Index>& columns) {
  MeridianModes out;
  out.lambda = modes.lambda(columns);
  out.m = modes.m(columns);
  out.radial_index = modes.radial_index(columns);
  out.u = modes.u(Eigen::all, columns);
  out.max_relative_residual = modes.max_relative_residual;
  out.operator_applications = modes.operator_applications;
  out.m1_solutions = modes.m1_solutions;
  return out;
}

MeridianErrorEstimate estimate_columns(const MeridianErrorEstimate& estimate, const std::vector<Eigen::Index>& columns) {
  MeridianErrorEstimate out;
  out.relative_error = estimate.relative_error(columns);
  for (const Eigen::Index k : columns) {
    out.trusted.push_back(estimate.trusted[std::size_t(k)]);
    out.reason.push_back(estimate.reason[std::size_t(k)]);
  }
  out.raised = estimate.raised;
  out.raised_modes = meridian_columns(estimate.raised_modes, columns);
  return out;
}

}  // namespace sloshfem
