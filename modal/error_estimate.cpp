#include "modal/error_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace sloshfem {

double eigenvalue_error_order(int order, bool exact_geometry, bool curved_wall) {
  if (order == 1) return 2.0;
  if (!exact_geometry) return 3.0;
  return order == 3 && !curved_wall ? 6.0 : 4.0;
}

double eigenvalue_error_order(int order, bool exact_geometry, double singular_exponent) {
  return eigenvalue_error_order(order, exact_geometry, false, singular_exponent);
}

double eigenvalue_error_order(int order, bool exact_geometry, bool curved_wall, double singular_exponent) {
  const double smooth = eigenvalue_error_order(order, exact_geometry, curved_wall);
  if (!(singular_exponent < std::numeric_limits<double>::infinity())) return smooth;
  return std::min(smooth, 2.0 * std::min(double(order), singular_exponent));
}

Eigen::VectorXd richardson_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group,
                                           const Eigen::VectorXd& coarse, double ratio, double error_order) {
  const Eigen::Index N = fine.size();
  if (group.size() != N || coarse.size() < N || !(ratio > 0.0) || ratio == 1.0 || !(error_order > 0.0))
    throw std::invalid_argument("richardson_error_estimates: need N groups, >= N other eigenvalues, ratio > 0, != 1");
  // lambda_H - lambda_h = (ratio^p - 1) C h^p for either a coarser (ratio > 1) or a finer mesh.
  const double factor = std::abs(std::pow(ratio, error_order) - 1.0);
  const Eigen::VectorXd shift = (coarse.head(N) - fine).cwiseAbs();
  Eigen::VectorXd estimate(N);
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && (group(end) == group(end - 1) ||
                       fine(end) - fine(end - 1) < 2.0 * std::max(shift(end), shift(end - 1))))
      ++end;
    const Eigen::Index k = end - begin;
    const double fine_mean = fine.segment(begin, k).mean();
    const double coarse_mean = coarse.segment(begin, k).mean();
    estimate.segment(begin, k).setConstant(std::abs(coarse_mean - fine_mean) / factor / fine_mean);
    begin = end;
  }
  return estimate;
}

}  // namespace sloshfem
