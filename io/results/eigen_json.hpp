// Eigen values as JSON: the one conversion behind results.json and the other JSON outputs.
#pragma once
#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace sloshfem {

// A matrix as a list of rows, every row a list of numbers, whatever its shape.
nlohmann::json json_rows(const Eigen::MatrixXd& m);

// A column vector as a list of numbers; any other matrix as json_rows.
nlohmann::json to_json(const Eigen::MatrixXd& m);

}  // namespace sloshfem
