#include "modal/error_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace sloshfem {

double eigenvalue_error_order(int order, bool exact_geometry) {
  if (order == 1) return 2.0;
  if (!exact_geometry) return 3.0;
  return 2.0 * order;
}

double curved_wall_error_order(int order) {
  if (order < 2) return eigenvalue_error_order(order, true);
  return std::min(2.0 * order, order + 2.0);
}

double eigenvalue_error_order(int order, bool exact_geometry, double singular_exponent) {
  const double smooth = eigenvalue_error_order(order, exact_geometry);
  if (!(singular_exponent < std::numeric_limits<double>::infinity())) return smooth;
  return std::min(smooth, 2.0 * std::min(double(order), singular_exponent));
}

Eigen::VectorXi richardson_clusters(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse) {
  const Eigen::Index N = fine.size();
  if (group.size() != N || coarse.size() < N)
    throw std::invalid_argument("richardson_clusters: need N groups and >= N other eigenvalues");
  const Eigen::VectorXd shift = (coarse.head(N) - fine).cwiseAbs();
  Eigen::VectorXi cluster(N);
  int id = -1;
  for (Eigen::Index n = 0; n < N; ++n) {
    const bool joins = n > 0 && (group(n) == group(n - 1) || fine(n) - fine(n - 1) < 2.0 * std::max(shift(n), shift(n - 1)));
    cluster(n) = joins ? id : ++id;
  }
  return cluster;
}

Eigen::VectorXd partner_group_spread(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse) {
  const Eigen::Index N = fine.size();
  const Eigen::VectorXi cluster = richardson_clusters(fine, group, coarse);
  Eigen::VectorXd spread = Eigen::VectorXd::Zero(N);
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && cluster(end) == cluster(begin)) ++end;
    const Eigen::Index k = end - begin;
    // Only a cluster that is one group keeps its ranks on both meshes.
    if (k >= 2 && (group.segment(begin, k).array() == group(begin)).all()) {
      const Eigen::VectorXd other = coarse.segment(begin, k);
      const double shift = std::abs(other.mean() - fine.segment(begin, k).mean());
      const double width = other.maxCoeff() - other.minCoeff();
      spread.segment(begin, k).setConstant(shift > 0 ? width / shift : width > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    }
    begin = end;
  }
  return spread;
}

Eigen::VectorXd richardson_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group,
                                           const Eigen::VectorXd& coarse, double ratio, double error_order) {
  const Eigen::Index N = fine.size();
  if (group.size() != N || coarse.size() < N || !(ratio > 0.0) || ratio == 1.0 || !(error_order > 0.0))
    throw std::invalid_argument("richardson_error_estimates: need N groups, >= N other eigenvalues, ratio > 0, != 1");
  // lambda_H - lambda_h = (ratio^p - 1) C h^p for either a coarser (ratio > 1) or a finer mesh.
  const double factor = std::abs(std::pow(ratio, error_order) - 1.0);
  const Eigen::VectorXi cluster = richardson_clusters(fine, group, coarse);
  Eigen::VectorXd estimate(N);
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && cluster(end) == cluster(begin)) ++end;
    const Eigen::Index k = end - begin;
    const double fine_mean = fine.segment(begin, k).mean();
    const double coarse_mean = coarse.segment(begin, k).mean();
    estimate.segment(begin, k).setConstant(std::abs(coarse_mean - fine_mean) / factor / fine_mean);
    begin = end;
  }
  return estimate;
}

Eigen::VectorXd revolved_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                         const Eigen::VectorXd& section_error, const Eigen::VectorXd& section_shift,
                                         double sector_ratio, double sector_order) {
  const Eigen::Index N = fine.size();
  if (section_error.size() != N || section_shift.size() != N || coarse.size() < N)
    throw std::invalid_argument("revolved_error_estimates: need N section errors and shifts, >= N other eigenvalues");
  Eigen::VectorXd sectors_only = coarse;
  sectors_only.head(N) -= section_shift.cwiseProduct(fine);
  return section_error + richardson_error_estimates(fine, group, sectors_only, sector_ratio, sector_order);
}

