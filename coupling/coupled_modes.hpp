// Coupled modes of tank + liquid + rigid body: K_r phi = omega^2 M_r phi on the reduced model
// (`global-oscillateur` with F = 0), with the zero-frequency rigid modes found from the kernel of
// K_r, not from small computed eigenvalues, so that a heavy body with a soft pendulum mode is
// never mistaken for a free one.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "coupling/reduced_model.hpp"

namespace sloshfem {

struct CoupledModesOptions {
  // A rotation axis is free (zero frequency) when its eigenvalue of the condensed rotation
  // stiffness K_c = K_tt - rho g C_tilde^T C_tilde is below rigid_tolerance times
  // max(|K_tt|, rho g |C_tilde|^2) (2-norms) [1e-10: rounding of K_c is ~1e-16 of that scale].
  double rigid_tolerance = 1e-10;
};

enum class CoupledModeKind {
  rigid_translation,  // K_r phi = 0, pure unit translation of the whole system
  rigid_rotation,     // K_r phi = 0, unit rotation with the static free-surface response a = -C_tilde theta
  oscillation,        // omega^2 > 0
  unstable,           // omega^2 < 0: exponential divergence at rate sqrt(-omega^2)
};

// Modes ordered: rigid translations (x, y, z), rigid rotations, unstable (most negative first),
// oscillations (ascending). Columns of `shapes` are (N + 6)-vectors in the dof order of the model.
// Elastic (unstable and oscillating) shapes are M_r-normalised, sign such that the largest
// component is positive. Rigid shapes are canonical: unit translation along a body axis, or unit
// rotation about an axis (body axes where the free rotations allow it); they lie in the kernel of
// K_r and are M_r-orthogonal to every elastic mode but not to each other.
struct CoupledModes {
  Eigen::VectorXd omega_squared;          // [rad^2/s^2]; exactly 0 for rigid modes
  Eigen::VectorXd omega;                  // sqrt(|omega^2|) [rad/s]: frequency, or growth rate if unstable
  Eigen::VectorXd frequency_hz;           // omega / (2 pi) for oscillations, 0 otherwise
  Eigen::MatrixXd shapes;                 // (N+6) x (N+6)
  std::vector<CoupledModeKind> kind;
  std::vector<std::string> label;         // "translation x", "rotation about (0, 0, 1)", "oscillation 3"
  Eigen::VectorXd sloshing_fraction;      // share of phi^T M_r phi carried by the modal dofs a_n
  Eigen::Matrix3d rotation_axes;          // columns 0..free_rotations-1: the free rotation axes
  int free_rotations = 0;                 // 0..3
  int num_rigid() const { return 3 + free_rotations; }
};

// Throws NumericalError if M_r is not positive definite (I_S + I_l singular).
CoupledModes compute_coupled_modes(const ReducedModel& model, const CoupledModesOptions& options = {});

// omega [rad/s] of the oscillating modes, ascending.
Eigen::VectorXd oscillation_omegas(const CoupledModes& modes);

}  // namespace sloshfem
