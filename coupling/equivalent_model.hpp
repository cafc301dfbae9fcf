// Equivalent mechanical models of the liquid (docs/theory.md section 2;
// the NASA SP-106 / Dodge form): a fixed mass plus lateral oscillators whose 6 x 6 dynamic mass
// D_mech(omega) reproduces the reduced model's D(omega) of coupling/dynamic_mass.hpp, fitted with
// Ceres (Ceres-style: EquivalentModelOptions in, EquivalentModelSummary with full_report() out).
//
// Conventions are those of dynamic_mass.hpp: u = (xi, theta) is the prescribed small translation of
// the body reference point xi and the small rotation of the tank; L = D(omega) u'' + K_s u is the
// load the tank applies to the liquid (force at xi, moment about xi, body axes); up = -g0 / g.
//
// THE MODELS. Fixed part: mass m_0 rigidly attached at x_0 with inertia I_0 about x_0. Oscillators:
// a point mass m_n at x_n (its rest position) that moves relative to the tank along one lateral
// unit direction e (a one-direction oscillator, "x" or "y": non-axisymmetric tanks) or in the whole
// plane normal to up (a two-direction oscillator, "xy": the degenerate cos/sin pair of a tank of
// revolution, Dodge's spherical pendulum; one frequency per direction, lateral_x and lateral_y, so
// a pair split by the mesh keeps both frequencies exact: a mass on two springs, or a pendulum on a
// gimbal whose swing axes sit at L_x and L_y above the mass), and is rigid with the tank in the
// other directions. Spring-mass: spring k_n, mass at height h_n. Pendulum: massless rod of length
// L_n hinged at x_H, mass at x_n = x_H - L_n up. All the masses add up to m_L and their first moment
// to m_L x_F (the mechanical model has the liquid's mass and static cg): m_0 and x_0 are not free.
//
// WHAT IS FITTED. Point-mass lateral oscillators cannot carry a moment about their own force
// direction (roll for a force along x), nor a pole without lateral slosh mass (a yaw-only mode of a
// box); a pair has one mass and one height. The fit's target D_rep is D with those parts removed
// (exactly zero where symmetry or the closed forms apply; 1e-7..1e-5 of D on an unstructured mesh
// of a tank of revolution), so the exact modal values are its optimum when every lateral mode has
// an oscillator; the summary reports how far D_rep is from D and the model's error against D.
//
// DERIVATION OF D_mech (r = x - P for the moment point P, T(r) = [I, -[r x]] the 3 x 6 map from u''
// to the acceleration of the body point r, v_e = T(r)^T e = (e, r x e), q_e = (0, e x up)).
// Spring-mass, relative displacement s e of the mass. Second-order energies (the first-order
// gravity terms are balanced by the reference motion, as in reduced_model.hpp):
//   T = (m/2) |T(r) u' + s' e|^2,
//   V = k s^2 / 2 + m g s theta.(e x up) + theta^T K_g(r) theta / 2,
// where m g s theta.(e x up) = -m g0 . (theta x s e) is the work of gravity on the mass displaced
// along the tilted tank axis (equivalently the moment m g s of its weight shifted by s), and
// K_g(r) = m [(g0.r) I - (g0 r^T + r g0^T)/2] its rigid-body gravity Hessian (the same expression as
// gravity_rotation_stiffness). The s-equation m v_e.u'' + m s'' + k s + m g q_e.u = 0 and the load
// L = m T^T T u'' + m s'' v_e + m g s q_e + K_g u give, for u ~ e^{i omega t}, omega_n^2 = k/m, after
// partial fractions in omega^2,
//   -omega^2 D_mech + K_mech with
//   D_mech = m (T^T T - v_e v_e^T) + m omega_n^2/(omega_n^2 - omega^2) V_e V_e^T,
//   V_e    = v_e - L_n q_e = (e, (r + L_n up) x e),   L_n = g / omega_n^2,
//   K_mech = K_g(r) - m g L_n q_e q_e^T.
// So the pole term is a force along e acting at the hinge point x_n + L_n up, the rigid part is the
// mass in the directions normal to e, and -m g L_n q q^T is the destabilising free-surface
// stiffness. Pendulum hinged at x_H, mass at r = x_H - L up, rest length L, swing s = L phi: the
// kinetic energy is the same and the rod lifts the mass by s^2/(2L), so
//   V = (m g / L) s^2 / 2 + m g s theta.(e x up) + theta^T K_g(r) theta / 2
// (the second term is now the tilt of the hinge-mass line): the same equations with k = m g / L, and
// V_e = (e, (x_H - P) x e) is a pure force at the hinge. The two model types are therefore the same
// mechanical system; they differ in their parameters (k_n, h_n vs L_n, hinge) and bounds. An "xy"
// oscillator sums both e in {e_x, e_y} with one mass (T^T T - sum_e v_e v_e^T = T^T up up^T T).
// The whole model, about P:
//   D_mech(omega) = m_0 T(r_0)^T T(r_0) + diag(0, I_0) + sum_n [D_rigid,n + D_pole,n(omega)],
//   K_mech        = K_tt(m_L, ell0)  [only when the reduced model has gravity_stiffness]
//                   - sum_n m_n g L_n sum_e q_e q_e^T.
// Against dynamic_mass.hpp, per mode: w_n w_n^T / mu_n <-> m_n V_e V_e^T (c_alpha_n = sqrt(m_n mu_n) e,
// c_beta_n - mu_n c_tilde_n = sqrt(m_n mu_n) (x_H - xi) x e), b_n b_n^T / mu_n <-> m_n v_e v_e^T
// (c_beta_n = sqrt(m_n mu_n) (x_n - xi) x e), rho g c_tilde c_tilde^T <-> m_n g L_n q q^T
// (c_tilde = c_alpha x up / rho); K_tt is reproduced because the first moment is the liquid's. A
// mode is exactly representable when its moment coupling has no component along its force
// (c_beta_n . c_alpha_n = 0); otherwise the fit leaves a residual. D_mech(0) has translation block
// m_L I and omega -> infinity leaves the rigid parts, like D.
//
// HEIGHTS are measured along up from the liquid cg x_F (the stated reference point) and, when the
// bottom (lowest wetted point) is given, also from it. Oscillators sit on the line through x_F
// along up ("xy") or at a fitted offset along up x e from it (one-direction: the offset gives the
// yaw coupling); the position along e itself is not identifiable from D (it trades with x_0, I_0).
#pragma once
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coupling/dynamic_mass.hpp"
#include "coupling/liquid_coupling.hpp"
#include "coupling/reduced_model.hpp"

