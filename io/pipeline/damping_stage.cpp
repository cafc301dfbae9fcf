#include "io/pipeline/damping_stage.hpp"

#include "io/pipeline/baffle_damping_stage.hpp"

#include <cmath>
#include <string>
#include <vector>

#include "coupling/damping.hpp"
#include "coupling/flow_regime.hpp"
#include "fem/geometry.hpp"
#include "fem/meridian_viscous.hpp"
#include "fem/viscous_integrals.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "modal/analytic_modes.hpp"

namespace sloshfem {

namespace {

// Depth and radius when the tank is an upright circular cylinder (flat bottom) filled within its
// barrel: the case of the Stephens and Mikishev correlations.
std::optional<std::pair<double, double>> upright_cylinder(const TankAnalysis& a) {
  if (a.problem.shape.kind != ShapeKind::cylinder) return std::nullopt;
  if (std::abs(std::abs(a.problem.shape.axis.normalized().dot(a.plane.up)) - 1.0) > 1e-9) return std::nullopt;
  const double depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  if (!(depth > 0.0) || depth > a.problem.shape.length) return std::nullopt;
  return std::make_pair(a.problem.shape.radius, depth);
}

// The modes of the lowest-frequency pair: lambda within 1e-2 of the lowest one (the first lateral
// pair of a cylinder or a sphere is its lowest mode).
std::vector<Eigen::Index> first_pair(const TankAnalysis& a, double lambda) {
  std::vector<Eigen::Index> pair;
  for (Eigen::Index n = 0; n < a.quantities.lambda.size(); ++n)
    if (std::abs(a.quantities.lambda(n) - lambda) <= 1e-2 * lambda) pair.push_back(n);
  return pair;
}

void add_sphere_correlation(const TankAnalysis& a, DampingEstimate& d, double g) {
  const double R = a.problem.shape.radius;
  const double h = a.plane.offset - a.geometry->support_min(a.plane.up);
  if (!(h > 0.0 && h < 2.0 * R) || a.quantities.lambda.size() == 0) return;
  const auto pair = first_pair(a, a.quantities.lambda.minCoeff());
  for (const Eigen::Index n : pair) d.modes[n].mikishev_sphere = mikishev_sphere_damping_ratio(d.kinematic_viscosity, R, h, g);
  d.notes.push_back("sphere correlation (Mikishev & Dorozhkin, SP-106) on the " + std::to_string(pair.size()) +
                    " mode(s) of the first lateral pair, h/R = " + std::to_string(h / R));
}

void add_correlations(const TankAnalysis& a, DampingEstimate& d, double g) {
  if (a.problem.shape.kind == ShapeKind::sphere) return add_sphere_correlation(a, d, g);
  const auto cylinder = upright_cylinder(a);
  if (!cylinder) {
    d.notes.push_back("no correlation applies (Stephens and Mikishev: upright flat-bottomed circular cylinders and "
                      "spheres only)");
    return;
  }
  const auto [R, h] = *cylinder;
  // The first lateral pair: lambda_11 = (k/R) tanh(k h/R), k the first zero of J1'.
  const double k = 1.8411837813406593;
  const auto pair = first_pair(a, k / R * std::tanh(k * h / R));
  for (const Eigen::Index n : pair) {
    d.modes[n].stephens = stephens_damping_ratio(d.kinematic_viscosity, R, h, g);
    if (h >= R) d.modes[n].mikishev = mikishev_damping_ratio(d.kinematic_viscosity, R, g);
  }
  d.notes.push_back("correlations on the " + std::to_string(pair.size()) +
                    " mode(s) of the first lateral (1,1) pair; Stephens for all depths, Mikishev for h/R >= 1");
}

// The 3-D integrals of the 3-D modes on the meridian path: those of each meridian mode (theta
// done analytically) times the square of the 3-D mode's amplitude; the cos and sin modes of a pair
// share them.
void add_meridian_integrals(const MeridianAnalysis& m, ModeDissipationIntegrals& in) {
  const MeridianDissipationIntegrals per = meridian_dissipation_integrals(m.mesh, m.modes.u, m.modes.m);
  const MeridianModeExpansion& e = m.expansion;
  const Eigen::VectorXd c2 = e.amplitude.array().square();
  in.energy = c2.cwiseProduct(per.energy(e.meridian_index));
  in.wall = c2.cwiseProduct(per.wall(e.meridian_index));
  in.surface = c2.cwiseProduct(per.surface(e.meridian_index));
  in.hessian = c2.cwiseProduct(per.hessian(e.meridian_index));
}

// The integrals of the 3-D FE modes (the hessian with P2 only).
void add_volume_integrals(const TankAnalysis& a, ModeDissipationIntegrals& in) {
  const Eigen::MatrixXd& U = a.modes.potential;
  in.energy = (U.transpose() * (a.A * U)).diagonal();
  in.wall = boundary_gradient_energies(a.space, FacetSelection::wall, U);
  in.surface = boundary_gradient_energies(a.space, FacetSelection::free_surface, U);
  if (a.space.order == 2) in.hessian = hessian_energies(a.space, U);
}

}  // namespace

void run_damping_stage(TankAnalysis& a) {
  const double g = a.problem.gravity.norm();
  const SectionProperties surface = free_surface_section(*a.geometry, a.plane);
  a.flow_regime = flow_regime(a.problem.density, g, surface.area, a.quantities.lambda, a.problem.surface_tension,
                              a.problem.kinematic_viscosity);
  if (!a.problem.kinematic_viscosity) return;
  ModeDissipationIntegrals in;
  in.omega = a.quantities.omega;
  in.lambda = a.quantities.lambda;
  if (a.meridian)
    add_meridian_integrals(*a.meridian, in);
  else
    add_volume_integrals(a, in);
  a.damping = boundary_layer_damping(in, *a.problem.kinematic_viscosity, g, a.flow_regime->length, false);
  a.damping->liquid_name = a.problem.liquid_name;
  add_correlations(a, *a.damping, g);
  add_ring_baffle_damping(a, *a.damping);
}

}  // namespace sloshfem
