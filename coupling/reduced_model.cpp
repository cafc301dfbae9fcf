#include "coupling/reduced_model.hpp"

#include <cmath>
#include <string>

#include "fem/errors.hpp"

namespace sloshfem {

namespace {

void require_finite(const Eigen::MatrixXd& m, const char* what) {
  if (!m.allFinite()) throw NumericalError(std::string("LiquidCoupling: ") + what + " has non-finite entries");
}

// Inertias from the FE side are Gram matrices summed in floating point: accept rounding-level
// asymmetry (and remove it, so that M_r is exactly symmetric), refuse anything larger.
Eigen::Matrix3d symmetric_inertia(const Eigen::Matrix3d& I, const char* what) {
  const double asym = (I - I.transpose()).norm();
  if (asym > 1e-9 * I.norm())
    throw NumericalError(std::string("LiquidCoupling: ") + what + " is not symmetric (|I - I^T| = " +
                         std::to_string(asym) + ")");
  return 0.5 * (I + I.transpose());
}

void validate(const LiquidCoupling& c) {
  if (!(c.density > 0.0) || !std::isfinite(c.density)) throw NumericalError("LiquidCoupling: density must be > 0");
  if (!(c.g > 0.0) || !std::isfinite(c.g)) throw NumericalError("LiquidCoupling: g must be > 0");
  if (!(c.liquid_mass > 0.0) || !std::isfinite(c.liquid_mass))
    throw NumericalError("LiquidCoupling: liquid_mass must be > 0");
  if (!(c.body_mass >= 0.0) || !std::isfinite(c.body_mass))
    throw NumericalError("LiquidCoupling: body_mass must be >= 0");
  if (!c.up.allFinite() || std::abs(c.up.norm() - 1.0) > 1e-9)
    throw NumericalError("LiquidCoupling: up must be a unit vector");
  const Eigen::Index n = c.lambda.size();
  if (c.c_alpha.rows() != n || c.c_beta.rows() != n || c.c_tilde.rows() != n || c.c_alpha.cols() != 3 ||
      c.c_beta.cols() != 3 || c.c_tilde.cols() != 3)
    throw NumericalError("LiquidCoupling: lambda (" + std::to_string(n) +
                         ") and c_alpha, c_beta, c_tilde (N x 3) disagree in size");
  require_finite(c.lambda, "lambda");
  require_finite(c.c_alpha, "c_alpha");
  require_finite(c.c_beta, "c_beta");
  require_finite(c.c_tilde, "c_tilde");
  require_finite(c.liquid_inertia, "liquid_inertia");
  require_finite(c.body_inertia, "body_inertia");
  require_finite(c.xi, "xi");
  require_finite(c.ell0, "ell0");
  require_finite(c.frozen_cg, "frozen_cg");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(c.lambda(i) > 0.0))
      throw NumericalError("LiquidCoupling: lambda[" + std::to_string(i) + "] must be > 0 (constant mode dropped)");
  const double scale = c.frozen_cg.norm() + c.xi.norm() + c.ell0.norm();
  if ((c.ell0 - (c.frozen_cg - c.xi)).norm() > 1e-9 * scale)
    throw NumericalError("LiquidCoupling: ell0 differs from frozen_cg - xi (`f-zero`)");
}

}  // namespace

Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Matrix3d gravity_rotation_stiffness(double liquid_mass, const Eigen::Vector3d& g0,
                                           const Eigen::Vector3d& ell0) {
  return liquid_mass * (g0.dot(ell0) * Eigen::Matrix3d::Identity() -
                        0.5 * (g0 * ell0.transpose() + ell0 * g0.transpose()));
}

namespace {

// The static residual of the modes beyond the model's N (ReducedModel::static_residual_mass).
void add_static_residual(ReducedModel& r, const FreeSurfaceMoments& exact) {
  const Eigen::MatrixXd& Ct = r.c_tilde;
  const Eigen::Matrix3d truncated_translation = Ct.transpose() * r.c_alpha;
  r.static_residual_mass.block<3, 3>(3, 0) = truncated_translation - exact.translation;
  r.static_residual_mass.block<3, 3>(0, 3) = r.static_residual_mass.block<3, 3>(3, 0).transpose();
  if (exact.rotation) {
    const Eigen::Matrix3d cross = Ct.transpose() * r.c_beta;
    const Eigen::Matrix3d truncated_rotation =
        cross + cross.transpose() - Ct.transpose() * r.modal_mass.asDiagonal() * Ct;
    const Eigen::Matrix3d d = truncated_rotation - *exact.rotation;
    r.static_residual_mass.block<3, 3>(3, 3) = 0.5 * (d + d.transpose());
  }
  const Eigen::Matrix3d dK = r.modal_stiffness * Ct.transpose() * Ct - r.g * exact.tilt;
  r.static_residual_stiffness = 0.5 * (dK + dK.transpose());
  r.liquid_rigid_mass += r.static_residual_mass;
  r.rotation_stiffness += r.static_residual_stiffness;
  r.static_correction = true;
}

}  // namespace

