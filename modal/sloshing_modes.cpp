#include "modal/sloshing_modes.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Householder>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "fem/cholmod_factor.hpp"
#include "fem/errors.hpp"
#include "fem/lateral_axis.hpp"
#include "fem/stopwatch.hpp"
#include "modal/surface_eigensolvers.hpp"

namespace sloshfem {
namespace {

using modal_detail::dense_schur_modes;
using modal_detail::PinnedOperator;
using modal_detail::RawModes;
using modal_detail::shift_invert_modes;
using modal_detail::ShiftedOperator;
using modal_detail::surface_rows;
using SparseMatrix = Eigen::SparseMatrix<double>;
using Clock = std::chrono::steady_clock;

// A coupling below this fraction of its Cauchy-Schwarz bound |t|_M is a symmetry zero plus
// rounding: it must not steer the basis or the sign of a mode.
constexpr double kNegligibleCoupling = 1e-6;
// Modes computed beyond the requested count, so that a degenerate group cut by the count can be
// completed (groups of a tank of revolution are pairs, of a cube-like box at most triples).
constexpr int kExtraModes = 4;

const char* method_name(SloshModeOptions::Method method) {
  switch (method) {
    case SloshModeOptions::Method::automatic:
      return "automatic";
    case SloshModeOptions::Method::dense_schur:
      return "dense_schur";
    case SloshModeOptions::Method::shift_invert:
      return "shift_invert";
  }
  return "unknown";
}

// Group index per mode: neighbours join when degenerate to solver accuracy or, for a tank of
// revolution, when they are split cos/sin partners of the same azimuthal number m >= 1.
Eigen::VectorXi degenerate_groups(const Eigen::VectorXd& lambda, const AzimuthalClassification* azimuthal,
                                  const SloshModeOptions& options) {
  Eigen::VectorXi group(lambda.size());
  if (lambda.size() == 0) return group;
  group(0) = 0;
  for (Eigen::Index i = 1; i < lambda.size(); ++i) {
    const double gap = (lambda(i) - lambda(i - 1)) / std::abs(lambda(i));
    const bool partners = azimuthal != nullptr && azimuthal->m(i) >= 1 && azimuthal->m(i) == azimuthal->m(i - 1) &&
                          gap <= options.axisymmetric_cluster_tolerance;
    group(i) = gap <= options.cluster_tolerance || partners ? group(i - 1) : group(i - 1) + 1;
  }
  return group;
}

// Monomials X^p Y^q Z^r, 1 <= p+q+r <= 4, of the centred, scaled surface coordinates (n_G x 3),
// degree by degree with x before y before z: the lateral couplings alpha_j come first, and the
// higher degrees still give groups that do not couple to translation a deterministic basis.
Eigen::MatrixXd monomial_functions(const Eigen::MatrixXd& X) {
  std::vector<Eigen::VectorXd> columns;
  for (int degree = 1; degree <= 4; ++degree)
    for (int p = degree; p >= 0; --p)
      for (int q = degree - p; q >= 0; --q) {
        const int r = degree - p - q;
        columns.push_back((X.col(0).array().pow(p) * X.col(1).array().pow(q) * X.col(2).array().pow(r)).matrix());
      }
  Eigen::MatrixXd T(X.rows(), Eigen::Index(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j) T.col(Eigen::Index(j)) = columns[j];
  return T;
}

// Orthonormal basis (r x (r-1), as W times it) of the complement of v inside span(W).
Eigen::MatrixXd complement_of(const Eigen::MatrixXd& W, const Eigen::VectorXd& v) {
  const Eigen::Index r = v.size();
  if (r == 1) return Eigen::MatrixXd(W.rows(), 0);
  Eigen::VectorXd essential(r - 1);
  double tau = 0.0, beta = 0.0;
  v.makeHouseholder(essential, tau, beta);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(r, r);
  Eigen::VectorXd workspace(r);
  H.applyHouseholderOnTheLeft(essential, tau, workspace.data());
  return W * H.rightCols(r - 1);
}

// Sign making the largest-magnitude entry positive; near-ties go to the lowest index so that the
// choice does not depend on rounding.
double sign_of_largest(const Eigen::VectorXd& z) {
  const double largest = z.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < z.size(); ++i)
    if (std::abs(z(i)) >= (1.0 - 1e-6) * largest) return z(i) >= 0.0 ? 1.0 : -1.0;
  return 1.0;
}

// Orthogonal k x k rotation Q of a group's M_G-orthonormal modes Z (n_G x k). Member i is the
// direction, within what earlier members left, of largest coupling to the next test function whose
// coupling there is not negligible, with that coupling positive; so a pair couples one member to x
// only and the other to y only whenever the symmetry allows it. MT = M_G T (n_G x t), bound = |T_j|_M.
Eigen::MatrixXd group_rotation(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& MT, const Eigen::VectorXd& bound) {
  const Eigen::Index k = Z.cols();
  const Eigen::MatrixXd coupling = Z.transpose() * MT;
  Eigen::MatrixXd remaining = Eigen::MatrixXd::Identity(k, k);
  Eigen::MatrixXd Q(k, k);
  Eigen::Index filled = 0;
  for (Eigen::Index j = 0; j < MT.cols() && remaining.cols() > 0; ++j) {
    const Eigen::VectorXd v = remaining.transpose() * coupling.col(j);
    const double size = v.norm();
    if (size <= kNegligibleCoupling * bound(j)) continue;
    Q.col(filled++) = remaining * v / size;
    remaining = complement_of(remaining, v);
  }
  for (Eigen::Index c = 0; c < remaining.cols(); ++c)
    Q.col(filled++) = sign_of_largest(Z * remaining.col(c)) * remaining.col(c);
  return Q;
}

// Frame of the axis: unit direction d and in-plane reference e1 (body x, or body y when x is along
// the axis), so that for m = 1 the cos/sin partners are the x/y ones.
struct AxisFrame {
  Eigen::Vector3d d, e1, e2;
};

AxisFrame axis_frame(const RevolutionAxis& axis) {
  if (!(axis.direction.norm() > 0.0)) throw std::invalid_argument("classify_azimuthal: zero axis direction");
  AxisFrame frame;
  frame.d = axis.direction.normalized();
  frame.e1 = lateral_axis(frame.d);
  frame.e2 = frame.d.cross(frame.e1);
  return frame;
}

// Sign changes of a radial profile, ignoring entries below 10% of its peak (noise at nodal circles).
int nodal_circles(const Eigen::VectorXd& profile) {
  const double peak = profile.cwiseAbs().maxCoeff();
  int changes = 0;
  double previous = 0.0;
  for (Eigen::Index k = 0; k < profile.size(); ++k) {
    if (std::abs(profile(k)) < 0.1 * peak) continue;
    if (previous != 0.0 && (profile(k) > 0.0) != (previous > 0.0)) ++changes;
    previous = profile(k);
  }
  return changes;
}

}  // namespace

std::string SloshModeSummary::full_report() const {
  std::ostringstream out;
  out << "Sloshing modes: " << modes << " modes by " << method_name(method_used) << " (" << degenerate_groups
      << " degenerate groups)\n"
      << "  dofs " << dofs << ", free-surface dofs " << surface_dofs << ", shift sigma " << shift << " 1/m\n";
  if (method_used == SloshModeOptions::Method::shift_invert)
    out << "  block Krylov: " << block_steps << " solves of " << block_size << " vectors, operator applications "
        << operator_applications << "\n";
  out << "  max relative residual " << max_relative_residual << ", max orthonormality error "
      << max_orthonormality_error << "\n"
      << "  time: factorisation " << factor_seconds << " s, eigensolve " << eigen_seconds << " s, post-processing "
      << post_seconds << " s, total " << total_seconds << " s\n";
  return out.str();
}

Eigen::SparseMatrix<double> surface_block(const Eigen::SparseMatrix<double>& B, const Eigen::VectorXi& surface_nodes) {
  const Eigen::Index n = B.rows();
  Eigen::VectorXi local = Eigen::VectorXi::Constant(n, -1);
  for (Eigen::Index i = 0; i < surface_nodes.size(); ++i) {
    const int v = surface_nodes(i);
    if (v < 0 || v >= n || local(v) >= 0)
      throw std::invalid_argument("surface_block: surface node indices must be distinct and in [0, #N)");
    local(v) = int(i);
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (int c = 0; c < B.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, c); it; ++it) {
      if (it.value() == 0.0) continue;
      const int row = local(int(it.row())), col = local(int(it.col()));
      if (row < 0 || col < 0) throw std::invalid_argument("surface_block: B has entries off the free-surface nodes");
      entries.emplace_back(row, col, it.value());
    }
  Eigen::SparseMatrix<double> M_G(surface_nodes.size(), surface_nodes.size());
  M_G.setFromTriplets(entries.begin(), entries.end());
  return M_G;
}

AzimuthalClassification classify_azimuthal(const Eigen::MatrixXd& zeta, const Eigen::MatrixXd& surface_positions,
                                           const Eigen::SparseMatrix<double>& M_G, const RevolutionAxis& axis,
                                           int max_m) {
  const Eigen::Index n_G = zeta.rows(), N = zeta.cols();
  if (surface_positions.rows() != n_G || surface_positions.cols() != 3 || M_G.rows() != n_G || M_G.cols() != n_G ||
      max_m < 0)
    throw std::invalid_argument("classify_azimuthal: zeta n_G x N, positions n_G x 3, M_G n_G x n_G, max_m >= 0");
  const AxisFrame frame = axis_frame(axis);
  Eigen::VectorXd radius(n_G), angle(n_G);
  for (Eigen::Index i = 0; i < n_G; ++i) {
    const Eigen::Vector3d x = surface_positions.row(i).transpose() - axis.origin;
    const double a = x.dot(frame.e1), b = x.dot(frame.e2);
    radius(i) = std::hypot(a, b);
    angle(i) = std::atan2(b, a);
  }
  // Radial hats about two node spacings wide: fine enough for the radial profiles the mesh
  // resolves, coarse enough that every hat sees several nodes.
  const double area = M_G.sum();
  const double spacing = std::sqrt(area / double(n_G));
  const double outer = radius.maxCoeff();
  const int intervals = std::clamp(int(std::lround(outer / (2.0 * spacing))), 2, 32);
  Eigen::VectorXi hat(n_G);
  Eigen::VectorXd upper_weight(n_G);
  for (Eigen::Index i = 0; i < n_G; ++i) {
    const double t = outer > 0.0 ? radius(i) / outer * intervals : 0.0;
    hat(i) = std::min(int(std::floor(t)), intervals - 1);
    upper_weight(i) = t - hat(i);
  }

  const Eigen::MatrixXd mass_zeta = M_G * zeta;
  const Eigen::VectorXd energy = (zeta.array() * mass_zeta.array()).colwise().sum().transpose();
  AzimuthalClassification result;
  result.m = Eigen::VectorXi::Zero(N);
  result.fraction = Eigen::VectorXd::Constant(N, -1.0);
  result.radial_index = Eigen::VectorXi::Zero(N);
  for (int m = 0; m <= max_m; ++m) {
    // For m >= 1 the hat at r = 0 is left out: such modes vanish on the axis.
    const int first = m == 0 ? 0 : 1;
    const int hats = intervals + 1 - first;
    const int functions = m == 0 ? hats : 2 * hats;
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index i = 0; i < n_G; ++i) {
      const double c = std::cos(m * angle(i)), s = std::sin(m * angle(i));
      const double weights[2] = {1.0 - upper_weight(i), upper_weight(i)};
      for (int side = 0; side < 2; ++side) {
        const int column = hat(i) + side - first;
        if (column < 0) continue;
        entries.emplace_back(int(i), column, weights[side] * c);
        if (m > 0) entries.emplace_back(int(i), hats + column, weights[side] * s);
      }
    }
    Eigen::SparseMatrix<double> Phi(n_G, functions);
    Phi.setFromTriplets(entries.begin(), entries.end());
    const Eigen::MatrixXd gram = Eigen::MatrixXd(Phi.transpose() * (M_G * Phi));
    const Eigen::MatrixXd load = Phi.transpose() * mass_zeta;
    // Pseudo-inverse: hats with no or few nodes (annular surfaces, high m near the axis) are
    // rank-deficient directions, not information.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
    const Eigen::VectorXd& d = eigen.eigenvalues();
    Eigen::VectorXd inverse = Eigen::VectorXd::Zero(functions);
    for (int f = 0; f < functions; ++f)
      if (d(f) > 1e-12 * d.maxCoeff()) inverse(f) = 1.0 / d(f);
    const Eigen::MatrixXd coefficients =
        eigen.eigenvectors() * inverse.asDiagonal() * (eigen.eigenvectors().transpose() * load);
    for (Eigen::Index n = 0; n < N; ++n) {
      const double fraction = load.col(n).dot(coefficients.col(n)) / energy(n);
      if (!(fraction > result.fraction(n))) continue;
      result.m(n) = m;
      result.fraction(n) = fraction;
      if (m == 0) {
        result.radial_index(n) = nodal_circles(coefficients.col(n));
        continue;
      }
      // The cos and sin profiles of one mode are proportional; combine them along their principal direction.
      const Eigen::VectorXd c = coefficients.col(n).head(hats), s = coefficients.col(n).tail(hats);
      Eigen::Matrix2d second;
      second << c.dot(c), c.dot(s), c.dot(s), s.dot(s);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal(second);
      const Eigen::Vector2d u = principal.eigenvectors().col(1);
      result.radial_index(n) = nodal_circles(u(0) * c + u(1) * s);
    }
  }
  result.fraction = result.fraction.cwiseMax(0.0).cwiseMin(1.0);
  return result;
}

