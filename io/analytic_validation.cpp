#include "io/analytic_validation.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>

#include "modal/analytic_modes.hpp"

namespace sloshfem {
namespace {

// Accuracy targets of the default mesh (issue acceptance): first mode, other modes, box modes
// (exact geometry), slosh mass and equivalent-model parameters.
constexpr double kFirstMode = 2e-5, kModes = 1e-4, kBoxModes = 1e-5, kSloshMass = 1e-3, kEquivalent = 1e-3;

// Surface node coordinates in the tank frame (the smallest rotation taking z to the tank axis,
// origin at the tank's reference point), x and y only.
Eigen::MatrixXd tank_frame_xy(const TankAnalysis& a, double x_shift, double y_shift) {
  const TankShape& shape = a.problem.shape;
  const Eigen::Matrix3d to_tank =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), shape.axis).toRotationMatrix().transpose();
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

void cylinder_rows(const TankAnalysis& a, double depth, std::vector<ValidationRow>& rows) {
  const double R = a.problem.shape.radius;
  char name[64];
  std::snprintf(name, sizeof name, "cylinder h/R=%.4g", depth / R);
  const Eigen::MatrixXd local = tank_frame_xy(a, 0.0, 0.0);
  const int families[6][2] = {{1, 1}, {2, 1}, {0, 1}, {3, 1}, {4, 1}, {1, 2}};
  for (int f = 0; f < 6; ++f) {
    const int m = families[f][0], n = families[f][1];
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(m, n, R, local));
    if (fraction < 0.9) continue;  // not among the computed modes
    char quantity[64];
    std::snprintf(quantity, sizeof quantity, "lambda(%d,%d) [mode %d]", m, n, index + 1);
    rows.push_back(make_row(name, quantity, cylinder_lambda(m, n, R, depth), a.quantities.lambda[index], 0.0,
                            f == 0 ? kFirstMode : kModes));
  }
  const int first = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(1, 1, R, local)).first;
  const double liquid_mass = a.stokes_zhukovsky.liquid_mass;
  rows.push_back(make_row(name, "slosh mass m1/mL (1,1)", cylinder_slosh_mass_ratio(1, R, depth),
                          a.quantities.slosh_mass.row(first).head<2>().sum() / liquid_mass, 0.0, kSloshMass));

  // Dodge's closed forms for the (1,n) oscillators (coupling/equivalent_validation.hpp).
  const double H = depth / R, g = a.problem.gravity.norm();
  for (int n = 1; n <= 3; ++n) {
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, cylinder_mode_shapes(1, n, R, local));
    if (fraction < 0.9) continue;
    const double k = bessel_prime_zero(1, n);
    const double omega = std::sqrt(g * k * std::tanh(k * H) / R);
    const double mass_ratio = 2.0 * R * std::tanh(k * H) / (k * (k * k - 1.0) * depth);
    const double height = 0.5 * depth - 2.0 * R / k * std::tanh(0.5 * k * H);
    const double length = R / (k * std::tanh(k * H));
    const std::string id = std::to_string(n);
    if (a.spring_mass) {
      if (const EquivalentOscillator* o = oscillator_of(a.spring_mass->model, index)) {
        rows.push_back(make_row(name, "spring-mass omega_" + id, omega, o->omega, 0.0, kEquivalent));
        rows.push_back(make_row(name, "spring-mass m_" + id + "/m_L", mass_ratio, o->mass / liquid_mass, 0.0, kEquivalent));
        rows.push_back(make_row(name, "spring-mass h_" + id + " above cg [m]", height, o->mass_height, R, kEquivalent));
      }
    }
    if (a.pendulum) {
      if (const EquivalentOscillator* o = oscillator_of(a.pendulum->model, index)) {
        rows.push_back(make_row(name, "pendulum L_" + id + " [m]", length, o->length, R, kEquivalent));
        rows.push_back(make_row(name, "pendulum hinge_" + id + " above cg [m]", height + length, o->hinge_height, R,
                                kEquivalent));
      }
    }
  }
}

void box_rows(const TankAnalysis& a, double depth, std::vector<ValidationRow>& rows) {
  const double la = a.problem.shape.size.x(), lb = a.problem.shape.size.y();
  char name[80];
  std::snprintf(name, sizeof name, "box %.4gx%.4g h=%.4g", la, lb, depth);
  // The tank frame has the box's base centred on the axis: shift to x in [0, a], y in [0, b].
  const Eigen::MatrixXd local = tank_frame_xy(a, la / 2, lb / 2);
  const int families[6][2] = {{1, 0}, {0, 1}, {1, 1}, {2, 0}, {2, 1}, {0, 2}};
  for (const auto& ij : families) {
    const auto [index, fraction] = best_matching_mode(a.modes.zeta, a.M_G, box_mode_shape(ij[0], ij[1], la, lb, local));
    if (fraction < 0.9) continue;
    char quantity[64];
    std::snprintf(quantity, sizeof quantity, "lambda(%d,%d) [mode %d]", ij[0], ij[1], index + 1);
    rows.push_back(make_row(name, quantity, box_lambda(ij[0], ij[1], la, lb, depth), a.quantities.lambda[index], 0.0,
                            kBoxModes));
  }
}

}  // namespace

std::vector<ValidationRow> analytic_case_rows(const TankAnalysis& a) {
  std::vector<ValidationRow> rows;
  const TankShape& shape = a.problem.shape;
  if (!a.has_free_surface || a.modes.zeta.cols() == 0 || !a.geometry) return rows;
  const bool cylinder = shape.kind == ShapeKind::cylinder;
  const bool box = shape.kind == ShapeKind::box;
  if (!cylinder && !box) return rows;
  // Upright: up along +axis, so the liquid rests on the flat end face at the start of the axis.
  if (a.plane.up.dot(shape.axis.normalized()) < 1.0 - 1e-12) return rows;
  const double depth = a.plane.offset - a.geometry->support_min(a.plane.up);
  if (cylinder) cylinder_rows(a, depth, rows);
  if (box) box_rows(a, depth, rows);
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
