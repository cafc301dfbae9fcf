#include "coupling/damping.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "fem/errors.hpp"

namespace sloshfem {

Eigen::VectorXd DampingEstimate::zeta() const {
  Eigen::VectorXd z(modes.size());
  for (size_t n = 0; n < modes.size(); ++n) z(static_cast<Eigen::Index>(n)) = modes[n].zeta;
  return z;
}

DampingEstimate boundary_layer_damping(const ModeDissipationIntegrals& in, double nu, double g, double length,
                                       bool contaminated_surface) {
  if (!(nu > 0.0) || !std::isfinite(nu)) throw std::invalid_argument("damping: kinematic viscosity must be > 0");
  DampingEstimate d;
  d.kinematic_viscosity = nu;
  d.contaminated_surface = contaminated_surface;
  d.length = length;
  d.galilei_number = length > 0.0 ? std::sqrt(g * length * length * length) / nu : 0.0;
  const bool fe_hessian = in.hessian.size() == in.omega.size();
  for (Eigen::Index n = 0; n < in.omega.size(); ++n) {
    const double w = in.omega(n), E = in.energy(n);
    if (!(w > 0.0) || !(E > 0.0)) throw NumericalError("damping: mode " + std::to_string(n + 1) + " has no energy");
    ModeDampingEstimate m;
    m.method = "boundary_layer";
    const double layer = 0.5 * std::sqrt(nu / (2.0 * w)) / E;
    m.zeta_wall = layer * in.wall(n);
    m.zeta_surface_film = layer * in.surface(n);
    m.interior_method = fe_hessian ? "fe_hessian" : "lamb_deep_water";
    m.zeta_interior = fe_hessian ? nu * in.hessian(n) / (w * E) : 2.0 * nu * in.lambda(n) * in.lambda(n) / w;
    m.zeta = m.zeta_wall + m.zeta_interior + (contaminated_surface ? m.zeta_surface_film : 0.0);
    m.boundary_layer_thickness = std::sqrt(2.0 * nu / w);
    d.modes.push_back(m);
  }
  d.validity =
      "laminar Stokes layers thin against the tank (delta << L) and small amplitudes; no contact-line, meniscus or "
      "baffle dissipation; accurate to tens of percent against experiments (docs/damping.md)";
  return d;
}

double stephens_damping_ratio(double nu, double radius, double depth, double g) {
  const double x = 1.84 * depth / radius;
  return 0.79 * std::sqrt(nu) * std::pow(radius, -0.75) * std::pow(g, -0.25) *
         (1.0 + 0.318 / std::sinh(x) * (1.0 + (1.0 - depth / radius) / std::cosh(x)));
}

double mikishev_damping_ratio(double nu, double radius, double g) {
  return 0.83 * std::sqrt(nu) * std::pow(radius, -0.75) * std::pow(g, -0.25);
}

double mikishev_sphere_damping_ratio(double nu, double radius, double depth, double g) {
  const double x = depth / radius;
  if (!(x > 0.0 && x < 2.0)) throw std::invalid_argument("sphere damping correlation: depth must lie in (0, 2R)");
  const double B = 1e4 * nu / (std::sqrt(g) * std::pow(2.0 * radius, 1.5));
  const double fill = x <= 1.0 ? 1.0 / x : (1.0 + 0.46 * (2.0 - x)) / (1.46 * (2.0 - x));
  return 0.131 * std::pow(B, 0.359) * fill / (2.0 * std::numbers::pi);
}

Eigen::Matrix<std::complex<double>, 6, 6> damped_dynamic_mass(const DynamicMassModel& model, const Eigen::VectorXd& zeta,
                                                             double omega) {
  if (!std::isfinite(omega)) throw std::invalid_argument("damped dynamic mass: omega must be finite");
  if (zeta.size() != model.pole_omega.size()) throw std::invalid_argument("damped dynamic mass: one damping ratio per mode");
  Eigen::Matrix<std::complex<double>, 6, 6> D = model.high_frequency_mass.cast<std::complex<double>>();
  for (Eigen::Index n = 0; n < model.pole_omega.size(); ++n) {
    const double wn = model.pole_omega(n);
    const std::complex<double> num(wn * wn, 2.0 * zeta(n) * wn * omega);
    const std::complex<double> den(wn * wn - omega * omega, 2.0 * zeta(n) * wn * omega);
    if (std::abs(den) <= 1e-12 * wn * wn)
      throw NumericalError("damped dynamic mass: omega = " + std::to_string(omega) + " rad/s is an undamped pole");
    const Vector6d w = model.pole_vectors.col(n);
    D += (num / (model.modal_mass(n) * den)) * (w * w.transpose()).cast<std::complex<double>>();
  }
  return D;
}

StateSpaceModel build_damped_state_space(const DynamicMassModel& model, const Eigen::VectorXd& zeta) {
  if (zeta.size() != model.pole_omega.size()) throw std::invalid_argument("damped state space: one damping ratio per mode");
  StateSpaceModel ss = build_state_space(model);
  const Eigen::Index N = model.pole_omega.size();
  for (Eigen::Index n = 0; n < N; ++n) {
    const double c = 2.0 * zeta(n) * model.pole_omega(n);
    ss.A(N + n, N + n) = -c;
    ss.C.col(N + n) = -c * model.pole_vectors.col(n);
  }
  return ss;
}

std::vector<OscillatorDamper> oscillator_dampers(const EquivalentModel& model, const Eigen::VectorXd& zeta) {
  std::vector<OscillatorDamper> out;
  for (const auto& o : model.oscillators) {
    OscillatorDamper d;
    const int first = o.modes.front(), second = o.modes.back();
    if (first >= zeta.size() || second >= zeta.size()) throw std::invalid_argument("oscillator dampers: one damping ratio per mode");
    d.zeta = zeta(first);
    d.c = 2.0 * d.zeta * o.mass * o.omega;
    d.zeta_y = zeta(second);
    d.c_y = 2.0 * d.zeta_y * o.mass * o.omega_y;
    out.push_back(d);
  }
  return out;
}

void attach_oscillator_damping(EquivalentModel& model, const Eigen::VectorXd& zeta) {
  const std::vector<OscillatorDamper> dampers = oscillator_dampers(model, zeta);
  for (size_t i = 0; i < dampers.size(); ++i) {
    model.oscillators[i].zeta = dampers[i].zeta;
    model.oscillators[i].zeta_y = dampers[i].zeta_y;
  }
}

Eigen::Matrix<std::complex<double>, 6, 6> damped_mechanical_dynamic_mass(const EquivalentModel& model,
                                                                        const std::vector<OscillatorDamper>& dampers,
                                                                        double omega, const Eigen::Vector3d& point) {
  if (dampers.size() != model.oscillators.size()) throw std::invalid_argument("damped D_mech: one damper per oscillator");
  Eigen::Matrix<std::complex<double>, 6, 6> D = mechanical_high_frequency_mass(model, point).cast<std::complex<double>>();
  for (size_t i = 0; i < model.oscillators.size(); ++i) {
    const EquivalentOscillator& o = model.oscillators[i];
    struct Swing {
      Eigen::Vector3d e, hinge;
      double omega, zeta;
    };
    std::vector<Swing> swings = {{o.axis, o.hinge_position, o.omega, dampers[i].zeta}};
    if (o.direction == "xy")
      swings = {{model.lateral_x, o.hinge_position, o.omega, dampers[i].zeta},
                {model.lateral_y, o.hinge_position_y, o.omega_y, dampers[i].zeta_y}};
    for (const Swing& s : swings) {
      const std::complex<double> num(s.omega * s.omega, 2.0 * s.zeta * s.omega * omega);
      const std::complex<double> den(s.omega * s.omega - omega * omega, 2.0 * s.zeta * s.omega * omega);
      if (std::abs(den) <= 1e-12 * s.omega * s.omega)
        throw NumericalError("damped D_mech: omega = " + std::to_string(omega) + " rad/s is an undamped pole");
      Vector6d V;
      V << s.e, (s.hinge - point).cross(s.e);
      D += (o.mass * num / den) * (V * V.transpose()).cast<std::complex<double>>();
    }
  }
  return D;
}

}  // namespace sloshfem
