#include "modal/surface_eigensolvers.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fem/cancellation.hpp"
#include "fem/errors.hpp"

namespace sloshfem::modal_detail {

Eigen::MatrixXd surface_rows(const Eigen::MatrixXd& U, const Eigen::VectorXi& surface_nodes) {
  Eigen::MatrixXd trace(surface_nodes.size(), U.cols());
  for (Eigen::Index i = 0; i < surface_nodes.size(); ++i) trace.row(i) = U.row(surface_nodes(i));
  return trace;
}

ShiftedOperator::ShiftedOperator(const SparseMatrix& K, const Eigen::VectorXi& surface_nodes, bool surface_last)
    : surface_nodes_(surface_nodes) {
  if (!surface_last) {
    factor_ = std::make_unique<CholmodFactor>(K);
    return;
  }
  const int n = int(K.rows());
  const int n_G = int(surface_nodes.size());
  new_index_ = Eigen::VectorXi::Constant(n, -1);
  for (int i = 0; i < n_G; ++i) new_index_(surface_nodes(i)) = n - n_G + i;
  int next = 0;
  for (int v = 0; v < n; ++v)
    if (new_index_(v) < 0) new_index_(v) = next++;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(K.nonZeros());
  for (int c = 0; c < K.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(K, c); it; ++it)
      entries.emplace_back(new_index_(int(it.row())), new_index_(int(it.col())), it.value());
  SparseMatrix permuted(n, n);
  permuted.setFromTriplets(entries.begin(), entries.end());
  factor_ = std::make_unique<CholmodFactor>(permuted, n_G);
}

Eigen::MatrixXd ShiftedOperator::solve_surface_load(const Eigen::MatrixXd& load) const {
  const int n = factor_->size();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, load.cols());
  for (Eigen::Index i = 0; i < surface_nodes_.size(); ++i) rhs.row(position(surface_nodes_(i))) = load.row(i);
  if (new_index_.size() == 0) return factor_->solve(rhs);
  const Eigen::MatrixXd permuted = factor_->solve(rhs);
  Eigen::MatrixXd solution(n, load.cols());
  for (int v = 0; v < n; ++v) solution.row(v) = permuted.row(new_index_(v));
  return solution;
}

namespace {

Eigen::VectorXi factor_rows(const PinnedStiffnessFactor& factor, const Eigen::VectorXi& nodes) {
  Eigen::VectorXi rows(nodes.size());
  for (Eigen::Index i = 0; i < nodes.size(); ++i) rows(i) = factor.factor_row(nodes(i));
  return rows;
}

}  // namespace

PinnedOperator::PinnedOperator(const PinnedStiffnessFactor& factor, const Eigen::VectorXi& surface_nodes,
                               const Eigen::VectorXd& mass_one)
    : factor_(factor),
      surface_nodes_(surface_nodes),
      mass_one_(mass_one),
      area_(mass_one.sum()),
      trace_solver_(factor.factor(), factor_rows(factor, surface_nodes)) {}

Eigen::MatrixXd PinnedOperator::compatible(const Eigen::MatrixXd& load) const {
  return load - mass_one_ * (load.colwise().sum() / area_);
}

Eigen::MatrixXd PinnedOperator::surface_trace(const Eigen::MatrixXd& load) const {
  return trace_solver_.solve(compatible(load));
}

Eigen::MatrixXd PinnedOperator::solve_surface_load(const Eigen::MatrixXd& load) const {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(factor_.factor().size(), load.cols());
  const Eigen::MatrixXd surface_load = compatible(load);
  for (Eigen::Index i = 0; i < surface_nodes_.size(); ++i) rhs.row(surface_nodes_(i)) = surface_load.row(i);
  return factor_.solve(rhs);
}

namespace {

// Deterministic pseudo-random numbers in [-1, 1) (splitmix64), for the starting block and for
// the rare replacement of a column that falls into the span of the basis.
class UnitRandom {
 public:
  double next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return double(z >> 11) * 0x1.0p-52 - 1.0;
  }
  void fill(Eigen::Ref<Eigen::MatrixXd> X) {
    for (Eigen::Index j = 0; j < X.cols(); ++j)
      for (Eigen::Index i = 0; i < X.rows(); ++i) X(i, j) = next();
  }

