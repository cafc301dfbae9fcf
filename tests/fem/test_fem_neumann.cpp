// NeumannSolver: patch tests (P1 linear, P2 quadratic, curved P2 linear), gauges, psi[eta],
// alpha_j = X_j, incompatible data.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/fe_space.hpp"
#include "fem/neumann.hpp"
#include "tests/fem_test_meshes.hpp"

namespace sloshfem {
namespace {

struct Harmonic {
  std::function<double(const Eigen::Vector3d&)> u;
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> grad;
};

const Harmonic kLinear{[](const Eigen::Vector3d& x) { return x(0) + 2 * x(1) - 3 * x(2) + 1; },
                       [](const Eigen::Vector3d&) { return Eigen::Vector3d(1, 2, -3); }};
const Harmonic kQuadratics[3] = {
    {[](const Eigen::Vector3d& x) { return x(0) * x(0) - x(1) * x(1); },
     [](const Eigen::Vector3d& x) { return Eigen::Vector3d(2 * x(0), -2 * x(1), 0); }},
    {[](const Eigen::Vector3d& x) { return x(0) * x(1) + x(1) * x(2); },
     [](const Eigen::Vector3d& x) { return Eigen::Vector3d(x(1), x(0) + x(2), x(1)); }},
    {[](const Eigen::Vector3d& x) { return x(0) * x(0) + x(1) * x(1) - 2 * x(2) * x(2); },
     [](const Eigen::Vector3d& x) { return Eigen::Vector3d(2 * x(0), 2 * x(1), -4 * x(2)); }}};

// Max nodal error of the Neumann solution against the exact field in the solver's gauge.
double patch_error(const FeSpace& space, const NeumannSolver& solver, const Harmonic& h) {
  const Eigen::VectorXd b = neumann_load(space, FacetSelection::all, [&](const Eigen::Vector3d& x, const Eigen::Vector3d& n) {
    return h.grad(x).dot(n);
  });
  const Eigen::VectorXd u = solver.solve(b);
  Eigen::VectorXd exact(space.nodes.rows());
  for (Eigen::Index i = 0; i < exact.size(); ++i) exact(i) = h.u(space.nodes.row(i).transpose());
  const Eigen::VectorXd weights = space.surface_nodes.size() > 0 ? free_surface_mass(space) * Eigen::VectorXd::Ones(exact.size())
                                                                 : volume_weights(space);
  exact.array() -= weights.dot(exact) / weights.sum();
  return (u - exact).cwiseAbs().maxCoeff();
}

TEST(FemNeumann, P1ReproducesLinearHarmonic) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.6, 3, 3, 2), 1, nullptr);
  const NeumannSolver solver(space, stiffness_matrix(space));
  EXPECT_LT(patch_error(space, solver, kLinear), 1e-10);
}

TEST(FemNeumann, P2ReproducesQuadraticHarmonics) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.6, 3, 2, 2), 2, nullptr);
  const NeumannSolver solver(space, stiffness_matrix(space));
  EXPECT_LT(patch_error(space, solver, kLinear), 1e-10);
  for (const Harmonic& h : kQuadratics) EXPECT_LT(patch_error(space, solver, h), 1e-10);
}

// Without the Schur complement CHOLMOD may order the Gamma0 nodes anywhere: same solutions (the
// pinned node and the gauge do not depend on the ordering), and no S.
TEST(FemNeumann, FreeOrderingGivesTheSameSolutions) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.6, 3, 2, 2), 2, nullptr);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  const NeumannSolver tail(space, A);
  const NeumannSolver free(space, A, PinnedStiffnessFactor::Ordering::free);
  for (const Harmonic& h : kQuadratics) EXPECT_LT(patch_error(space, free, h), 1e-10);
  Eigen::MatrixXd b(space.nodes.rows(), 3);
  for (int j = 0; j < 3; ++j)
    b.col(j) = neumann_load(space, FacetSelection::all, [j](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return n(j); });
  EXPECT_LT((tail.solve(b) - free.solve(b)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(tail.free_surface_schur().rows(), 0);
  EXPECT_THROW(free.free_surface_schur(), std::logic_error);
}

TEST(FemNeumann, FilledCavityUsesTheVolumeGauge) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.6, 2, 2, 2, false), 2, nullptr);
  ASSERT_EQ(space.surface_nodes.size(), 0);
  const NeumannSolver solver(space, stiffness_matrix(space));
  EXPECT_FALSE(solver.has_free_surface());
  for (const Harmonic& h : kQuadratics) EXPECT_LT(patch_error(space, solver, h), 1e-10);
  const Eigen::VectorXd b = neumann_load(space, FacetSelection::all,
                                         [](const Eigen::Vector3d& x, const Eigen::Vector3d& n) { return x(2) * n(0); });
  EXPECT_NEAR(volume_weights(space).dot(solver.solve(b).col(0)), 0.0, 1e-13);
  EXPECT_THROW(solver.solve_psi(Eigen::VectorXd::Zero(0)), NumericalError);
}

