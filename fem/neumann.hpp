// Pure Neumann problems for harmonic potentials on Omega0 (docs/theory.md): alpha_j
// (`pb-alpha`), beta_j (`pb-beta`) and the free-surface potential psi[eta] (`pb-psi`).
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fem/fe_space.hpp"
#include "fem/schur.hpp"

namespace sloshfem {

// A pure Neumann problem is solvable iff int g = sum_i b_i = 0. Loads are accepted when the
// relative defect |sum b| / sum |b| (neumann_defect; 0 for b = 0) is at most this.
inline constexpr double kNeumannCompatibility = 1e-10;
double neumann_defect(const Eigen::Ref<const Eigen::VectorXd>& b);

// Solves -Lap u = 0 in Omega0, du/dn = g on dOmega0, discretised A u = b, with one
// factorisation for any number of right-hand sides. The constant kernel is removed by the
// rank-one pin of PinnedStiffnessFactor (Gamma0 nodes ordered last, so the same factor also
// yields S), then u is re-gauged: int_Gamma0 u = 0 (`jauge-psi`) when Gamma0 exists, else
// int_Omega0 u = 0 (completely filled cavity).
class NeumannSolver {
 public:
  // space: the FE space; A  #N x #N stiffness_matrix(space) (connected mesh). ordering: free
  // when free_surface_schur() is not needed (a faster factorisation, see PinnedStiffnessFactor;
  // on P2 it eliminates in vertex_graph_ordering, fem/ordering.hpp).
  NeumannSolver(const FeSpace& space, const Eigen::SparseMatrix<double>& A,
                PinnedStiffnessFactor::Ordering ordering = PinnedStiffnessFactor::Ordering::surface_last);
  // Ordering::free with a fill-reducing order computed beforehand (CholmodFactor's
  // elimination_order, node numbering), such as vertex_graph_ordering(space) made during assembly.
  NeumannSolver(const FeSpace& space, const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& elimination_order);

  // Inputs: b  #N x k Neumann loads (neumann_load). Output: u  #N x k, A u = b, gauged.
  // Throws NumericalError("incompatible Neumann data: ...") when a column has
  // neumann_defect(b) > kNeumannCompatibility.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) const;

  // psi[eta] of `pb-psi` with `jauge-psi`, load B_G eta = M_G eta embedded on the Gamma0 nodes.
  // Inputs: eta  n_G x k values on space.surface_nodes, each column with int_Gamma0 eta = 0
  // (NumericalError otherwise, or when there is no free surface). Output: psi  #N x k.
  Eigen::MatrixXd solve_psi(const Eigen::MatrixXd& eta) const;

  // S = A_GG - A_GI A_II^-1 A_IG (n_G x n_G) from the same factorisation (free_surface_schur).
  Eigen::MatrixXd free_surface_schur() const { return factor_.schur(); }
  // M_GG  n_G x n_G (free_surface_mass_restricted).
  const Eigen::SparseMatrix<double>& surface_mass() const { return surface_mass_; }
  bool has_free_surface() const { return surface_mass_.rows() > 0; }
  const PinnedStiffnessFactor& factor() const { return factor_; }

 private:
  NeumannSolver(const FeSpace& space, PinnedStiffnessFactor factor);

  PinnedStiffnessFactor factor_;
  Eigen::VectorXi surface_nodes_;
  Eigen::SparseMatrix<double> surface_mass_;
  Eigen::VectorXd gauge_;      // #N: gauge_ . u = int_Gamma0 u (or int_Omega0 u)
  double gauge_measure_ = 0.0;  // gauge_ . 1 = |Gamma0| (or |Omega0|)
};

}  // namespace sloshfem
