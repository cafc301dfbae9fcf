#include "io/pipeline/baffle_damping_stage.hpp"

#include <cmath>
#include <string>

#include "coupling/baffle_damping.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {

void add_ring_baffle_damping(const TankAnalysis& a, DampingEstimate& d) {
  const TankShape& shape = a.problem.shape;
  bool any = false;
  for (const Internal& in : a.problem.internals) any = any || in.kind == InternalKind::ring_baffle;
  if (!any || a.quantities.lambda.size() == 0) return;
  const double alignment = shape.axis.normalized().dot(a.plane.up);
  if (shape.kind != ShapeKind::cylinder || std::abs(std::abs(alignment) - 1.0) > 1e-9) {
    d.notes.push_back("ring-baffle correlation (Miles 1958) not applied: upright circular cylinders only");
    return;
  }
  const double R = shape.radius, eta = kBaffleReferenceWaveRatio * R;
  double zeta = 0.0;
  int wetted = 0;
  std::string outside;
  for (std::size_t k = 0; k < a.problem.internals.size(); ++k) {
    const Internal& in = a.problem.internals[k];
    if (in.kind != InternalKind::ring_baffle || std::isfinite(in.outer_radius)) continue;
    const double mid = 0.5 * (in.bottom + in.top);
    const double depth = a.plane.offset - a.plane.up.dot(shape.origin + mid * shape.axis.normalized());
    if (!(depth > 0.0)) continue;
    const double width = R - in.inner_radius;
    zeta += miles_ring_baffle_damping(width, depth, R, eta);
    ++wetted;
    const std::string note = miles_validity_note(width, depth, R, eta);
    if (!note.empty()) outside += " internals[" + std::to_string(k) + "]: " + note + ";";
  }
  if (wetted == 0) return;
  const double lowest = a.quantities.lambda(0);
  int matched = 0;
  for (std::size_t n = 0; n < d.modes.size() && Eigen::Index(n) < a.quantities.lambda.size(); ++n) {
    if (std::abs(a.quantities.lambda(Eigen::Index(n)) - lowest) > 1e-2 * lowest) continue;
    d.modes[n].ring_baffle = zeta;
    d.modes[n].zeta += zeta;
    ++matched;
  }
  d.notes.push_back("ring-baffle damping (Miles 1958, empirical) " + format_number(zeta) + " from " +
                    std::to_string(wetted) + " wetted baffle(s) added to the " + std::to_string(matched) +
                    " mode(s) of the first lateral pair, at a wave height of " +
                    format_number(kBaffleReferenceWaveRatio) + " R (zeta grows as its square root)" +
                    (outside.empty() ? std::string() : "; outside the correlation's range:" + outside));
}

}  // namespace sloshfem
