#include "io/results/eigen_json.hpp"

#include <vector>

namespace sloshfem {

nlohmann::json json_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  if (m.cols() == 1) return std::vector<double>(m.data(), m.data() + m.rows());
  return json_rows(m);
}

}  // namespace sloshfem