 private:
  std::uint64_t state_ = 0x5105f3a1ULL;
};

struct KrylovPairs {
  Eigen::VectorXd theta;  // descending
  Eigen::MatrixXd Z;      // n_G x nev, M_G-orthonormal
  int block = 0, steps = 0, applications = 0;
};

// The nev largest eigenpairs of T, self-adjoint in the M_G inner product, by block Krylov: the
// basis V grows by T applied to its last block, M_G-orthogonalised against all of V (classical
// Gram-Schmidt, twice), and Rayleigh-Ritz on H = V^T M_G T V gives the pairs. The residual of a
// Ritz pair V s is F s_last, F the orthogonalised last image, so it costs no extra solve. With
// `constants` (m = M_G 1) every vector is kept M_G-orthogonal to the constants, on which T is
// zero. One block solve streams the factor once for all its vectors: eight cost about 1.3 single
// ones (docs/performance.md, "Eigensolver").
// The growing M_G-orthonormal basis V of block_krylov and the operations on vectors it needs.
class KrylovBasis {
 public:
  KrylovBasis(const SparseMatrix& M, const Eigen::VectorXd& constants, Eigen::Index capacity)
      : M_(M), constants_(constants), project_(constants.size() > 0), area_(project_ ? constants.sum() : 1.0),
        n_(M.rows()), dimension_(project_ ? n_ - 1 : n_), V(n_, capacity) {}

  Eigen::Index dimension() const { return dimension_; }

  // X minus its M_G-projection on the constants (with `constants`), on which T is zero.
  void remove_constants(Eigen::Ref<Eigen::MatrixXd> X) const {
    if (project_) X -= Eigen::VectorXd::Ones(n_) * ((constants_.transpose() * X) / area_);
  }

  double m_norm(const Eigen::VectorXd& x) const { return std::sqrt(std::max(0.0, x.dot(M_ * x))); }

  // Orthonormalises W, already M_G-orthogonal to V(:, 0:cols) (twice-is-enough block
  // Gram-Schmidt), within itself; a column left with less than 1e-10 of its M_G-norm lies in the
  // span and is replaced by a random one. Keeps at most dimension - cols columns.
  void orthonormalise(Eigen::MatrixXd& W, const Eigen::VectorXd& before) {
    if (W.cols() > dimension_ - cols) W.conservativeResize(n_, dimension_ - cols);
    for (Eigen::Index c = 0; c < W.cols(); ++c) {
      Eigen::VectorXd w = W.col(c);
      double reference = before(c);
      for (int attempt = 0;; ++attempt) {
        for (int pass = 0; pass < 2; ++pass) {
          const Eigen::VectorXd Mw = M_ * w;
          if (attempt > 0 && cols > 0) w -= V.leftCols(cols) * (V.leftCols(cols).transpose() * Mw);
          if (c > 0) w -= W.leftCols(c) * (W.leftCols(c).transpose() * Mw);
        }
        const double norm = m_norm(w);
        if (norm > 1e-10 * reference && norm > 0.0) {
          W.col(c) = w / norm;
          break;
        }
        if (attempt == 8) throw NumericalError("block Krylov: no vector outside the basis could be found");
        random.fill(w);
        remove_constants(w);
        reference = m_norm(w);
      }
    }
  }

 private:
  const SparseMatrix& M_;
  const Eigen::VectorXd& constants_;
  const bool project_;
  const double area_;
  const Eigen::Index n_, dimension_;

 public:
  Eigen::MatrixXd V;      // n x capacity; its first cols columns are the basis
  Eigen::Index cols = 0;
  UnitRandom random;
};