namespace sloshfem {

enum class EquivalentModelType { spring_mass, pendulum };
const char* to_string(EquivalentModelType type);  // "spring_mass", "pendulum"

struct EquivalentOscillator {
  std::string direction;           // "x", "y" (moves along `axis` only) or "xy" (isotropic, in the plane normal to up)
  std::vector<int> modes;          // 0-based reduced-model modes it represents (two for an "xy" pair)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit direction of motion; "xy": lateral_x of the model
  double mass = 0.0;               // m_n [kg]
  double omega = 0.0;              // omega_n [rad/s]
  double stiffness = 0.0;          // k_n = m_n omega_n^2 [N/m] (spring-mass spring; pendulum: equivalent m g / L)
  double length = 0.0;             // L_n = g / omega_n^2 [m] (pendulum rod; spring-mass: equivalent)
  double mass_height = 0.0;        // rest position of the mass above the liquid cg along up [m]
  double hinge_height = 0.0;       // mass_height + length: pendulum hinge, where the pole force acts [m]
  double lateral_offset = 0.0;     // along up x axis from the line through x_F (one-direction only) [m]
  Eigen::Vector3d mass_position = Eigen::Vector3d::Zero();   // body frame [m]
  Eigen::Vector3d hinge_position = Eigen::Vector3d::Zero();  // body frame [m]
  // "xy": the motion along lateral_y of the model, with its own frequency (a mesh splits the pair
  // slightly: one mass on two springs, or a pendulum on a gimbal whose swing axes sit at two heights);
  // one-direction oscillators: copies of omega, stiffness, length, hinge_height, hinge_position.
  double omega_y = 0.0, stiffness_y = 0.0, length_y = 0.0, hinge_height_y = 0.0;
  Eigen::Vector3d hinge_position_y = Eigen::Vector3d::Zero();
  // Damping-ratio ESTIMATES of the modes it stands for (attach_oscillator_damping, docs/damping.md);
  // unset without a viscosity. Its dashpots: c = 2 zeta m omega, c_y = 2 zeta_y m omega_y [N s/m].
  std::optional<double> zeta, zeta_y;
};

// Dodge's planar fixed part for motion along one lateral axis e (lateral_x or lateral_y): what moves
// rigidly with the tank in that plane (the oscillators not moving along e count in it).
struct PlanarFixedPart {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // e, the direction of motion of the plane
  double mass = 0.0;           // m_0 = m_L - sum_n m_n (e_n . e)^2 [kg]
  double height = 0.0;         // z_0 above x_F along up: m_0 z_0 = -sum_n m_n (e_n . e)^2 h_n [m]
  double pitch_inertia = 0.0;  // I_0 about the fixed mass, about the pitch axis up x e: the pitch entry of
                               // D_mech,inf about x_F minus m_0 z_0^2 [kg m^2]
};

struct EquivalentModel {
  EquivalentModelType type = EquivalentModelType::spring_mass;
  double liquid_mass = 0.0;                                  // m_L [kg]
  double g = 0.0;                                            // [m/s^2]
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d lateral_x = Eigen::Vector3d::UnitX();      // body x projected normal to up
  Eigen::Vector3d lateral_y = Eigen::Vector3d::UnitY();      // up x lateral_x
  Eigen::Vector3d liquid_cg = Eigen::Vector3d::Zero();       // x_F: heights are measured from it
  std::optional<double> cg_above_bottom;                     // up . (x_F - bottom) when the bottom is known [m]
  Eigen::Vector3d load_point = Eigen::Vector3d::Zero();      // xi: D_mech force at it, moments about it
  bool gravity_stiffness = false;                            // K_mech carries K_tt (mirrors the reduced model)

