#include "coupling/axisymmetric_coupling.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <numbers>
#include <sstream>

#include "fem/errors.hpp"
#include "fem/meridian_fe.hpp"

namespace sloshfem {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

Eigen::Matrix3d skew(const Eigen::Vector3d& d) {
  Eigen::Matrix3d D;
  D << 0, -d.z(), d.y(), d.z(), 0, -d.x(), -d.y(), d.x(), 0;
  return D;
}

Eigen::Matrix3d frame_rotation(const MeridianFrame& f) {
  Eigen::Matrix3d R;
  R << f.e1, f.e2, f.up;
  return R;
}

// The rotation moment T = rho int (alpha~ beta^T + beta alpha~^T) - rho a(psi[alpha~], psi[alpha~])
// (FreeSurfaceMoments) of the level disc, theta integrated analytically. In the frame (e1, e2, up)
// alpha~ = (r sin, -r cos, 0) on Gamma0 and beta[xi_a] = (b sin, -b cos, 0), so
//   rho int alpha~ beta[xi_a]^T = rho pi int_Gamma0 b r^2 dr  diag(1, 1, 0),
// and beta[xi] = beta[xi_a] + D alpha (D = [(xi_a - xi) x], alpha = x up to a constant that the
// zero-mean alpha~ does not see) adds rho int alpha~ alpha^T D^T = P D^T, P the translation moment;
// psi[alpha~_1] = p sin, psi[alpha~_2] = -p cos with a_1(p, v) = int_Gamma0 r v r dr, whose energy
// is pi a_1(p, p) per component.
Eigen::Matrix3d meridian_rotation_moment(const MeridianStokesZhukovsky& msz, const MeridianMesh& mesh,
                                         const Eigen::Matrix3d& translation) {
  const double pi = std::numbers::pi, rho = msz.sz.density;
  const SparseMatrix B = meridian_surface_mass(mesh);
  const double b_r2 = (B * msz.b).dot(Eigen::VectorXd(mesh.nodes.col(0)));
  const double t = 2.0 * rho * pi * b_r2 - rho * pi * msz.surface_psi_energy;
  const Eigen::Matrix3d R = frame_rotation(mesh.frame);
  const Eigen::Matrix3d D = skew(msz.xi_axis - msz.sz.xi);
  const Eigen::Matrix3d T = R * Eigen::Vector3d(t, t, 0.0).asDiagonal() * R.transpose() + translation * D.transpose() +
                            D * translation.transpose();
  return 0.5 * (T + T.transpose());
}

// a_1^-1 of the node loads on the nodes off the axis (zero on it), by a factorisation of a_1.
Eigen::MatrixXd solve_m1(const MeridianMesh& mesh, const Eigen::MatrixXd& loads) {
  const Eigen::VectorXi free = meridian_free_nodes(mesh, 1);
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index k = 0; k < free.size(); ++k) t.emplace_back(int(k), free[k], 1.0);
  SparseMatrix P(free.size(), mesh.nodes.rows());
  P.setFromTriplets(t.begin(), t.end());
  const SparseMatrix A_f = P * meridian_stiffness(mesh, 1) * P.transpose();
  const Eigen::SimplicialLDLT<SparseMatrix> solver(A_f);
  if (solver.info() != Eigen::Success) throw NumericalError("meridian Stokes-Zhukovsky: m = 1 factorisation failed");
  return P.transpose() * solver.solve(P * loads);
}

}  // namespace

Eigen::MatrixXd meridian_rotation_loads(const MeridianMesh& mesh) {
  Eigen::MatrixXd loads = Eigen::MatrixXd::Zero(mesh.nodes.rows(), 3);
  loads.col(0) = meridian_neumann_load(mesh, [](double, double, double nr, double) { return nr; });
  loads.col(1) = meridian_neumann_load(mesh, [](double r, double z, double nr, double nz) { return r * nz - z * nr; });
  if (mesh.has_free_surface) loads.col(2) = meridian_surface_mass(mesh) * Eigen::VectorXd(mesh.nodes.col(0));
  return loads;
}

