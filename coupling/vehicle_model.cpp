#include "coupling/vehicle_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coupling/reduced_model.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

Eigen::Matrix3d rotate_tensor(const Eigen::Matrix3d& R, const Eigen::Matrix3d& I) { return R * I * R.transpose(); }

// Parallel-axis shift of an inertia-like tensor of mass m from a point at -ell0 of the cg to a
// point at -ell0_new of it: I + m ([ell0 x]^2 - [ell0_new x]^2).
Eigen::Matrix3d shift_inertia(const Eigen::Matrix3d& I, double m, const Eigen::Vector3d& ell0,
                              const Eigen::Vector3d& ell0_new) {
  const Eigen::Matrix3d L = cross_matrix(ell0), Ln = cross_matrix(ell0_new);
  return I + m * (L * L - Ln * Ln);
}

// Sums the exact surface moments of the stacked tanks (rho-weighted, so densities may differ); the
// vehicle has them only when every tank has them.
void add_surface_moments(LiquidCoupling& v, const LiquidCoupling& tank, bool first) {
  if (first) {
    v.surface_moments = tank.surface_moments;
    return;
  }
  if (!v.surface_moments || !tank.surface_moments) {
    v.surface_moments.reset();
    return;
  }
  FreeSurfaceMoments& m = *v.surface_moments;
  m.tilt += tank.surface_moments->tilt;
  m.translation += tank.surface_moments->translation;
  if (m.rotation && tank.surface_moments->rotation)
    *m.rotation += *tank.surface_moments->rotation;
  else
    m.rotation.reset();
}

void append_rows(Eigen::MatrixXd& to, const Eigen::MatrixXd& rows) {
  const Eigen::Index old = to.rows();
  to.conservativeResize(old + rows.rows(), 3);
  to.bottomRows(rows.rows()) = rows;
}

}  // namespace

LiquidCoupling place_coupling(const LiquidCoupling& tank, const TankPlacement& placement) {
  const Eigen::Matrix3d& R = placement.rotation;
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-12 || R.determinant() < 0)
    throw std::invalid_argument("place_coupling: rotation is not a proper rotation");
  auto point = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return placement.position + R * x; };
  LiquidCoupling c = tank;
  c.up = R * tank.up;
  c.xi = point(tank.xi);
  c.frozen_cg = point(tank.frozen_cg);
  c.surface_centroid = point(tank.surface_centroid);
  c.ell0 = R * tank.ell0;
  c.liquid_inertia = rotate_tensor(R, tank.liquid_inertia);
  c.frozen_inertia = rotate_tensor(R, tank.frozen_inertia);
  c.body_inertia = rotate_tensor(R, tank.body_inertia);
  // Row n of each coupling matrix is a body-frame vector (axial for c_beta, which a proper
  // rotation carries like the others).
  c.c_alpha = tank.c_alpha * R.transpose();
  c.c_beta = tank.c_beta * R.transpose();
  c.c_tilde = tank.c_tilde * R.transpose();
  if (tank.surface_moments) {
    FreeSurfaceMoments& m = *c.surface_moments;
    m.tilt = rotate_tensor(R, m.tilt);
    m.translation = rotate_tensor(R, m.translation);
    if (m.rotation) m.rotation = rotate_tensor(R, *m.rotation);
  }
  return c;
}

LiquidCoupling move_reference_point(const LiquidCoupling& coupling, const Eigen::Vector3d& xi_new) {
  if (coupling.body_mass != 0.0 || !coupling.body_inertia.isZero(0.0))
    throw std::invalid_argument("move_reference_point: the coupling carries a body; move the liquid alone");
  const Eigen::Vector3d d = coupling.xi - xi_new;
  LiquidCoupling c = coupling;
  c.xi = xi_new;
  c.ell0 = coupling.ell0 + d;
  // c_beta'[n] = c_beta[n] + d x c_alpha[n], rows as vectors.
  c.c_beta = coupling.c_beta + coupling.c_alpha * cross_matrix(d).transpose();
  c.liquid_inertia = shift_inertia(coupling.liquid_inertia, coupling.liquid_mass, coupling.ell0, c.ell0);
  c.frozen_inertia = shift_inertia(coupling.frozen_inertia, coupling.liquid_mass, coupling.ell0, c.ell0);
  // S and P do not involve xi; T = Q + Q^T - E with Q = rho int alpha~ beta^T and beta' = beta + [d x] alpha.
  if (c.surface_moments && c.surface_moments->rotation) {
    const Eigen::Matrix3d dQ = c.surface_moments->translation * cross_matrix(d).transpose();
    *c.surface_moments->rotation += dQ + dQ.transpose();
  }
  return c;
}