// The nev largest eigenpairs of T, self-adjoint in the M_G inner product, by block Krylov: the
// basis V grows by T applied to its last block, M_G-orthogonalised against all of V (classical
// Gram-Schmidt, twice), and Rayleigh-Ritz on H = V^T M_G T V gives the pairs. The residual of a
// Ritz pair V s is F s_last, F the orthogonalised last image, so it costs no extra solve. With
// `constants` (m = M_G 1) every vector is kept M_G-orthogonal to the constants, on which T is
// zero. One block solve streams the factor once for all its vectors: eight cost about 1.3 single
// ones (docs/performance.md, "Eigensolver").
KrylovPairs block_krylov(const std::function<Eigen::MatrixXd(const Eigen::MatrixXd&)>& apply, const SparseMatrix& M,
                         const Eigen::VectorXd& constants, Eigen::Index nev, double tolerance,
                         const std::atomic<bool>* cancel) {
  const Eigen::Index n = M.rows();
  const Eigen::Index dimension = constants.size() > 0 ? n - 1 : n;
  // Eight vectors per solve was the fastest of 4 to 24 for 4, 10, 20 and 40 modes (a 75k-dof
  // cylinder): larger blocks need fewer solves but more vectors and a costlier Rayleigh-Ritz.
  const Eigen::Index block = std::min<Eigen::Index>(8, dimension);
  const Eigen::Index capacity = std::min(dimension, std::max<Eigen::Index>(24 * nev, 400));
  KrylovBasis basis(M, constants, capacity);
  Eigen::MatrixXd& V = basis.V;
  Eigen::Index& cols = basis.cols;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(capacity, capacity);
  const auto remove_constants = [&basis](Eigen::Ref<Eigen::MatrixXd> X) { basis.remove_constants(X); };
  const auto m_norm = [&basis](const Eigen::VectorXd& x) { return basis.m_norm(x); };

  KrylovPairs out;
  out.block = int(block);
  Eigen::MatrixXd Q(n, std::min(block, dimension));
  basis.random.fill(Q);
  remove_constants(Q);
  basis.orthonormalise(Q, (Q.transpose() * (M * Q)).diagonal().cwiseSqrt());
  // Rayleigh-Ritz costs O(cols^3): it runs once the basis can hold the pairs, then at the step
  // where the observed geometric decrease of the worst residual should reach the tolerance.
  Eigen::Index next_check = nev + block;
  double last_worst = 0.0;
  int last_check_step = 0;
  while (true) {
    check_cancelled(cancel, "block Krylov eigensolver");
    const Eigen::Index b = Q.cols(), first = cols;
    Eigen::MatrixXd T = apply(Q);
    remove_constants(T);
    ++out.steps;
    out.applications += int(b);
    V.middleCols(first, b) = Q;
    cols += b;
    const Eigen::MatrixXd MT = M * T;
    H.block(0, first, cols, b) = V.leftCols(cols).transpose() * MT;
    H.block(first, 0, b, first) = H.block(0, first, first, b).transpose();
    const Eigen::MatrixXd diagonal = H.block(first, first, b, b);
    H.block(first, first, b, b) = 0.5 * (diagonal + diagonal.transpose());
    const Eigen::VectorXd image_norms = (T.transpose() * MT).diagonal().cwiseMax(0.0).cwiseSqrt();
    Eigen::MatrixXd F = T - V.leftCols(cols) * H.block(0, first, cols, b);
    F -= V.leftCols(cols) * (V.leftCols(cols).transpose() * (M * F));
    remove_constants(F);

    const bool exhausted = cols >= std::min(dimension, capacity);
    if (cols >= next_check || exhausted) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ritz(H.topLeftCorner(cols, cols));
      if (ritz.info() != Eigen::Success) throw NumericalError("block Krylov: Rayleigh-Ritz eigensolver failed");
      const Eigen::Index k = std::min(nev, cols);
      const Eigen::MatrixXd S = ritz.eigenvectors().rightCols(k).rowwise().reverse();
      const Eigen::VectorXd theta = ritz.eigenvalues().tail(k).reverse();
      const Eigen::MatrixXd R = F * S.bottomRows(b);
      double worst = 0.0;
      for (Eigen::Index i = 0; i < k; ++i) worst = std::max(worst, m_norm(R.col(i)) / std::abs(theta(i)));
      if (!std::isfinite(worst)) throw NumericalError("block Krylov: non-finite Ritz residual (the solves failed)");
      if ((k == nev && worst <= tolerance) || cols >= dimension) {
        out.theta = theta;
        out.Z = V.leftCols(cols) * S;
        return out;
      }
      if (exhausted) {
        std::ostringstream message;
        message << "block Krylov did not converge to " << nev << " sloshing modes in " << cols
                << " vectors (relative residual " << worst << ", tolerance " << tolerance << ")";
        throw NumericalError(message.str());
      }
      Eigen::Index steps_ahead = 1;
      if (last_worst > 0.0 && worst < last_worst) {
        const double rate = std::pow(worst / last_worst, 1.0 / double(out.steps - last_check_step));
        if (rate < 0.9) steps_ahead = Eigen::Index(std::ceil(std::log(tolerance / worst) / std::log(rate))) - 1;
      }
      steps_ahead = std::clamp<Eigen::Index>(steps_ahead, 1, 4);
      next_check = cols + steps_ahead * block;
      last_worst = worst;
      last_check_step = out.steps;
    }
    Q = std::move(F);
    basis.orthonormalise(Q, image_norms);
  }
}

}  // namespace

