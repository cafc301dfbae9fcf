// Stokes-Zhukovsky vector fields of the frozen liquid (docs/theory.md): the translation
// fields alpha_j (`pb-alpha`), the rotation fields beta_j (`pb-beta`), the liquid inertia tensor
// I_l (`inertie-liquide`) beside the frozen rigid-body inertia of the liquid, the geometric
// quantities x0, x_F, ell0 (`centre-surface-libre`, `f-zero`), alpha~ on Gamma0, and the paper's
// identities (`tech-prop-i`, `tech-prop-iii`) as residuals. make_liquid_coupling hands all of it,
// with the modal coupling vectors, to the reduced oscillator (coupling/reduced_model.hpp).
//
// Components: j = 1, 2, 3 are the BODY axes e_x, e_y, e_z (the paper writes eps_j; its formulas
// are frame-independent except where X_1, X_2 tangential / X_3 = up is used, noted there).
// Discrete identities hold to rounding, not only to discretisation error (docs/theory.md section 2):
// with v = x_k (in V_h, P1 and isoparametric P2) and the same quadrature in A and in the
// integrals, rho int grad u = rho a_h(u, x) and Green's formula on the discrete domain is exact.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>

#include "coupling/liquid_coupling.hpp"
#include "fem/fe_space.hpp"
#include "fem/neumann.hpp"
#include "fem/tank.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {

// Identity residuals (all dimensionless, rounding level ~1e-13 on a sane mesh). L = size scale of
// the mesh (bounding-box diagonal of the nodes), m_L = rho |Omega0|.
struct StokesZhukovskyResiduals {
  // `pb-alpha`: alpha_h_j = X_j + const. max_j (max_i d_i - min_i d_i) / (2 L), d = alpha_h_j - x_j
  // at the nodes (the best constant removed).
  double alpha_deviation = 0.0;
  // `tech-prop-i`: max_j |rho int grad alpha_j - m_L eps_j| / m_L.
  double translation_momentum = 0.0;
  // `tech-prop-i`: max_j |rho int grad beta_j - m_L eps_j x (x_F - xi)| / (m_L L).
  double rotation_momentum = 0.0;
  // `tech-prop-iii`: max_j |rho int (x - xi) x grad alpha_j - m_L (x_F - xi) x eps_j| / (m_L L).
  double translation_moment = 0.0;
  // `tech-prop-iii`: max_j |rho int (x - xi) x grad beta_j - I_l eps_j| / |frozen_inertia|_F.
  double rotation_moment = 0.0;
  // |I - I^T|_F / |I|_F of rho beta^T A beta before symmetrisation.
  double inertia_asymmetry = 0.0;
};

struct StokesZhukovsky {
  Eigen::MatrixXd alpha;  // #N x 3: FE solutions of `pb-alpha` (data n_j on all of dOmega0), gauged
                          // int_Gamma0 alpha_j = 0 (so alpha_j = X_j), int_Omega0 alpha_j = 0 without Gamma0
  Eigen::MatrixXd beta;   // #N x 3: FE solutions of `pb-beta` (data ((x - xi) x n)_j on all of dOmega0),
                          // same gauge; without Gamma0 the classic Zhukovsky potential of the cavity
  Eigen::MatrixX3d alpha_tilde_surface;  // n_G x 3: alpha~ = (x - x0) x up at space.surface_nodes
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();                // reference point (moments about it)
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();               // eps3, unit, = -g0 / |g0|
  Eigen::Vector3d surface_centroid = Eigen::Vector3d::Zero();  // x0 (`centre-surface-libre`); = x_F without Gamma0
  Eigen::Vector3d frozen_cg = Eigen::Vector3d::Zero();         // x_F of the discrete domain
  Eigen::Vector3d ell0 = Eigen::Vector3d::Zero();              // x_F - xi (`f-zero`)
  double density = 0.0;       // rho_L
  double volume = 0.0;        // |Omega0| of the discrete (possibly curved) domain
  double liquid_mass = 0.0;   // m_L = rho |Omega0|
  double surface_area = 0.0;  // |Gamma0| (0 without free surface)
  double size_scale = 0.0;    // L: bounding-box diagonal of the nodes
  Eigen::Matrix3d liquid_inertia = Eigen::Matrix3d::Zero();  // I_l = rho beta^T A beta (`inertie-liquide`), about xi
  Eigen::Matrix3d frozen_inertia = Eigen::Matrix3d::Zero();  // rigid liquid about xi: rho int |x-xi|^2 I - (x-xi)(x-xi)^T
  StokesZhukovskyResiduals residuals;

