#include "coupling/coupled_operators.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "coupling/reduced_model.hpp"
#include "fem/errors.hpp"
#include "fem/schur.hpp"

namespace sloshfem {

namespace {

Eigen::MatrixXd symmetric_part(const Eigen::MatrixXd& B, double* asymmetry) {
  const double scale = B.size() > 0 ? B.cwiseAbs().maxCoeff() : 0.0;
  if (asymmetry) *asymmetry = scale > 0.0 ? (B - B.transpose()).cwiseAbs().maxCoeff() / scale : 0.0;
  return 0.5 * (B + B.transpose());
}

}  // namespace

Eigen::MatrixXd zero_mean_basis(const Eigen::SparseMatrix<double>& M_G) {
  const Eigen::Index n = M_G.rows();
  if (M_G.cols() != n) throw std::invalid_argument("zero_mean_basis: M_G must be square");
  if (n == 0) return Eigen::MatrixXd(0, 0);
  const Eigen::VectorXd m = M_G * Eigen::VectorXd::Ones(n);
  const double norm = m.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("zero_mean_basis: M_G 1 vanishes");
  // Householder reflector H = I - 2 v v^T / v^T v with v = u + sign(u_1) e_1, u = m / |m|:
  // H u = -sign(u_1) e_1, so the other columns of the orthogonal H span u^perp = {1^T M_G eta = 0}.
  Eigen::VectorXd v = m / norm;
  v(0) += v(0) >= 0.0 ? 1.0 : -1.0;
  const double tau = 2.0 / v.squaredNorm();
  Eigen::MatrixXd Z = -tau * v * v.tail(n - 1).transpose();
  Z.bottomRows(n - 1).diagonal().array() += 1.0;
  return Z;
}

Eigen::MatrixXd CoupledOperators::mass() const {
  const int nG = surface_dofs;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size(), size());
  // `matrice-M`: both triangles from the same numbers, so M is exactly symmetric.
  M.topLeftCorner(nG, nG) = M_eta_eta;
  M.block(0, nG, nG, 3) = M_eta_xi;
  M.block(0, nG + 3, nG, 3) = M_eta_theta;
  M.block(nG, 0, 3, nG) = M_eta_xi.transpose();
  M.block(nG + 3, 0, 3, nG) = M_eta_theta.transpose();
  M.block<3, 3>(nG, nG) = M_xi_xi;
  M.block<3, 3>(nG, nG + 3) = M_xi_theta;
  M.block<3, 3>(nG + 3, nG) = M_xi_theta.transpose();
  M.block<3, 3>(nG + 3, nG + 3) = M_theta_theta;
  return M;
}

Eigen::MatrixXd CoupledOperators::stiffness() const {
  const int nG = surface_dofs;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size(), size());
  // `matrice-K`: rho g on eta, rho g alpha~ between eta and theta, K_tt (0 in the paper).
  K.topLeftCorner(nG, nG) = K_eta_eta;
  K.block(0, nG + 3, nG, 3) = K_eta_theta;
  K.block(nG + 3, 0, 3, nG) = K_eta_theta.transpose();
  K.block<3, 3>(nG + 3, nG + 3) = K_theta_theta;
  return K;
}

Eigen::VectorXd CoupledOperators::force(const Eigen::Vector3d& R, const Eigen::Vector3d& x_A) const {
  Eigen::VectorXd F = Eigen::VectorXd::Zero(size());
  F.segment<3>(surface_dofs) = R;
  F.segment<3>(surface_dofs + 3) = (x_A - xi).cross(R);
  return F;
}

Eigen::MatrixXd CoupledOperators::zero_mean_embedding() const {
  const Eigen::Index k = zero_mean_basis.cols();
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(size(), k + 6);
  Phi.topLeftCorner(surface_dofs, k) = zero_mean_basis;
  Phi.bottomRightCorner<6, 6>().setIdentity();
  return Phi;
}