MeridianStokesZhukovsky meridian_stokes_zhukovsky(const MeridianMesh& mesh, double rho, const Eigen::Vector3d& xi,
                                                  const Eigen::MatrixXd* m1_solutions) {
  constexpr double pi = std::numbers::pi;
  const MeridianFrame& f = mesh.frame;
  const double z_xi = (xi - f.origin).dot(f.up);
  // m = 1 loads: alpha_1 = a(r, z) cos(theta) with data n_r; beta about xi_a with r n_z - (z - z_xi) n_r,
  // linear in z_xi, so b = b_0 + z_xi a.
  const Eigen::MatrixXd loads = meridian_rotation_loads(mesh);
  const Eigen::MatrixXd x = m1_solutions && m1_solutions->cols() == 3 && m1_solutions->rows() == loads.rows()
                                ? *m1_solutions
                                : solve_m1(mesh, loads);
  const Eigen::VectorXd a = x.col(0);

  MeridianStokesZhukovsky out;
  out.b = x.col(1) + z_xi * x.col(0);
  out.xi_axis = f.point(0.0, 0.0, z_xi);
  // a_1(u, u) = f(u) for the solution u of a_1(u, v) = f(v) (u vanishes where f is not tested).
  out.energy = out.b.dot(loads.col(1) + z_xi * loads.col(0));
  if (mesh.has_free_surface) out.surface_psi_energy = x.col(2).dot(loads.col(2));
  StokesZhukovsky& sz = out.sz;
  sz.xi = xi;
  sz.up = f.up;
  sz.density = rho;
  const double L = 2.0 * mesh.nodes.colwise().maxCoeff().maxCoeff() + (mesh.nodes.col(1).maxCoeff() - mesh.nodes.col(1).minCoeff());
  sz.size_scale = L;
  sz.residuals.alpha_deviation = (a - mesh.nodes.col(0)).cwiseAbs().maxCoeff() / L;
  if (!(sz.residuals.alpha_deviation <= 1e-8)) {
    std::ostringstream msg;
    msg << "meridian Stokes-Zhukovsky: the m = 1 translation field deviates from r by " << sz.residuals.alpha_deviation
        << " of the tank size: the Neumann loads or the stiffness are inconsistent";
    throw NumericalError(msg.str());
  }

  const Eigen::Vector4d mom = meridian_moments(mesh);
  const double V = 2 * pi * mom[0], z_F = mom[1] / mom[0];
  sz.volume = V;
  sz.liquid_mass = rho * V;
  sz.frozen_cg = f.point(0.0, 0.0, z_F);
  sz.ell0 = sz.frozen_cg - xi;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(mesh.nodes.rows());
  sz.surface_area = mesh.has_free_surface ? 2 * pi * meridian_surface_moment(mesh, one, 1) : 0.0;
  sz.surface_centroid = mesh.has_free_surface ? f.point(0.0, 0.0, mesh.surface_level) : sz.frozen_cg;

  const Eigen::Matrix3d R = frame_rotation(f);
  // Frozen inertia about x_F in the frame: int X^2 = int Y^2 = pi int r^3, int Z'^2 = 2 pi int r (z - z_F)^2.
  const double xx = pi * mom[3], zz = 2 * pi * (mom[2] - z_F * mom[1]);
  const Eigen::Matrix3d I_F = rho * Eigen::Vector3d(xx + zz, xx + zz, 2 * xx).asDiagonal();
  const Eigen::Vector3d d_F = sz.frozen_cg - xi;
  sz.frozen_inertia =
      R * I_F * R.transpose() + sz.liquid_mass * (d_F.squaredNorm() * Eigen::Matrix3d::Identity() - d_F * d_F.transpose());

  // a(beta_j, beta_k) about xi_a: pi a_1(b, b) for j = k in {1, 2}; a(beta_j, alpha_l) = int grad beta_j . e_l,
  // with int grad(b sin) = G e2, int grad(-b cos) = -G e1, G = pi int (r b_r + b) dr dz.
  const Eigen::Vector3d gi = meridian_gradient_integrals(mesh, out.b);
  const double G = pi * (gi[0] + gi[2]);
  Eigen::Matrix3d Gl = Eigen::Matrix3d::Zero();
  Gl(0, 1) = G;
  Gl(1, 0) = -G;
  const Eigen::Matrix3d A_bb = R * Eigen::Vector3d(pi * out.energy, pi * out.energy, 0.0).asDiagonal() * R.transpose();
  const Eigen::Matrix3d G_ba = R * Gl * R.transpose();
  // beta[xi] = beta[xi_a] + D alpha, D = [(xi_a - xi) x]; a(alpha_k, alpha_l) = V delta_kl.
  const Eigen::Matrix3d D = skew(out.xi_axis - xi);
  sz.liquid_inertia = rho * (A_bb + G_ba * D.transpose() + D * G_ba.transpose() + V * D * D.transpose());
  sz.liquid_inertia = 0.5 * (sz.liquid_inertia + sz.liquid_inertia.transpose()).eval();
  // `tech-prop-i`: int grad beta_j = |Omega0| e_j x (x_F - xi).
  const Eigen::Matrix3d momentum = G_ba + V * D;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d exact = V * Eigen::Vector3d::Unit(j).cross(sz.ell0);
    sz.residuals.rotation_momentum =
        std::max(sz.residuals.rotation_momentum, (momentum.row(j).transpose() - exact).norm() / (V * L));
  }
  return out;
}

