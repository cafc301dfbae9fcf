// Sparse Cholesky factorisation A = L L^T of a symmetric positive definite matrix with
// CHOLMOD (supernodal), owning the CHOLMOD workspace. Real state, hence a class.
#pragma once
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace sloshfem {

// Read-only view of a supernodal factor in CHOLMOD's layout: supernode s holds the factor columns
// super[s]..super[s+1]-1 as a dense column-major panel (rows x cols, leading dimension rows) at
// values + value_start[s], whose row indices are rows[row_start[s]..row_start[s+1]-1] (the first
// `cols` of them the panel's own columns, the others below the diagonal block, ascending).
// permutation[k] is the unknown eliminated k-th. Valid while the CholmodFactor lives.
struct SupernodalFactorView {
  long size = 0;
  long supernodes = 0;
  const long* super = nullptr;
  const long* row_start = nullptr;
  const long* value_start = nullptr;
  const long* rows = nullptr;
  const double* values = nullptr;
  const long* permutation = nullptr;
};

// A term `value` added to the diagonal entry (index, index) of the matrix as it is copied for
// CHOLMOD, so that a caller factorising A + c e_i e_i^T needs no shifted copy of A (index < 0: none).
// The entry must be in A's pattern.
struct DiagonalShift {
  int index = -1;
  double value = 0.0;
};

class CholmodFactor {
 public:
  // Factorises the SPD matrix A (n x n, both triangles or upper triangle stored).
  // fixed_tail > 0 keeps the last `fixed_tail` unknowns last, in their order, in the
  // fill-reducing ordering (the rest is ordered by CHOLMOD's default AMD / METIS strategy), so
  // that the trailing block of L is the Cholesky factor of the Schur complement on those
  // unknowns. Throws NumericalError if A is not SPD.
  explicit CholmodFactor(const Eigen::SparseMatrix<double>& A, int fixed_tail = 0);
  // Factorises A + shift (DiagonalShift) with the given fill-reducing order (elimination_order(k):
  // the unknown eliminated k-th, a permutation of 0..n-1), postordered by CHOLMOD's elimination tree.
  CholmodFactor(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& elimination_order,
                DiagonalShift shift = {});
  ~CholmodFactor();
  CholmodFactor(const CholmodFactor&) = delete;
  CholmodFactor& operator=(const CholmodFactor&) = delete;
  CholmodFactor(CholmodFactor&&) noexcept;
  CholmodFactor& operator=(CholmodFactor&&) noexcept;

  // Numeric refactorisation of a matrix with the nonzero pattern of the one this factor was built
  // from (or a subset of it): the ordering and symbolic analysis are kept, so a family of matrices
  // on one pattern (the meridian problems of every azimuthal number m) pays for them once.
  // Throws NumericalError if A is not SPD or not of this factor's size.
  void refactorise(const Eigen::SparseMatrix<double>& A);

  int size() const;
  int fixed_tail() const;
  // nnz(L) of the fundamental supernodes (CHOLMOD's Common.lnz), for summaries.
  double factor_nonzeros() const;
  // Solves A X = B (B n x k dense). Not thread-safe: calls share the CHOLMOD workspace.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  // Dense trailing block L_TT (fixed_tail x fixed_tail, lower triangular) of the factor in the
  // ordering above: L_TT L_TT^T = A_TT - A_TR A_RR^-1 A_RT.
  Eigen::MatrixXd trailing_factor() const;
  SupernodalFactorView supernodal_view() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sloshfem