CoupledOperators build_coupled_operators(const StokesZhukovsky& sz, const FeSpace& space,
                                         const Eigen::SparseMatrix<double>& A, const NeumannSolver& solver, double g,
                                         const std::optional<RigidBody>& body, const CoupledOperatorOptions& options) {
  const Eigen::Index n = space.nodes.rows();
  const int nG = static_cast<int>(space.surface_nodes.size());
  if (A.rows() != n || A.cols() != n || sz.alpha.rows() != n || sz.beta.rows() != n ||
      sz.alpha_tilde_surface.rows() != nG)
    throw std::invalid_argument("build_coupled_operators: stiffness or Stokes-Zhukovsky fields do not match the space");
  if (!(g > 0.0) || !std::isfinite(g)) throw std::invalid_argument("build_coupled_operators: g must be > 0");
  if (solver.surface_mass().rows() != nG)
    throw std::invalid_argument("build_coupled_operators: the NeumannSolver belongs to another space");

  CoupledOperators op;
  op.surface_dofs = nG;
  op.density = sz.density;
  op.g = g;
  op.liquid_mass = sz.liquid_mass;
  op.xi = sz.xi;
  op.up = sz.up;
  op.ell0 = sz.ell0;
  const double rho = sz.density, mL = sz.liquid_mass;

  Eigen::Matrix3d I_S = Eigen::Matrix3d::Zero();
  if (body) {
    if ((body->cg - sz.xi).norm() > 1e-12 * std::max(1.0, sz.size_scale))
      throw std::invalid_argument("build_coupled_operators: the body cg differs from xi (moments are about the body cg)");
    if (!(body->mass >= 0.0)) throw std::invalid_argument("build_coupled_operators: body mass must be >= 0");
    op.body_mass = body->mass;
    I_S = 0.5 * (body->inertia + body->inertia.transpose());
  }

  // Rigid-rigid blocks: rho [alpha beta]^T A [alpha beta] (6 x 6 Gram, `tech-prop-i`,
  // `inertie-liquide`), plus the solid.
  Eigen::MatrixXd G(n, 6);
  G << sz.alpha, sz.beta;
  const Eigen::MatrixXd R = symmetric_part(rho * (G.transpose() * (A * G)), nullptr);
  op.M_xi_xi = op.body_mass * Eigen::Matrix3d::Identity() + R.topLeftCorner(3, 3);
  op.M_xi_theta = R.topRightCorner(3, 3);
  op.M_theta_theta = I_S + sz.liquid_inertia;
  op.rigid_block_deviation =
      std::max((R.topLeftCorner(3, 3) - mL * Eigen::Matrix3d::Identity()).norm(),
               (R.topRightCorner(3, 3) + mL * cross_matrix(sz.ell0)).norm() / std::max(1.0, sz.size_scale)) /
      mL;

  if (options.gravity_stiffness) op.K_theta_theta = gravity_rotation_stiffness(mL, -g * sz.up, sz.ell0);

  op.M_eta_eta.resize(nG, nG);
  op.M_eta_xi.resize(nG, 3);
  op.M_eta_theta.resize(nG, 3);
  op.K_eta_eta.resize(nG, nG);
  op.K_eta_theta.resize(nG, 3);
  if (nG == 0) return op;

  const Eigen::SparseMatrix<double>& MG = solver.surface_mass();
  // M_eta,eta = rho M_G W: eta'^T M_G W eta = a(psi[eta'], psi[eta]), W from the Schur complement
  // S = A_GG - A_GI A_II^-1 A_IG of the solver's factorisation (`def-W`, `W-is-positive`).
  const NeumannToDirichlet W(solver.free_surface_schur(), MG);
  op.M_eta_eta = symmetric_part(rho * W.energy_matrix(), &op.eta_block_asymmetry);
  // rho int_Gamma0 eta alpha_j = rho a(psi[eta], alpha_j), likewise beta (`moments-psi-eta`).
  op.M_eta_xi = rho * (MG * Eigen::MatrixXd(sz.alpha(space.surface_nodes, Eigen::all)));
  op.M_eta_theta = rho * (MG * Eigen::MatrixXd(sz.beta(space.surface_nodes, Eigen::all)));
  // U = (rho g / 2) |eta|^2 + rho g int_Gamma0 (alpha~ . theta) eta (`poten-1011`).
  op.K_eta_eta = rho * g * Eigen::MatrixXd(MG);
  op.K_eta_eta = symmetric_part(op.K_eta_eta, nullptr);
  op.K_eta_theta = rho * g * (MG * Eigen::MatrixXd(sz.alpha_tilde_surface));
  op.zero_mean_basis = zero_mean_basis(MG);
  return op;
}

Eigen::MatrixXd restrict_to_eta_basis(const Eigen::MatrixXd& Op, const Eigen::MatrixXd& E) {
  const Eigen::Index nG = E.rows(), k = E.cols();
  if (Op.rows() != nG + 6 || Op.cols() != nG + 6)
    throw std::invalid_argument("restrict_to_eta_basis: operator is " + std::to_string(Op.rows()) + " x " +
                                std::to_string(Op.cols()) + ", expected n_G + 6 = " + std::to_string(nG + 6));
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Zero(nG + 6, k + 6);
  Phi.topLeftCorner(nG, k) = E;
  Phi.bottomRightCorner<6, 6>().setIdentity();
  const Eigen::MatrixXd P = Phi.transpose() * Op * Phi;
  return 0.5 * (P + P.transpose());
}

}  // namespace sloshfem
