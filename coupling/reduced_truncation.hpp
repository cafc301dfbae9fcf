// The mode-selection rule of the reduced oscillator, used by every path (analyze, sweep, vehicle):
// which prefix 1..N of the sloshing modes the reduced model keeps, and the truncation study that
// documents the choice (docs/theory.md section 2, "Mode selection").
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "coupling/coupled_modes.hpp"
#include "coupling/liquid_coupling.hpp"

namespace sloshfem {

// Defaults in brackets.
struct TruncationStudyOptions {
  double tolerance = 1e-6;        // relative change of D(omega) allowed against all modes [1e-6]
  int num_frequencies = 3;        // lowest coupled oscillation frequencies tabulated (body only) [3]
  bool gravity_stiffness = true;  // K_tt of the reduced models [true]
  // A mode COUPLES when its slosh mass |c_alpha_n|^2 / mu_n is at least coupling_fraction m_L, or
  // its rotational residue |c_beta_n - mu_n c_tilde_n|^2 / mu_n (the pole vector's moment part, about
  // the liquid cg x_F) is at least coupling_fraction |frozen inertia about x_F|_2 [1e-3: 0.1 % of the liquid; the static residual carries the rest exactly at DC]. Every coupling mode is
  // kept; modes below the threshold in both carry less than this fraction of the liquid's mass and
  // moment into the tank load.
  double coupling_fraction = 1e-3;
  // Neighbouring modes with lambda_{n+1} - lambda_n <= cluster_tolerance lambda_{n+1} form a
  // degenerate group that a truncation never splits (a split cos/sin pair makes an axisymmetric
  // tank anisotropic) [1e-3: the modal solve's pair tolerance for mesh-split partners].
  double cluster_tolerance = 1e-3;
  // Frequencies [rad/s] at which D(omega) is compared; empty: {0, omega_1 / 2} [empty].
  std::vector<double> dynamic_mass_omegas;
  CoupledModesOptions modes;      // passed to compute_coupled_modes
};

// Candidate N compared with all available modes N_all.
struct TruncationRow {
  int num_modes = 0;
  int compared_with = 0;           // N_all, every computed mode
  Eigen::VectorXd omega;           // the first coupled oscillation frequencies at N [rad/s] (body only)
  double frequency_change = 0.0;   // max_k |omega_k(N) - omega_k(N_all)| / omega_k(N_all) (body only, else 0)
  double dynamic_mass_change = 0.0;  // max over the grid of |D_N - D_all|_F / |D_all|_F
  int dropped_coupling_modes = 0;  // coupling modes beyond N (a candidate with any is refused)
};

struct TruncationStudySummary {
  int available_modes = 0;
  std::vector<bool> coupling;       // per available mode: does it couple (coupling_fraction)
  double coupling_fraction = 0.0;   // the threshold used
  std::vector<TruncationRow> rows;  // every group boundary N < available_modes
  int chosen_num_modes = 0;
  bool converged = false;           // false: no N passed; chosen_num_modes = available_modes
  int coupling_modes() const;       // how many modes couple
  std::string full_report() const;  // the table, readable
  std::string csv() const;          // N [-], N_all [-], changes [-], dropped coupling modes, omega_k [rad/s]
};

// Per mode, whether it couples to the tank motion (the rule of TruncationStudyOptions::coupling_fraction,
// moments about coupling.xi: choose_num_modes passes the liquid about x_F).
std::vector<bool> coupling_modes(const LiquidCoupling& coupling, double coupling_fraction);

// The mode-selection rule: the smallest group boundary N (a degenerate group is kept or dropped
// whole) such that (i) no coupling mode lies beyond N and (ii) D(omega) on the grid changes by less
// than options.tolerance (relative, Frobenius) against the model with all available modes. Both are
// evaluated on the liquid alone about its cg x_F, so the rule gives the same N with and without a
// body and for any reference point (analyze, sweep and the tanks of a vehicle agree); with a body
// the first coupled frequencies are tabulated as a check.
// None passes: all available modes (converged = false). Throws like build_reduced_model /
// compute_coupled_modes, std::invalid_argument for options out of range or no modes.
int choose_num_modes(const LiquidCoupling& coupling, const TruncationStudyOptions& options = {},
                     TruncationStudySummary* summary = nullptr);

// The smallest group boundary >= num_modes (TruncationStudyOptions::cluster_tolerance), at most the
// number of modes: a requested count that would split a degenerate group keeps it whole.
int whole_group_count(const LiquidCoupling& coupling, int num_modes, double cluster_tolerance = 1e-3);

// The first num_modes modes of `coupling` (rows of lambda, c_alpha, c_beta, c_tilde); the rigid
// fields, the body and the exact surface moments unchanged. Throws std::invalid_argument outside
// [0, number of modes].
LiquidCoupling truncate_coupling(const LiquidCoupling& coupling, int num_modes);

}  // namespace sloshfem
