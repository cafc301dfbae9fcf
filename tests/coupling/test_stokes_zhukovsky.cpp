// Stokes-Zhukovsky fields on CGAL meshes of the real tank shapes (docs/validation.md):
// alpha_h = X_j, the paper's identities `tech-prop-i`, `tech-prop-iii`, `moments-psi-eta` to
// rounding, c_beta = rho a(beta, psi[zeta]), and the liquid inertia I_l (`inertie-liquide`) against
// the completely filled sphere (closed form) and the cylinder series of
// coupling/reduced_cylinder_reference.hpp.
// GCC 12 -O2 false -Wmaybe-uninitialized in Eigen 3.4's selfadjoint kernels (see coupled_modes.cpp).
// ctest label: slow
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Dense>
#pragma GCC diagnostic pop
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "coupling/reduced_cylinder_reference.hpp"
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

using Eigen::Vector3d;
constexpr double kRho = 1000.0;
constexpr double kPi = std::numbers::pi;

using test_support::cylinder;
using test_support::ellipsoid;
using test_support::sphere;

// Hemispherical capsule whose axis is tilted 40 degrees from the vertical (and off the x-z plane).
TankShape tilted_capsule() {
  const Dome hemisphere = test_support::dome(DomeKind::hemispherical, 1.0);
  return test_support::capsule(0.5, 1.0, hemisphere, hemisphere, Vector3d(0.1, -0.2, 0.0),
                               Vector3d(std::sin(0.7) * std::cos(0.3), std::sin(0.7) * std::sin(0.3), std::cos(0.7)));
}

// One meshed liquid under its gravity (cached: meshing is the slow part).
struct Liquid : test_support::MeshedLiquid {
  Vector3d gravity;
};

const Liquid& liquid(const std::string& key, const TankShape& shape, const FillSpec& fill, double size, int order,
                     const Vector3d& gravity = Vector3d(0, 0, -9.81), bool curved = true) {
  static std::map<std::string, std::unique_ptr<Liquid>> cache;
  auto& entry = cache[key];
  if (!entry) {
    auto l = std::make_unique<Liquid>();
    l->gravity = gravity;
    test_support::mesh_and_factor(*l, shape, gravity, fill, size, order, curved);
    entry = std::move(l);
  }
  return *entry;
}

StokesZhukovsky fields(const Liquid& l, const Vector3d& xi) {
  return compute_stokes_zhukovsky(l.space, l.A, *l.solver, kRho, xi, l.plane.up);
}

// The tanks of the identity tests, each with an off-centre reference point so that every
// identity has a non-trivial right-hand side.
struct Case {
  std::string name;
  const Liquid* liquid;
  Vector3d xi;
};

std::vector<Case> identity_cases() {
  const Vector3d tilted_gravity = Vector3d(0.3, -0.2, -1.0).normalized() * 9.81;
  return {
      {"cylinder h=1", &liquid("cyl", cylinder(1.0, 2.0), {false, 1.0}, 0.25, 2), Vector3d(0.2, -0.1, 1.4)},
      {"sphere 25%", &liquid("sph25", sphere(1.0), {true, 0.25}, 0.25, 2), Vector3d(0.1, 0.3, 0.2)},
      {"sphere 50% tilted g", &liquid("sph50", sphere(1.0), {true, 0.5}, 0.25, 2, tilted_gravity),
       Vector3d(-0.2, 0.1, 0.5)},
      {"sphere 80%", &liquid("sph80", sphere(1.0), {true, 0.8}, 0.25, 2), Vector3d(0.0, 0.0, -0.3)},
      {"tilted capsule 50%", &liquid("cap", tilted_capsule(), {true, 0.5}, 0.15, 2), Vector3d(0.4, 0.1, 0.9)},
  };
}

TEST(StokesZhukovsky, AlphaIsXjPlusConstantP1AndP2) {
  for (int order : {1, 2}) {
    const Liquid& l = liquid("cyl-p" + std::to_string(order), cylinder(1.0, 2.0), {false, 1.0}, 0.25, order);
    const StokesZhukovsky sz = fields(l, Vector3d(0.0, 0.0, 0.5));
    const double L = l.geometry->size_scale();
    for (int j = 0; j < 3; ++j) {
      // Gauge int_Gamma0 alpha_j = 0 makes the constant -x0_j: alpha_j = X_j exactly.
      const Eigen::VectorXd X = l.space.nodes.col(j).array() - sz.surface_centroid(j);
      EXPECT_LT((sz.alpha.col(j) - X).cwiseAbs().maxCoeff(), 1e-10 * L) << "order " << order << " j " << j;
    }
    EXPECT_LT(sz.residuals.alpha_deviation, 1e-10);
    std::printf("P%d: max |alpha_h - X_j| / L = %.2e\n", order, sz.residuals.alpha_deviation);
    // x0 lies in the free-surface plane, at the centre of the disc.
    EXPECT_NEAR(sz.surface_centroid.z(), 1.0, 1e-12);
    EXPECT_LT(sz.surface_centroid.head<2>().norm(), 1e-3);
  }
}

