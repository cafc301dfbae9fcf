#include "coupling/reduced_truncation.hpp"

#include <cmath>
#include <cstdio>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <stdexcept>

#include "coupling/dynamic_mass.hpp"
#include "fem/number_format.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/vehicle_model.hpp"
#include "fem/errors.hpp"

namespace sloshfem {

namespace {

struct Candidate {
  Eigen::VectorXd omega;
  std::vector<Matrix6d> dynamic_mass;
};

}  // namespace

std::string TruncationStudySummary::full_report() const {
  std::string out = "Truncation study (" + std::to_string(available_modes) + " modes available, " +
                    std::to_string(coupling_modes()) + " coupling at " + format_number(coupling_fraction, 3) +
                    " of the liquid's mass or moment)\n";
  out += "     N  N_all   coupling modes   max rel. change of       max rel. change    omega_1 [rad/s]\n";
  out += "                beyond N         first coupled omegas      of D(omega)\n";
  char buf[200];
  for (const TruncationRow& r : rows) {
    std::snprintf(buf, sizeof buf, "  %4d   %4d   %6d           %12.3e              %12.3e       %.10g\n", r.num_modes,
                  r.compared_with, r.dropped_coupling_modes, r.frequency_change, r.dynamic_mass_change,
                  r.omega.size() ? r.omega(0) : 0.0);
    out += buf;
  }
  out += converged ? "  chosen N = " + std::to_string(chosen_num_modes) + "\n"
                   : "  not converged: using all " + std::to_string(chosen_num_modes) + " modes\n";
  return out;
}

std::string TruncationStudySummary::csv() const {
  std::size_t K = 0;
  for (const TruncationRow& r : rows) K = std::max(K, static_cast<std::size_t>(r.omega.size()));
  std::string out = "N [-],N_all [-],frequency_change [-],dynamic_mass_change [-],dropped_coupling_modes [-]";
  for (std::size_t k = 0; k < K; ++k) out += ",omega_" + std::to_string(k + 1) + " [rad/s]";
  out += '\n';
  for (const TruncationRow& r : rows) {
    out += std::to_string(r.num_modes) + "," + std::to_string(r.compared_with) + ",";
    append_round_trip_number(out, r.frequency_change);
    out += ',';
    append_round_trip_number(out, r.dynamic_mass_change);
    out += ',' + std::to_string(r.dropped_coupling_modes);
    for (std::size_t k = 0; k < K; ++k) {
      out += ',';
      if (k < static_cast<std::size_t>(r.omega.size())) append_round_trip_number(out, r.omega(static_cast<Eigen::Index>(k)));
    }
    out += '\n';
  }
  return out;
}

int TruncationStudySummary::coupling_modes() const {
  return static_cast<int>(std::count(coupling.begin(), coupling.end(), true));
}

std::vector<bool> coupling_modes(const LiquidCoupling& coupling, double coupling_fraction) {
  const Eigen::Index n = coupling.lambda.size();
  const double inertia_scale = coupling.frozen_inertia.operatorNorm();
  std::vector<bool> couples(static_cast<std::size_t>(n), false);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mu = coupling.density / coupling.lambda(i);
    const Eigen::Vector3d ca = coupling.c_alpha.row(i).transpose();
    const Eigen::Vector3d moment = coupling.c_beta.row(i).transpose() - mu * coupling.c_tilde.row(i).transpose();
    couples[static_cast<std::size_t>(i)] = ca.squaredNorm() / mu >= coupling_fraction * coupling.liquid_mass ||
                                           moment.squaredNorm() / mu >= coupling_fraction * inertia_scale;
  }
  return couples;
}

int whole_group_count(const LiquidCoupling& coupling, int num_modes, double cluster_tolerance) {
  const int available = static_cast<int>(coupling.lambda.size());
  int N = std::clamp(num_modes, 0, available);
  while (N > 0 && N < available && coupling.lambda(N) - coupling.lambda(N - 1) <= cluster_tolerance * coupling.lambda(N))
    ++N;
  return N;
}

