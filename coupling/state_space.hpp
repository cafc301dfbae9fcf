// State-space model of the liquid for GNC: input the prescribed tank acceleration, output the
// inertial part of the interface load (the realisation of D(omega) in dynamic_mass.hpp):
//
//   x  = (a~_1..a~_N, a~_1'..a~_N'),  a~_n = a_n + c_tilde_n . theta  [m^2, m^2/s]
//   u  = (xi'', theta'')                                               [m/s^2, rad/s^2]
//   y  = (F, M) = load the tank applies to the liquid minus K_s (xi, theta)   [N, N m]
//   x' = A x + B u,  y = C x + D u,
//   A = [[0, I], [-diag(omega_n^2), 0]],  B = [[0], [-w_n^T / mu_n]],
//   C = [-omega_n^2 w_n ..., 0],          D = D_inf,
// so that C (i omega - A)^{-1} B + D = D(omega). States are measured from the level free surface
// (a~, not a): with a as state the gravity coupling rho g C_tilde theta would need theta itself
// as an input or two more integrators per axis. The total load is y + K_s (xi, theta); the load
// of the liquid on the tank is its opposite; moments are about xi.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "coupling/dynamic_mass.hpp"

namespace sloshfem {

struct StateSpaceModel {
  Eigen::MatrixXd A;  // 2N x 2N
  Eigen::MatrixXd B;  // 2N x 6
  Eigen::MatrixXd C;  // 6 x 2N
  Eigen::MatrixXd D;  // 6 x 6
  Matrix6d static_stiffness = Matrix6d::Zero();  // K_s, to add times (xi, theta)
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  std::vector<std::string> state_names, state_units;
  std::vector<std::string> input_names, input_units;
  std::vector<std::string> output_names, output_units;
};

StateSpaceModel build_state_space(const DynamicMassModel& model);

// C (i omega I - A)^{-1} B + D (6 x 6). Throws NumericalError at a pole.
Eigen::MatrixXcd frequency_response(const StateSpaceModel& ss, double omega);

}  // namespace sloshfem