LiquidCoupling meridian_liquid_coupling(const MeridianStokesZhukovsky& msz, const MeridianModes& modes,
                                        const MeridianModeExpansion& e, const MeridianMesh& mesh, double g,
                                        const std::optional<RigidBody>& body) {
  const StokesZhukovsky& sz = msz.sz;
  LiquidCoupling c = rigid_liquid_coupling(sz, g);
  const Eigen::Index N = e.modes.lambda.size();
  c.lambda = e.modes.lambda;
  c.c_alpha = e.quantities.coupling;
  c.c_beta = Eigen::MatrixXd::Zero(N, 3);
  c.c_tilde = Eigen::MatrixXd::Zero(N, 3);
  if (N > 0) {
    const SparseMatrix B = meridian_surface_mass(mesh);
    const Eigen::VectorXd Bb = B * msz.b;
    const Eigen::Matrix3d D = skew(msz.xi_axis - sz.xi);
    for (Eigen::Index n = 0; n < N; ++n) {
      const Eigen::Vector3d ca = c.c_alpha.row(n).transpose();
      c.c_tilde.row(n) = (ca.cross(sz.up) / sz.density).transpose();
      if (e.modes.azimuthal->m[n] != 1) continue;
      // rho c_1 int u (b sin or -b cos)(cos or sin) = rho c_1 pi int u b r dr, on e1 (sin) or -e2 (cos).
      const double ub = sz.density * e.amplitude[n] * std::numbers::pi * modes.u.col(e.meridian_index[n]).dot(Bb);
      const Eigen::Vector3d axis_part = e.sine[n] ? Eigen::Vector3d(ub * mesh.frame.e1) : Eigen::Vector3d(-ub * mesh.frame.e2);
      c.c_beta.row(n) = (axis_part + D * ca).transpose();
    }
  }
  if (mesh.has_free_surface) {
    const double pi = std::numbers::pi, rho = sz.density;
    const Eigen::Matrix3d lateral = Eigen::Matrix3d::Identity() - sz.up * sz.up.transpose();
    const double I_Gamma = pi * meridian_surface_moment(mesh, Eigen::VectorXd::Ones(mesh.nodes.rows()), 3);
    FreeSurfaceMoments m;
    m.tilt = rho * I_Gamma * lateral;
    m.translation = -rho * I_Gamma * skew(sz.up);
    m.rotation = meridian_rotation_moment(msz, mesh, m.translation);
    c.surface_moments = m;
  }
  if (body) {
    if ((body->cg - sz.xi).norm() > 1e-12 * std::max(1.0, sz.size_scale))
      throw std::invalid_argument("meridian_liquid_coupling: the body cg differs from xi");
    c.body_mass = body->mass;
    c.body_inertia = body->inertia;
  }
  return c;
}

}  // namespace sloshfem