namespace {

// Gauge, grouping, alignment within groups, classification and the residual checks of the raw
// eigenpairs; fills the summary's sizes and timings.
SloshModes finish_modes(RawModes raw, const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                        const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& nodes, const SparseMatrix& M_G,
                        const SloshModeOptions& options, SloshModeSummary& summary, Clock::time_point start,
                        SloshModeSummary* summary_out) {
  const Eigen::Index n = A.rows();
  const Eigen::Index n_G = surface_nodes.size();
  const Eigen::VectorXd mass_one = M_G * Eigen::VectorXd::Ones(n_G);
  const double area = mass_one.sum();
  const Clock::time_point stage = Clock::now();
  // Gauge (`jauge-psi`): zero mean on Gamma0; the trace of the gauged potential is zeta.
  raw.potential -=
      Eigen::VectorXd::Ones(n) * ((mass_one.transpose() * surface_rows(raw.potential, surface_nodes)) / area);
  raw.zeta = surface_rows(raw.potential, surface_nodes);
  Eigen::MatrixXd surface_positions(n_G, 3);
  for (Eigen::Index i = 0; i < n_G; ++i) surface_positions.row(i) = nodes.row(surface_nodes(i));

  std::optional<AzimuthalClassification> azimuthal;
  if (options.axisymmetric)
    azimuthal = classify_azimuthal(raw.zeta, surface_positions, M_G, *options.axisymmetric, options.max_azimuthal);
  const Eigen::VectorXi raw_group = degenerate_groups(raw.lambda, azimuthal ? &*azimuthal : nullptr, options);
  Eigen::Index N = std::min<Eigen::Index>(options.count, raw.lambda.size());
  while (N < raw.lambda.size() && raw_group(N) == raw_group(N - 1)) ++N;

  SloshModes modes;
  modes.lambda = raw.lambda.head(N);
  modes.zeta = raw.zeta.leftCols(N);
  modes.potential = raw.potential.leftCols(N);
  modes.group = raw_group.head(N);

  const Eigen::RowVector3d centroid = (mass_one.transpose() * surface_positions) / area;
  const double length = std::sqrt(area);
  const Eigen::MatrixXd centred = (surface_positions.rowwise() - centroid) / length;
  const Eigen::MatrixXd monomials = monomial_functions(centred);
  const Eigen::MatrixXd mass_monomials = M_G * monomials;
  const Eigen::VectorXd monomial_bound =
      (monomials.array() * mass_monomials.array()).colwise().sum().sqrt().transpose();
  const AxisFrame frame = options.axisymmetric ? axis_frame(*options.axisymmetric) : AxisFrame{};
  for (Eigen::Index begin = 0; begin < N;) {
    Eigen::Index end = begin + 1;
    while (end < N && modes.group(end) == modes.group(begin)) ++end;
    const Eigen::Index k = end - begin;
    summary.degenerate_groups += k > 1 ? 1 : 0;
    Eigen::MatrixXd mass_tests = mass_monomials;
    Eigen::VectorXd bound = monomial_bound;
    // Partners of m >= 2 do not couple to X, Y, Z and hardly to the low monomials, which a slightly
    // asymmetric mesh turns into noise; r^m cos(m phi), r^m sin(m phi) right after X, Y, Z pick
    // the canonical pair instead.
    if (azimuthal && azimuthal->m(begin) >= 2) {
      const int m = azimuthal->m(begin);
      Eigen::MatrixXd harmonic(n_G, 2);
      for (Eigen::Index i = 0; i < n_G; ++i) {
        const Eigen::Vector3d x = (surface_positions.row(i).transpose() - options.axisymmetric->origin) / length;
        const double a = x.dot(frame.e1), b = x.dot(frame.e2), r = std::hypot(a, b), phi = std::atan2(b, a);
        harmonic(i, 0) = std::pow(r, m) * std::cos(m * phi);
        harmonic(i, 1) = std::pow(r, m) * std::sin(m * phi);
      }
      const Eigen::MatrixXd mass_harmonic = M_G * harmonic;
      const Eigen::Index rest = mass_monomials.cols() - 3;
      mass_tests.resize(n_G, 2 + mass_monomials.cols());
      mass_tests << mass_monomials.leftCols(3), mass_harmonic, mass_monomials.rightCols(rest);
      bound.resize(2 + monomial_bound.size());
      bound << monomial_bound.head(3), (harmonic.array() * mass_harmonic.array()).colwise().sum().sqrt().transpose(),
          monomial_bound.tail(rest);
    }
    const Eigen::MatrixXd Q = group_rotation(modes.zeta.middleCols(begin, k), mass_tests, bound);
    modes.zeta.middleCols(begin, k) = (modes.zeta.middleCols(begin, k) * Q).eval();
    modes.potential.middleCols(begin, k) = (modes.potential.middleCols(begin, k) * Q).eval();
    // Rayleigh quotients of the rotated members: exact for an exactly degenerate group, the
    // Q-weighted mean of the split eigenvalues otherwise.
    modes.lambda.segment(begin, k) = (Q.array().square().matrix().transpose() * modes.lambda.segment(begin, k)).eval();
    begin = end;
  }
  if (options.axisymmetric)
    modes.azimuthal =
        classify_azimuthal(modes.zeta, surface_positions, M_G, *options.axisymmetric, options.max_azimuthal);

  const Eigen::MatrixXd AU = A * modes.potential;
  const Eigen::MatrixXd BU = B * modes.potential;
  for (Eigen::Index j = 0; j < N; ++j)
    summary.max_relative_residual =
        std::max(summary.max_relative_residual,
                 (AU.col(j) - modes.lambda(j) * BU.col(j)).norm() / (modes.lambda(j) * BU.col(j).norm()));
  summary.max_orthonormality_error =
      (modes.zeta.transpose() * (M_G * modes.zeta) - Eigen::MatrixXd::Identity(N, N)).cwiseAbs().maxCoeff();
  summary.modes = int(N);
  summary.post_seconds = seconds_since(stage);
  summary.total_seconds = seconds_since(start);
  if (summary_out != nullptr) *summary_out = summary;
  return modes;
}

// Both public entry points: `pinned` selects the sigma = 0 route through the caller's factor.
SloshModes solve_modes(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                       const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& nodes,
                       const SloshModeOptions& options, SloshModeSummary* summary_out, const Eigen::MatrixXd* S,
                       const PinnedStiffnessFactor* pinned) {
  const Clock::time_point start = Clock::now();
  const Eigen::Index n = A.rows();
  const Eigen::Index n_G = surface_nodes.size();
  if (A.cols() != n || B.rows() != n || B.cols() != n || nodes.rows() != n || nodes.cols() != 3)
    throw std::invalid_argument("solve_sloshing_modes: A, B must be #N x #N and nodes #N x 3");
  if (n_G < 3 || options.count < 1 || options.count > n_G - 2)
    throw std::invalid_argument("solve_sloshing_modes: need 1 <= count <= n_G - 2");
  if (!(options.shift <= 0.0)) throw std::invalid_argument("solve_sloshing_modes: the shift must be negative (or 0)");
  if (S != nullptr && (S->rows() != n_G || S->cols() != n_G))
    throw std::invalid_argument("solve_sloshing_modes: S must be n_G x n_G");

  SloshModeSummary summary;
  summary.dofs = int(n);
  summary.surface_dofs = int(n_G);
  const SparseMatrix M_G = surface_block(B, surface_nodes);
  const Eigen::VectorXd mass_one = M_G * Eigen::VectorXd::Ones(n_G);
  const double area = mass_one.sum();
  if (!(area > 0.0)) throw std::invalid_argument("solve_sloshing_modes: free-surface mass has no positive area");
  // |sigma| of the order of the lowest eigenvalues (~ pi / diameter) keeps the Krylov convergence fast
  // while A - sigma B stays well conditioned.
  const double sigma = pinned != nullptr ? 0.0 : options.shift < 0.0 ? options.shift : -1.0 / std::sqrt(area);
  summary.shift = sigma;
  const SloshModeOptions::Method method = pinned != nullptr ? SloshModeOptions::Method::shift_invert
                                          : options.method != SloshModeOptions::Method::automatic ? options.method
                                          : n_G <= options.dense_limit ? SloshModeOptions::Method::dense_schur
                                                                       : SloshModeOptions::Method::shift_invert;
  summary.method_used = method;
  const bool dense = method == SloshModeOptions::Method::dense_schur;
  const int wanted = int(std::min<Eigen::Index>(options.count + kExtraModes, n_G - 2));

  Clock::time_point stage = Clock::now();
  RawModes raw;
  if (pinned != nullptr) {
    if (pinned->factor().size() != n) throw std::invalid_argument("solve_sloshing_modes: factor is not #N x #N");
    const PinnedOperator op(*pinned, surface_nodes, mass_one);
    raw = shift_invert_modes(op, true, A, M_G, surface_nodes, sigma, wanted, options, summary);
    summary.eigen_seconds = seconds_since(stage);
    return finish_modes(std::move(raw), A, B, surface_nodes, nodes, M_G, options, summary, start, summary_out);
  }
  const SparseMatrix K = A - sigma * B;
  const ShiftedOperator op(K, surface_nodes, dense && S == nullptr);
  summary.factor_seconds = seconds_since(stage);

  stage = Clock::now();
  if (dense) {
    Eigen::MatrixXd own_schur;
    if (S == nullptr) own_schur = op.shifted_schur() + sigma * Eigen::MatrixXd(M_G);
    raw = dense_schur_modes(op, S != nullptr ? *S : own_schur, M_G, sigma, wanted);
  } else {
    raw = shift_invert_modes(op, false, A, M_G, surface_nodes, sigma, wanted, options, summary);
  }
  summary.eigen_seconds = seconds_since(stage);
  return finish_modes(std::move(raw), A, B, surface_nodes, nodes, M_G, options, summary, start, summary_out);
}

}  // namespace