Eigen::VectorXd split_error_estimates(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                      double bulk_ratio, double edge_ratio, const Eigen::VectorXd& edges_fine,
                                      double bulk_ratio_edges_fine, double edge_ratio_edges_fine, double edge_order,
                                      double bulk_order) {
  const Eigen::Index N = fine.size();
  if (group.size() != N || coarse.size() < N || edges_fine.size() < N)
    throw std::invalid_argument("split_error_estimates: need N groups and >= N eigenvalues of both other meshes");
  // Rows: the coarse mesh, the mesh with fine edges; columns: the edges' part a, the bulk's b.
  const double a1 = std::pow(edge_ratio, edge_order) - 1.0, b1 = std::pow(bulk_ratio, bulk_order) - 1.0;
  const double a2 = std::pow(edge_ratio_edges_fine, edge_order) - 1.0;
  const double b2 = std::pow(bulk_ratio_edges_fine, bulk_order) - 1.0;
  const double det = a1 * b2 - a2 * b1;
  // The third mesh separates the parts when its edges are much closer to the fine ones than the
  // coarse mesh's: then det is near a1 b2.
  if (!(std::isfinite(det) && det > 0.5 * std::abs(a1 * b2)))
    throw std::invalid_argument("split_error_estimates: the meshes' ratios do not separate the edges' error from the bulk's");
  const Eigen::VectorXi c1 = richardson_clusters(fine, group, coarse), c2 = richardson_clusters(fine, group, edges_fine);
  Eigen::VectorXd estimate(N);
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && (c1(end) == c1(end - 1) || c2(end) == c2(end - 1))) ++end;
    const Eigen::Index k = end - begin;
    const double f = fine.segment(begin, k).mean();
    const double d1 = coarse.segment(begin, k).mean() - f, d2 = edges_fine.segment(begin, k).mean() - f;
    const double a = (d1 * b2 - d2 * b1) / det, b = (a1 * d2 - a2 * d1) / det;
    estimate.segment(begin, k).setConstant((std::abs(a) + std::abs(b)) / f);
    begin = end;
  }
  return estimate;
}

std::vector<int> match_modes_by_rank(const Eigen::VectorXd& fine, const Eigen::VectorXi& group, const Eigen::VectorXd& coarse,
                                     const Eigen::VectorXi& fine_m, const Eigen::VectorXi& coarse_m, std::string* reason) {
  const Eigen::Index N = fine.size();
  const Eigen::VectorXi cluster = richardson_clusters(fine, group, coarse);
  const bool azimuthal = fine_m.size() == N && coarse_m.size() >= N;
  std::vector<int> map(std::size_t(N), -1);
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && cluster(end) == cluster(begin)) ++end;
    const bool one_group = (group.segment(begin, end - begin).array() == group(begin)).all();
    if (one_group) {
      for (Eigen::Index n = begin; n < end; ++n) map[std::size_t(n)] = int(n);
    } else if (azimuthal) {
      // Members of one azimuthal number keep their order on both meshes.
      for (Eigen::Index n = begin; n < end; ++n) {
        const int rank = int((fine_m.segment(begin, n - begin).array() == fine_m(n)).count());
        int seen = 0;
        for (Eigen::Index k = begin; k < end; ++k)
          if (coarse_m(k) == fine_m(n) && seen++ == rank) map[std::size_t(n)] = int(k);
      }
      for (Eigen::Index n = begin; n < end; ++n)
        if ((fine_m.segment(begin, end - begin).array() == fine_m(n)).count() !=
            (coarse_m.segment(begin, end - begin).array() == fine_m(n)).count())
          map[std::size_t(n)] = -1;
    }
    if (reason && reason->empty() && std::any_of(map.begin() + begin, map.begin() + end, [](int k) { return k < 0; }))
      *reason = "mode matching ambiguous: modes " + std::to_string(begin + 1) + ".." + std::to_string(end) +
                " are closer than their coarse-fine shifts and of more than one group, so the two meshes may order them "
                "differently";
    begin = end;
  }
  return map;
}

}  // namespace sloshfem
