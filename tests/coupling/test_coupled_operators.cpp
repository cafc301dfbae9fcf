// The paper's coupled operators `matrice-M`, `matrice-K`, `global-F` on the full discrete free
// surface (coupling/coupled_operators.hpp): symmetry and positivity of M (paper section 3),
// Proposition 8 for K with `angle-petit`, the force vector, and the eigen-truncation to the
// sloshing modes reproducing M_r, K_r of build_reduced_model (issue 5 acceptance).
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's selfadjoint kernels (see coupled_modes.cpp).
// ctest label: slow
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <random>

#include "coupling/coupled_operators.hpp"
#include "coupling/dynamic_mass.hpp"
#include "coupling/reduced_model.hpp"
#include "coupling/stokes_zhukovsky.hpp"
#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "modal/sloshing_modes.hpp"
#include "tests/meshed_liquid.hpp"
#include "tests/tank_shapes.hpp"

namespace sloshfem {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
constexpr double kRho = 1000.0, kG = 9.81;

// Upright cylinder R = 1 (length 2) filled to h = 1, curved P2, with a rigid body whose cg is xi.
struct CylinderCase : test_support::MeshedLiquid {
  RigidBody body;
  StokesZhukovsky sz;
  SloshModes modes;
};

const CylinderCase& cylinder_setup() {
  static const std::unique_ptr<CylinderCase> setup = [] {
    auto s = std::make_unique<CylinderCase>();
    test_support::mesh_and_factor(*s, test_support::cylinder(1.0, 2.0), Vector3d(0, 0, -kG), FillSpec{false, 1.0}, 0.25, 2);
    s->body.mass = 500.0;
    s->body.cg = Vector3d(0.05, -0.02, 0.8);
    s->body.inertia << 300.0, 5.0, -3.0, 5.0, 280.0, 2.0, -3.0, 2.0, 200.0;
    s->sz = compute_stokes_zhukovsky(s->space, s->A, *s->solver, kRho, default_reference_point(s->space, s->body),
                                     s->plane.up);
    SloshModeOptions modal;
    modal.count = 8;
    s->modes = solve_sloshing_modes(s->A, free_surface_mass(s->space), s->space.surface_nodes, s->space.nodes, modal);
    return s;
  }();
  return *setup;
}

CoupledOperators operators(bool gravity_stiffness = false, bool with_body = true) {
  const CylinderCase& s = cylinder_setup();
  CoupledOperatorOptions options;
  options.gravity_stiffness = gravity_stiffness;
  return build_coupled_operators(s.sz, s.space, s.A, *s.solver, kG,
                                 with_body ? std::optional<RigidBody>(s.body) : std::nullopt, options);
}

double max_abs(const MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(CoupledOperators, ZeroMeanBasisIsOrthonormalAndMeanFree) {
  const CylinderCase& s = cylinder_setup();
  const auto& MG = s.solver->surface_mass();
  const MatrixXd Z = zero_mean_basis(MG);
  const int nG = int(MG.rows());
  ASSERT_EQ(Z.rows(), nG);
  ASSERT_EQ(Z.cols(), nG - 1);
  EXPECT_LT(max_abs(Z.transpose() * Z - MatrixXd::Identity(nG - 1, nG - 1)), 1e-13);
  const VectorXd m = MG * VectorXd::Ones(nG);
  EXPECT_LT((m.transpose() * Z).cwiseAbs().maxCoeff(), 1e-14 * m.norm());
}

TEST(CoupledOperators, MassIsSymmetricPositiveDefinite) {
  const CoupledOperators op = operators();
  const CylinderCase& s = cylinder_setup();
  const int nG = int(s.space.surface_nodes.size());
  ASSERT_EQ(op.size(), nG + 6);
  const MatrixXd M = op.mass(), K = op.stiffness();
  // Symmetric by construction; the eta block before symmetrisation, and the rigid Gram blocks
  // against (m_S + m_L) I and -m_L [ell0 x] (`tech-prop-i`), to rounding.
  EXPECT_LT(max_abs(M - M.transpose()) / max_abs(M), 1e-12);
  EXPECT_LT(max_abs(K - K.transpose()) / max_abs(K), 1e-12);
  EXPECT_LT(op.eta_block_asymmetry, 1e-12);
  EXPECT_LT(op.rigid_block_deviation, 1e-12);
  EXPECT_LT((op.M_xi_xi - (s.body.mass + s.sz.liquid_mass) * Eigen::Matrix3d::Identity()).norm(),
            1e-12 * s.sz.liquid_mass);
  EXPECT_LT((op.M_theta_theta - s.body.inertia - s.sz.liquid_inertia).norm(), 1e-12 * s.sz.liquid_inertia.norm());
  // The nodal M annihilates the constant eta (excluded by `integrale-nulle`).
  VectorXd one = VectorXd::Zero(op.size());
  one.head(nG).setOnes();
  EXPECT_LT((M * one).norm(), 1e-10 * max_abs(M));
  // On Q0 (zero-mean eta): positive definite.
  const MatrixXd Phi = op.zero_mean_embedding();
  const MatrixXd Mq = Phi.transpose() * M * Phi;
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(0.5 * (Mq + Mq.transpose()));
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  EXPECT_GT(lmin, 0.0);
  EXPECT_EQ(Eigen::LLT<MatrixXd>(Mq).info(), Eigen::Success);
  EXPECT_LT(max_abs(Mq - restrict_to_eta_basis(M, op.zero_mean_basis)), 1e-12 * max_abs(Mq));
  std::printf("M on Q0: %d x %d, eigenvalues in [%.3e, %.3e]\n", int(Mq.rows()), int(Mq.cols()), lmin, lmax);
  // (q, M q) = m_S |xi|^2 + theta.I_S theta + rho a(phi_h, phi_h), phi_h = alpha.xi + beta.theta + psi[eta].
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  VectorXd e(nG - 1);
  for (auto& v : e) v = normal(rng);
  const VectorXd eta = op.zero_mean_basis * e;
  const Vector3d xi(normal(rng), normal(rng), normal(rng)), theta(normal(rng), normal(rng), normal(rng));
  VectorXd q(op.size());
  q << eta, xi, theta;
  const VectorXd phi = s.sz.alpha * xi + s.sz.beta * theta + s.solver->solve_psi(eta);
  const double energy =
      s.body.mass * xi.squaredNorm() + theta.dot(s.body.inertia * theta) + kRho * phi.dot(s.A * phi);
  EXPECT_NEAR(q.dot(M * q), energy, 1e-10 * energy);
  // Without a body M_theta,theta is I_l alone; about up it is only the parallel-axis term of the
  // off-axis xi (an ideal liquid does not spin up in a body of revolution).
  const CoupledOperators bare = operators(false, false);
  EXPECT_EQ(bare.body_mass, 0.0);
  const Vector3d ell0 = s.sz.ell0;
  const double spin = s.sz.liquid_mass * ell0.head<2>().squaredNorm();
  EXPECT_NEAR(bare.M_theta_theta(2, 2), spin, 1e-2 * spin);
}

// Proposition 8: (q, K q) = rho g (|eta|^2 + 2 int eta alpha~.theta) >= 0 under `angle-petit`
// |theta_1| + |theta_2| <= |eta| / (2 a^2), a^4 = max_j int_Gamma0 X_j^2 (`taille-caract`).
TEST(CoupledOperators, StiffnessProposition8) {
  const CoupledOperators op = operators();
  const CylinderCase& s = cylinder_setup();
  const auto& MG = s.solver->surface_mass();
  const int nG = op.surface_dofs;
  const MatrixXd K = op.stiffness();
  // Free-surface frame: eps3 = up = e_z here, eps1 = e_x, eps2 = e_y.
  const MatrixXd XG = s.space.nodes(s.space.surface_nodes, Eigen::all);
  const VectorXd X1 = XG.col(0).array() - s.sz.surface_centroid.x(), X2 = XG.col(1).array() - s.sz.surface_centroid.y();
  const double a2 = std::sqrt(std::max(X1.dot(MG * X1), X2.dot(MG * X2)));  // a^2
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double smallest = 1e300;
  for (int trial = 0; trial < 200; ++trial) {
    VectorXd e(nG - 1);
    for (auto& v : e) v = normal(rng);
    // Smooth and rough free surfaces: random nodal values, and random combinations of X1, X2.
    VectorXd eta = op.zero_mean_basis * e;
    if (trial % 2) eta = normal(rng) * X1 + normal(rng) * X2 + 0.1 * eta;
    const double eta_norm = std::sqrt(eta.dot(MG * eta));
    const double budget = uniform(rng) * eta_norm / (2.0 * a2);  // |theta_1| + |theta_2|
    const double split = uniform(rng);
    Vector3d theta(budget * split * (normal(rng) > 0 ? 1 : -1), budget * (1 - split) * (normal(rng) > 0 ? 1 : -1),
                   normal(rng));
    VectorXd q(op.size());
    q << eta, normal(rng), normal(rng), normal(rng), theta;
    const double qKq = q.dot(K * q);
    EXPECT_GE(qKq, 0.0) << "trial " << trial;
    smallest = std::min(smallest, qKq / (kRho * kG * eta_norm * eta_norm));
  }
  // Violating `angle-petit`: eta = -eps X2, theta_1 = eps gives rho g (eps^2 - 2 eps^2) int X2^2 < 0.
  const double eps = 0.01;
  VectorXd q = VectorXd::Zero(op.size());
  q.head(nG) = -eps * X2;
  q(nG + 3) = eps;
  const double eta_norm = eps * std::sqrt(X2.dot(MG * X2));
  EXPECT_GT(eps, eta_norm / (2.0 * a2));  // the hypothesis is violated
  const double qKq = q.dot(K * q);
  EXPECT_LT(qKq, 0.0);
  EXPECT_NEAR(qKq, -kRho * kG * eps * eps * X2.dot(MG * X2), 1e-10 * std::abs(qKq));
  std::printf("Proposition 8: min (q,Kq)/(rho g |eta|^2) over 200 admissible q = %.3f; violating q: %.3e\n", smallest,
              qKq);
}

TEST(CoupledOperators, GravityStiffnessOptionAndForce) {
  const CoupledOperators paper = operators(false), consistent = operators(true);
  const CylinderCase& s = cylinder_setup();
  EXPECT_EQ(paper.K_theta_theta, Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d Ktt = gravity_rotation_stiffness(s.sz.liquid_mass, Vector3d(0, 0, -kG), s.sz.ell0);
  EXPECT_LT((consistent.K_theta_theta - Ktt).norm(), 1e-14 * Ktt.norm());
  const MatrixXd K = consistent.stiffness();
  EXPECT_LT(max_abs(K - K.transpose()), 1e-12 * max_abs(K));
  // F . q' = R . u_A with u_A = xi' + theta' x (x_A - xi) (`global-F` without the balanced gravity load).
  const Vector3d R(10.0, -4.0, 25.0), xA(0.3, 0.2, 1.7), xid(0.1, 0.2, -0.3), thetad(0.02, -0.05, 0.01);
  const VectorXd F = paper.force(R, xA);
  ASSERT_EQ(F.size(), paper.size());
  EXPECT_EQ(F.head(paper.surface_dofs).norm(), 0.0);
  VectorXd qd = VectorXd::Random(paper.size());
  qd.segment<3>(paper.surface_dofs) = xid;
  qd.segment<3>(paper.surface_dofs + 3) = thetad;
  EXPECT_NEAR(F.dot(qd), R.dot(xid + thetad.cross(xA - s.sz.xi)), 1e-12 * R.norm());
}

// Issue 5 acceptance: M, K restricted to Phi = blockdiag(Z_N, I_6), Z_N = zeta_1..zeta_N, are M_r,
// K_r of build_reduced_model(make_liquid_coupling(...), N, ...).
TEST(CoupledOperators, ModalRestrictionIsReducedModel) {
  const CylinderCase& s = cylinder_setup();
  const LiquidCoupling coupling =
      make_liquid_coupling(s.sz, s.modes, s.space, s.solver->surface_mass(), kRho, kG, s.plane.up, s.body);
  const int N = int(coupling.lambda.size());
  ASSERT_GE(N, 8);
  for (bool gravity : {false, true}) {
    const CoupledOperators op = operators(gravity);
    const ReducedModel r = build_reduced_model(coupling, N, gravity, false);
    const MatrixXd Mr = restrict_to_eta_basis(op.mass(), s.modes.zeta);
    const MatrixXd Kr = restrict_to_eta_basis(op.stiffness(), s.modes.zeta);
    const double dM = max_abs(Mr - r.M) / max_abs(r.M), dK = max_abs(Kr - r.K) / max_abs(r.K);
    EXPECT_LT(dM, 1e-10) << "gravity stiffness " << gravity;
    EXPECT_LT(dK, 1e-10) << "gravity stiffness " << gravity;
    // Block by block, relative to each block (mu_n = rho / lambda_n on the diagonal).
    EXPECT_LT(max_abs(Mr.topLeftCorner(N, N) - r.M.topLeftCorner(N, N)) / r.modal_mass.maxCoeff(), 1e-10);
    EXPECT_LT(max_abs(Mr.block(0, N, N, 6) - r.M.block(0, N, N, 6)) / max_abs(r.M.block(0, N, N, 6)), 1e-10);
    std::printf("modal restriction (N = %d, K_tt %s): |M_r diff| %.1e, |K_r diff| %.1e\n", N,
                gravity ? "gravity" : "0", dM, dK);
  }
  // F restricted likewise is reduced_force.
  const ReducedModel r = build_reduced_model(coupling, N, false, false);
  const CoupledOperators op = operators();
  const Vector3d R(1.0, 2.0, 3.0), xA(0.5, 0.0, 1.2);
  VectorXd Fr(N + 6);
  Fr << s.modes.zeta.transpose() * op.force(R, xA).head(op.surface_dofs), op.force(R, xA).tail(6);
  EXPECT_LT((Fr - reduced_force(r, R, xA)).norm(), 1e-14 * R.norm());
}

// Issue 28 deliver 3: the exact free-surface moments (FreeSurfaceMoments) are the all-modes limits
// of the truncated sums, so with them a model of 2 modes has the D(0) and K_s of the model with
// every mode of the discrete surface; S is rho I_Gamma = rho pi R^4 / 4 to discretisation error.
TEST(CoupledOperators, StaticCorrectionGivesTheAllModesStaticLimits) {
  const CylinderCase& s = cylinder_setup();
  const Eigen::Index nG = s.space.surface_nodes.size();
  SloshModeOptions modal;
  modal.count = int(nG) - 2;
  modal.method = SloshModeOptions::Method::dense_schur;
  const SloshModes all =
      solve_sloshing_modes(s.A, free_surface_mass(s.space), s.space.surface_nodes, s.space.nodes, modal);
  const LiquidCoupling full =
      make_liquid_coupling(s.sz, all, s.space, s.solver->surface_mass(), kRho, kG, s.plane.up, s.body, s.solver.get());
  ASSERT_TRUE(full.surface_moments && full.surface_moments->rotation);
  const int N_all = int(full.lambda.size());
  std::printf("surface dofs %ld, modes %d\n", long(nG), N_all);
  ASSERT_EQ(N_all, nG - 2);  // every mode but the constant and one (the solver keeps n_G - 2 at most)
  const double I_Gamma = std::numbers::pi / 4.0;
  EXPECT_NEAR(full.surface_moments->tilt(0, 0), kRho * I_Gamma, 2e-3 * kRho * I_Gamma);
  EXPECT_NEAR(full.surface_moments->tilt(1, 1), kRho * I_Gamma, 2e-3 * kRho * I_Gamma);
  EXPECT_NEAR(full.surface_moments->translation(1, 0), -kRho * I_Gamma, 2e-3 * kRho * I_Gamma);

  // The modal sums with all modes but one equal the exact moments up to that one mode's share.
  const ReducedModel truncated_all = build_reduced_model(full, N_all, true, false);
  const DynamicMassModel dm_all = dynamic_mass_model(truncated_all);
  for (int N : {2, 8}) {
    const ReducedModel r = build_reduced_model(full, N, true);
    const DynamicMassModel dm = dynamic_mass_model(r);
    const Matrix6d D0 = low_frequency_mass(dm), D0_all = low_frequency_mass(dm_all);
    const double dK = (dm.static_stiffness - dm_all.static_stiffness).norm() / dm_all.static_stiffness.norm();
    const double dD = (D0 - D0_all).norm() / D0_all.norm();
    std::printf("N = %d: |K_s - K_s(all)| %.2e, |D(0) - D(0, all)| %.2e\n", N, dK, dD);
    EXPECT_LT(dK, 1e-6);
    EXPECT_LT(dD, 1e-6);
    // Without the correction the 2-mode model misses the higher modes' share.
    if (N == 2) {
      const DynamicMassModel plain = dynamic_mass_model(build_reduced_model(full, N, true, false));
      EXPECT_GT((plain.static_stiffness - dm_all.static_stiffness).norm() / dm_all.static_stiffness.norm(), 1e-4);
    }
  }
}

TEST(CoupledOperators, FilledCavityHasOnlyRigidRows) {
  TankShape shape;
  shape.kind = ShapeKind::sphere;
  shape.radius = 0.6;
  const auto geometry = TankGeometry::create(shape);
  const SurfacePlane plane = free_surface_plane(*geometry, Vector3d(0, 0, -kG), FillSpec{true, 1.0});
  MeshingOptions options;
  options.size = 0.2;
  MeshingSummary summary;
  const LiquidMesh mesh = mesh_liquid(*geometry, plane, false, options, summary);
  const FeSpace space = build_fe_space(mesh, 2, geometry.get());
  const auto A = stiffness_matrix(space);
  const NeumannSolver solver(space, A);
  RigidBody body;
  body.mass = 50.0;
  body.cg = Vector3d(0.0, 0.0, 0.2);
  body.inertia = Vector3d(4.0, 4.0, 3.0).asDiagonal();
  const StokesZhukovsky sz = compute_stokes_zhukovsky(space, A, solver, kRho, body.cg, plane.up);
  const CoupledOperators op = build_coupled_operators(sz, space, A, solver, kG, body);
  ASSERT_EQ(op.size(), 6);
  const MatrixXd M = op.mass();
  EXPECT_EQ(Eigen::LLT<MatrixXd>(M).info(), Eigen::Success);
  // The liquid in a filled sphere moves like a point mass at its centre: I_l = m_L (|d|^2 I - d d^T).
  const Vector3d d = body.cg;
  const Eigen::Matrix3d expected = sz.liquid_mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  EXPECT_LT((op.M_theta_theta - body.inertia - expected).norm(), 1e-3 * expected.norm());
  EXPECT_EQ(op.stiffness(), MatrixXd::Zero(6, 6));
}

}  // namespace
}  // namespace sloshfem
