// Evaluation of an equivalent mechanical model (coupling/equivalent_model.hpp): D_mech(omega), its
// high-frequency limit and K_mech, from the public model alone (no fit internals).
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "coupling/equivalent_model.hpp"
#include "fem/errors.hpp"

namespace sloshfem {

const char* to_string(EquivalentModelType type) {
  return type == EquivalentModelType::spring_mass ? "spring_mass" : "pendulum";
}

double EquivalentModel::total_mass() const {
  double m = fixed_mass;
  for (const auto& o : oscillators) m += o.mass;
  return m;
}

std::optional<double> EquivalentModel::above_bottom(double height_above_cg) const {
  if (!cg_above_bottom) return std::nullopt;
  return height_above_cg + *cg_above_bottom;
}

namespace {

Matrix6d point_mass(double m, const Eigen::Vector3d& r, const Eigen::Matrix3d& proj) {
  Eigen::Matrix<double, 3, 6> T;
  T.leftCols<3>() = Eigen::Matrix3d::Identity();
  T.rightCols<3>() = -cross_matrix(r);
  return m * T.transpose() * proj * T;
}

Matrix6d rigid_parts(const EquivalentModel& model, const Eigen::Vector3d& point) {
  Matrix6d D = point_mass(model.fixed_mass, model.fixed_position - point, Eigen::Matrix3d::Identity());
  D.bottomRightCorner<3, 3>() += model.fixed_inertia;
  for (const auto& o : model.oscillators) {
    Eigen::Matrix3d E = o.axis * o.axis.transpose();
    if (o.direction == "xy") E = Eigen::Matrix3d::Identity() - model.up * model.up.transpose();
    D += point_mass(o.mass, o.mass_position - point, Eigen::Matrix3d::Identity() - E);
  }
  return D;
}

// One direction of motion of an oscillator: its unit direction, frequency, length and hinge.
struct Swing {
  Eigen::Vector3d e;
  double omega, length;
  Eigen::Vector3d hinge;
};

std::vector<Swing> swings(const EquivalentModel& model, const EquivalentOscillator& o) {
  if (o.direction == "xy")
    return {{model.lateral_x, o.omega, o.length, o.hinge_position},
            {model.lateral_y, o.omega_y, o.length_y, o.hinge_position_y}};
  return {{o.axis, o.omega, o.length, o.hinge_position}};
}

}  // namespace

Matrix6d mechanical_high_frequency_mass(const EquivalentModel& model, const Eigen::Vector3d& point) {
  return rigid_parts(model, point);
}

Matrix6d mechanical_dynamic_mass(const EquivalentModel& model, double omega, const Eigen::Vector3d& point) {
  if (!std::isfinite(omega)) throw std::invalid_argument("mechanical dynamic mass: omega must be finite");
  const double w2 = omega * omega;
  Matrix6d D = rigid_parts(model, point);
  for (size_t n = 0; n < model.oscillators.size(); ++n) {
    const auto& o = model.oscillators[n];
    for (const Swing& swing : swings(model, o)) {
      const double p2 = swing.omega * swing.omega;
      if (std::abs(p2 - w2) <= 1e-12 * p2)
        throw NumericalError("mechanical dynamic mass: omega = " + std::to_string(omega) +
                             " rad/s is a frequency of oscillator " + std::to_string(n + 1));
      Vector6d V;
      V << swing.e, (swing.hinge - point).cross(swing.e);
      D += (o.mass * p2 / (p2 - w2)) * (V * V.transpose());
    }
  }
  return D;
}

Matrix6d mechanical_static_stiffness(const EquivalentModel& model) {
  Matrix6d K = Matrix6d::Zero();
  if (model.gravity_stiffness) {
    Eigen::Vector3d moment = model.fixed_mass * (model.fixed_position - model.load_point);
    for (const auto& o : model.oscillators) moment += o.mass * (o.mass_position - model.load_point);
    K.bottomRightCorner<3, 3>() = gravity_rotation_stiffness(1.0, -model.g * model.up, moment);
  }
  for (const auto& o : model.oscillators)
    for (const Swing& swing : swings(model, o)) {
      const Eigen::Vector3d q = swing.e.cross(model.up);
      K.bottomRightCorner<3, 3>() -= o.mass * model.g * swing.length * q * q.transpose();
    }
  return K;
}

}  // namespace sloshfem