LiquidCoupling truncate_coupling(const LiquidCoupling& coupling, int num_modes) {
  if (num_modes < 0 || num_modes > coupling.lambda.size())
    throw std::invalid_argument("truncate_coupling: " + std::to_string(num_modes) + " modes outside [0, " +
                                std::to_string(coupling.lambda.size()) + "]");
  LiquidCoupling c = coupling;
  c.lambda = coupling.lambda.head(num_modes).eval();
  c.c_alpha = coupling.c_alpha.topRows(num_modes).eval();
  c.c_beta = coupling.c_beta.topRows(num_modes).eval();
  c.c_tilde = coupling.c_tilde.topRows(num_modes).eval();
  return c;
}

int choose_num_modes(const LiquidCoupling& coupling, const TruncationStudyOptions& options,
                     TruncationStudySummary* summary) {
  const int available = static_cast<int>(coupling.lambda.size());
  if (available == 0) throw std::invalid_argument("truncation study: the coupling has no sloshing modes");
  if (!(options.tolerance > 0.0)) throw std::invalid_argument("truncation study: tolerance must be > 0");
  if (options.num_frequencies < 1) throw std::invalid_argument("truncation study: num_frequencies must be >= 1");
  if (!(options.cluster_tolerance >= 0.0)) throw std::invalid_argument("truncation study: cluster_tolerance must be >= 0");
  if (!(options.coupling_fraction >= 0.0)) throw std::invalid_argument("truncation study: coupling_fraction must be >= 0");

  std::vector<int> boundaries;
  for (int N = 1; N <= available; ++N)
    if (N == available || coupling.lambda(N) - coupling.lambda(N - 1) > options.cluster_tolerance * coupling.lambda(N))
      boundaries.push_back(N);

  // The rule looks at the liquid alone about its own cg, so that neither the body nor the reference
  // point (body cg or liquid cg) changes the modes it keeps.
  LiquidCoupling liquid = coupling;
  liquid.body_mass = 0.0;
  liquid.body_inertia.setZero();
  liquid = move_reference_point(liquid, coupling.frozen_cg);

  std::vector<double> omegas = options.dynamic_mass_omegas;
  if (omegas.empty()) omegas = {0.0, 0.5 * std::sqrt(coupling.g * coupling.lambda.minCoeff())};
  // Coupled frequencies need the tank's mass; D(omega), the criterion, does not.
  const bool has_body = coupling.body_mass > 0.0;

  auto candidate = [&](int N) {
    Candidate c;
    if (has_body)
      c.omega = oscillation_omegas(
          compute_coupled_modes(build_reduced_model(coupling, N, options.gravity_stiffness), options.modes));
    const DynamicMassModel dm = dynamic_mass_model(build_reduced_model(liquid, N, options.gravity_stiffness));
    for (double w : omegas) c.dynamic_mass.push_back(dynamic_mass(dm, w));
    return c;
  };

  TruncationStudySummary s;
  s.available_modes = available;
  s.chosen_num_modes = available;
  s.coupling_fraction = options.coupling_fraction;
  s.coupling = coupling_modes(liquid, options.coupling_fraction);
  const Candidate all = candidate(available);
  for (int N : boundaries) {
    if (N == available) break;
    const Candidate lo = candidate(N);
    TruncationRow row;
    row.num_modes = N;
    row.compared_with = available;
    row.dropped_coupling_modes = static_cast<int>(std::count(s.coupling.begin() + N, s.coupling.end(), true));
    if (has_body) {
      const Eigen::Index K = std::min<Eigen::Index>({options.num_frequencies, lo.omega.size(), all.omega.size()});
      if (K == 0) throw NumericalError("truncation study: no coupled oscillation at N = " + std::to_string(N));
      row.omega = lo.omega.head(K);
      row.frequency_change =
          ((lo.omega.head(K) - all.omega.head(K)).array().abs() / all.omega.head(K).array()).maxCoeff();
    }
    for (std::size_t i = 0; i < omegas.size(); ++i)
      row.dynamic_mass_change = std::max(row.dynamic_mass_change, (lo.dynamic_mass[i] - all.dynamic_mass[i]).norm() /
                                                                      all.dynamic_mass[i].norm());
    if (!s.converged && row.dropped_coupling_modes == 0 && row.dynamic_mass_change < options.tolerance) {
      s.converged = true;
      s.chosen_num_modes = N;
    }
    s.rows.push_back(std::move(row));
  }
  if (summary) *summary = s;
  return s.chosen_num_modes;
}

}  // namespace sloshfem