TEST(FemNeumann, CurvedP2ReproducesLinearHarmonicAndAlphaIsX) {
  const test::ExactCylinder cylinder(1.0, 2.0);
  const FeSpace space = build_fe_space(test::cylinder_mesh(1.0, 0.8, 3, 2), 2, &cylinder);
  ASSERT_TRUE(space.curved);
  const NeumannSolver solver(space, stiffness_matrix(space));
  EXPECT_LT(patch_error(space, solver, kLinear), 1e-10);
  // alpha_j (pb-alpha): Neumann datum n_j, exact solution X_j; three loads, one factorisation.
  Eigen::MatrixXd b(space.nodes.rows(), 3);
  for (int j = 0; j < 3; ++j)
    b.col(j) = neumann_load(space, FacetSelection::all, [j](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return n(j); });
  const Eigen::MatrixXd alpha = solver.solve(b);
  const double area = surface_integral(space, Eigen::VectorXd::Ones(space.nodes.rows()));
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd X = space.nodes.col(j);
    X.array() -= surface_integral(space, X) / area;
    EXPECT_LT((alpha.col(j) - X).cwiseAbs().maxCoeff(), 1e-10) << "alpha_" << j;
    EXPECT_NEAR(surface_integral(space, alpha.col(j)), 0.0, 1e-13);  // jauge-psi
  }
}

TEST(FemNeumann, IncompatibleDataThrows) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 1.0, 1.0, 2, 2, 2), 2, nullptr);
  const NeumannSolver solver(space, stiffness_matrix(space));
  const Eigen::VectorXd b = neumann_load(space, FacetSelection::wall,
                                         [](const Eigen::Vector3d&, const Eigen::Vector3d& n) { return n.norm(); });
  try {
    solver.solve(b);
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("incompatible Neumann data: ", 0), 0u) << e.what();
  }
  EXPECT_DOUBLE_EQ(neumann_defect(b), 1.0);
  EXPECT_EQ(neumann_defect(Eigen::VectorXd::Zero(4)), 0.0);
}

TEST(FemNeumann, PsiSolvesThePsiProblemWithItsGauge) {
  const FeSpace space = build_fe_space(test::box_mesh(1.0, 0.8, 0.5, 3, 2, 2), 2, nullptr);
  const Eigen::SparseMatrix<double> A = stiffness_matrix(space);
  const NeumannSolver solver(space, A);
  const Eigen::SparseMatrix<double>& M = solver.surface_mass();
  const Eigen::Index nG = space.surface_nodes.size();
  // Two zero-mean elevations: int eta = 1^T M eta = 0.
  Eigen::MatrixXd eta(nG, 2);
  for (Eigen::Index k = 0; k < nG; ++k) {
    const Eigen::Vector3d x = space.nodes.row(space.surface_nodes(k));
    eta(k, 0) = std::cos(3.14159 * x(0)) + 0.3 * x(1);
    eta(k, 1) = x(0) * x(1) * x(1);
  }
  const Eigen::VectorXd m = M * Eigen::VectorXd::Ones(nG);
  for (int c = 0; c < 2; ++c) eta.col(c).array() -= m.dot(eta.col(c)) / m.sum();
  const Eigen::MatrixXd psi = solver.solve_psi(eta);
  Eigen::MatrixXd load = Eigen::MatrixXd::Zero(space.nodes.rows(), 2);
  load(space.surface_nodes, Eigen::all) = M * eta;
  EXPECT_LT((A * psi - load).norm() / load.norm(), 1e-12);
  for (int c = 0; c < 2; ++c) EXPECT_NEAR(surface_integral(space, psi.col(c)), 0.0, 1e-14);
  Eigen::VectorXd biased = eta.col(0);
  biased.array() += 0.1;
  EXPECT_THROW(solver.solve_psi(biased), NumericalError);
}

}  // namespace
}  // namespace sloshfem