  double fixed_mass = 0.0;                                   // m_0 = m_L - sum m_n [kg] (negative when one-direction
                                                             // oscillators of both directions carry most of m_L)
  Eigen::Vector2d plane_fixed_mass = Eigen::Vector2d::Zero(); // per lateral plane (lateral_x, lateral_y): m_L minus the
                                                             // oscillator mass moving along it, the planar (Dodge) m_0 [kg]
  Eigen::Vector3d fixed_position = Eigen::Vector3d::Zero();  // x_0 (body frame) [m]
  double fixed_height = 0.0;                                 // h_0 = up . (x_0 - x_F) [m]
  Eigen::Matrix3d fixed_inertia = Eigen::Matrix3d::Zero();   // I_0 about x_0 [kg m^2] (may be indefinite)
  Eigen::Matrix3d fixed_inertia_about_cg = Eigen::Matrix3d::Zero();  // J_0 = I_0 + m_0 (|r_0|^2 I - r_0 r_0^T), r_0 = x_0 - x_F
  std::vector<EquivalentOscillator> oscillators;             // ascending omega
  // The primary fixed part (Dodge's planar m_0, z_0, I_0) per lateral plane (lateral_x, lateral_y);
  // fixed_mass, fixed_position and fixed_inertia above are the 3-D model's (secondary: they count
  // one-direction oscillators of both planes at once).
  std::array<PlanarFixedPart, 2> planar_fixed;

  double total_mass() const;                                 // m_0 + sum m_n
  std::optional<double> above_bottom(double height_above_cg) const;
};

// D_mech(omega) about `point` (6 x 6 symmetric, kg / kg m / kg m^2 blocks). Throws NumericalError
// within 1e-12 (relative, in omega^2) of an oscillator frequency, std::invalid_argument for non-finite omega.
Matrix6d mechanical_dynamic_mass(const EquivalentModel& model, double omega, const Eigen::Vector3d& point);
inline Matrix6d mechanical_dynamic_mass(const EquivalentModel& model, double omega) {
  return mechanical_dynamic_mass(model, omega, model.load_point);
}
// omega -> infinity: the rigid parts only.
Matrix6d mechanical_high_frequency_mass(const EquivalentModel& model, const Eigen::Vector3d& point);
// K_mech about the load point xi (rotation block only), the analogue of DynamicMassModel::static_stiffness.
Matrix6d mechanical_static_stiffness(const EquivalentModel& model);

struct EquivalentModelOptions {
  EquivalentModelType type = EquivalentModelType::spring_mass;

