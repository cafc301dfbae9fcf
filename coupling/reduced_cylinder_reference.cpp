#include "coupling/reduced_cylinder_reference.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace sloshfem {

LiquidCoupling upright_cylinder_coupling(const CylinderReferenceSpec& spec) {
  if (!(spec.radius > 0.0) || !(spec.depth > 0.0) || !(spec.density > 0.0) || !(spec.g > 0.0))
    throw std::invalid_argument("upright_cylinder_coupling: radius, depth, density and g must be > 0");
  if (!spec.reference_point.allFinite())
    throw std::invalid_argument("upright_cylinder_coupling: reference_point must be finite");
  if (spec.radial_modes < 0) throw std::invalid_argument("upright_cylinder_coupling: radial_modes must be >= 0");
  const double pi = std::numbers::pi;
  const double R = spec.radius, h = spec.depth, rho = spec.density;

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

  const double Ic = cylinder_liquid_inertia(rho, R, h);
  c.liquid_inertia = Eigen::Vector3d(Ic, Ic, 0.0).asDiagonal();
  c.liquid_inertia += steiner;

  const int n = 2 * spec.radial_modes;
  c.lambda.resize(n);
  c.c_alpha = Eigen::MatrixXd::Zero(n, 3);
  c.c_beta = Eigen::MatrixXd::Zero(n, 3);
  c.c_tilde = Eigen::MatrixXd::Zero(n, 3);
  for (int s = 1; s <= spec.radial_modes; ++s) {
    const DodgeOscillator dodge = dodge_cylinder_oscillator(s, R, h, spec.g);
    const double lambda = cylinder_lambda(1, s, R, h);
    const double mu = rho / lambda;
    const double slosh_mass = dodge.mass_ratio * c.liquid_mass;
    const double ca = std::sqrt(slosh_mass * mu);
    const Eigen::Vector3d arm = Eigen::Vector3d(0.0, 0.0, 0.5 * h + dodge.height) - c.xi;
    for (int member = 0; member < 2; ++member) {
      const int row = 2 * (s - 1) + member;
      const Eigen::Vector3d alpha = ca * (member == 0 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
      c.lambda(row) = lambda;
      c.c_alpha.row(row) = alpha.transpose();
      c.c_beta.row(row) = arm.cross(alpha).transpose();
      c.c_tilde.row(row) = (alpha / rho).cross(c.up).transpose();
    }
  }
  if (spec.surface_moments) {
    const double I_Gamma = pi * std::pow(R, 4) / 4.0;
    FreeSurfaceMoments m;
    m.tilt = rho * I_Gamma * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
    m.translation << 0.0, rho * I_Gamma, 0.0, -rho * I_Gamma, 0.0, 0.0, 0.0, 0.0, 0.0;  // -rho I_Gamma [e_z x]
    c.surface_moments = m;
  }
  return c;
}

}  // namespace sloshfem
