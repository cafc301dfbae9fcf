#include "coupling/state_space.hpp"

#include <Eigen/LU>
#include <complex>
#include <stdexcept>

#include "fem/number_format.hpp"
#include "fem/errors.hpp"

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

DynamicMassModel select_poles(const DynamicMassModel& model, const std::vector<bool>& keep, std::vector<int>* kept) {
  const Eigen::Index N = model.pole_omega.size();
  if (Eigen::Index(keep.size()) != N)
    throw std::invalid_argument("select_poles: " + std::to_string(keep.size()) + " flags for " + std::to_string(N) +
                                " poles");
  std::vector<Eigen::Index> on;
  DynamicMassModel out = model;
  for (Eigen::Index n = 0; n < N; ++n) {
    if (keep[std::size_t(n)]) {
      on.push_back(n);
      continue;
    }
    const auto w = model.pole_vectors.col(n);
    out.high_frequency_mass += w * w.transpose() / model.modal_mass(n);
  }
  const Eigen::Index K = Eigen::Index(on.size());
  out.pole_omega.resize(K);
  out.modal_mass.resize(K);
  out.pole_vectors.resize(6, K);
  if (kept) kept->clear();
  for (Eigen::Index k = 0; k < K; ++k) {
    out.pole_omega(k) = model.pole_omega(on[std::size_t(k)]);
    out.modal_mass(k) = model.modal_mass(on[std::size_t(k)]);
    out.pole_vectors.col(k) = model.pole_vectors.col(on[std::size_t(k)]);
    if (kept) kept->push_back(int(on[std::size_t(k)]) + 1);
  }
  return out;
}

StateSpaceModel build_state_space(const DynamicMassModel& model, const std::vector<int>& mode_numbers) {
  const Eigen::Index N = model.pole_omega.size();
  const Eigen::VectorXd w2 = model.pole_omega.cwiseAbs2();
  StateSpaceModel ss;
  ss.A = Eigen::MatrixXd::Zero(2 * N, 2 * N);
  ss.A.topRightCorner(N, N).setIdentity();
  ss.A.bottomLeftCorner(N, N) = (-w2).asDiagonal();
  ss.B = Eigen::MatrixXd::Zero(2 * N, 6);
  ss.B.bottomRows(N) = -(model.modal_mass.cwiseInverse().asDiagonal() * model.pole_vectors.transpose());
  ss.C = Eigen::MatrixXd::Zero(6, 2 * N);
  ss.C.leftCols(N) = -(model.pole_vectors * w2.asDiagonal());
  ss.D = model.high_frequency_mass;
  ss.static_stiffness = model.static_stiffness;
  ss.reference_point = model.reference_point;
  if (!mode_numbers.empty() && Eigen::Index(mode_numbers.size()) != N)
    throw std::invalid_argument("build_state_space: one mode number per pole");
  auto number = [&](Eigen::Index n) { return std::to_string(mode_numbers.empty() ? int(n) + 1 : mode_numbers[std::size_t(n)]); };
  for (Eigen::Index n = 0; n < N; ++n) {
    ss.state_names.push_back("a" + number(n) + "_rel");
    ss.state_units.push_back("m^2");
  }
  for (Eigen::Index n = 0; n < N; ++n) {
    ss.state_names.push_back("a" + number(n) + "_rel_dot");
    ss.state_units.push_back("m^2/s");
  }
  ss.input_names = {"xi_x_ddot", "xi_y_ddot", "xi_z_ddot", "theta_x_ddot", "theta_y_ddot", "theta_z_ddot"};
  ss.input_units = {"m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2"};
  ss.output_names = {"F_x", "F_y", "F_z", "M_x", "M_y", "M_z"};
  ss.output_units = {"N", "N", "N", "N m", "N m", "N m"};
  return ss;
}

Eigen::MatrixXcd frequency_response(const StateSpaceModel& ss, double omega) {
  const Eigen::Index n = ss.A.rows();
  Eigen::MatrixXcd shifted = -ss.A.cast<std::complex<double>>();
  shifted.diagonal().array() += std::complex<double>(0.0, omega);
  Eigen::MatrixXcd H = ss.D.cast<std::complex<double>>();
  if (n == 0) return H;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(shifted);
  if (!(lu.rcond() > 1e-14))
    throw NumericalError("state space: i omega - A is singular at omega = " + std::to_string(omega) +
                         " rad/s (a sloshing pole)");
  H += ss.C.cast<std::complex<double>>() * lu.solve(ss.B.cast<std::complex<double>>());
  return H;
}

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
