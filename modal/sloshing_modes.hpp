// Sloshing modes of the fixed tank (`sloshing-classique`): S zeta = lambda M_G zeta on the free
// surface Gamma0, lambda = omega^2 / g, equivalently the Steklov problem A u = lambda B u on all
// nodes, and the modal quantities of docs/theory.md section 2 (modal mass, coupling, slosh masses).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <atomic>
#include <optional>
#include <string>

#include "fem/schur.hpp"

namespace sloshfem {

// Axis of a tank of revolution (body frame); direction need not be unit.
struct RevolutionAxis {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

// Modal solve options; defaults in brackets.
struct SloshModeOptions {
  enum class Method { automatic, dense_schur, shift_invert };
  int count = 10;                     // modes wanted besides the lambda = 0 constant [10]
  Method method = Method::automatic;  // automatic: dense_schur iff n_G <= dense_limit
  // [1000] surface dofs. The dense route's full eigendecomposition grows as n_G^3: at n_G = 3000
  // it took 49 s against 1.1 s for shift_invert (10 modes, 27k dofs), at n_G = 1200 3.6 s vs 0.8 s.
  int dense_limit = 1000;
  // Block Krylov: relative residual of the shift-inverted pairs [1e-7]. A Ritz value's error is of
  // the order of its square, and the final Rayleigh-Ritz on the harmonic extensions does the rest:
  // on the P3 cylinder at 1e-5 and 1e-6, 1e-10 took 4 more of 21 and 22 block solves for the same
  // eigenvalues to 3e-15, estimates to 3e-9 and shape bars to 3e-8 (docs/performance.md).
  double tolerance = 1e-7;
  double shift = 0.0;        // sigma < 0 of A - sigma B; 0: -1 / sqrt(|Gamma0|) [0]
  // Neighbouring modes whose relative eigenvalue gap is below cluster_tolerance are one degenerate
  // group [1e-8: well above the 1e-12 accuracy of both routes, well below P1/P2 discretisation
  // splittings]. With `axisymmetric` set, neighbours of the same azimuthal number m >= 1 also
  // group when their gap is below axisymmetric_cluster_tolerance [1e-3]: an unstructured mesh
  // splits the cos/sin partners of a tank of revolution by its asymmetry.
  double cluster_tolerance = 1e-8;
  std::optional<RevolutionAxis> axisymmetric;  // set for a tank of revolution with axis along gravity
  double axisymmetric_cluster_tolerance = 1e-3;
  int max_azimuthal = 20;  // largest azimuthal number tried by the classification [20]
  // Raised by another thread to stop the eigensolver at its next operator application
  // with Cancelled (fem/cancellation.hpp); null: never.
  const std::atomic<bool>* cancel = nullptr;
};

// What a modal solve did (Ceres-style summary).
struct SloshModeSummary {
  SloshModeOptions::Method method_used = SloshModeOptions::Method::automatic;
  int dofs = 0, surface_dofs = 0, modes = 0;
  int degenerate_groups = 0;              // groups of two or more modes
  double shift = 0.0;                     // sigma actually used
  int block_size = 0, block_steps = 0;    // block Krylov (shift_invert): vectors per solve, block solves
  int operator_applications = 0;          // vectors solved for inside the eigensolver
  double max_relative_residual = 0.0;     // max_n |A u_n - lambda_n B u_n| / (lambda_n |B u_n|)
  double max_orthonormality_error = 0.0;  // max |zeta^T M_G zeta - I|
  double factor_seconds = 0.0, eigen_seconds = 0.0, post_seconds = 0.0, total_seconds = 0.0;
  int factor_blas_threads = 0;            // BLAS threads the factorisation ran with (0: not recorded)
  // Multi-line human-readable report.
  std::string full_report() const;
};

// Azimuthal classification of modes about an axis: dominant azimuthal number m, the fraction of
// the mode's M_G-energy carried by that m (1 = pure), and the number of nodal circles.
struct AzimuthalClassification {
  Eigen::VectorXi m;             // N
  Eigen::VectorXd fraction;      // N, in [0, 1]
  Eigen::VectorXi radial_index;  // N
};

struct SloshModes {
  Eigen::VectorXd lambda;     // N, omega_n^2 / g [1/m]; ascending except within a degenerate group
  Eigen::MatrixXd zeta;       // n_G x N free-surface shapes, M_G-orthonormal: zeta^T M_G zeta = I
  Eigen::MatrixXd potential;  // #N x N discrete-harmonic u_n with u_n|Gamma0 = zeta_n, zero mean on Gamma0
  Eigen::VectorXi group;      // N, degenerate group index (consecutive modes share it), 0-based
  std::optional<AzimuthalClassification> azimuthal;  // when options.axisymmetric is set
};

// M_G: the surface block B(G, G) (n_G x n_G) of the free-surface mass B (#N x #N). Throws
// std::invalid_argument if B has entries outside the surface rows/columns.
Eigen::SparseMatrix<double> surface_block(const Eigen::SparseMatrix<double>& B, const Eigen::VectorXi& surface_nodes);

// Lowest sloshing modes of A u = lambda B u (`sloshing-classique`), the constant mode dropped.
// A #N x #N stiffness (symmetric PSD, kernel = constants, both triangles stored); B #N x #N
// free-surface mass (zero off the surface block); surface_nodes n_G node indices of Gamma0 (the
// row order of zeta); nodes #N x 3 positions (degenerate-group alignment, classification);
// S optional n_G x n_G Schur complement A_GG - A_GI A_II^-1 A_IG for the dense route.
// Returns at least options.count modes: a degenerate group cut by the count is completed.
// Throws NumericalError on non-convergence or a kernel that is not exactly the constants.
SloshModes solve_sloshing_modes(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                                const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& nodes,
                                const SloshModeOptions& options, SloshModeSummary* summary = nullptr,
                                const Eigen::MatrixXd* S = nullptr);

// The same modes through the caller's pinned-Neumann factorisation of A (`factor`: NeumannSolver's
// factor(), any ordering): shift-invert block Krylov at sigma = 0 on W = S^+ M_G (`def-W`) restricted to
// zero-mean eta, eigenvalues 1 / lambda_n, so that one factorisation serves the modes and the
// Neumann solves for alpha and beta. Always the sparse route; options.shift and method are ignored.
SloshModes solve_sloshing_modes(const PinnedStiffnessFactor& factor, const Eigen::SparseMatrix<double>& A,
                                const Eigen::SparseMatrix<double>& B, const Eigen::VectorXi& surface_nodes,
                                const Eigen::MatrixXd& nodes, const SloshModeOptions& options,
                                SloshModeSummary* summary = nullptr);

// Dominant azimuthal number of each column of zeta (n_G x N) about `axis`, by M_G-projection onto
// {cos(m phi) h_k(r), sin(m phi) h_k(r)} with radial hat functions h_k; surface_positions n_G x 3,
// M_G n_G x n_G.
AzimuthalClassification classify_azimuthal(const Eigen::MatrixXd& zeta, const Eigen::MatrixXd& surface_positions,
                                           const Eigen::SparseMatrix<double>& M_G, const RevolutionAxis& axis,
                                           int max_m = 20);

// Per-mode quantities of docs/theory.md section 2 in body axes j = x, y, z: the (1,1) and (2,1) blocks of
// `matrice-M` and the (1,1) block of `matrice-K` on the M_G-orthonormal modes.
struct ModalQuantities {
  double surface_area = 0.0;                                   // |Gamma0| = 1^T M_G 1
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();  // x0 = int_Gamma0 x / |Gamma0|
  Eigen::VectorXd lambda, omega, frequency_hz;                 // N: [1/m], [rad/s], [Hz]
  Eigen::VectorXd modal_mass;                                  // N: mu_n = rho / lambda_n
  Eigen::VectorXd modal_stiffness;                             // N: kappa_n = rho g
  Eigen::MatrixX3d coupling;    // N x 3: c_alpha[n][j] = rho zeta_n^T M_G alpha_j, alpha_j = x_j - x0_j
  Eigen::MatrixX3d slosh_mass;  // N x 3: m_n,j = c_alpha[n][j]^2 / mu_n [kg]
};

// Modal quantities of `modes` for liquid density rho and apparent gravity magnitude g;
// surface_positions n_G x 3 body-frame positions of the surface nodes, M_G n_G x n_G.
ModalQuantities modal_quantities(const SloshModes& modes, const Eigen::MatrixXd& surface_positions,
                                 const Eigen::SparseMatrix<double>& M_G, double rho, double g);

}  // namespace sloshfem