// Dense route: with M_G = L L^T, S zeta = lambda M_G zeta becomes C y = lambda y, C = L^-1 S L^-T,
// y = L^T zeta. The constant zeta = 1 is y = w = L^T 1; a Householder reflection H with H w ~ e_0
// gives an orthonormal basis (columns 1.. of H) of w's complement, so the lambda = 0 mode is removed
// exactly instead of being recognised by a threshold.
RawModes dense_schur_modes(const ShiftedOperator& op, const Eigen::MatrixXd& S, const SparseMatrix& M_G, double sigma,
                           int wanted) {
  const Eigen::Index n_G = S.rows();
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(n_G);
  const double scale = S.cwiseAbs().rowwise().sum().maxCoeff();
  const double kernel_defect = (S * one).cwiseAbs().maxCoeff();
  if (!(kernel_defect <= 1e-8 * scale)) {
    std::ostringstream message;
    message << "dense sloshing solve: the Schur complement does not annihilate constants (|S 1| = " << kernel_defect
            << ", |S| = " << scale << ")";
    throw NumericalError(message.str());
  }
  const Eigen::MatrixXd M = M_G;
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) throw NumericalError("dense sloshing solve: M_G is not positive definite");

  const Eigen::MatrixXd half = llt.matrixL().solve(S);
  Eigen::MatrixXd C = llt.matrixL().solve(half.transpose());
  Eigen::VectorXd w = llt.matrixU() * one;
  Eigen::VectorXd essential(n_G - 1);
  double tau = 0.0, beta = 0.0;
  w.makeHouseholder(essential, tau, beta);
  Eigen::VectorXd workspace(n_G);
  C.applyHouseholderOnTheLeft(essential, tau, workspace.data());
  C.applyHouseholderOnTheRight(essential, tau, workspace.data());
  Eigen::MatrixXd reduced = C.bottomRightCorner(n_G - 1, n_G - 1);
  reduced = 0.5 * (reduced + reduced.transpose()).eval();

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(reduced);
  if (eigen.info() != Eigen::Success) throw NumericalError("dense sloshing solve: symmetric eigensolver failed");
  const Eigen::VectorXd& values = eigen.eigenvalues();
  if (!(values(0) > 1e-10 * values(n_G - 2))) {
    std::ostringstream message;
    message << "dense sloshing solve: a second zero eigenvalue (" << values(0)
            << "): the stiffness kernel is larger than the constants (disconnected liquid?)";
    throw NumericalError(message.str());
  }
  const Eigen::Index k = std::min<Eigen::Index>(wanted, n_G - 1);
  Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n_G, k);
  Y.bottomRows(n_G - 1) = eigen.eigenvectors().leftCols(k);
  Y.applyHouseholderOnTheLeft(essential, tau, workspace.data());

  RawModes raw;
  raw.lambda = values.head(k);
  raw.zeta = llt.matrixU().solve(Y);
  // Discrete-harmonic extension: (A - sigma B) u = E (S - sigma M_G) zeta has trace zeta.
  raw.potential = op.solve_surface_load(S * raw.zeta - sigma * (M_G * raw.zeta));
  return raw;
}

