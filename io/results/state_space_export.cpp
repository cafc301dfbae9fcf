#include "io/results/state_space_export.hpp"

#include "fem/number_format.hpp"

namespace sloshfem {

namespace {

nlohmann::json rows_of(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace

std::string state_space_csv(const StateSpaceModel& ss, StateSpaceMatrix which) {
  const Eigen::MatrixXd* m = nullptr;
  const std::vector<std::string>* rows = nullptr;
  const std::vector<std::string>* cols = nullptr;
  switch (which) {
    case StateSpaceMatrix::A: m = &ss.A, rows = &ss.state_names, cols = &ss.state_names; break;
    case StateSpaceMatrix::B: m = &ss.B, rows = &ss.state_names, cols = &ss.input_names; break;
    case StateSpaceMatrix::C: m = &ss.C, rows = &ss.output_names, cols = &ss.state_names; break;
    case StateSpaceMatrix::D: m = &ss.D, rows = &ss.output_names, cols = &ss.input_names; break;
  }
  std::string out = "row";
  for (const std::string& c : *cols) out += "," + c;
  out += '\n';
  for (Eigen::Index i = 0; i < m->rows(); ++i) {
    out += (*rows)[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < m->cols(); ++j) {
      out += ',';
      append_round_trip_number(out, (*m)(i, j));
    }
    out += '\n';
  }
  return out;
}

nlohmann::json state_space_json(const StateSpaceModel& ss) {
  nlohmann::json j;
  j["schema"] = "sloshfem.state_space/1";
  j["definition"] = {
      {"equations", "x' = A x + B u, y = C x + D u"},
      {"input", "prescribed tank acceleration (xi'', theta''), body axes"},
      {"output", "inertial part of the load the tank applies to the liquid: force at reference_point, moment "
                 "about it; total load = y + static_stiffness (xi, theta); the liquid's load on the tank is "
                 "minus the total"},
      {"states", "modal amplitudes of the free surface measured from the level plane, a_n + c_tilde_n . theta, "
                 "and their rates"}};
  j["A"] = rows_of(ss.A);
  j["B"] = rows_of(ss.B);
  j["C"] = rows_of(ss.C);
  j["D"] = rows_of(ss.D);
  j["static_stiffness"] = rows_of(ss.static_stiffness);
  j["static_stiffness_units"] = {{"force/translation", "N/m"}, {"moment/rotation", "N m/rad"}};
  j["reference_point"] = {ss.reference_point.x(), ss.reference_point.y(), ss.reference_point.z()};
  j["state_names"] = ss.state_names;
  j["state_units"] = ss.state_units;
  j["input_names"] = ss.input_names;
  j["input_units"] = ss.input_units;
  j["output_names"] = ss.output_names;
  j["output_units"] = ss.output_units;
  return j;
}

}  // namespace sloshfem
