// The lowest eigenpairs of a dense symmetric matrix, computing only those asked for (LAPACK
// dsyevr with an index range: Householder tridiagonalisation, then the wanted eigenvalues and
// eigenvectors of the tridiagonal matrix and the back-transformation of those vectors alone).
// The meridian path's surface problems want a few dozen modes of a few hundred unknowns, where
// every eigenvector (Eigen's SelfAdjointEigenSolver) costs several times the reduction.
#pragma once
#include <Eigen/Core>

namespace sloshfem {

struct DenseEigenpairs {
  Eigen::VectorXd values;   // count, ascending
  Eigen::MatrixXd vectors;  // n x count, orthonormal, each with its entry of largest magnitude
                            // positive (empty when not asked for)
};

// The `count` smallest eigenvalues of the symmetric n x n matrix whose lower triangle is that of
// `a` (the strict upper triangle is not read), with their eigenvectors when `vectors`; count is
// clamped to [0, n]. `a` is overwritten. Throws NumericalError when LAPACK reports a failure.
DenseEigenpairs lowest_eigenpairs(Eigen::MatrixXd& a, Eigen::Index count, bool vectors = true);

}  // namespace sloshfem
