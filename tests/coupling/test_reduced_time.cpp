// Excitations and Newmark time integration of the reduced oscillator: energy conservation
// (`conservation-energie`) and the second-order energy balance with a force.
#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "coupling/excitation.hpp"
#include "coupling/reduced_cylinder_reference.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/time_integration.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

constexpr double kPi = 3.14159265358979323846;

LiquidCoupling standard(int radial_modes) {
  CylinderReferenceSpec s;
  s.radial_modes = radial_modes;
  s.reference_point = Eigen::Vector3d(0, 0, 2);  // liquid cg 1.5 m below xi: stable with K_tt
  s.body_mass = 2000.0;
  s.body_inertia = Eigen::Vector3d(3000, 3000, 1500).asDiagonal();
  return upright_cylinder_coupling(s);
}

Excitation sweep() {
  Excitation e;
  e.kind = ExcitationKind::sine_sweep;
  e.point = Eigen::Vector3d(0.8, -0.2, 0.3);
  e.start_time = 0.5;
  e.amplitude = Eigen::Vector3d(400.0, 150.0, 80.0);
  e.f0 = 0.2;
  e.f1 = 1.5;
  e.duration = 4.0;
  return e;
}

TEST(Excitation, StepAndSweeps) {
  Excitation step;
  step.amplitude = Eigen::Vector3d(1, 2, 3);
  step.start_time = 1.0;
  EXPECT_EQ(excitation_force(step, 0.999).norm(), 0.0);
  EXPECT_EQ(excitation_force(step, 1.0), step.amplitude);

  Excitation lin = sweep();
  validate_excitation(lin);
  const double T = lin.duration;
  for (double tau : {0.0, 0.7, 2.5, 4.0}) {
    const double phase = lin.f0 * tau + 0.5 * (lin.f1 - lin.f0) * tau * tau / T;
    EXPECT_LE((excitation_force(lin, lin.start_time + tau) - lin.amplitude * std::sin(2 * kPi * phase)).norm(), 1e-12);
  }
  EXPECT_EQ(excitation_force(lin, 0.4).norm(), 0.0);
  EXPECT_EQ(excitation_force(lin, 4.6).norm(), 0.0);

  Excitation log = sweep();
  log.sweep_law = SweepLaw::logarithmic;
  validate_excitation(log);
  // Instantaneous frequency f0 (f1/f0)^(tau/T): the phase is its integral.
  const double r = log.f1 / log.f0;
  for (double tau : {0.3, 1.9, 4.0}) {
    const double phase = log.f0 * T * (std::pow(r, tau / T) - 1.0) / std::log(r);
    EXPECT_LE((excitation_force(log, log.start_time + tau) - log.amplitude * std::sin(2 * kPi * phase)).norm(), 1e-9);
  }
  log.f1 = log.f0;  // degenerate sweep: a sine at f0
  EXPECT_LE((excitation_force(log, 1.5) - log.amplitude * std::sin(2 * kPi * log.f0 * 1.0)).norm(), 1e-12);

  Excitation bad = sweep();
  bad.duration = 0.0;
  EXPECT_THROW(validate_excitation(bad), InputError);
  bad = sweep();
  bad.sweep_law = SweepLaw::logarithmic;
  bad.f0 = 0.0;
  EXPECT_THROW(validate_excitation(bad), InputError);
}

TEST(Excitation, TableFromCsv) {
  const std::string text =
      "# thrust perturbation\n"
      "t, Rx, Ry, Rz\n"
      "0, 0, 0, 0\n"
      "1.0; 10; -4; 2\n"
      "\n"
      "3.0, 30, 0, 2\n";
  Excitation e;
  e.kind = ExcitationKind::table;
  e.start_time = 2.0;
  e.table = parse_force_table_csv(text, "thrust.csv");
  ASSERT_EQ(e.table.time.size(), 3u);
  validate_excitation(e);
  EXPECT_LE((excitation_force(e, 2.5) - Eigen::Vector3d(5, -2, 1)).norm(), 1e-12);
  EXPECT_LE((excitation_force(e, 4.0) - Eigen::Vector3d(20, -2, 2)).norm(), 1e-12);
  EXPECT_EQ(excitation_force(e, 0.0), Eigen::Vector3d(0, 0, 0));    // held before the table
  EXPECT_EQ(excitation_force(e, 10.0), Eigen::Vector3d(30, 0, 2));  // held after it

  try {
    parse_force_table_csv("t,Rx,Ry,Rz\n0,1,2,3\n1,2,x,4\n", "f.csv");
    FAIL() << "no error";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("f.csv:3"), std::string::npos) << err.what();
  }
  EXPECT_THROW(parse_force_table_csv("0,1,2,3\n0,1,2,3\n", "f.csv"), InputError);  // time not increasing
  EXPECT_THROW(parse_force_table_csv("0,1,2\n", "f.csv"), InputError);             // 3 columns
  EXPECT_THROW(parse_force_table_csv("t,Rx,Ry,Rz\n", "f.csv"), InputError);        // no data
}

