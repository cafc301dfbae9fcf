#include "coupling/equivalent_error.hpp"

#include <algorithm>
#include <cmath>

#include "coupling/reduced_model.hpp"
#include "coupling/reduced_truncation.hpp"

namespace sloshfem {
namespace {

// The first N modes of `c` in the order of `map` (row map[n] for mode n); -1 rows keep row n of
// `fallback` (they are never compared: their oscillators and the planes get no bar).
LiquidCoupling reordered(const LiquidCoupling& c, const LiquidCoupling& fallback, const std::vector<int>& map, int N) {
  LiquidCoupling r = truncate_coupling(fallback, N);
  r.liquid_mass = c.liquid_mass;
  r.frozen_cg = c.frozen_cg;
  r.xi = c.xi;
  r.ell0 = c.ell0;
  r.surface_centroid = c.surface_centroid;
  r.liquid_inertia = c.liquid_inertia;
  r.frozen_inertia = c.frozen_inertia;
  r.surface_moments = c.surface_moments;
  for (int n = 0; n < N; ++n) {
    const int k = map[std::size_t(n)];
    if (k < 0) continue;
    r.lambda(n) = c.lambda(k);
    r.c_alpha.row(n) = c.c_alpha.row(k);
    r.c_beta.row(n) = c.c_beta.row(k);
    r.c_tilde.row(n) = c.c_tilde.row(k);
  }
  return r;
}

// One oscillator's values pooled over the oscillators that represent the same modes (a pair one
// discretisation splits into two one-direction oscillators and the other merges): the mean mass per
// direction of motion, its mass-weighted height and the mean hinge height of the directions.
struct Pooled {
  double mass = 0.0, height = 0.0, hinge = 0.0;
};

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

// The oscillators of `m` whose modes lie in `modes`, when together they are exactly `modes`.
std::optional<std::vector<const EquivalentOscillator*>> covering(const EquivalentModel& m, const std::vector<int>& modes) {
  std::vector<const EquivalentOscillator*> out;
  std::vector<int> covered;
  for (const EquivalentOscillator& o : m.oscillators) {
    const bool inside = std::all_of(o.modes.begin(), o.modes.end(), [&](int n) {
      return std::find(modes.begin(), modes.end(), n) != modes.end();
    });
    if (!inside) continue;
    out.push_back(&o);
    covered.insert(covered.end(), o.modes.begin(), o.modes.end());
  }
  if (sorted(covered) != sorted(modes)) return std::nullopt;
  return out;
}

double height_of(const EquivalentModel& m, const EquivalentModel& partner, double above_cg) {
  const std::optional<double> b = m.above_bottom(above_cg), p = partner.above_bottom(0.0);
  return b && p ? *b : above_cg;
}

Pooled pooled(const EquivalentModel& m, const EquivalentModel& partner, const std::vector<const EquivalentOscillator*>& os) {
  Pooled p;
  double directions = 0.0, weight = 0.0, hinges = 0.0;
  for (const EquivalentOscillator* o : os) {
    const double d = o->direction == "xy" ? 2.0 : 1.0;
    directions += d;
    p.mass += d * o->mass;
    weight += d * o->mass;
    p.height += d * o->mass * height_of(m, partner, o->mass_height);
    p.hinge += height_of(m, partner, o->hinge_height) + (d == 2.0 ? height_of(m, partner, o->hinge_height_y) : 0.0);
    hinges += d;
  }
  p.mass /= directions;
  p.height = weight > 0.0 ? p.height / weight : 0.0;
  p.hinge /= hinges;
  return p;
}

// Bars of one oscillator of `fine` (spring-mass) and `fine_pendulum` against the other models.
OscillatorErrorBars oscillator_bars(const EquivalentOscillator& o, const EquivalentModel& fine,
                                    const EquivalentModel& fine_pendulum, const EquivalentModel& other,
                                    const EquivalentModel& other_pendulum, const ShapeReference& ref,
                                    const std::vector<bool>& trusted) {
  OscillatorErrorBars bars;
  for (const int n : o.modes) {
    if (n >= int(ref.mode_map.size()) || ref.mode_map[std::size_t(n)] < 0) {
      bars.reason = ref.unmatched_reason.empty() ? "mode " + std::to_string(n + 1) + " has no partner in the second discretisation"
                                                 : ref.unmatched_reason;
      return bars;
    }
    if (n >= int(trusted.size()) || !trusted[std::size_t(n)]) {
      bars.reason = "the eigenvalue error estimate of mode " + std::to_string(n + 1) + " is not trusted";
      return bars;
    }
  }
  const auto f = covering(fine, o.modes), c = covering(other, o.modes);
  const auto fp = covering(fine_pendulum, o.modes), cp = covering(other_pendulum, o.modes);
  if (!f || !c || !fp || !cp) {
    bars.reason = "mode matching ambiguous: the second discretisation represents these modes by other oscillators";
    return bars;
  }
  const Pooled a = pooled(fine, other, *f), b = pooled(other, fine, *c);
  const Pooled ap = pooled(fine_pendulum, other_pendulum, *fp), bp = pooled(other_pendulum, fine_pendulum, *cp);
  bars.mass = std::abs(b.mass - a.mass) / ref.divisor;
  bars.mass_height = std::abs(b.height - a.height) / ref.divisor;
  bars.hinge_height = std::abs(bp.hinge - ap.hinge) / ref.divisor;
  return bars;
}

}  // namespace

EquivalentErrorBars missing_error_bars(std::size_t oscillators, const std::string& reason) {
  EquivalentErrorBars bars;
  bars.oscillators.assign(oscillators, OscillatorErrorBars{{}, {}, {}, reason});
  for (PlaneErrorBars& p : bars.planes) p.reason = reason;
  return bars;
}

EquivalentErrorBars equivalent_error_bars(const LiquidCoupling& liquid, int N, const EquivalentModelOptions& options,
                                          const ShapeReference& other, const std::vector<bool>& trusted) {
  EquivalentModelOptions fine_options = options;
  fine_options.fit = false;
  EquivalentModelOptions other_options = fine_options;
  other_options.bottom = other.bottom;
  const ReducedModel fine_reduced = build_reduced_model(truncate_coupling(liquid, N), N, true, false);
  const ReducedModel other_reduced = build_reduced_model(reordered(other.liquid, liquid, other.mode_map, N), N, true, false);
  EquivalentModel models[2][2];  // [fine, other][spring-mass, pendulum]
  for (int k = 0; k < 2; ++k) {
    const EquivalentModelType type = k == 0 ? EquivalentModelType::spring_mass : EquivalentModelType::pendulum;
    fine_options.type = other_options.type = type;
    models[0][k] = closed_form_equivalent_model(fine_reduced, fine_options);
    models[1][k] = closed_form_equivalent_model(other_reduced, other_options);
  }
  EquivalentErrorBars bars;
  bars.method = other.method;
  std::string plane_reason;
  for (const EquivalentOscillator& o : models[0][0].oscillators) {
    bars.oscillators.push_back(oscillator_bars(o, models[0][0], models[0][1], models[1][0], models[1][1], other, trusted));
    if (!bars.oscillators.back().mass && plane_reason.empty())
      plane_reason = "oscillator " + std::to_string(bars.oscillators.size()) + ": " + bars.oscillators.back().reason;
  }
  for (int n = 0; n < N && plane_reason.empty(); ++n)
    if (n >= int(trusted.size()) || !trusted[std::size_t(n)] || n >= int(other.mode_map.size()) || other.mode_map[std::size_t(n)] < 0)
      plane_reason = "mode " + std::to_string(n + 1) + " (in m_0 through the omitted slosh masses) is unmatched or untrusted";
  const EquivalentModel &fine = models[0][0], &coarse = models[1][0];
  for (int k = 0; k < 2; ++k) {
    PlaneErrorBars& p = bars.planes[std::size_t(k)];
    if (!plane_reason.empty()) {
      p.reason = plane_reason;
      continue;
    }
    const PlanarFixedPart &a = fine.planar_fixed[std::size_t(k)], &b = coarse.planar_fixed[std::size_t(k)];
    p.mass = std::abs(b.mass - a.mass) / other.divisor;
    p.height = std::abs(height_of(coarse, fine, b.height) - height_of(fine, coarse, a.height)) / other.divisor;
    p.pitch_inertia = std::abs(b.pitch_inertia - a.pitch_inertia) / other.divisor;
  }
  return bars;
}

}  // namespace sloshfem
