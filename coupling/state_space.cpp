#include "coupling/state_space.hpp"

#include <Eigen/LU>
#include <complex>
#include <stdexcept>

#include "fem/errors.hpp"

namespace sloshfem {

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

}  // namespace sloshfem