// Free run, R = 0, from a non-equilibrium start: T + U + V constant over 10,000 Newmark steps.
TEST(TimeIntegration, FreeRunConservesEnergy) {
  const ReducedModel r = build_reduced_model(standard(3), 6, true);
  TimeIntegrationOptions opt;
  opt.time_step = 0.01;
  opt.end_time = 100.0;
  opt.initial_displacement = Eigen::VectorXd::Zero(12);
  opt.initial_displacement << 0.02, -0.01, 0.004, 0.002, -0.001, 0.0005, 0.01, 0.0, -0.02, 0.01, -0.02, 0.03;
  opt.initial_velocity = Eigen::VectorXd::Zero(12);
  opt.initial_velocity << 0.0, 0.03, -0.01, 0.0, 0.002, 0.0, 0.05, -0.02, 0.01, 0.0, 0.01, -0.02;
  TimeIntegrationSummary summary;
  const TimeHistory h = integrate_reduced_model(r, {}, opt, &summary);
  ASSERT_EQ(summary.steps, 10000);
  ASSERT_EQ(h.values.rows(), 10001);
  const int T = h.column("T"), U = h.column("U"), V = h.column("V");
  const Eigen::VectorXd E = h.values.col(T) + h.values.col(U) + h.values.col(V);
  const double drift = (E.array() - E(0)).abs().maxCoeff() / E(0);
  const double exchange = (h.values.col(T).maxCoeff() - h.values.col(T).minCoeff()) / E(0);
  std::printf("free run: E0 = %.10g J, max |E - E0| / E0 = %.3e over %d steps, T varies by %.2f E0\n", E(0), drift,
              summary.steps, exchange);
  EXPECT_LE(drift, 1e-10);
  EXPECT_GT(exchange, 0.1);  // the run really trades kinetic and potential energy
  EXPECT_LE(summary.relative_energy_balance_error, 1e-10);
  EXPECT_EQ(h.values.col(h.column("W")).cwiseAbs().maxCoeff(), 0.0);
}

// With R(t): E(t) - E(0) - int R . u_A dt -> 0 like dt^2.
TEST(TimeIntegration, EnergyBalanceConvergesAtSecondOrder) {
  const ReducedModel r = build_reduced_model(standard(3), 6, true);
  Excitation kick;  // a step at another body point, on top of the sweep
  kick.point = Eigen::Vector3d(-0.5, 0.4, 1.0);
  kick.start_time = 1.0;
  kick.amplitude = Eigen::Vector3d(0.0, 60.0, -30.0);
  const std::vector<Excitation> loads = {sweep(), kick};
  std::vector<double> errors;
  double work = 0.0;
  for (double dt : {0.02, 0.01, 0.005, 0.0025}) {
    TimeIntegrationOptions opt;
    opt.time_step = dt;
    opt.end_time = 6.0;
    TimeIntegrationSummary s;
    integrate_reduced_model(r, loads, opt, &s);
    errors.push_back(s.max_energy_balance_error);
    work = s.work;
  }
  std::printf("energy balance: work of R %.6g J, max |E - E0 - W| = %.3e %.3e %.3e %.3e J (dt = 0.02 .. 0.0025)\n",
              work, errors[0], errors[1], errors[2], errors[3]);
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    std::printf("  observed order %.3f\n", order);
    EXPECT_NEAR(order, 2.0, 0.15);
  }
  EXPECT_LE(errors.back(), 1e-4 * std::abs(work));
}

TEST(TimeIntegration, OutputsAndCsv) {
  const ReducedModel r = build_reduced_model(standard(1), 2, true);
  TimeIntegrationOptions opt;
  opt.time_step = 0.01;
  opt.end_time = 0.105;  // 11 steps (rounded up), rows at 0, 5, 10 and 11
  opt.output_every = 5;
  TimeIntegrationSummary s;
  const TimeHistory h = integrate_reduced_model(r, {sweep()}, opt, &s);
  EXPECT_EQ(s.steps, 11);
  ASSERT_EQ(h.values.rows(), 4);
  EXPECT_NEAR(h.values(3, 0), 0.11, 1e-15);
  const std::vector<std::string> head = {"t", "a1", "a2", "xi_x"};
  for (std::size_t i = 0; i < head.size(); ++i) EXPECT_EQ(h.columns[i], head[i]);
  EXPECT_EQ(h.columns.size(), 1u + 8u + 6u + 3u + 4u);
  const std::string csv = time_history_csv(h);
  EXPECT_EQ(csv.substr(0, csv.find('\n')).substr(0, 22), "t [s],a1 [m^2],a2 [m^2");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5);
  EXPECT_NE(s.full_report().find("Newmark"), std::string::npos);
  EXPECT_THROW(h.column("nope"), std::invalid_argument);

  TimeIntegrationOptions bad = opt;
  bad.initial_velocity = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(integrate_reduced_model(r, {}, bad, nullptr), std::invalid_argument);
  bad = opt;
  bad.time_step = 0.0;
  EXPECT_THROW(integrate_reduced_model(r, {}, bad, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace sloshfem