  // --- Which oscillators.
  int num_oscillators = -1;              // kept in ascending frequency; -1: every lateral mode/pair [-1]
  double min_slosh_mass_fraction = 1e-9; // a mode is lateral when |c_alpha|^2/mu >= this * m_L [1e-9]:
                                         // on a mesh, modes close to a lateral one (the (4,1) of a
                                         // cylinder near its (1,2)) mix in 1e-8 of it, which D shows
                                         // near their poles
  double min_pole_residue = 1e-6;        // a mode without lateral slosh mass is reported as not
                                         // representable when its scaled residue |w_n|^2 / (mu m_L)
                                         // (moments divided by l) is at least this [1e-6]
  bool merge_degenerate_pairs = true;    // one "xy" oscillator per isotropic pair (Dodge) [true]; false:
                                         // one-direction oscillators (also exact; m_0 is then smaller)
  double degenerate_tolerance = 1e-3;    // largest relative omega gap of a pair (matches the modal
                                         // solver's axisymmetric_cluster_tolerance) [1e-3]; within it,
                                         // two consecutive lateral modes are one "xy" oscillator when
                                         // their relative lambda gap, relative slosh-mass gap and
                                         // mass-height gap (over l) are all within the pair's
                                         // discretisation tolerance (below), they are orthogonal and
                                         // move along lateral_x and lateral_y to 1e-4 rad. The merged
                                         // oscillator keeps one omega per direction and the pair's
                                         // mean mass at its mass-weighted mean height.
  Eigen::VectorXd mode_error_estimate;   // per reduced-model mode, the estimated relative eigenvalue
                                         // error (TankAnalysis::lambda_error_estimate); the tolerance
                                         // of a pair (n, m) is eps_n + eps_m [empty]
  double pair_tolerance = 1e-4;          // the pair tolerance when mode_error_estimate is empty: the
                                         // size of the cos/sin split that curved P2 meshes at the
                                         // default sizes produce (1e-5..5e-5 in slosh mass, measured),
                                         // with margin, and well below the 1e-2 and larger splits of
                                         // genuinely different sections (box, ellipse) [1e-4]
  std::optional<Eigen::Vector3d> bottom; // lowest wetted point (body frame), for heights above bottom

  // --- Frequency band and weights.
  double band_low = 0.25;                // band starts at band_low * lowest kept omega [0.25]
  double band_high = 1.5;                // and ends at band_high * highest kept omega [1.5]
  int points_per_interval = 8;           // interior grid points between consecutive poles (and band
                                         // ends), at t = j / (points + 1): never on a pole [8]
  double min_interval = 1e-2;            // intervals shorter than this * omega carry no points [1e-2]
  bool include_limits = true;            // also fit D(0) and D_inf (omega -> infinity) [true]
  double static_weight = 1.0;            // weight of the K_s rows (free-surface stiffness) [1]
  // Each grid residual is (D_mech - D) entry-wise, the blocks divided by m_L, m_L l, m_L l^2
  // (l: radius of gyration of I_l about x_F, else 1/lambda_1), times the pole weight
  // min(1, min_n |omega_n^2 - omega^2| / omega_n^2) over the significant poles of D: the pole terms
  // of both sides stay bounded and the residual near a pole measures the residue.
  int check_points = 50;                 // off-grid frequencies of the post-fit check, each at least
                                         // 0.2 % from every pole of D [50]

  // --- Solver.
  bool fit = true;                       // false: return the closed-form model (no Ceres) [true]
  int max_iterations = 200;              // Levenberg-Marquardt iterations [200]
  double function_tolerance = 1e-16;     // Ceres tolerances [1e-16, 1e-16, 1e-14]
  double gradient_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  double min_mass_fraction = 1e-9;       // lower bound of m_n / m_L; m_0 >= 0 by penalty [1e-9]
  bool fix_frequencies = false;          // hold omega_n (L_n) at the closed form, fit the rest [false]
  double initial_perturbation = 0.0;     // relative perturbation of the closed-form start (tests) [0]

  // --- Reporting.
  double warning_residual = 1e-3;        // relative residual above which the fit is flagged [1e-3]

  // Only for the LiquidCoupling overload: modes of the reduced model and its K_tt option.
  int num_modes = -1;                    // -1: all [-1]
  bool gravity_stiffness = true;         // [true]

  // True when every option is in its documented range; otherwise false with *error (if non-null)
  // naming the first offending option (as Ceres' Solver::Options::IsValid).
  bool is_valid(std::string* error) const;
};

struct EquivalentParameter {
  std::string name, unit;
  double value = 0.0;          // fitted
  double initial = 0.0;        // closed form (before any initial_perturbation)
  double sensitivity = 0.0;    // scale * sqrt((J^T J)^-1)_jj: parameter change per unit RMS normalized residual
  double standard_error = 0.0; // sensitivity * sqrt(2 cost / (residuals - parameters))
  bool at_bound = false;
  bool held = false;           // not fitted (fix_frequencies)
};

struct EquivalentModelSummary {
  EquivalentModelType type = EquivalentModelType::spring_mass;
  int reduced_modes = 0;            // N of the reduced model
  int lateral_modes = 0;            // modes with a lateral slosh mass
  int oscillators = 0, pairs = 0;
  std::vector<int> dropped_modes;   // lateral modes not represented (their slosh mass is in m_0)
  double dropped_mass = 0.0;        // [kg]
  std::vector<int> nonlateral_modes;  // significant poles without lateral slosh mass (not representable)
  int parameters = 0, residuals = 0, frequencies = 0;
  double band_low = 0.0, band_high = 0.0;  // [rad/s]
  std::vector<double> fit_omegas;   // the grid (limits excluded) [rad/s]
  std::vector<std::pair<double, double>> frequency_cells;  // per oscillator: omega_n is bounded to this open
                                    // interval between the grid frequencies adjacent to its mode(s) [rad/s]
  double length_scale = 0.0;        // l [m]

