#include "modal/lowest_eigenpairs.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "fem/errors.hpp"

// The generic Fortran LAPACK interface (liblapack.so.3, OpenBLAS's LAPACK on Debian once
// installed), with gfortran's hidden lengths of the character arguments.
extern "C" {
void dsyevr_(const char* jobz, const char* range, const char* uplo, const int* n, double* a, const int* lda,
             const double* vl, const double* vu, const int* il, const int* iu, const double* abstol, int* m,
             double* w, double* z, const int* ldz, int* isuppz, double* work, const int* lwork, int* iwork,
             const int* liwork, int* info, std::size_t jobz_length, std::size_t range_length,
             std::size_t uplo_length);
}

namespace sloshfem {

DenseEigenpairs lowest_eigenpairs(Eigen::MatrixXd& a, Eigen::Index count, bool vectors) {
  if (a.rows() != a.cols()) throw NumericalError("lowest_eigenpairs: the matrix is not square");
  const int n = int(a.rows());
  const int iu = int(std::clamp<Eigen::Index>(count, 0, n));
  DenseEigenpairs out;
  if (iu == 0) {
    out.values.resize(0);
    out.vectors.resize(n, 0);
    return out;
  }
  const char* jobz = vectors ? "V" : "N";
  const int il = 1, lda = std::max(1, n), ldz = lda;
  // Eigenvalues to full relative accuracy where the tridiagonal form allows it (LAPACK's advice).
  const double abstol = std::numeric_limits<double>::min(), unused = 0.0;
  int found = 0, info = 0, lwork = -1, liwork = -1, iwork_size = 0;
  double work_size = 0.0;
  out.values.resize(n);  // dsyevr writes up to n values while it works
  if (vectors) out.vectors.resize(n, iu);
  std::vector<int> isuppz(2 * std::size_t(iu));
  dsyevr_(jobz, "I", "L", &n, a.data(), &lda, &unused, &unused, &il, &iu, &abstol, &found, out.values.data(),
          vectors ? out.vectors.data() : nullptr, &ldz, isuppz.data(), &work_size, &lwork, &iwork_size, &liwork,
          &info, 1, 1, 1);
  if (info != 0) throw NumericalError("lowest_eigenpairs: LAPACK dsyevr workspace query failed (info " +
                                      std::to_string(info) + ")");
  lwork = int(work_size);
  liwork = iwork_size;
  std::vector<double> work(std::size_t(std::max(lwork, 1)));
  std::vector<int> iwork(std::size_t(std::max(liwork, 1)));
  dsyevr_(jobz, "I", "L", &n, a.data(), &lda, &unused, &unused, &il, &iu, &abstol, &found, out.values.data(),
          vectors ? out.vectors.data() : nullptr, &ldz, isuppz.data(), work.data(), &lwork, iwork.data(), &liwork,
          &info, 1, 1, 1);
  if (info != 0 || found != iu)
    throw NumericalError("lowest_eigenpairs: LAPACK dsyevr failed (info " + std::to_string(info) + ", " +
                         std::to_string(found) + " of " + std::to_string(iu) + " eigenvalues)");
  out.values.conservativeResize(iu);
  // The sign of an eigenvector is LAPACK's choice: fix it (entry of largest magnitude positive) so
  // that the modes do not depend on the LAPACK build.
  for (Eigen::Index j = 0; j < out.vectors.cols(); ++j) {
    Eigen::Index largest = 0;
    out.vectors.col(j).cwiseAbs().maxCoeff(&largest);
    if (out.vectors(largest, j) < 0) out.vectors.col(j) *= -1.0;
  }
  return out;
}

}  // namespace sloshfem
