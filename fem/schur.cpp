#include "fem/schur.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fem/errors.hpp"
#include "fem/neumann.hpp"

namespace sloshfem {

namespace {

using Permutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

// Interior nodes first in their natural order, then the Gamma0 nodes in the given order; the
// identity when the Gamma0 nodes need not be last (CHOLMOD orders them with the rest).
Permutation surface_last(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& surface_nodes,
                         bool keep_last) {
  const auto n = static_cast<int>(A.rows());
  if (A.cols() != n || n == 0)
    throw std::invalid_argument("PinnedStiffnessFactor: stiffness is " + std::to_string(A.rows()) + " x " +
                                std::to_string(A.cols()));
  const auto nG = static_cast<int>(surface_nodes.size());
  std::vector<int> position(n, -1);
  for (int k = 0; k < nG; ++k) {
    const int node = surface_nodes(k);
    if (node < 0 || node >= n || position[node] >= 0)
      throw std::invalid_argument("PinnedStiffnessFactor: surface node " + std::to_string(node) +
                                  " is out of range or repeated");
    position[node] = keep_last ? n - nG + k : node;
  }
  int next = 0;
  for (int i = 0; i < n; ++i)
    if (position[i] < 0) position[i] = keep_last ? next++ : i;
  Permutation P(n);
  for (int i = 0; i < n; ++i) P.indices()(i) = position[i];
  return P;
}

double mean_diagonal(const Eigen::SparseMatrix<double>& A) {
  const double c = A.diagonal().mean();
  if (!(c > 0.0))
    throw NumericalError("PinnedStiffnessFactor: stiffness has a non-positive mean diagonal (" +
                         std::to_string(c) + ")");
  return c;
}

// P (A + c e_g e_g^T) P^T, the matrix CHOLMOD factorises with the Gamma0 block as fixed tail.
Eigen::SparseMatrix<double> pinned_permuted(const Eigen::SparseMatrix<double>& A, const Permutation& P,
                                            int pinned, double shift) {
  Eigen::SparseMatrix<double> B;
  B = A.twistedBy(P);
  const int g = P.indices()(pinned);
  B.coeffRef(g, g) += shift;
  return B;
}

}  // namespace

PinnedStiffnessFactor::PinnedStiffnessFactor(const Eigen::SparseMatrix<double>& A,
                                             const Eigen::VectorXi& surface_nodes, Ordering ordering)
    : permutation_(surface_last(A, surface_nodes, ordering == Ordering::surface_last)),
      surface_last_(ordering == Ordering::surface_last),
      pinned_(surface_nodes.size() > 0 ? surface_nodes(0) : 0),
      shift_(mean_diagonal(A)),
      factor_(pinned_permuted(A, permutation_, pinned_, shift_),
              surface_last_ ? static_cast<int>(surface_nodes.size()) : 0) {}

PinnedStiffnessFactor::PinnedStiffnessFactor(const Eigen::SparseMatrix<double>& A,
                                             const Eigen::VectorXi& surface_nodes,
                                             const Eigen::VectorXi& elimination_order)
    : permutation_(surface_last(A, surface_nodes, false)),
      surface_last_(false),
      pinned_(surface_nodes.size() > 0 ? surface_nodes(0) : 0),
      shift_(mean_diagonal(A)),
      // The permutation is the identity here: the pinned term goes in as CHOLMOD's copy is made,
      // without a shifted copy of A (about 40 MB at the peak of the 72,866-dof P3 factorisation).
      factor_(A, elimination_order, DiagonalShift{pinned_, shift_}) {}

Eigen::MatrixXd PinnedStiffnessFactor::solve(const Eigen::MatrixXd& B) const {
  if (B.rows() != permutation_.size())
    throw std::invalid_argument("PinnedStiffnessFactor::solve: right-hand side has " + std::to_string(B.rows()) +
                                " rows, expected " + std::to_string(permutation_.size()));
  return permutation_.transpose() * factor_.solve(permutation_ * B);
}

Eigen::MatrixXd PinnedStiffnessFactor::schur() const {
  if (!surface_last_)
    throw std::logic_error("PinnedStiffnessFactor::schur: factor built without the Gamma0 tail (Ordering::free)");
  const Eigen::MatrixXd L = factor_.trailing_factor();
  const auto nG = static_cast<int>(L.rows());
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(nG, nG);
  // L L^T by column panels: panel k of the lower triangular L is zero above row k0, so each
  // panel updates only the trailing corner (n^3 / 3 flops instead of n^3 for a plain product).
  constexpr int panel = 128;
  for (int k0 = 0; k0 < nG; k0 += panel) {
    const int w = std::min(panel, nG - k0), m = nG - k0;
    S.bottomRightCorner(m, m).selfadjointView<Eigen::Lower>().rankUpdate(L.block(k0, k0, m, w));
  }
  for (int j = 0; j < nG; ++j)
    for (int i = 0; i < j; ++i) S(i, j) = S(j, i);
  if (nG > 0) S(0, 0) -= shift_;
  return S;
}

Eigen::MatrixXd free_surface_schur(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& surface_nodes) {
  return PinnedStiffnessFactor(A, surface_nodes).schur();
}

NeumannToDirichlet::NeumannToDirichlet(const Eigen::MatrixXd& S, const Eigen::SparseMatrix<double>& M_GG)
    : mass_(M_GG) {
  const auto nG = S.rows();
  if (S.cols() != nG || M_GG.rows() != nG || M_GG.cols() != nG || nG == 0)
    throw std::invalid_argument("NeumannToDirichlet: S is " + std::to_string(S.rows()) + " x " +
                                std::to_string(S.cols()) + ", M_GG " + std::to_string(M_GG.rows()) + " x " +
                                std::to_string(M_GG.cols()));
  m_ = M_GG * Eigen::VectorXd::Ones(nG);
  area_ = m_.sum();
  // Scaled so that the added eigenvalue c |m|^2 is the mean eigenvalue of S: no conditioning loss.
  c_ = S.trace() / (static_cast<double>(nG) * m_.squaredNorm());
  Eigen::MatrixXd K = S;
  K.selfadjointView<Eigen::Lower>().rankUpdate(m_, c_);
  llt_.compute(K);
  if (llt_.info() != Eigen::Success)
    throw NumericalError("NeumannToDirichlet: S + c m m^T is not positive definite; S must be symmetric PSD "
                         "with the constants as its only kernel (Proposition 3)");
}

Eigen::MatrixXd NeumannToDirichlet::apply(const Eigen::MatrixXd& eta) const {
  if (eta.rows() != size())
    throw std::invalid_argument("NeumannToDirichlet::apply: eta has " + std::to_string(eta.rows()) +
                                " rows, expected n_G = " + std::to_string(size()));
  const Eigen::MatrixXd b = mass_ * eta;
  for (Eigen::Index k = 0; k < b.cols(); ++k) {
    const double defect = neumann_defect(b.col(k));
    if (defect > kNeumannCompatibility)
      throw NumericalError("NeumannToDirichlet::apply: eta column " + std::to_string(k) +
                           " does not have zero mean over Gamma0 (|int eta| / sum |M_GG eta| = " +
                           std::to_string(defect) + " > 1e-10); W is defined on zero-mean eta");
  }
  return llt_.solve(b);
}

Eigen::MatrixXd NeumannToDirichlet::dense() const {
  Eigen::MatrixXd W = llt_.solve(Eigen::MatrixXd(mass_));
  W.noalias() -= Eigen::VectorXd::Ones(size()) * (m_.transpose() / (c_ * area_ * area_));
  return W;
}

Eigen::MatrixXd NeumannToDirichlet::energy_matrix() const { return mass_ * dense(); }

bool Proposition3Check::holds(double tolerance) const {
  return asymmetry <= 1e-12 && std::abs(smallest_eigenvalue) <= tolerance && second_eigenvalue > tolerance &&
         null_vector_defect <= tolerance;
}

Proposition3Check check_proposition3(const Eigen::MatrixXd& K) {
  if (K.rows() != K.cols() || K.rows() < 2)
    throw std::invalid_argument("check_proposition3: operator is " + std::to_string(K.rows()) + " x " +
                                std::to_string(K.cols()) + ", expected square with n >= 2");
  Proposition3Check check;
  const double scale = K.cwiseAbs().maxCoeff();
  check.asymmetry = scale > 0.0 ? (K - K.transpose()).cwiseAbs().maxCoeff() / scale : 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (K + K.transpose()));
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double top = std::max(std::abs(lambda(0)), std::abs(lambda(lambda.size() - 1)));
  check.smallest_eigenvalue = lambda(0) / top;
  check.second_eigenvalue = lambda(1) / top;
  const double n = static_cast<double>(K.rows());
  check.null_vector_defect = 1.0 - std::abs(eig.eigenvectors().col(0).sum()) / std::sqrt(n);
  return check;
}

}  // namespace sloshfem
