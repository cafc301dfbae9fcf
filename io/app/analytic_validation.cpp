#include "io/app/analytic_validation.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "coupling/dynamic_mass.hpp"
#include "fem/geometry.hpp"
#include "fem/lateral_axis.hpp"
#include "modal/analytic_modes.hpp"

namespace sloshfem {
namespace {

// Surface node coordinates in the tank frame (origin at the tank's reference point), x and y only.
Eigen::MatrixXd tank_frame_xy(const TankAnalysis& a, double x_shift, double y_shift) {
  const TankShape& shape = a.problem.shape;
  const Eigen::Matrix3d to_tank = tank_frame_rotation(shape.axis).transpose();
  Eigen::MatrixXd local(a.space.surface_nodes.size(), 2);
  for (Eigen::Index k = 0; k < local.rows(); ++k) {
    const Eigen::Vector3d x = to_tank * (a.space.nodes.row(a.space.surface_nodes[k]).transpose() - shape.origin);
    local(k, 0) = x.x() + x_shift;
    local(k, 1) = x.y() + y_shift;
  }
  return local;
}

ValidationRow make_row(const std::string& name, const std::string& quantity, double exact, double computed,
                       double scale, double tolerance) {
  return {name, quantity, exact, computed, std::abs(computed - exact) / std::max(std::abs(exact), scale), tolerance};
}

const EquivalentOscillator* oscillator_of(const EquivalentModel& model, int mode) {
  for (const auto& o : model.oscillators)
    for (int n : o.modes)
      if (n == mode) return &o;
  return nullptr;
}

std::string mode_quantity(const std::array<int, 2>& family, int index, double fraction, bool list_unmatched) {
  char quantity[64];
  if (list_unmatched)
    std::snprintf(quantity, sizeof quantity, "lambda(%d,%d) [mode %d, match %.3f]", family[0], family[1], index + 1,
                  fraction);
  else
    std::snprintf(quantity, sizeof quantity, "lambda(%d,%d) [mode %d]", family[0], family[1], index + 1);
  return quantity;
}

// Dodge's closed forms for the (1,n) oscillators of the fitted equivalent models.
void equivalent_rows(const TankAnalysis& a, const std::string& name, double depth, const Eigen::MatrixXd& local,
                     double tolerance, std::vector<ValidationRow>& rows) {
  const double R = a.problem.shape.radius, g = a.problem.gravity.norm();
  const double liquid_mass = a.stokes_zhukovsky.liquid_mass;
  for (int n = 1; n <= 3; ++n) {
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(1, n, R, local));
    if (fraction < 0.9) continue;
    const DodgeOscillator dodge = dodge_cylinder_oscillator(n, R, depth, g);
    const std::string id = std::to_string(n);
    if (a.spring_mass) {
      if (const EquivalentOscillator* o = oscillator_of(a.spring_mass->model, index)) {
        rows.push_back(make_row(name, "spring-mass omega_" + id, dodge.omega, o->omega, 0.0, tolerance));
        rows.push_back(make_row(name, "spring-mass m_" + id + "/m_L", dodge.mass_ratio, o->mass / liquid_mass, 0.0,
                                tolerance));
        rows.push_back(
            make_row(name, "spring-mass h_" + id + " above cg [m]", dodge.height, o->mass_height, R, tolerance));
      }
    }
    if (a.pendulum) {
      if (const EquivalentOscillator* o = oscillator_of(a.pendulum->model, index)) {
        rows.push_back(make_row(name, "pendulum L_" + id + " [m]", dodge.length, o->length, R, tolerance));
        rows.push_back(make_row(name, "pendulum hinge_" + id + " above cg [m]", dodge.height + dodge.length,
                                o->hinge_height, R, tolerance));
      }
    }
  }
}

}  // namespace

void cylinder_mode_rows(const TankAnalysis& a, const std::string& name, double depth, double liquid_mass,
                        const AnalyticTolerances& tol, bool list_unmatched, std::vector<ValidationRow>& rows) {
  const double R = a.problem.shape.radius;
  const Eigen::MatrixXd local = tank_frame_xy(a, 0.0, 0.0);
  for (std::size_t f = 0; f < kCylinderModeFamilies.size(); ++f) {
    const auto [m, n] = kCylinderModeFamilies[f];
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(m, n, R, local));
    if (!list_unmatched && fraction < 0.9) continue;
    rows.push_back(make_row(name, mode_quantity(kCylinderModeFamilies[f], index, fraction, list_unmatched),
                            cylinder_lambda(m, n, R, depth), a.quantities.lambda[index], 0.0,
                            f == 0 ? tol.first_mode : tol.modes));
    if (index < a.lambda_error_estimate.size()) rows.back().estimate = a.lambda_error_estimate[index];
  }
  // The (1,1) pair shares its slosh mass between x and y; the matched member carries it all
  // once aligned with a body axis, and the sum over x, y is rotation-invariant.
  const int first = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(1, 1, R, local)).first;
  rows.push_back(make_row(name, "slosh mass m1/mL (1,1)", cylinder_slosh_mass_ratio(1, R, depth),
                          a.quantities.slosh_mass.row(first).head<2>().sum() / liquid_mass, 0.0, tol.slosh_mass));
}