SloshModes solve_sloshing_modes(const Eigen::SparseMatrix<double>& A, const Eigen::SparseMatrix<double>& B,
                                const Eigen::VectorXi& surface_nodes, const Eigen::MatrixXd& nodes,
                                const SloshModeOptions& options, SloshModeSummary* summary,
                                const Eigen::MatrixXd* S) {
  return solve_modes(A, B, surface_nodes, nodes, options, summary, S, nullptr);
}

SloshModes solve_sloshing_modes(const PinnedStiffnessFactor& factor, const Eigen::SparseMatrix<double>& A,
                                const Eigen::SparseMatrix<double>& B, const Eigen::VectorXi& surface_nodes,
                                const Eigen::MatrixXd& nodes, const SloshModeOptions& options,
                                SloshModeSummary* summary) {
  return solve_modes(A, B, surface_nodes, nodes, options, summary, nullptr, &factor);
}

ModalQuantities modal_quantities(const SloshModes& modes, const Eigen::MatrixXd& surface_positions,
                                 const Eigen::SparseMatrix<double>& M_G, double rho, double g) {
  const Eigen::Index n_G = modes.zeta.rows();
  if (surface_positions.rows() != n_G || surface_positions.cols() != 3 || M_G.rows() != n_G || M_G.cols() != n_G)
    throw std::invalid_argument("modal_quantities: positions n_G x 3 and M_G n_G x n_G expected");
  if (!(rho > 0.0) || !(g > 0.0)) throw std::invalid_argument("modal_quantities: rho and g must be positive");
  ModalQuantities q;
  const Eigen::VectorXd mass_one = M_G * Eigen::VectorXd::Ones(n_G);
  q.surface_area = mass_one.sum();
  // Exact for P1/P2: the coordinates are in the discrete space, so M_G 1 integrates them exactly.
  q.surface_centroid = (surface_positions.transpose() * mass_one) / q.surface_area;
  const Eigen::MatrixXd alpha = surface_positions.rowwise() - q.surface_centroid.transpose();
  q.lambda = modes.lambda;
  q.omega = (g * q.lambda.array()).sqrt().matrix();
  q.frequency_hz = q.omega / (2.0 * std::numbers::pi);
  q.modal_mass = (rho / q.lambda.array()).matrix();
  q.modal_stiffness = Eigen::VectorXd::Constant(q.lambda.size(), rho * g);
  q.coupling = rho * modes.zeta.transpose() * (M_G * alpha);
  q.slosh_mass = (q.coupling.array().square().colwise() / q.modal_mass.array()).matrix();
  return q;
}

}  // namespace sloshfem