ReducedModel build_reduced_model(const LiquidCoupling& coupling, int num_modes, bool gravity_stiffness,
                                 bool static_correction) {
  validate(coupling);
  const int available = static_cast<int>(coupling.lambda.size());
  if (num_modes < 0 || num_modes > available)
    throw std::invalid_argument("reduced model: number of modes " + std::to_string(num_modes) + " outside [0, " +
                     std::to_string(available) + "] (modes available from the modal solve)");
  const int N = num_modes;
  const double rho = coupling.density, g = coupling.g, mL = coupling.liquid_mass;

  ReducedModel r;
  r.num_modes = N;
  r.gravity_stiffness = gravity_stiffness;
  r.density = rho;
  r.g = g;
  r.liquid_mass = mL;
  r.up = coupling.up;
  r.xi = coupling.xi;
  r.ell0 = coupling.ell0;
  r.modal_stiffness = rho * g;
  r.modal_mass = rho * coupling.lambda.head(N).cwiseInverse();
  r.omega = (g * coupling.lambda.head(N)).cwiseSqrt();
  r.c_alpha = coupling.c_alpha.topRows(N);
  r.c_beta = coupling.c_beta.topRows(N);
  r.c_tilde = coupling.c_tilde.topRows(N);

  const Eigen::Matrix3d L = cross_matrix(coupling.ell0);
  const Eigen::Matrix3d Il = symmetric_inertia(coupling.liquid_inertia, "liquid_inertia");
  const Eigen::Matrix3d Is = symmetric_inertia(coupling.body_inertia, "body_inertia");
  r.liquid_rigid_mass.topLeftCorner<3, 3>() = mL * Eigen::Matrix3d::Identity();
  r.liquid_rigid_mass.topRightCorner<3, 3>() = -mL * L;
  r.liquid_rigid_mass.bottomLeftCorner<3, 3>() = mL * L;
  r.liquid_rigid_mass.bottomRightCorner<3, 3>() = Il;
  r.body_mass.topLeftCorner<3, 3>() = coupling.body_mass * Eigen::Matrix3d::Identity();
  r.body_mass.bottomRightCorner<3, 3>() = Is;
  if (gravity_stiffness) r.rotation_stiffness = gravity_rotation_stiffness(mL, -g * coupling.up, coupling.ell0);
  if (static_correction && coupling.surface_moments) add_static_residual(r, *coupling.surface_moments);

  // `matrice-M` projected on (zeta_1..zeta_N, rigid dofs); both triangles are written from the
  // same numbers so that M_r and K_r are symmetric to the last bit.
  const int n = N + 6;
  r.M = Eigen::MatrixXd::Zero(n, n);
  r.M.topLeftCorner(N, N) = r.modal_mass.asDiagonal();
  r.M.block(0, N, N, 3) = r.c_alpha;
  r.M.block(0, N + 3, N, 3) = r.c_beta;
  r.M.block(N, 0, 3, N) = r.c_alpha.transpose();
  r.M.block(N + 3, 0, 3, N) = r.c_beta.transpose();
  r.M.bottomRightCorner<6, 6>() = r.liquid_rigid_mass + r.body_mass;

  // `matrice-K` projected likewise: rho g on the modes, rho g alpha~ coupling modes and theta.
  r.K = Eigen::MatrixXd::Zero(n, n);
  r.K.topLeftCorner(N, N) = r.modal_stiffness * Eigen::MatrixXd::Identity(N, N);
  r.K.block(0, N + 3, N, 3) = r.modal_stiffness * r.c_tilde;
  r.K.block(N + 3, 0, 3, N) = r.modal_stiffness * r.c_tilde.transpose();
  r.K.bottomRightCorner<3, 3>() = r.rotation_stiffness;

  for (int i = 0; i < N; ++i) {
    r.dof_names.push_back("a" + std::to_string(i + 1));
    r.dof_units.push_back("m^2");
  }
  for (const char* s : {"xi_x", "xi_y", "xi_z"}) {
    r.dof_names.push_back(s);
    r.dof_units.push_back("m");
  }
  for (const char* s : {"theta_x", "theta_y", "theta_z"}) {
    r.dof_names.push_back(s);
    r.dof_units.push_back("rad");
  }
  return r;
}

Eigen::VectorXd reduced_force(const ReducedModel& model, const Eigen::Vector3d& force,
                              const Eigen::Vector3d& point) {
  Eigen::VectorXd F = Eigen::VectorXd::Zero(model.num_modes + 6);
  F.segment<3>(model.num_modes) = force;
  F.segment<3>(model.num_modes + 3) = (point - model.xi).cross(force);
  return F;
}

Vector6d liquid_load_on_tank(const ReducedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qdd) {
  const int N = model.num_modes;
  const auto a = q.head(N);
  const auto add = qdd.head(N);
  const Vector6d udd = qdd.segment<6>(N);
  Vector6d on_liquid = model.liquid_rigid_mass * udd;
  on_liquid.head<3>() += model.c_alpha.transpose() * add;
  on_liquid.tail<3>() += model.c_beta.transpose() * add + model.modal_stiffness * (model.c_tilde.transpose() * a) +
                         model.rotation_stiffness * q.segment<3>(N + 3);
  return -on_liquid;
}

ReducedEnergies reduced_energies(const ReducedModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const int N = model.num_modes;
  const auto a = q.head(N);
  const Eigen::Vector3d theta = q.segment<3>(N + 3);
  ReducedEnergies e;
  e.kinetic = 0.5 * qd.dot(model.M * qd);
  e.interaction = model.modal_stiffness * (0.5 * a.squaredNorm() + a.dot(model.c_tilde * theta));
  e.gravity = 0.5 * theta.dot(model.rotation_stiffness * theta);
  return e;
}

}  // namespace sloshfem
