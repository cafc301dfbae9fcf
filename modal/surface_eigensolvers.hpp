// The eigensolvers behind solve_sloshing_modes (modal/sloshing_modes.hpp): factorised operators
// applied to loads on Gamma0, and the dense-Schur and shift-invert block Krylov routes to the raw
// eigenpairs of the surface pencil (S, M_G) before grouping and alignment. Internal to modal.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

#include "fem/cholmod_factor.hpp"
#include "fem/restricted_solve.hpp"
#include "fem/schur.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem::modal_detail {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Rows of U at the free-surface nodes (the trace on Gamma0).
Eigen::MatrixXd surface_rows(const Eigen::MatrixXd& U, const Eigen::VectorXi& surface_nodes);

// Solves with a factorised operator whose load is carried by Gamma0 only.
class SurfaceLoadSolver {
 public:
  virtual ~SurfaceLoadSolver() = default;
  // #N x k solution for the load E load (load n_G x k on Gamma0, E embeds surface values).
  virtual Eigen::MatrixXd solve_surface_load(const Eigen::MatrixXd& load) const = 0;
  // Its trace on Gamma0 only (n_G x k).
  virtual Eigen::MatrixXd surface_trace(const Eigen::MatrixXd& load) const = 0;
};

// K = A - sigma B, SPD for sigma < 0 (A is PSD with the constants as kernel and 1^T B 1 > 0),
// factorised once and applied to loads carried by Gamma0 only.
class ShiftedOperator final : public SurfaceLoadSolver {
 public:
  // surface_last: number interior nodes first and Gamma0 last, so that the trailing block of the
  // factor is the Cholesky factor of the Schur complement S - sigma M_G.
  ShiftedOperator(const SparseMatrix& K, const Eigen::VectorXi& surface_nodes, bool surface_last);

  // (A - sigma B)^{-1} E load: #N x k, for load n_G x k on Gamma0 (E embeds surface values).
  Eigen::MatrixXd solve_surface_load(const Eigen::MatrixXd& load) const override;
  Eigen::MatrixXd surface_trace(const Eigen::MatrixXd& load) const override {
    return surface_rows(solve_surface_load(load), surface_nodes_);
  }

  // S - sigma M_G (n_G x n_G); needs surface_last.
  Eigen::MatrixXd shifted_schur() const {
    const Eigen::MatrixXd L = factor_->trailing_factor();
    return L * L.transpose();
  }

 private:
  int position(int v) const { return new_index_.size() == 0 ? v : new_index_(v); }

  Eigen::VectorXi surface_nodes_;
  Eigen::VectorXi new_index_;  // empty: natural numbering
  std::unique_ptr<CholmodFactor> factor_;
};

// sigma = 0 through the pinned-Neumann factor of A (PinnedStiffnessFactor): the load is first made
// compatible (Q^T x = x - m (1^T x) / |Gamma0|, m = M_G 1), so A u = E Q^T x is solvable and the pin
// picks one solution; the caller removes the constant. The eigensolver then runs on W = Q S^+ Q^T M_G
// (`def-W`), whose eigenvalues are 1 / lambda_n and 0 for the constant mode, which is never wanted.
// The same factor serves the Neumann solves for alpha and beta afterwards.
class PinnedOperator final : public SurfaceLoadSolver {
 public:
  PinnedOperator(const PinnedStiffnessFactor& factor, const Eigen::VectorXi& surface_nodes,
                 const Eigen::VectorXd& mass_one);

  Eigen::MatrixXd solve_surface_load(const Eigen::MatrixXd& load) const override;
  // Through RestrictedSolver: only the factor's supernodes Gamma0 reaches, on two threads.
  Eigen::MatrixXd surface_trace(const Eigen::MatrixXd& load) const override;

 private:
  Eigen::MatrixXd compatible(const Eigen::MatrixXd& load) const;  // Q^T load

  const PinnedStiffnessFactor& factor_;
  const Eigen::VectorXi& surface_nodes_;
  Eigen::VectorXd mass_one_;
  double area_;
  RestrictedSolver trace_solver_;
};

// Nonconstant eigenpairs, ascending, before grouping and alignment.
struct RawModes {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd zeta;       // n_G x k, M_G-orthonormal
  Eigen::MatrixXd potential;  // #N x k
};

// Dense route: with M_G = L L^T, S zeta = lambda M_G zeta becomes C y = lambda y, C = L^-1 S L^-T,
// y = L^T zeta. The constant zeta = 1 is y = w = L^T 1; a Householder reflection H with H w ~ e_0
// gives an orthonormal basis (columns 1.. of H) of w's complement, so the lambda = 0 mode is removed
// exactly instead of being recognised by a threshold.
RawModes dense_schur_modes(const ShiftedOperator& op, const Eigen::MatrixXd& S, const SparseMatrix& M_G, double sigma,
                           int wanted);

// Sparse route: shift-invert block Krylov on the surface pencil (S, M_G), S applied through
// the factor of A - sigma B (count + 1 pairs including the constant, which is then dropped) or,
// with `pinned`, through the pinned-Neumann factor at sigma = 0 (the constant is never computed).
RawModes shift_invert_modes(const SurfaceLoadSolver& op, bool pinned, const SparseMatrix& A, const SparseMatrix& M_G,
                            const Eigen::VectorXi& surface_nodes, double sigma, int wanted,
                            const SloshModeOptions& options, SloshModeSummary& summary);

}  // namespace sloshfem::modal_detail
