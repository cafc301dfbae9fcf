#include "coupling/excitation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

// Phase in cycles of the sweep at tau in [0, duration]: the integral of f.
double sweep_phase(const Excitation& e, double tau) {
  if (e.sweep_law == SweepLaw::linear) return e.f0 * tau + 0.5 * (e.f1 - e.f0) * tau * tau / e.duration;
  if (e.f1 == e.f0) return e.f0 * tau;
  const double log_ratio = std::log(e.f1 / e.f0);
  return e.f0 * e.duration * std::expm1(log_ratio * tau / e.duration) / log_ratio;
}

}  // namespace

void validate_excitation(const Excitation& e) {
  if (!e.point.allFinite()) throw DataError("excitation: point must be finite");
  if (!std::isfinite(e.start_time)) throw DataError("excitation: start_time must be finite");
  switch (e.kind) {
    case ExcitationKind::step:
      if (!e.amplitude.allFinite()) throw DataError("excitation (step): amplitude must be finite");
      return;
    case ExcitationKind::sine_sweep:
      if (!e.amplitude.allFinite()) throw DataError("excitation (sine sweep): amplitude must be finite");
      if (!(e.duration > 0.0) || !std::isfinite(e.duration))
        throw DataError("excitation (sine sweep): duration must be > 0");
      if (!(e.f0 >= 0.0) || !(e.f1 >= 0.0) || !std::isfinite(e.f0) || !std::isfinite(e.f1))
        throw DataError("excitation (sine sweep): f0 and f1 must be finite and >= 0");
      if (e.sweep_law == SweepLaw::logarithmic && !(e.f0 > 0.0 && e.f1 > 0.0))
        throw DataError("excitation (sine sweep): a logarithmic sweep needs f0 > 0 and f1 > 0");
      return;
    case ExcitationKind::table:
      if (e.table.time.empty() || e.table.time.size() != e.table.force.size())
        throw DataError("excitation (table): needs at least one row and one force per time");
      for (std::size_t i = 0; i < e.table.time.size(); ++i) {
        if (!std::isfinite(e.table.time[i]) || !e.table.force[i].allFinite())
          throw DataError("excitation (table): row " + std::to_string(i + 1) + " is not finite");
        if (i > 0 && !(e.table.time[i] > e.table.time[i - 1]))
          throw DataError("excitation (table): times must increase strictly (row " + std::to_string(i + 1) + ")");
      }
      return;
  }
}

Eigen::Vector3d excitation_force(const Excitation& e, double t) {
  const double tau = t - e.start_time;
  switch (e.kind) {
    case ExcitationKind::step:
      return tau >= 0.0 ? e.amplitude : Eigen::Vector3d::Zero();
    case ExcitationKind::sine_sweep:
      // The cheap part of validate_excitation, so that a caller who skipped it gets an error
      // rather than a NaN.
      if (!(e.duration > 0.0) || (e.sweep_law == SweepLaw::logarithmic && !(e.f0 > 0.0 && e.f1 > 0.0)))
        throw std::invalid_argument("excitation (sine sweep): needs duration > 0 (and f0, f1 > 0 when logarithmic)");
      if (tau < 0.0 || tau > e.duration) return Eigen::Vector3d::Zero();
      return e.amplitude * std::sin(2.0 * std::numbers::pi * sweep_phase(e, tau));
    case ExcitationKind::table: {
      const auto& ts = e.table.time;
      if (ts.empty() || ts.size() != e.table.force.size())
        throw std::invalid_argument("excitation (table): needs at least one row and one force per time");
      if (tau <= ts.front()) return e.table.force.front();
      if (tau >= ts.back()) return e.table.force.back();
      const auto hi = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), tau) - ts.begin());
      const double w = (tau - ts[hi - 1]) / (ts[hi] - ts[hi - 1]);
      return (1.0 - w) * e.table.force[hi - 1] + w * e.table.force[hi];
    }
  }
  return Eigen::Vector3d::Zero();
}

}  // namespace sloshfem
