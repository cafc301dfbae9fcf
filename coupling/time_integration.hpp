// Time integration of the reduced coupled oscillator M_r q'' + K_r q = F_r(t)
// (`global-oscillateur`) by the Newmark average-acceleration rule (beta = 1/4, gamma = 1/2).
// For this rule E = q'^T M q'/2 + q^T K q/2 obeys exactly, step by step,
//   E_{n+1} - E_n = (dt/4) (q'_n + q'_{n+1}) . (F_n + F_{n+1}),
// so a free run conserves T + U + V to rounding and, with a force, the balance
// E - E_0 - W (W = trapezoidal integral of R . u_A) is -(dt/4) sum (q'_{n+1}-q'_n).(F_{n+1}-F_n),
// O(dt^2): the discrete form of `conservation-energie`.
#pragma once
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "coupling/excitation.hpp"
#include "coupling/reduced_model.hpp"

namespace sloshfem {

// Defaults in brackets.
struct TimeIntegrationOptions {
  double time_step = 0.0;                // dt > 0 [s], required
  double end_time = 0.0;                 // > 0 [s], required; steps = end_time/dt rounded up
                                         // (to the nearest integer when within 1e-9 of it)
  int output_every = 1;                  // a row every k steps; the first and last always [1]
  Eigen::VectorXd initial_displacement;  // q(0), N+6 or empty for zero [empty]
  Eigen::VectorXd initial_velocity;      // q'(0), N+6 or empty for zero [empty]
};

// Rows of a run. Columns, in order:
//   t [s]; a1..aN [m^2]; xi_x, xi_y, xi_z [m]; theta_x, theta_y, theta_z [rad];
//   F_x, F_y, F_z [N] and M_x, M_y, M_z [N m]: load of the liquid on the tank (moment about xi,
//   see liquid_load_on_tank); R_x, R_y, R_z [N]: total applied force;
//   T, U, V [J]: reduced_energies; W [J]: work of the applied forces since t = 0.
struct TimeHistory {
  std::vector<std::string> columns;
  std::vector<std::string> units;
  Eigen::MatrixXd values;  // rows x columns
  // Index of a column by name; throws std::invalid_argument if absent.
  int column(std::string_view name) const;
};

// Ceres-style record of a run.
struct TimeIntegrationSummary {
  int steps = 0;
  double time_step = 0.0, final_time = 0.0;
  int rows = 0;
  double initial_energy = 0.0, final_energy = 0.0, work = 0.0;  // E = T + U + V [J]
  double max_energy_balance_error = 0.0;       // max over steps of |E_n - E_0 - W_n| [J]
  double relative_energy_balance_error = 0.0;  // the above / max over steps of (T + |U| + |V| + |W|)
  double iteration_matrix_rcond = 0.0;         // reciprocal condition estimate of M + dt^2/4 K
  double seconds = 0.0;
  std::string full_report() const;
};

// Integrates from q(0), q'(0) with F_r(t) = sum over `excitations` of reduced_force(R_k(t), A_k).
// Throws std::invalid_argument for bad options, DataError for bad excitations, NumericalError if M_r is not positive
// definite or M + dt^2/4 K is numerically singular.
TimeHistory integrate_reduced_model(const ReducedModel& model, const std::vector<Excitation>& excitations,
                                    const TimeIntegrationOptions& options, TimeIntegrationSummary* summary = nullptr);

// CSV text: one header line of "name [unit]" fields, then one line per row.
std::string time_history_csv(const TimeHistory& history);

}  // namespace sloshfem