  bool fitted = false;
  std::string termination;          // Ceres termination type and message
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;  // Ceres cost (1/2 sum r^2)
  // The fit's target is D_rep, the part of D point-mass lateral oscillators can carry (lateral modes
  // without their moment about the force direction; no poles of modes without lateral slosh mass).
  double relative_residual = 0.0;   // sqrt(sum |r|^2 / sum |r_D|^2) on the fit grid (r_D: the same weights applied to D_rep)
  double max_grid_error = 0.0;      // max over the grid of |S (D_mech - D_rep) S|_F / |S D_rep S|_F
  double max_check_error = 0.0;     // the same at check_points off-grid frequencies
  double closed_form_check_error = 0.0;  // the same for the closed-form model (the initial guess)
  double unrepresentable_fraction = 0.0;  // max at the check frequencies of |S (D - D_rep) S|_F / |S D S|_F
  double max_check_error_full = 0.0;      // max at the check frequencies of |S (D_mech - D) S|_F / |S D S|_F
  double max_check_error_lateral_pitch = 0.0;  // the same on the lateral and pitch entries (frame lateral_x,
                                               // lateral_y, up): D_xx, D_yy, D_x,theta_y, D_y,theta_x,
                                               // D_theta_x theta_x, D_theta_y theta_y
  bool fixed_frequencies = false;   // options.fix_frequencies
  double high_frequency_error = 0.0;  // |S (D_mech,inf - D_inf) S|_F / |S D_inf S|_F
  double static_error = 0.0;        // |K_mech - K_s| / (m_L g l)
  double max_height_consistency = 0.0;  // max |hinge from w_n - L_n - mass height from b_n| / l (closed form)
  double jacobian_condition = 0.0;  // of the column-equilibrated final Jacobian
  std::vector<EquivalentParameter> parameter_table;
  std::vector<std::string> warnings;  // fit quality, dropped modes, bounds; never silent
  std::vector<std::string> notes;     // informative (e.g. indefinite I_0)
  double seconds = 0.0;

  std::string brief_report() const;  // one line
  std::string full_report() const;   // multi-line, for the CLI and the report
};

struct EquivalentModelFit {
  EquivalentModel model;        // fitted (or closed form when options.fit is false)
  EquivalentModel closed_form;  // the initial guess: closed-form modal values
  EquivalentModelSummary summary;
};

// Closed-form modal values (the Ceres initial guess): m_n = |c_alpha_n|^2 / mu_n,
// omega_n^2 = g lambda_n, k_n = m_n omega_n^2, L_n = g / omega_n^2, mass height from c_beta_n
// ((x_n - xi) x e = c_beta_n / |c_alpha_n|), hinge from w_n, m_0 = m_L - sum m_n, x_0 from the first
// moment, J_0 from the rotation block of D_inf. Pairs average their two members.
EquivalentModel closed_form_equivalent_model(const ReducedModel& reduced, const EquivalentModelOptions& options);

// Closed form, then (options.fit) the Ceres fit of every free parameter (per oscillator m_n,
// omega_n (spring-mass: k_n = m_n omega_n^2) or L_n (pendulum), mass or hinge height, offset; the 6
// entries of J_0) on the band, m_n and L_n positive, each omega_n bounded to its pole cell. Throws NumericalError if Ceres
// fails to evaluate at the start; a poor fit is returned with warnings, not thrown.
EquivalentModelFit fit_equivalent_model(const ReducedModel& reduced, const EquivalentModelOptions& options);
// Builds the reduced model first (options.num_modes, options.gravity_stiffness).
EquivalentModelFit fit_equivalent_model(const LiquidCoupling& coupling, const EquivalentModelOptions& options);

}  // namespace sloshfem