TEST(StokesZhukovsky, TechPropIAndIII) {
  for (const Case& c : identity_cases()) {
    const FeSpace& space = c.liquid->space;
    const StokesZhukovsky sz = fields(*c.liquid, c.xi);
    const double mL = sz.liquid_mass, L = c.liquid->geometry->size_scale();
    EXPECT_NEAR(mL, kRho * volume_moments(space).volume, 1e-12 * mL);
    EXPECT_LT((sz.ell0 - (sz.frozen_cg - c.xi)).norm(), 1e-14 * L);
    double worst_i = 0.0, worst_iii = 0.0;
    for (int j = 0; j < 3; ++j) {
      const Vector3d e = Vector3d::Unit(j);
      const Eigen::VectorXd a = sz.alpha.col(j), b = sz.beta.col(j);
      // `tech-prop-i`
      const double ia = (kRho * integrate_gradient(space, a) - mL * e).norm() / mL;
      const Vector3d ib_exact = mL * e.cross(sz.frozen_cg - c.xi);
      // Relative to m_L |ell0| and |I_l|: single components can vanish (e_j parallel to ell0, or
      // the axis of a body of revolution).
      const double lever = mL * (sz.frozen_cg - c.xi).norm();
      const double ib = (kRho * integrate_gradient(space, b) - ib_exact).norm() / lever;
      // `tech-prop-iii`
      const Vector3d iiia_exact = mL * (sz.frozen_cg - c.xi).cross(e);
      const double iiia = (kRho * integrate_cross_gradient(space, a, c.xi) - iiia_exact).norm() / lever;
      const Vector3d iiib_exact = sz.liquid_inertia * e;
      const double iiib =
          (kRho * integrate_cross_gradient(space, b, c.xi) - iiib_exact).norm() / sz.liquid_inertia.norm();
      EXPECT_LT(ia, 1e-9) << c.name << " j " << j;
      EXPECT_LT(ib, 1e-9) << c.name << " j " << j;
      EXPECT_LT(iiia, 1e-9) << c.name << " j " << j;
      EXPECT_LT(iiib, 1e-9) << c.name << " j " << j;
      worst_i = std::max({worst_i, ia, ib});
      worst_iii = std::max({worst_iii, iiia, iiib});
    }
    // The built-in residuals agree.
    const StokesZhukovskyResiduals& r = sz.residuals;
    EXPECT_LT(std::max({r.alpha_deviation, r.translation_momentum, r.rotation_momentum, r.translation_moment,
                        r.rotation_moment, r.inertia_asymmetry}),
              1e-9)
        << c.name;
    // I_l is symmetric positive definite (`inertie-liquide`) and below the frozen inertia.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(sz.liquid_inertia);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << c.name;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> gap(sz.frozen_inertia - sz.liquid_inertia);
    EXPECT_GT(gap.eigenvalues().minCoeff(), 0.0) << c.name;
    std::printf("%-20s dofs %6d n_G %5d  tech-prop-i %.1e  tech-prop-iii %.1e  |I_l|/|I_frozen| %.4f\n",
                c.name.c_str(), int(space.nodes.rows()), int(space.surface_nodes.size()), worst_i, worst_iii,
                sz.inertia_ratio());
  }
}

