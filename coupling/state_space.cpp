#include "coupling/state_space.hpp"

#include <Eigen/LU>
#include <complex>

#include "fem/errors.hpp"

namespace sloshfem {

StateSpaceModel build_state_space(const DynamicMassModel& model) {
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
  for (Eigen::Index n = 0; n < N; ++n) {
    ss.state_names.push_back("a" + std::to_string(n + 1) + "_rel");
    ss.state_units.push_back("m^2");
  }
  for (Eigen::Index n = 0; n < N; ++n) {
    ss.state_names.push_back("a" + std::to_string(n + 1) + "_rel_dot");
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
