#include "coupling/stokes_zhukovsky.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"

namespace sloshfem {

namespace {

double bounding_box_diagonal(const Eigen::MatrixX3d& nodes) {
  if (nodes.rows() == 0) return 0.0;
  return (nodes.colwise().maxCoeff() - nodes.colwise().minCoeff()).norm();
}

Eigen::Vector3d unit_up(const Eigen::Vector3d& up, const char* who) {
  const double n = up.norm();
  if (!up.allFinite() || std::abs(n - 1.0) > 1e-9)
    throw std::invalid_argument(std::string(who) + ": up must be a unit vector");
  return up / n;
}

// M_G on Gamma0 (n_G x n_G) from either the restricted or the full free-surface mass.
Eigen::SparseMatrix<double> surface_mass_block(const Eigen::SparseMatrix<double>& M_G, const FeSpace& space) {
  const Eigen::Index nG = space.surface_nodes.size();
  if (M_G.rows() == nG && M_G.cols() == nG) return M_G;
  if (M_G.rows() == space.nodes.rows() && M_G.cols() == space.nodes.rows())
    return surface_block(M_G, space.surface_nodes);
  throw std::invalid_argument("make_liquid_coupling: M_G is " + std::to_string(M_G.rows()) + " x " +
                              std::to_string(M_G.cols()) + ", expected n_G x n_G (" + std::to_string(nG) +
                              ") or #N x #N");
}

}  // namespace

double StokesZhukovsky::inertia_ratio() const {
  const double f = frozen_inertia.norm();
  return f > 0.0 ? liquid_inertia.norm() / f : 0.0;
}

Eigen::Vector3d default_reference_point(const FeSpace& space, const std::optional<RigidBody>& body) {
  if (body) return body->cg;
  return volume_moments(space).centroid();
}

StokesZhukovsky compute_stokes_zhukovsky(const FeSpace& space, const Eigen::SparseMatrix<double>& A,
                                         const NeumannSolver& solver, double rho, const Eigen::Vector3d& xi,
                                         const Eigen::Vector3d& up) {
  const Eigen::Index n = space.nodes.rows();
  if (A.rows() != n || A.cols() != n)
    throw std::invalid_argument("compute_stokes_zhukovsky: stiffness is " + std::to_string(A.rows()) + " x " +
                                std::to_string(A.cols()) + ", the space has " + std::to_string(n) + " nodes");
  if (!(rho > 0.0) || !std::isfinite(rho)) throw std::invalid_argument("compute_stokes_zhukovsky: rho must be > 0");
  if (!xi.allFinite()) throw std::invalid_argument("compute_stokes_zhukovsky: xi must be finite");

  StokesZhukovsky sz;
  sz.xi = xi;
  sz.up = unit_up(up, "compute_stokes_zhukovsky");
  sz.density = rho;
  sz.size_scale = bounding_box_diagonal(space.nodes);

  // Frozen liquid (`f-zero`): exact moments of the discrete, possibly curved, domain.
  const Moments moments = volume_moments(space);
  sz.volume = moments.volume;
  sz.liquid_mass = rho * moments.volume;
  sz.frozen_cg = moments.centroid();
  sz.ell0 = sz.frozen_cg - xi;
  sz.frozen_inertia = rho * moments.inertia_about(xi);

  // x0 (`centre-surface-libre`): int_Gamma0 (x - x0) = 0 on the discrete Gamma0 (curved rims).
  const bool surface = space.surface_nodes.size() > 0;
  if (surface) {
    sz.surface_area = surface_integral(space, Eigen::VectorXd::Ones(n));
    for (int k = 0; k < 3; ++k)
      sz.surface_centroid(k) = surface_integral(space, space.nodes.col(k)) / sz.surface_area;
  } else {
    sz.surface_centroid = sz.frozen_cg;  // no Gamma0: the volume gauge makes alpha_j = x_j - x_F_j
  }

  // Neumann loads, exact for this polynomial data (neumann_load):
  //   b_alpha_j,i = int_dOmega0 n_j phi_i dS               (`pb-alpha`)
  //   b_beta_j,i  = int_dOmega0 ((x - xi) x n)_j phi_i dS  (`pb-beta`)
  Eigen::MatrixXd b(n, 6);
  for (int j = 0; j < 3; ++j) {
    b.col(j) = neumann_load(space, FacetSelection::all,
                            [j](const Eigen::Vector3d&, const Eigen::Vector3d& n_dS) { return n_dS(j); });
    b.col(3 + j) = neumann_load(space, FacetSelection::all, [j, &xi](const Eigen::Vector3d& x, const Eigen::Vector3d& n_dS) {
      return (x - xi).cross(n_dS)(j);
    });
  }
  const Eigen::MatrixXd u = solver.solve(b);
  sz.alpha = u.leftCols(3);
  sz.beta = u.rightCols(3);

  // (I_l)_jk = rho int grad beta_j . grad beta_k = rho (beta^T A beta)_jk (`inertie-liquide`).
  const Eigen::Matrix3d Il = rho * (sz.beta.transpose() * (A * sz.beta));
  sz.residuals.inertia_asymmetry = Il.norm() > 0.0 ? (Il - Il.transpose()).norm() / Il.norm() : 0.0;
  sz.liquid_inertia = 0.5 * (Il + Il.transpose());

  // alpha~ = (x - x0) x up on Gamma0 (paper: alpha x eps3 = X2 eps1 - X1 eps2).
  const Eigen::Index nG = space.surface_nodes.size();
  sz.alpha_tilde_surface.resize(nG, 3);
  for (Eigen::Index k = 0; k < nG; ++k) {
    const Eigen::Vector3d x = space.nodes.row(space.surface_nodes(k)).transpose();
    sz.alpha_tilde_surface.row(k) = (x - sz.surface_centroid).cross(sz.up).transpose();
  }

  // Residuals of the identities.
  const double L = sz.size_scale, mL = sz.liquid_mass;
  StokesZhukovskyResiduals& r = sz.residuals;
  Eigen::MatrixXd alpha_beta(space.nodes.rows(), 6);
  alpha_beta << sz.alpha, sz.beta;
  const Eigen::Matrix3Xd momenta = integrate_gradients(space, alpha_beta);
  const Eigen::Matrix3Xd cross_moments = integrate_cross_gradients(space, alpha_beta, xi);
  for (int j = 0; j < 3; ++j) {
    const Eigen::VectorXd d = sz.alpha.col(j) - space.nodes.col(j);
    r.alpha_deviation = std::max(r.alpha_deviation, 0.5 * (d.maxCoeff() - d.minCoeff()) / L);
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(j);
    // `tech-prop-i`
    r.translation_momentum = std::max(r.translation_momentum, (rho * momenta.col(j) - mL * e).norm() / mL);
    r.rotation_momentum =
        std::max(r.rotation_momentum, (rho * momenta.col(3 + j) - mL * e.cross(sz.ell0)).norm() / (mL * L));
    // `tech-prop-iii`
    r.translation_moment = std::max(
        r.translation_moment, (rho * cross_moments.col(j) - mL * sz.ell0.cross(e)).norm() / (mL * L));
    r.rotation_moment =
        std::max(r.rotation_moment, (rho * cross_moments.col(3 + j) - sz.liquid_inertia.col(j)).norm() /
                                        sz.frozen_inertia.norm());
  }
  if (!(r.alpha_deviation <= kAlphaTolerance)) {
    std::ostringstream msg;
    msg << "Stokes-Zhukovsky: the FE translation field deviates from X_j + const by " << r.alpha_deviation
        << " of the tank size (> " << kAlphaTolerance << "): the Neumann loads or the stiffness are inconsistent";
    throw NumericalError(msg.str());
  }
  return sz;
}

LiquidCoupling rigid_liquid_coupling(const StokesZhukovsky& sz, double g) {
  LiquidCoupling c;
  c.density = sz.density;
  c.g = g;
  c.up = sz.up;
  c.liquid_mass = sz.liquid_mass;
  c.xi = sz.xi;
  c.frozen_cg = sz.frozen_cg;
  c.surface_centroid = sz.surface_centroid;
  c.ell0 = sz.ell0;
  c.liquid_inertia = sz.liquid_inertia;
  c.frozen_inertia = sz.frozen_inertia;
  return c;
}

FreeSurfaceMoments free_surface_moments(const StokesZhukovsky& sz, const FeSpace& space,
                                        const Eigen::SparseMatrix<double>& MG, const NeumannSolver* solver) {
  const Eigen::Index nG = space.surface_nodes.size();
  const Eigen::MatrixXd at = sz.alpha_tilde_surface;
  Eigen::MatrixXd offset(nG, 3);  // x - x0 on Gamma0
  for (Eigen::Index k = 0; k < nG; ++k)
    offset.row(k) = space.nodes.row(space.surface_nodes(k)) - sz.surface_centroid.transpose();
  const Eigen::MatrixXd M_at = MG * at;  // M_G alpha~ (M_G symmetric)
  const double rho = sz.density;
  FreeSurfaceMoments m;
  m.tilt = rho * (M_at.transpose() * at);
  m.tilt = (0.5 * (m.tilt + m.tilt.transpose())).eval();
  m.translation = rho * (M_at.transpose() * offset);
  if (solver != nullptr && solver->has_free_surface()) {
    const Eigen::MatrixXd beta_G = sz.beta(space.surface_nodes, Eigen::all);
    const Eigen::Matrix3d Q = rho * (M_at.transpose() * beta_G);   // rho int alpha~ beta^T
    const Eigen::MatrixXd psi = solver->solve_psi(at);                // psi[alpha~_j], #N x 3
    const Eigen::MatrixXd psi_G = psi(space.surface_nodes, Eigen::all);
    Eigen::Matrix3d E = rho * (M_at.transpose() * psi_G);              // rho a(psi[alpha~], psi[alpha~])
    E = (0.5 * (E + E.transpose())).eval();
    m.rotation = Q + Q.transpose() - E;
  }
  return m;
}

LiquidCoupling make_liquid_coupling(const StokesZhukovsky& sz, const SloshModes& modes, const FeSpace& space,
                                    const Eigen::SparseMatrix<double>& M_G, double rho, double g,
                                    const Eigen::Vector3d& up, const std::optional<RigidBody>& body,
                                    const NeumannSolver* solver) {
  const Eigen::Index nG = space.surface_nodes.size();
  if (sz.alpha.rows() != space.nodes.rows() || sz.beta.rows() != space.nodes.rows() ||
      sz.alpha_tilde_surface.rows() != nG)
    throw std::invalid_argument("make_liquid_coupling: the Stokes-Zhukovsky fields do not belong to this space");
  if (std::abs(rho - sz.density) > 1e-12 * sz.density)
    throw std::invalid_argument("make_liquid_coupling: rho differs from the density given to compute_stokes_zhukovsky");
  if ((unit_up(up, "make_liquid_coupling") - sz.up).norm() > 1e-12)
    throw std::invalid_argument("make_liquid_coupling: up differs from the one given to compute_stokes_zhukovsky");
  if (!(g > 0.0) || !std::isfinite(g)) throw std::invalid_argument("make_liquid_coupling: g must be > 0");
  const Eigen::Index N = modes.lambda.size();
  if (modes.zeta.cols() != N || (N > 0 && modes.zeta.rows() != nG))
    throw std::invalid_argument("make_liquid_coupling: modes.zeta is " + std::to_string(modes.zeta.rows()) + " x " +
                                std::to_string(modes.zeta.cols()) + ", expected n_G x N = " + std::to_string(nG) +
                                " x " + std::to_string(N));

  LiquidCoupling c = rigid_liquid_coupling(sz, g);
  c.lambda = modes.lambda;
  c.c_alpha = Eigen::MatrixXd::Zero(N, 3);
  c.c_beta = Eigen::MatrixXd::Zero(N, 3);
  c.c_tilde = Eigen::MatrixXd::Zero(N, 3);
  if (N > 0) {
    const Eigen::SparseMatrix<double> MG = surface_mass_block(M_G, space);
    const Eigen::MatrixXd MZ = MG * modes.zeta;  // n_G x N, M_G zeta (M_G symmetric)
    const Eigen::MatrixXd alpha_G = sz.alpha(space.surface_nodes, Eigen::all);
    const Eigen::MatrixXd beta_G = sz.beta(space.surface_nodes, Eigen::all);
    c.c_alpha = sz.density * MZ.transpose() * alpha_G;  // rho zeta^T M_G alpha_j
    c.c_beta = sz.density * MZ.transpose() * beta_G;    // rho zeta^T M_G beta_j
    c.c_tilde = MZ.transpose() * Eigen::MatrixXd(sz.alpha_tilde_surface);  // zeta^T M_G alpha~_j
  }
  if (nG > 0) c.surface_moments = free_surface_moments(sz, space, surface_mass_block(M_G, space), solver);
  if (body) {
    if ((body->cg - sz.xi).norm() > 1e-12 * std::max(1.0, sz.size_scale))
      throw std::invalid_argument(
          "make_liquid_coupling: the body cg differs from xi; compute the Stokes-Zhukovsky fields about the body cg "
          "(default_reference_point)");
    if (!(body->mass >= 0.0)) throw std::invalid_argument("make_liquid_coupling: body mass must be >= 0");
    c.body_mass = body->mass;
    c.body_inertia = body->inertia;
  }
  return c;
}

}  // namespace sloshfem
