// Free-surface Schur complement S (the discrete Dirichlet-to-Neumann map on Gamma0) from one
// CHOLMOD factorisation with the Gamma0 nodes ordered last, and the Neumann-to-Dirichlet
// operator W_h (`def-W`) built from it (docs/theory.md section 2).
#pragma once
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fem/cholmod_factor.hpp"

namespace sloshfem {

// CHOLMOD factor of the stiffness made definite by one rank-one term, Gamma0 nodes last:
//   A_c = A + c e_g e_g^T,  g = surface_nodes(0) (node 0 without Gamma0),  c = mean diag(A).
// A_c is SPD when the kernel of A is the constants (connected mesh), because e_g . 1 = 1.
// For a compatible load (1^T b = 0), A_c u = b gives c u_g = 1^T A_c u = 0, so u solves
// A u = b with u_g = 0: the pinned solution, without changing the size or pattern of A.
// The rank-one term lives in the Gamma0 block only, so A_II is untouched and the trailing
// block of the factor satisfies L_GG L_GG^T = S + c e_g e_g^T.
// Without the Schur complement (Ordering::free) CHOLMOD orders every node itself: the dense
// Gamma0 tail costs about 1.6x the factorisation time (18 s against 11 s, default cylinder).
class PinnedStiffnessFactor {
 public:
  enum class Ordering { surface_last, free };
  // A  #N x #N stiffness (stiffness_matrix); surface_nodes  n_G distinct node indices (may be empty).
  PinnedStiffnessFactor(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& surface_nodes,
                        Ordering ordering = Ordering::surface_last);
  // Ordering::free with a given fill-reducing order (CholmodFactor's elimination_order, in node
  // numbering) instead of CHOLMOD's own.
  PinnedStiffnessFactor(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& surface_nodes,
                        const Eigen::VectorXi& elimination_order);
  // X = A_c^-1 B; B, X  #N x k in node numbering.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  // S = A_GG - A_GI A_II^-1 A_IG = L_GG L_GG^T - c e_g e_g^T  (n_G x n_G dense, rows and
  // columns in surface_nodes order, exactly symmetric). std::logic_error with Ordering::free.
  Eigen::MatrixXd schur() const;
  int pinned_node() const { return pinned_; }
  // Row of `node` in the factorised matrix (factor()'s numbering).
  int factor_row(int node) const { return permutation_.indices()(node); }
  double shift() const { return shift_; }
  const CholmodFactor& factor() const { return factor_; }

 private:
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> permutation_;  // node -> factor position
  bool surface_last_;  // the Gamma0 nodes are the factor's fixed tail
  int pinned_;
  double shift_;
  CholmodFactor factor_;
};

// S = A_GG - A_GI A_II^-1 A_IG, the discrete Dirichlet-to-Neumann map on Gamma0 (W_h = S^+ M_G on
// zero-mean eta, `def-W`), from ONE factorisation (PinnedStiffnessFactor).
// Inputs: A  #N x #N stiffness of a connected mesh; surface_nodes  n_G node indices (G).
// Output: S  n_G x n_G dense symmetric PSD, S 1 = 0, rows / columns in surface_nodes order.
Eigen::MatrixXd free_surface_schur(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& surface_nodes);

// Neumann-to-Dirichlet operator W_h of `def-W` on zero-mean eta (Gamma0 nodal values):
//   zeta = W eta  <=>  S zeta = M_GG eta  and  int_Gamma0 zeta = m^T zeta = 0  (m = M_GG 1, `jauge-psi`),
// solved as (S + c m m^T) zeta = M_GG eta with c = trace(S) / (n_G m.m): multiplying by 1^T,
// S 1 = 0 and 1^T M_GG eta = int eta = 0 leave c (1^T m)(m^T zeta) = 0, so the gauge holds and
// S zeta = M_GG eta. S + c m m^T is SPD since S is PSD with kernel span(1) and m . 1 = |Gamma0|.
class NeumannToDirichlet {
 public:
  // S  n_G x n_G (free_surface_schur); M_GG  n_G x n_G (free_surface_mass_restricted).
  // Throws NumericalError when S + c m m^T is not SPD (S not PSD with kernel span(1)).
  NeumannToDirichlet(const Eigen::MatrixXd& S, const Eigen::SparseMatrix<double>& M_GG);
  // zeta = W eta, eta and zeta  n_G x k; every column must satisfy |int eta| <= 1e-10 * sum_i |(M_GG eta)_i|
  // (NumericalError otherwise).
  Eigen::MatrixXd apply(const Eigen::MatrixXd& eta) const;
  // Dense W (n_G x n_G) extended by W 1 = 0: W = W_h P with P eta = eta - mean(eta) the
  // L2(Gamma0) projection on zero-mean functions; W = (S + c m m^T)^-1 M_GG - 1 m^T / (c |Gamma0|^2).
  Eigen::MatrixXd dense() const;
  // M_GG W (n_G x n_G): (eta', W eta) = eta'^T (M_GG W) eta; symmetric PSD with kernel span(1)
  // (Proposition 3). O(n_G^3).
  Eigen::MatrixXd energy_matrix() const;
  int size() const { return static_cast<int>(m_.size()); }

 private:
  Eigen::LLT<Eigen::MatrixXd> llt_;   // S + c m m^T
  Eigen::SparseMatrix<double> mass_;  // M_GG
  Eigen::VectorXd m_;                 // M_GG 1
  double area_ = 0.0;                 // |Gamma0| = 1^T m
  double c_ = 0.0;
};

// Proposition 3 diagnostics of a dense operator K (n x n: S or M_GG W). O(n^3): for tests and
// small meshes.
struct Proposition3Check {
  double asymmetry = 0.0;            // max |K - K^T| / max |K|
  double smallest_eigenvalue = 0.0;  // lambda_0 / lambda_max of (K + K^T) / 2
  double second_eigenvalue = 0.0;    // lambda_1 / lambda_max (> 0: the kernel is one-dimensional)
  double null_vector_defect = 0.0;   // 1 - |v_0 . 1| / sqrt(n) (0: the kernel is the constants)
  // Symmetric to 1e-12 relative, PSD with |lambda_0| <= tolerance, lambda_1 > tolerance and a
  // constant null vector (defect <= tolerance).
  bool holds(double tolerance = 1e-10) const;
};
Proposition3Check check_proposition3(const Eigen::MatrixXd& K);

}  // namespace sloshfem