// Sparse route: shift-invert block Krylov on the surface pencil (S, M_G), S applied through
// the factor of A - sigma B (count + 1 pairs including the constant, which is then dropped) or,
// with `pinned`, through the pinned-Neumann factor at sigma = 0 (the constant is never computed).
RawModes shift_invert_modes(const SurfaceLoadSolver& op, bool pinned, const SparseMatrix& A, const SparseMatrix& M_G,
                            const Eigen::VectorXi& surface_nodes, double sigma, int wanted,
                            const SloshModeOptions& options, SloshModeSummary& summary) {
  const Eigen::Index n_G = M_G.rows();
  const Eigen::Index nev = pinned ? wanted : wanted + 1;
  const Eigen::VectorXd mass_one = M_G * Eigen::VectorXd::Ones(n_G);
  const double area = mass_one.sum();
  // T = (S - sigma M_G)^-1 M_G: one solve with the load M_G x on Gamma0, and its trace.
  const auto apply = [&](const Eigen::MatrixXd& X) { return op.surface_trace(M_G * X); };
  const KrylovPairs pairs =
      block_krylov(apply, M_G, pinned ? mass_one : Eigen::VectorXd(), nev, options.tolerance, options.cancel);
  summary.block_size = pairs.block;
  summary.block_steps = pairs.steps;
  summary.operator_applications = pairs.applications;
  const Eigen::VectorXd values = (sigma + pairs.theta.array().inverse()).matrix();
  const Eigen::MatrixXd& Z = pairs.Z;

  Eigen::MatrixXd nonconstant(n_G, wanted);
  if (pinned) {
    nonconstant = Z;
  } else {
    const Eigen::VectorXd constant_overlap = (mass_one.transpose() * Z).cwiseAbs() / std::sqrt(area);
    Eigen::Index constant = 0;
    constant_overlap.maxCoeff(&constant);
    const double top = values.cwiseAbs().maxCoeff();
    int zeros = 0;
    for (Eigen::Index i = 0; i < values.size(); ++i) zeros += std::abs(values(i)) <= 1e-6 * top ? 1 : 0;
    if (constant_overlap(constant) < 1.0 - 1e-4 || zeros != 1) {
      std::ostringstream message;
      message << "shift-invert sloshing solve: " << zeros << " zero eigenvalues and constant-mode overlap "
              << constant_overlap(constant) << ": the stiffness kernel is not exactly the constants";
      throw NumericalError(message.str());
    }
    for (Eigen::Index i = 0, j = 0; i < nev; ++i)
      if (i != constant) nonconstant.col(j++) = Z.col(i);
  }
  nonconstant -= Eigen::VectorXd::Ones(n_G) * ((mass_one.transpose() * nonconstant) / area);

  // Rayleigh-Ritz on the discrete-harmonic span Y = (A - sigma B)^{-1} B Z (one inverse-iteration
  // step; A_c^{-1} B Z on the pinned route): the potentials are then exactly harmonic with trace
  // zeta, and the eigenvalues are their Rayleigh quotients (Y^T A Y = Y_G^T S Y_G for
  // discrete-harmonic Y).
  Eigen::MatrixXd Y = op.solve_surface_load(M_G * nonconstant);
  Y -= Eigen::VectorXd::Ones(Y.rows()) * ((mass_one.transpose() * surface_rows(Y, surface_nodes)) / area);
  const Eigen::MatrixXd Y_G = surface_rows(Y, surface_nodes);
  Eigen::MatrixXd stiffness = Y.transpose() * (A * Y);
  Eigen::MatrixXd gram = Y_G.transpose() * (M_G * Y_G);
  stiffness = 0.5 * (stiffness + stiffness.transpose()).eval();
  gram = 0.5 * (gram + gram.transpose()).eval();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> ritz(stiffness, gram);
  if (ritz.info() != Eigen::Success) throw NumericalError("shift-invert sloshing solve: Rayleigh-Ritz step failed");

  RawModes raw;
  raw.lambda = ritz.eigenvalues();
  raw.potential = Y * ritz.eigenvectors();
  raw.zeta = surface_rows(raw.potential, surface_nodes);
  return raw;
}

}  // namespace sloshfem::modal_detail