LiquidCoupling stack_vehicle_coupling(const std::vector<LiquidCoupling>& tanks, const RigidBody& body,
                                      std::vector<VehicleModeBlock>* blocks) {
  if (tanks.empty()) throw std::invalid_argument("vehicle model: no tanks");
  const LiquidCoupling& first = tanks.front();
  LiquidCoupling v;
  v.density = first.density;
  v.g = first.g;
  v.up = first.up;
  v.xi = body.cg;
  v.surface_centroid = first.surface_centroid;
  v.body_mass = body.mass;
  v.body_inertia = body.inertia;
  v.c_alpha.resize(0, 3);
  v.c_beta.resize(0, 3);
  v.c_tilde.resize(0, 3);
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  std::vector<double> lambdas;
  if (blocks) blocks->clear();
  const double length = 1.0 + body.cg.norm();
  for (std::size_t t = 0; t < tanks.size(); ++t) {
    const LiquidCoupling& c = tanks[t];
    const std::string which = "vehicle: tank " + std::to_string(t + 1) + ": ";
    if ((c.xi - body.cg).norm() > 1e-9 * (length + c.xi.norm()))
      throw std::invalid_argument(which + "coupling is not about the body cg (move_reference_point first)");
    if (std::abs(c.g - first.g) > 1e-12 * first.g || (c.up - first.up).norm() > 1e-12)
      throw std::invalid_argument(which + "apparent acceleration differs from the first tank's");
    const double s = std::sqrt(first.density / c.density);
    if (blocks) blocks->push_back({int(lambdas.size()), int(c.lambda.size()), s});
    for (Eigen::Index n = 0; n < c.lambda.size(); ++n) lambdas.push_back(c.lambda(n));
    append_rows(v.c_alpha, s * c.c_alpha);
    append_rows(v.c_beta, s * c.c_beta);
    append_rows(v.c_tilde, c.c_tilde / s);
    add_surface_moments(v, c, t == 0);
    v.liquid_mass += c.liquid_mass;
    moment += c.liquid_mass * c.frozen_cg;
    v.liquid_inertia += c.liquid_inertia;
    v.frozen_inertia += c.frozen_inertia;
  }
  v.lambda = Eigen::Map<const Eigen::VectorXd>(lambdas.data(), Eigen::Index(lambdas.size()));
  v.frozen_cg = moment / v.liquid_mass;
  v.ell0 = v.frozen_cg - v.xi;
  return v;
}

EquivalentModel place_equivalent_model(const EquivalentModel& model, const TankPlacement& placement) {
  const Eigen::Matrix3d& R = placement.rotation;
  auto point = [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return placement.position + R * x; };
  EquivalentModel m = model;
  m.up = R * model.up;
  m.lateral_x = R * model.lateral_x;
  m.lateral_y = R * model.lateral_y;
  m.liquid_cg = point(model.liquid_cg);
  m.load_point = point(model.load_point);
  m.fixed_position = point(model.fixed_position);
  m.fixed_inertia = rotate_tensor(R, model.fixed_inertia);
  m.fixed_inertia_about_cg = rotate_tensor(R, model.fixed_inertia_about_cg);
  for (PlanarFixedPart& plane : m.planar_fixed) plane.axis = R * plane.axis;
  for (EquivalentOscillator& o : m.oscillators) {
    o.axis = R * o.axis;
    o.mass_position = point(o.mass_position);
    o.hinge_position = point(o.hinge_position);
    o.hinge_position_y = point(o.hinge_position_y);
  }
  return m;
}

Matrix6d change_of_point(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Matrix6d T = Matrix6d::Identity();
  T.topRightCorner<3, 3>() = -cross_matrix(from - to);
  return T;
}

}  // namespace sloshfem