// Orthonormal frame (eps1, eps2, eps3 = up) of the free surface.
Eigen::Matrix3d surface_frame(const Vector3d& up) {
  const Vector3d t = std::abs(up.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  const Vector3d e1 = (t - t.dot(up) * up).normalized();
  Eigen::Matrix3d E;
  E << e1, up.cross(e1), up;
  return E;
}

TEST(StokesZhukovsky, MomentsPsiEtaAndCouplingVectors) {
  const std::vector<Case> cases = identity_cases();
  for (const Case& c : {cases[0], cases[2], cases[4]}) {
    const Liquid& l = *c.liquid;
    const FeSpace& space = l.space;
    const StokesZhukovsky sz = fields(l, c.xi);
    const Eigen::SparseMatrix<double> B = free_surface_mass(space);
    SloshModeOptions options;
    options.count = 4;
    const SloshModes modes = solve_sloshing_modes(l.A, B, space.surface_nodes, space.nodes, options);
    const Eigen::SparseMatrix<double>& MG = l.solver->surface_mass();
    const Eigen::MatrixXd XG = space.nodes(space.surface_nodes, Eigen::all);
    const Eigen::MatrixXd betaG = sz.beta(space.surface_nodes, Eigen::all);
    const Eigen::Matrix3d E = surface_frame(sz.up);
    // X1 eps1 + X2 eps2 at the surface nodes, the tangential part of x - x0.
    Eigen::MatrixXd Xt = XG.rowwise() - sz.surface_centroid.transpose();
    Xt = Xt * (E.col(0) * E.col(0).transpose() + E.col(1) * E.col(1).transpose());
    const double area = sz.surface_area, L = l.geometry->size_scale();
    const Eigen::MatrixXd psi = l.solver->solve_psi(modes.zeta.leftCols(4));
    double worst = 0.0;
    for (int n = 0; n < 4; ++n) {
      const Eigen::VectorXd eta = modes.zeta.col(n), p = psi.col(n);
      const double eta_norm = std::sqrt(eta.dot(MG * eta));  // = 1 (M_G-orthonormal)
      // `moments-psi-eta`, relative to the Cauchy-Schwarz bounds of the right-hand sides.
      const Vector3d lhs1 = kRho * integrate_gradient(space, p);
      const Vector3d rhs1 = kRho * Xt.transpose() * (MG * eta);
      const double r1 = (lhs1 - rhs1).norm() / (kRho * eta_norm * std::sqrt(area) * L);
      const Vector3d lhs2 = kRho * integrate_cross_gradient(space, p, c.xi);
      const Vector3d rhs2 = kRho * betaG.transpose() * (MG * eta);
      double beta_norm = 0.0;
      for (int j = 0; j < 3; ++j) beta_norm += betaG.col(j).dot(MG * betaG.col(j));
      const double r2 = (lhs2 - rhs2).norm() / (kRho * eta_norm * std::sqrt(beta_norm));
      EXPECT_LT(r1, 1e-9) << c.name << " mode " << n;
      EXPECT_LT(r2, 1e-9) << c.name << " mode " << n;
      worst = std::max({worst, r1, r2});
    }
    // c_beta = rho zeta^T M_G beta = rho a(beta_j, psi[zeta_n]); likewise c_alpha with alpha.
    const LiquidCoupling lc = make_liquid_coupling(sz, modes, space, MG, kRho, 9.81, l.plane.up, std::nullopt);
    const Eigen::MatrixXd c_beta_energy = kRho * psi.transpose() * (l.A * sz.beta);
    const Eigen::MatrixXd c_alpha_energy = kRho * psi.transpose() * (l.A * sz.alpha);
    const double cb = (lc.c_beta.topRows(4) - c_beta_energy).cwiseAbs().maxCoeff() / lc.c_beta.cwiseAbs().maxCoeff();
    const double ca =
        (lc.c_alpha.topRows(4) - c_alpha_energy).cwiseAbs().maxCoeff() / lc.c_alpha.cwiseAbs().maxCoeff();
    EXPECT_LT(cb, 1e-9) << c.name;
    EXPECT_LT(ca, 1e-9) << c.name;
    // c_tilde = zeta^T M_G alpha~ with alpha~ = (x - x0) x up; c_alpha as modal_quantities.
    const ModalQuantities mq = modal_quantities(modes, XG, MG, kRho, 9.81);
    EXPECT_LT((lc.c_alpha - mq.coupling).cwiseAbs().maxCoeff(), 1e-9 * mq.coupling.cwiseAbs().maxCoeff());
    for (int n = 0; n < modes.zeta.cols(); ++n) {
      const Vector3d ct = lc.c_tilde.row(n).transpose(), ca = lc.c_alpha.row(n).transpose();
      const Vector3d expected = ca.cross(sz.up) / kRho;
      EXPECT_LT((ct - expected).norm(), 1e-9 * lc.c_alpha.cwiseAbs().maxCoeff() / kRho) << c.name << " mode " << n;
    }
    std::printf("%-20s moments-psi-eta (4 modes) %.1e, c_beta vs energy %.1e\n", c.name.c_str(), worst, cb);
  }
}

// Upright cylinder against the closed forms: lowest sloshing pair, c_beta = (x_s - xi) x c_alpha
// (slosh-mass height z_s) and I_l (the series of reduced_cylinder_reference.hpp).
TEST(StokesZhukovsky, CylinderCouplingMatchesClosedForm) {
  const Liquid& l = liquid("cyl", cylinder(1.0, 2.0), {false, 1.0}, 0.25, 2);
  const Vector3d xi(0.0, 0.0, 0.8);
  const StokesZhukovsky sz = fields(l, xi);
  SloshModeOptions options;
  options.count = 2;
  options.axisymmetric = RevolutionAxis{};
  const SloshModes modes = solve_sloshing_modes(l.A, free_surface_mass(l.space), l.space.surface_nodes,
                                                l.space.nodes, options);
  RigidBody body;
  body.mass = 500.0;
  body.cg = xi;
  body.inertia = Vector3d(300.0, 300.0, 200.0).asDiagonal();
  const LiquidCoupling fe =
      make_liquid_coupling(sz, modes, l.space, l.solver->surface_mass(), kRho, 9.81, l.plane.up, body);
  CylinderReferenceSpec spec;
  spec.reference_point = xi;
  spec.radial_modes = 1;
  const LiquidCoupling ref = upright_cylinder_coupling(spec);
  EXPECT_EQ(fe.body_mass, 500.0);
  EXPECT_EQ(fe.body_inertia, body.inertia);
  EXPECT_NEAR(fe.lambda(0), ref.lambda(0), 1e-3 * ref.lambda(0));
  EXPECT_NEAR(fe.liquid_mass, ref.liquid_mass, 1e-4 * ref.liquid_mass);
  EXPECT_LT((fe.liquid_inertia - ref.liquid_inertia).norm(), 5e-3 * ref.liquid_inertia.norm());
  EXPECT_LT((fe.frozen_inertia - ref.frozen_inertia).norm(), 1e-4 * ref.frozen_inertia.norm());
  // Sign-independent check of the pair: |c_alpha|^2 summed over the pair, c_beta against the
  // slosh-mass lever arm.
  const double k = bessel_j1_prime_zero(1);
  const Vector3d xs(0.0, 0.0, 1.0 - 2.0 / k * std::tanh(0.5 * k));
  for (int n = 0; n < 2; ++n) {
    const Vector3d ca = fe.c_alpha.row(n).transpose(), cb = fe.c_beta.row(n).transpose();
    EXPECT_NEAR(ca.norm(), ref.c_alpha.row(0).norm(), 5e-3 * ref.c_alpha.row(0).norm()) << n;
    EXPECT_LT((cb - (xs - xi).cross(ca)).norm(), 1e-2 * cb.norm()) << n;
  }
}

// Completely filled sphere: beta = ((c - xi) x x)-rotation of the rigid translation; about the
// centre it vanishes (an ideal liquid in a spherical cavity does not turn with it), offset by d
// I_l = m_L (|d|^2 I - d d^T) exactly in the continuum.
TEST(StokesZhukovsky, FilledSphereZhukovsky) {
  const Liquid& l = liquid("sph-full", sphere(1.0), {true, 1.0}, 0.25, 2);
  ASSERT_EQ(l.space.surface_nodes.size(), 0);
  const StokesZhukovsky centred = fields(l, Vector3d::Zero());
  const double ratio = centred.liquid_inertia.norm() / centred.frozen_inertia.norm();
  EXPECT_LT(ratio, 1e-3);
  EXPECT_LT(centred.residuals.rotation_moment, 1e-9);
  const Vector3d d(0.3, -0.2, 0.25);
  const StokesZhukovsky offset = fields(l, d);
  const Eigen::Matrix3d expected =
      offset.liquid_mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  const double err = (offset.liquid_inertia - expected).norm() / expected.norm();
  EXPECT_LT(err, 1e-3);
  // Without a free surface x0 is x_F and alpha_j = x_j - x_F,j (volume gauge).
  EXPECT_EQ(offset.surface_centroid, offset.frozen_cg);
  EXPECT_LT(offset.residuals.alpha_deviation, 1e-10);
  EXPECT_EQ(offset.alpha_tilde_surface.rows(), 0);
  std::printf("filled sphere: |I_l| / |I_rigid| about the centre %.2e; offset d: rel. error %.2e\n", ratio, err);
}

// Completely filled ellipsoid: Zhukovsky's closed form I_x = (m_L/5)(b^2 - c^2)^2/(b^2 + c^2)
// about the centre (modal/analytic_references.hpp), far below the frozen inertia.
TEST(StokesZhukovsky, FilledEllipsoidZhukovsky) {
  const Vector3d semi_axes(1.0, 0.8, 0.6);
  const Liquid& l = liquid("ell-full", ellipsoid(semi_axes), {true, 1.0}, 0.2, 2);
  ASSERT_EQ(l.space.surface_nodes.size(), 0);
  const StokesZhukovsky sz = fields(l, Vector3d::Zero());
  const Eigen::Matrix3d exact = filled_ellipsoid_liquid_inertia(kRho, semi_axes);
  const double err = (sz.liquid_inertia - exact).norm() / exact.norm();
  std::printf("filled ellipsoid (1, 0.8, 0.6): |I_l - I_Zhukovsky| / |I_Zhukovsky| = %.2e, I_l,xx / I_frozen,xx = %.4f\n",
              err, sz.liquid_inertia(0, 0) / sz.frozen_inertia(0, 0));
  EXPECT_LT(err, 1e-2);
  // The sphere limit of the closed form is zero: the liquid does not turn with the cavity.
  EXPECT_EQ(filled_ellipsoid_liquid_inertia(kRho, Vector3d::Constant(0.7)).norm(), 0.0);
}

// I_l of a completely filled upright cylinder R = 1, length 2 (H = 2) under refinement against
// the Zhukovsky series (the same beta as a free-surface cylinder of depth 2: pb-beta has the
// rigid-wall data on Gamma0 too).
TEST(StokesZhukovsky, FilledCylinderInertiaConverges) {
  CylinderReferenceSpec spec;
  spec.depth = 2.0;
  spec.reference_point = Vector3d(0, 0, 1);
  const double reference = upright_cylinder_coupling(spec).liquid_inertia(0, 0);
  const double frozen = kRho * kPi * 2.0 * (3.0 + 4.0) / 12.0;
  std::printf("filled cylinder R=1 L=2, curved P2, xi = centre: reference I_l,xx = %.6f (frozen %.6f)\n", reference,
              frozen);
  std::printf("%6s %7s %12s %12s %10s %10s\n", "h", "dofs", "I_l,xx", "I_l,zz", "rel.err", "I_l/I_fr");
  std::vector<double> errors;
  for (double h : {0.35, 0.25, 0.15}) {
    const Liquid& l = liquid("cyl-full-" + std::to_string(h), cylinder(1.0, 2.0), {true, 1.0}, h, 2);
    const StokesZhukovsky sz = fields(l, Vector3d(0, 0, 1));
    const double Ixx = 0.5 * (sz.liquid_inertia(0, 0) + sz.liquid_inertia(1, 1));
    const double err = std::abs(Ixx - reference) / reference;
    errors.push_back(err);
    std::printf("%6.3f %7d %12.6f %12.2e %10.2e %10.6f\n", h, int(l.space.nodes.rows()), Ixx, sz.liquid_inertia(2, 2),
                err, Ixx / sz.frozen_inertia(0, 0));
    EXPECT_LT(sz.liquid_inertia(2, 2), 1e-4 * Ixx);  // about the axis: 0 in the continuum
  }
  for (std::size_t i = 1; i < errors.size(); ++i) EXPECT_LT(errors[i], errors[i - 1]);
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(StokesZhukovsky, RejectsInconsistentInput) {
  const Liquid& l = liquid("cyl", cylinder(1.0, 2.0), {false, 1.0}, 0.25, 2);
  EXPECT_THROW(compute_stokes_zhukovsky(l.space, l.A, *l.solver, -1.0, Vector3d::Zero(), l.plane.up),
               std::invalid_argument);
  EXPECT_THROW(compute_stokes_zhukovsky(l.space, l.A, *l.solver, kRho, Vector3d::Zero(), Vector3d(0, 0, 2)),
               std::invalid_argument);
  const StokesZhukovsky sz = fields(l, Vector3d(0, 0, 0.5));
  SloshModes none;
  RigidBody body;
  body.cg = Vector3d(0, 0, 0.6);  // not xi
  const auto& MG = l.solver->surface_mass();
  EXPECT_THROW(make_liquid_coupling(sz, none, l.space, MG, kRho, 9.81, l.plane.up, body), std::invalid_argument);
  EXPECT_THROW(make_liquid_coupling(sz, none, l.space, MG, 2 * kRho, 9.81, l.plane.up, std::nullopt),
               std::invalid_argument);
  body.cg = sz.xi;
  const LiquidCoupling c = make_liquid_coupling(sz, none, l.space, MG, kRho, 9.81, l.plane.up, body);
  EXPECT_EQ(c.lambda.size(), 0);
  EXPECT_EQ(c.c_beta.rows(), 0);
  EXPECT_EQ(default_reference_point(l.space, body), body.cg);
  EXPECT_LT((default_reference_point(l.space, std::nullopt) - sz.frozen_cg).norm(), 1e-14);
}

}  // namespace
}  // namespace sloshfem
