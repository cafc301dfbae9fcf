#include "coupling/reduced_cylinder_reference.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

// Enough roots that the neglected tail of the I_l series, about 1/(4 pi^5 S^4), is below 1e-17
// of the sum.
constexpr int kInertiaSeriesTerms = 4000;

double j1_prime(double x) { return std::cyl_bessel_j(0.0, x) - std::cyl_bessel_j(1.0, x) / x; }

const std::vector<double>& series_roots() {
  static const std::vector<double> roots = [] {
    std::vector<double> k(kInertiaSeriesTerms);
    for (int s = 1; s <= kInertiaSeriesTerms; ++s) k[s - 1] = bessel_j1_prime_zero(s);
    return k;
  }();
  return roots;
}

}  // namespace

double bessel_j1_prime_zero(int s) {
  if (s < 1) throw InputError("bessel_j1_prime_zero: root index must be >= 1, got " + std::to_string(s));
  const double pi = std::numbers::pi;
  const double b = (s - 0.25) * pi;
  double x = b - 7.0 / (8.0 * b);  // McMahon: beta - (mu + 3)/(8 beta), mu = 4 nu^2 = 4
  for (int it = 0; it < 50; ++it) {
    const double f = j1_prime(x);
    // Bessel's equation gives J1'' = -J1'/x - (1 - 1/x^2) J1.
    const double df = -f / x - (1.0 - 1.0 / (x * x)) * std::cyl_bessel_j(1.0, x);
    const double dx = f / df;
    x -= dx;
    // std::cyl_bessel_j is accurate to ~1e-15 relative near large roots, so Newton ends in a
    // rounding-level cycle there rather than at a fixed point.
    if (std::abs(dx) <= 1e-13 * x) return x;
  }
  throw NumericalError("bessel_j1_prime_zero: Newton did not converge for root " + std::to_string(s));
}

LiquidCoupling upright_cylinder_coupling(const CylinderReferenceSpec& spec) {
  if (!(spec.radius > 0.0) || !(spec.depth > 0.0) || !(spec.density > 0.0) || !(spec.g > 0.0))
    throw InputError("upright_cylinder_coupling: radius, depth, density and g must be > 0");
  if (!spec.reference_point.allFinite()) throw InputError("upright_cylinder_coupling: reference_point must be finite");
  if (spec.radial_modes < 0) throw InputError("upright_cylinder_coupling: radial_modes must be >= 0");
  const double pi = std::numbers::pi;
  const double R = spec.radius, h = spec.depth, rho = spec.density, H = h / R;

  LiquidCoupling c;
  c.density = rho;
  c.g = spec.g;
  c.up = Eigen::Vector3d::UnitZ();
  c.liquid_mass = rho * pi * R * R * h;
  c.xi = spec.reference_point;
  c.frozen_cg = Eigen::Vector3d(0.0, 0.0, 0.5 * h);
  c.surface_centroid = Eigen::Vector3d(0.0, 0.0, h);
  c.ell0 = c.frozen_cg - c.xi;
  c.body_mass = spec.body_mass;
  c.body_inertia = spec.body_inertia;

  const Eigen::Matrix3d steiner = c.liquid_mass * (c.ell0.squaredNorm() * Eigen::Matrix3d::Identity() -
                                                   c.ell0 * c.ell0.transpose());
  const double mL = c.liquid_mass;
  c.frozen_inertia = Eigen::Vector3d(mL * (3 * R * R + h * h) / 12, mL * (3 * R * R + h * h) / 12, mL * R * R / 2)
                         .asDiagonal();
  c.frozen_inertia += steiner;

  double series = 0.0;
  const std::vector<double>& roots = series_roots();
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {  // smallest terms first
    const double k = *it;
    series += std::tanh(0.5 * k * H) / (k * k * k * (k * k - 1.0));
  }
  const double Ic = rho * std::pow(R, 5) * pi * (H * H * H / 12.0 - 0.75 * H + 16.0 * series);
  c.liquid_inertia = Eigen::Vector3d(Ic, Ic, 0.0).asDiagonal();
  c.liquid_inertia += steiner;

  const int n = 2 * spec.radial_modes;
  c.lambda.resize(n);
  c.c_alpha = Eigen::MatrixXd::Zero(n, 3);
  c.c_beta = Eigen::MatrixXd::Zero(n, 3);
  c.c_tilde = Eigen::MatrixXd::Zero(n, 3);
  for (int s = 1; s <= spec.radial_modes; ++s) {
    const double k = s <= kInertiaSeriesTerms ? roots[s - 1] : bessel_j1_prime_zero(s);
    const double lambda = k / R * std::tanh(k * H);
    const double mu = rho / lambda;
    const double slosh_mass = 2.0 * rho * pi * R * R * R * std::tanh(k * H) / (k * (k * k - 1.0));
    const double ca = std::sqrt(slosh_mass * mu);
    const Eigen::Vector3d arm = Eigen::Vector3d(0.0, 0.0, h - 2.0 * R / k * std::tanh(0.5 * k * H)) - c.xi;
    for (int member = 0; member < 2; ++member) {
      const int row = 2 * (s - 1) + member;
      const Eigen::Vector3d alpha = ca * (member == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
      c.lambda(row) = lambda;
      c.c_alpha.row(row) = alpha.transpose();
      c.c_beta.row(row) = arm.cross(alpha).transpose();
      c.c_tilde.row(row) = (alpha / rho).cross(c.up).transpose();
    }
  }
  return c;
}

}  // namespace sloshfem