  // I_l relative to the frozen inertia: |I_l|_F / |frozen|_F (the paper's point against Lomen).
  double inertia_ratio() const;
};

// Reference point xi of the paper: the body cg when a body is given, else the frozen-liquid cg
// x_F (volume_moments of the discrete domain). The caller passes it to compute_stokes_zhukovsky.
Eigen::Vector3d default_reference_point(const FeSpace& space, const std::optional<RigidBody>& body);

// Solves `pb-alpha` and `pb-beta` (6 right-hand sides, one factorisation) and assembles I_l, the
// frozen inertia, x0, x_F, ell0, alpha~ and the residuals.
// Inputs: space  FE space (P1/P2, possibly curved); A  #N x #N stiffness_matrix(space); solver
// NeumannSolver(space, A); rho > 0; xi reference point (default_reference_point); up unit normal
// of Gamma0 (= -gravity / |gravity|, also for a filled cavity).
// Throws std::invalid_argument on bad sizes / rho / up, NumericalError when the built-in check
// alpha_h = X_j + const fails beyond 1e-10 L (kAlphaTolerance).
inline constexpr double kAlphaTolerance = 1e-10;
StokesZhukovsky compute_stokes_zhukovsky(const FeSpace& space, const Eigen::SparseMatrix<double>& A,
                                         const NeumannSolver& solver, double rho, const Eigen::Vector3d& xi,
                                         const Eigen::Vector3d& up);

// The rigid-liquid part of the coupling (density, g, up, m_L, xi, x_F, x0, ell0, I_l, frozen
// inertia) from the Stokes-Zhukovsky stage, before any sloshing mode is added; shared by the 3-D
// and meridian paths.
LiquidCoupling rigid_liquid_coupling(const StokesZhukovsky& sz, double g);

// Fills every field of LiquidCoupling (docs/theory.md section 2) from the Stokes-Zhukovsky fields and
// the M_G-orthonormal sloshing modes (n_G x N zeta on space.surface_nodes; N = 0 allowed, e.g. for
// a filled cavity):
//   c_alpha = rho zeta^T M_G alpha|G,  c_beta = rho zeta^T M_G beta|G (= rho a(beta_j, psi[zeta_n])),
//   c_tilde = zeta^T M_G alpha~         (N x 3 each),  lambda, I_l, frozen inertia, ell0, x0, x_F.
// M_G: n_G x n_G (free_surface_mass_restricted) or #N x #N (free_surface_mass). rho and up must
// be those given to compute_stokes_zhukovsky (std::invalid_argument otherwise); g = |gravity| > 0.
// body: mass and inertia about its cg; its cg must be sz.xi (to 1e-12 L, std::invalid_argument
// otherwise: the reduced model takes moments about the body cg). No body: zero mass and inertia.
// With a free surface, also surface_moments (LiquidCoupling: S, P and, when `solver` is given, the
// rotation moment T, which needs psi[alpha~], three Neumann solves on its factorisation).
LiquidCoupling make_liquid_coupling(const StokesZhukovsky& sz, const SloshModes& modes, const FeSpace& space,
                                    const Eigen::SparseMatrix<double>& M_G, double rho, double g,
                                    const Eigen::Vector3d& up, const std::optional<RigidBody>& body,
                                    const NeumannSolver* solver = nullptr);

// The exact free-surface moments S, P, T of FreeSurfaceMoments (coupling/liquid_coupling.hpp) on
// the discrete Gamma0: S = rho alpha~^T M_G alpha~, P = rho alpha~^T M_G (x - x0), T = Q + Q^T - E
// with Q = rho alpha~^T M_G beta|G and E = rho alpha~^T M_G psi[alpha~]|G (= rho a(psi, psi) by the
// definition of psi, `pb-psi`); T only when `solver` (of this space) is given. MG: n_G x n_G.
FreeSurfaceMoments free_surface_moments(const StokesZhukovsky& sz, const FeSpace& space,
                                        const Eigen::SparseMatrix<double>& MG, const NeumannSolver* solver);

}  // namespace sloshfem
