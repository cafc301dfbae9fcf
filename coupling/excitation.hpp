// Force histories R(t) applied at a body point A (`global-F`): step, sine sweep, or a table.
// Plain data: io fills Excitation from the tank file's `excitation:` block.
#pragma once
#include <Eigen/Core>
#include <string_view>
#include <vector>

namespace sloshfem {

enum class ExcitationKind { step, sine_sweep, table };
enum class SweepLaw { linear, logarithmic };

// Samples of R(t): strictly increasing times [s], one force [N] (body axes) per time.
struct ForceTable {
  std::vector<double> time;
  std::vector<Eigen::Vector3d> force;
};

// With tau = t - start_time:
//   step:       R = amplitude for tau >= 0, 0 before.
//   sine_sweep: R = amplitude sin(2 pi phase(tau)) for 0 <= tau <= duration, 0 outside, with
//               instantaneous frequency f(tau) going from f0 to f1 [Hz]:
//               linear:      f = f0 + (f1 - f0) tau / duration
//               logarithmic: f = f0 (f1/f0)^(tau/duration)  (f0, f1 > 0)
//   table:      R = linear interpolation of `table` at tau, holding the first/last sample outside.
struct Excitation {
  ExcitationKind kind = ExcitationKind::step;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // x_A, body frame [m]
  double start_time = 0.0;                              // [s]
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // [N], step and sine_sweep
  SweepLaw sweep_law = SweepLaw::linear;
  double f0 = 0.0, f1 = 0.0;                            // [Hz], sine_sweep
  double duration = 0.0;                                // [s], sine_sweep
  ForceTable table;                                     // table
};

// Throws DataError naming the offending field if `e` cannot be evaluated (non-finite values,
// duration <= 0, negative frequencies, log sweep with f0 or f1 <= 0, empty or unsorted table):
// it judges user data (io prefixes the tank file and the key path).
void validate_excitation(const Excitation& e);

// R(t) [N]. Validate once with validate_excitation: this only repeats the checks that would
// otherwise produce a NaN or read past an empty table (std::invalid_argument: the caller skipped
// the validation).
Eigen::Vector3d excitation_force(const Excitation& e, double t);

}  // namespace sloshfem