void box_mode_rows(const TankAnalysis& a, const std::string& name, double depth, const AnalyticTolerances& tol,
                   bool list_unmatched, std::vector<ValidationRow>& rows) {
  const double la = a.problem.shape.size.x(), lb = a.problem.shape.size.y();
  // The tank frame has the box's base centred on the axis: shift to x in [0, a], y in [0, b].
  const Eigen::MatrixXd local = tank_frame_xy(a, la / 2, lb / 2);
  for (const auto& ij : kBoxModeFamilies) {
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, box_mode_shape(ij[0], ij[1], la, lb, local));
    if (!list_unmatched && fraction < 0.9) continue;
    rows.push_back(make_row(name, mode_quantity(ij, index, fraction, list_unmatched),
                            box_lambda(ij[0], ij[1], la, lb, depth), a.quantities.lambda[index], 0.0, tol.box_modes));
    if (index < a.lambda_error_estimate.size()) rows.back().estimate = a.lambda_error_estimate[index];
  }
}

void cylinder_static_rows(const TankAnalysis& a, const std::string& name, double depth, double tolerance,
                          std::vector<ValidationRow>& rows) {
  if (!a.dynamic_mass) return;
  const double pi = std::numbers::pi, R = a.problem.shape.radius, rho = a.problem.density;
  const double g = a.problem.gravity.norm(), I_Gamma = pi * std::pow(R, 4) / 4.0, mL = rho * pi * R * R * depth;
  const Eigen::Vector3d up = a.plane.up, e = lateral_axis(up), p = up.cross(e);
  const Eigen::Vector3d bottom = a.coupling.frozen_cg - (up.dot(a.coupling.frozen_cg) - a.geometry->support_min(up)) * up;
  const Eigen::Vector3d ell0 = bottom + 0.5 * depth * up - a.coupling.xi;  // closed-form x_F - xi
  const Eigen::Matrix3d K_tt = gravity_rotation_stiffness(mL, -g * up, ell0);
  const Matrix6d D0 = low_frequency_mass(*a.dynamic_mass);
  const Matrix6d& Ks = a.dynamic_mass->static_stiffness;
  auto rotation = [&](const Matrix6d& M, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    return u.dot(M.bottomRightCorner<3, 3>() * v);
  };
  const double ks_exact = e.dot(K_tt * e) - rho * g * I_Gamma;
  rows.push_back(make_row(name, "K_s roll (lateral_x) [N m/rad]", ks_exact, rotation(Ks, e, e), rho * g * I_Gamma, tolerance));
  rows.push_back(make_row(name, "D(0) lateral [kg] (DC gain m_L)", mL, e.dot(D0.topLeftCorner<3, 3>() * e), 0.0, tolerance));
  const double coupling_exact = mL * p.dot(ell0.cross(e)) + rho * I_Gamma;
  rows.push_back(make_row(name, "D(0) pitch|lateral [kg m] (rho I_Gamma)", coupling_exact,
                          p.dot(D0.bottomLeftCorner<3, 3>() * e), rho * I_Gamma, tolerance));
}

std::vector<ValidationRow> analytic_case_rows(const TankAnalysis& a) {
  std::vector<ValidationRow> rows;
  const TankShape& shape = a.problem.shape;
  // The closed forms are the bare tank's: internals change every mode.
  if (!a.has_free_surface || a.modes.zeta.cols() == 0 || !a.geometry || !a.problem.internals.empty()) return rows;
  const bool cylinder = shape.kind == ShapeKind::cylinder;
  const bool box = shape.kind == ShapeKind::box;
  if (!cylinder && !box) return rows;
  // Upright: up along +axis, so the liquid rests on the flat end face at the start of the axis.
  if (a.plane.up.dot(shape.axis.normalized()) < 1.0 - 1e-12) return rows;
  const double depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  const AnalyticTolerances tol = analytic_tolerances(false);
  char name[80];
  if (cylinder) {
    std::snprintf(name, sizeof name, "cylinder h/R=%.4g", depth / shape.radius);
    cylinder_mode_rows(a, name, depth, a.stokes_zhukovsky.liquid_mass, tol, false, rows);
    equivalent_rows(a, name, depth, tank_frame_xy(a, 0.0, 0.0), tol.equivalent, rows);
    cylinder_static_rows(a, name, depth, tol.equivalent, rows);
  }
  if (box) {
    std::snprintf(name, sizeof name, "box %.4gx%.4g h=%.4g", shape.size.x(), shape.size.y(), depth);
    box_mode_rows(a, name, depth, tol, false, rows);
  }
  return rows;
}

nlohmann::json validation_json(const std::vector<ValidationRow>& rows) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& r : rows)
    list.push_back({{"case", r.case_name},
                    {"quantity", r.quantity},
                    {"exact", r.exact},
                    {"computed", r.computed},
                    {"relative_error", r.relative_error},
                    {"tolerance", r.tolerance},
                    {"passed", r.passed()}});
  return list;
}

}  // namespace sloshfem
