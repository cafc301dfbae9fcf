#include "modal/axisymmetric_modes.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <numbers>
#include <sstream>
#include <thread>
#include <vector>

#include "fem/cholmod_factor.hpp"
#include "fem/errors.hpp"
#include "fem/meridian_fe.hpp"
#include "modal/lowest_eigenpairs.hpp"

namespace sloshfem {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The two parts of a_m and the surface mass on one nonzero pattern, the element pattern (explicit
// zeros where only another has an entry), so that every restriction of them shares one pattern too.
struct SharedPattern {
  SparseMatrix gradient, azimuthal, mass;
};

SharedPattern shared_pattern(const MeridianStiffnessParts& parts, const SparseMatrix& B) {
  // The stiffness parts come on one pattern, the element pattern, which holds the surface mass's
  // (a free-surface edge lies in one triangle): B's values are scattered onto it.
  const SparseMatrix& P = parts.gradient;
  const Eigen::Index nnz = P.nonZeros();
  const auto same = [&](const SparseMatrix& A) {
    return A.isCompressed() && A.rows() == P.rows() && A.nonZeros() == nnz &&
           std::equal(P.outerIndexPtr(), P.outerIndexPtr() + P.outerSize() + 1, A.outerIndexPtr()) &&
           std::equal(P.innerIndexPtr(), P.innerIndexPtr() + nnz, A.innerIndexPtr());
  };
  if (!P.isCompressed() || !same(parts.azimuthal) || B.rows() != P.rows())
    throw NumericalError("meridian modes: the stiffness parts do not share a pattern");
  SharedPattern s{P, parts.azimuthal, P};
  std::fill(s.mass.valuePtr(), s.mass.valuePtr() + nnz, 0.0);
  const int* outer = P.outerIndexPtr();
  const int* inner = P.innerIndexPtr();
  for (Eigen::Index j = 0; j < B.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(B, j); it; ++it) {
      const int* at = std::lower_bound(inner + outer[j], inner + outer[j + 1], int(it.row()));
      if (at == inner + outer[j + 1] || *at != it.row())
        throw NumericalError("meridian modes: the surface mass has an entry outside the element pattern");
      s.mass.valuePtr()[at - inner] += it.value();
    }
  return s;
}

// The rows and columns of the nodes order[0..n-1] of the three matrices of `full`, renumbered in
// that order (index[node]: its position, -1 for the nodes left out), built column by column on the
// shared pattern (no triplets: the restriction was a tenth of a baffled tank's run).
void restrict_shared(const SharedPattern& full, const std::vector<int>& order, const std::vector<int>& index,
                     SparseMatrix& gradient, SparseMatrix& azimuthal, SparseMatrix& mass) {
  const Eigen::Index n = Eigen::Index(order.size());
  const SparseMatrix& P = full.gradient;
  std::vector<int> outer(std::size_t(n) + 1, 0);
  std::vector<std::pair<int, int>> entries;  // (new row, position in the full value arrays)
  entries.reserve(std::size_t(P.nonZeros()));
  for (Eigen::Index j = 0; j < n; ++j) {
    const int c = order[std::size_t(j)];
    const std::size_t first = entries.size();
    for (int k = P.outerIndexPtr()[c]; k < P.outerIndexPtr()[c + 1]; ++k)
      if (index[std::size_t(P.innerIndexPtr()[k])] >= 0) entries.emplace_back(index[std::size_t(P.innerIndexPtr()[k])], k);
    std::sort(entries.begin() + std::ptrdiff_t(first), entries.end());
    outer[std::size_t(j) + 1] = int(entries.size());
  }
  for (auto [R, F] : {std::pair{&gradient, &full.gradient}, std::pair{&azimuthal, &full.azimuthal}, std::pair{&mass, &full.mass}}) {
    R->resize(n, n);
    R->resizeNonZeros(Eigen::Index(entries.size()));
    std::copy(outer.begin(), outer.end(), R->outerIndexPtr());
    for (std::size_t e = 0; e < entries.size(); ++e) {
      R->innerIndexPtr()[e] = entries[e].first;
      R->valuePtr()[e] = F->valuePtr()[entries[e].second];
    }
  }
}

struct AzimuthalSolve {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd u;  // #N x k
  Eigen::MatrixXd unshifted;  // #N x l: a_m^-1 of the unshifted loads (empty: none asked for)
  double residual = 0.0;
  int applications = 0;
};

// The unknowns of m = 0 (every node) or of m >= 1 (off the axis), interior ones first and the
// free-surface ones last, with the restricted parts of a_m and the surface mass: the same for
// every m of the class, so built once. The three matrices share one nonzero pattern (explicit
// zeros where only another has an entry), so the shifted operators of every m of the class have
// it too: the factor's ordering and symbolic analysis are done for the first m and reused.
struct AzimuthalSystem {
  std::vector<int> order;  // node of each unknown
  Eigen::Index surface = 0;
  SparseMatrix gradient, azimuthal, mass;
};

// The factors of one worker: of the last m solved of each class (m = 0, m >= 1), refactorised for
// the next m of its class.
struct FactorSlots {
  std::unique_ptr<CholmodFactor> axisymmetric, lateral;
  std::unique_ptr<CholmodFactor>& of(int m) { return m == 0 ? axisymmetric : lateral; }
};

// Runs first() here and second() on a thread of its own when `parallel`, else one after the
// other; rethrows the first one's exception, else the second one's.
void run_pair(bool parallel, const std::function<void()>& first, const std::function<void()>& second) {
  if (!parallel) {
    first();
    second();
    return;
  }
  std::exception_ptr failure;
  std::thread other([&] {
    try {
      second();
    } catch (...) {
      failure = std::current_exception();
    }
  });
  try {
    first();
  } catch (...) {
    other.join();
    throw;
  }
  other.join();
  if (failure) std::rethrow_exception(failure);
}

// A - sigma B for the parts of `s` at azimuthal number m, on the shared pattern.
SparseMatrix shifted_operator(const AzimuthalSystem& s, int m, double sigma) {
  SparseMatrix K = s.gradient;
  const Eigen::Index nnz = K.nonZeros();
  Eigen::Map<Eigen::VectorXd>(K.valuePtr(), nnz) =
      Eigen::Map<const Eigen::VectorXd>(s.gradient.valuePtr(), nnz) +
      double(m) * m * Eigen::Map<const Eigen::VectorXd>(s.azimuthal.valuePtr(), nnz) -
      sigma * Eigen::Map<const Eigen::VectorXd>(s.mass.valuePtr(), nnz);
  return K;
}

AzimuthalSystem azimuthal_system(const MeridianMesh& mesh, const SharedPattern& full, int m) {
  const Eigen::VectorXi free = meridian_free_nodes(mesh, m);
  std::vector<char> is_surface(mesh.nodes.rows(), 0);
  for (Eigen::Index k = 0; k < mesh.surface_nodes.size(); ++k) is_surface[mesh.surface_nodes[k]] = 1;
  AzimuthalSystem s;
  for (int pass = 0; pass < 2; ++pass)
    for (Eigen::Index k = 0; k < free.size(); ++k)
      if (is_surface[free[k]] == pass) s.order.push_back(free[k]);
  s.surface = Eigen::Index(std::count_if(s.order.begin(), s.order.end(), [&](int v) { return is_surface[v]; }));
  std::vector<int> index(mesh.nodes.rows(), -1);
  for (std::size_t k = 0; k < s.order.size(); ++k) index[s.order[k]] = int(k);
  restrict_shared(full, s.order, index, s.gradient, s.azimuthal, s.mass);
  return s;
}

// Lowest `wanted` nonconstant modes of azimuthal number m. The shifted operator A - sigma B
// (sigma < 0, so it is positive definite for m = 0 too) is factorised by CHOLMOD with the
// free-surface unknowns last; the trailing block of the factor is the Cholesky factor of the
// Schur complement S - sigma M_G on Gamma0, and the dense surface problem
// (S - sigma M_G) zeta = (lambda - sigma) M_G zeta gives every mode of the section at once (a
// few hundred surface unknowns: cheaper and more robust than Lanczos restarts). The potentials
// follow from one solve with all the surface loads.
// Solves a_m x = f (no shift) for the #N x l node loads f with the factor of K = a_m - sigma B:
// B lives on Gamma0 only (B x = E M_G x_G), so K x + sigma E M_G x_G = f gives, with y = K^-1 f and
// (K^-1)_GG = S^-1 (S = L_TT L_TT^T), (S + sigma M_G) x_G = S y_G and x = y - sigma K^-1 E M_G x_G.
// S + sigma M_G is the Schur complement of a_m on Gamma0, positive definite for m >= 1.
Eigen::MatrixXd solve_unshifted(const MeridianMesh& mesh, const AzimuthalSystem& system, const CholmodFactor& factor,
                                const Eigen::MatrixXd& L, const Eigen::MatrixXd& M_G, double sigma,
                                const Eigen::MatrixXd& loads, int m) {
  const Eigen::Index n = Eigen::Index(system.order.size()), nG = system.surface;
  Eigen::MatrixXd f(n, loads.cols());
  for (Eigen::Index i = 0; i < n; ++i) f.row(i) = loads.row(system.order[std::size_t(i)]);
  const Eigen::MatrixXd y = factor.solve(f);
  const Eigen::MatrixXd S = L * L.transpose();
  const Eigen::LLT<Eigen::MatrixXd> schur(S + sigma * M_G);
  if (schur.info() != Eigen::Success)
    throw NumericalError("meridian modes: the Schur complement of a_m on Gamma0 is not positive definite for m = " +
                         std::to_string(m));
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, loads.cols());
  g.bottomRows(nG) = M_G * schur.solve(S * y.bottomRows(nG));
  const Eigen::MatrixXd x = y - sigma * factor.solve(g);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(mesh.nodes.rows(), loads.cols());
  for (Eigen::Index i = 0; i < n; ++i) out.row(system.order[std::size_t(i)]) = x.row(i);
  return out;
}

// Potentials are computed for the leading shapes(lambda) of the `wanted` eigenvalues (every one
// when `shapes` is empty); out.lambda has them all.
AzimuthalSolve solve_azimuthal(const MeridianMesh& mesh, const AzimuthalSystem& system,
                               std::unique_ptr<CholmodFactor>& slot, int m, int wanted,
                               const std::function<Eigen::Index(const Eigen::VectorXd&)>& shapes,
                               const Eigen::MatrixXd& unshifted_loads = {}) {
  const std::vector<int>& order = system.order;
  const Eigen::Index n = Eigen::Index(order.size()), nG = system.surface;
  const int constant = m == 0 ? 1 : 0;
  if (nG < 3 + constant) throw NumericalError("meridian modes: too few free-surface nodes for m = " + std::to_string(m));
  const double radius = mesh.nodes(mesh.surface_nodes[mesh.surface_nodes.size() - 1], 0);
  const double sigma = -1.0 / radius;
  const SparseMatrix& B = system.mass;
  const SparseMatrix K = shifted_operator(system, m, sigma);
  if (slot)
    slot->refactorise(K);
  else
    slot = std::make_unique<CholmodFactor>(K, int(nG));
  const CholmodFactor& factor = *slot;
  const Eigen::MatrixXd L = factor.trailing_factor();
  const Eigen::MatrixXd M_G = Eigen::MatrixXd(B.bottomRightCorner(nG, nG));
  // M_G = C C^T and S = L L^T; the symmetric problem C^-1 S C^-T y = mu y, zeta = C^-T y
  // (M_G-orthonormal), with C^-1 S C^-T = W W^T, W = C^-1 L: one triangular solve and one
  // symmetric rank update (the lower triangle) instead of forming C^-1 and two full products.
  const Eigen::LLT<Eigen::MatrixXd> mass(M_G);
  if (mass.info() != Eigen::Success)
    throw NumericalError("meridian modes: the free-surface mass is not positive definite for m = " + std::to_string(m));
  Eigen::MatrixXd W = L;
  mass.matrixL().solveInPlace(W);
  Eigen::MatrixXd reduced = Eigen::MatrixXd::Zero(nG, nG);
  reduced.selfadjointView<Eigen::Lower>().rankUpdate(W);
  // Only the modes kept (for m = 0 after the constant, which the check below compares with the
  // highest of them).
  const Eigen::Index k = std::min<Eigen::Index>(wanted, nG - constant);
  const DenseEigenpairs dense = lowest_eigenpairs(reduced, k + constant);
  const Eigen::VectorXd values = dense.values.array() + sigma;
  if (m == 0 && !(std::abs(values[0]) <= 1e-8 * std::abs(values[k])))
    throw NumericalError("meridian modes: the m = 0 problem has no zero eigenvalue (lowest " +
                         std::to_string(values[0]) + "): the stiffness kernel is not the constants");
  AzimuthalSolve out;
  if (unshifted_loads.cols() > 0)
    out.unshifted = solve_unshifted(mesh, system, factor, L, M_G, sigma, unshifted_loads, m);
  out.lambda = values.segment(constant, k);
  out.applications = 1;
  const Eigen::Index ks = shapes ? std::clamp<Eigen::Index>(shapes(out.lambda), 0, k) : k;
  if (ks == 0) return out;
  const Eigen::VectorXd lambda = out.lambda.head(ks);
  // (A - sigma B) u = (lambda - sigma) B u, and B u only sees the trace zeta.
  Eigen::MatrixXd load = Eigen::MatrixXd::Zero(n, ks);
  load.bottomRows(nG) = M_G * (mass.matrixL().transpose().solve(dense.vectors.middleCols(constant, ks)));
  const Eigen::MatrixXd U = factor.solve(load) * (lambda.array() - sigma).matrix().asDiagonal();
  // A u = (A - sigma B) u + sigma B u, every mode in one sparse product with each matrix.
  const Eigen::MatrixXd BU = B * U;
  const Eigen::MatrixXd R = K * U + BU * (sigma - lambda.array()).matrix().asDiagonal();
  for (Eigen::Index j = 0; j < ks; ++j)
    out.residual = std::max(out.residual, R.col(j).norm() / (out.lambda[j] * BU.col(j).norm()));
  out.u = Eigen::MatrixXd::Zero(mesh.nodes.rows(), ks);
  for (Eigen::Index i = 0; i < n; ++i) out.u.row(order[std::size_t(i)]) = U.row(i);
  return out;
}

struct Candidate {
  double lambda;
  int m, radial;
  Eigen::VectorXd u;
};

// The lowest `count` 3-D modes among the candidates (a pair counting 2), ascending in lambda, into
// `out`.
void sorted_modes(const MeridianMesh& mesh, std::vector<Candidate>& all, int count, MeridianModes& out) {
  std::sort(all.begin(), all.end(),
            [](const Candidate& a, const Candidate& b) { return a.lambda != b.lambda ? a.lambda < b.lambda : a.m < b.m; });
  int total = 0;
  std::size_t keep = 0;
  while (keep < all.size() && total < count) total += all[keep++].m == 0 ? 1 : 2;
  out.lambda.resize(Eigen::Index(keep));
  out.m.resize(Eigen::Index(keep));
  out.radial_index.resize(Eigen::Index(keep));
  out.u.resize(mesh.nodes.rows(), Eigen::Index(keep));
  for (std::size_t k = 0; k < keep; ++k) {
    out.lambda[k] = all[k].lambda;
    out.m[k] = all[k].m;
    out.radial_index[k] = all[k].radial;
    out.u.col(k) = all[k].u;
  }
}

}  // namespace

MeridianModes solve_meridian_modes(const MeridianMesh& mesh, const MeridianModeOptions& options) {
  if (!mesh.has_free_surface || mesh.surface_nodes.size() < 3)
    throw NumericalError("meridian modes: the section has no free surface");
  const SharedPattern full = shared_pattern(meridian_stiffness_parts(mesh), meridian_surface_mass(mesh));
  const AzimuthalSystem axisymmetric = azimuthal_system(mesh, full, 0), lateral = azimuthal_system(mesh, full, 1);
  std::vector<Candidate> all;
  MeridianModes out;
  // count-th smallest 3-D eigenvalue among the candidates and the eigenvalues `more` of
  // azimuthal number m_more (infinite while fewer). It only decreases as candidates are added, so
  // an eigenvalue above it is never among the modes kept and needs no potential.
  auto threshold = [&](const Eigen::VectorXd& more = {}, int m_more = 0) {
    std::vector<std::pair<double, int>> sorted;
    sorted.reserve(all.size() + std::size_t(more.size()));
    for (const Candidate& c : all) sorted.emplace_back(c.lambda, c.m == 0 ? 1 : 2);
    for (const double l : more) sorted.emplace_back(l, m_more == 0 ? 1 : 2);
    std::sort(sorted.begin(), sorted.end());
    int total = 0;
    for (const auto& [l, w] : sorted)
      if ((total += w) >= options.count) return l;
    return std::numeric_limits<double>::infinity();
  };
  // Azimuthal numbers two at a time, one per worker: m + 1 is solved beside m, its potentials for
  // the eigenvalues below the threshold without m's candidates (a superset, trimmed below), and
  // dropped when m ends the search. The modes are those of the search one m at a time.
  FactorSlots slots[2];
  for (int m = 0; m <= options.max_m; m += 2) {
    AzimuthalSolve pair[2];
    const bool both = m + 1 <= options.max_m;
    auto solve = [&](int j) {
      const int mj = m + j;
      auto shapes = [&](const Eigen::VectorXd& lambda) {
        const double limit = threshold(lambda, mj);
        return Eigen::Index(std::count_if(lambda.begin(), lambda.end(), [&](double l) { return l <= limit; }));
      };
      pair[j] = solve_azimuthal(mesh, mj == 0 ? axisymmetric : lateral, slots[j].of(mj), mj,
                                mj == 0 ? options.count : (options.count + 1) / 2, shapes,
                                mj == 1 ? options.m1_loads : Eigen::MatrixXd());
    };
    run_pair(both && options.threads > 1, [&] { solve(0); }, [&] { if (both) solve(1); });
    for (int j = 0; j < (both ? 2 : 1); ++j) {
      const int mj = m + j;
      const AzimuthalSolve& s = pair[j];
      if (mj == 1) out.m1_solutions = s.unshifted;
      out.max_relative_residual = std::max(out.max_relative_residual, s.residual);
      out.operator_applications += s.applications;
      if (mj > 0 && s.lambda[0] > threshold()) {
        sorted_modes(mesh, all, options.count, out);
        return out;
      }
      const double keep = threshold(s.lambda, mj);
      for (Eigen::Index k = 0; k < s.u.cols() && s.lambda[k] <= keep; ++k)
        all.push_back({s.lambda[k], mj, int(k), s.u.col(k)});
    }
  }
  throw NumericalError("meridian modes: azimuthal numbers up to " + std::to_string(options.max_m) +
                       " do not give " + std::to_string(options.count) + " modes");
}

MeridianModes solve_meridian_families(const MeridianMesh& mesh, const MeridianModes& like,
                                      const Eigen::MatrixXd& m1_loads, int threads) {
  if (!mesh.has_free_surface || mesh.surface_nodes.size() < 3)
    throw NumericalError("meridian modes: the section has no free surface");
  const SharedPattern full = shared_pattern(meridian_stiffness_parts(mesh), meridian_surface_mass(mesh));
  const AzimuthalSystem axisymmetric = azimuthal_system(mesh, full, 0), lateral = azimuthal_system(mesh, full, 1);
  const int max_m = like.m.size() ? like.m.maxCoeff() : -1;
  std::vector<int> wanted(std::size_t(max_m + 1), 0);
  for (Eigen::Index k = 0; k < like.m.size(); ++k)
    wanted[std::size_t(like.m[k])] = std::max(wanted[std::size_t(like.m[k])], like.radial_index[k] + 1);
  std::vector<int> numbers;
  for (int m = 0; m <= max_m; ++m)
    if (wanted[std::size_t(m)] > 0) numbers.push_back(m);
  // The azimuthal numbers dealt alternately to two workers, each with factors of its own.
  std::vector<AzimuthalSolve> solves(numbers.size());
  FactorSlots slots[2];
  auto worker = [&](std::size_t first) {
    for (std::size_t i = first; i < numbers.size(); i += 2) {
      const int m = numbers[i];
      solves[i] = solve_azimuthal(mesh, m == 0 ? axisymmetric : lateral, slots[first].of(m), m,
                                  wanted[std::size_t(m)], {}, m == 1 ? m1_loads : Eigen::MatrixXd());
    }
  };
  run_pair(threads > 1 && numbers.size() > 1, [&] { worker(0); }, [&] { worker(1); });
  MeridianModes out;
  out.lambda = Eigen::VectorXd::Constant(like.m.size(), std::numeric_limits<double>::quiet_NaN());
  out.m = like.m;
  out.radial_index = like.radial_index;
  out.u = Eigen::MatrixXd::Zero(mesh.nodes.rows(), like.m.size());
  for (std::size_t i = 0; i < numbers.size(); ++i) {
    const int m = numbers[i];
    const AzimuthalSolve& s = solves[i];
    if (m == 1) out.m1_solutions = s.unshifted;
    out.operator_applications += s.applications;
    for (Eigen::Index k = 0; k < like.m.size(); ++k)
      if (like.m[k] == m && like.radial_index[k] < s.lambda.size()) {
        out.lambda[k] = s.lambda[like.radial_index[k]];
        out.u.col(k) = s.u.col(like.radial_index[k]);
      }
  }
  return out;
}

int three_d_mode_count(const MeridianModes& modes) {
  int n = 0;
  for (Eigen::Index k = 0; k < modes.m.size(); ++k) n += modes.m[k] == 0 ? 1 : 2;
  return n;
}

MeridianModeExpansion expand_meridian_modes(const MeridianModes& modes, const MeridianMesh& mesh, double rho, double g) {
  const int N = three_d_mode_count(modes);
  MeridianModeExpansion e;
  e.meridian_index.resize(N);
  e.sine.resize(N);
  e.amplitude.resize(N);
  e.first_moment.resize(N);
  SloshModes& s = e.modes;
  s.lambda.resize(N);
  s.group.resize(N);
  AzimuthalClassification az;
  az.m.resize(N);
  az.fraction = Eigen::VectorXd::Ones(N);
  az.radial_index.resize(N);
  ModalQuantities& q = e.quantities;
  const Eigen::VectorXd one = Eigen::VectorXd::Ones(mesh.nodes.rows());
  q.surface_area = 2 * std::numbers::pi * meridian_surface_moment(mesh, one, 1);
  q.surface_centroid = mesh.frame.point(0.0, 0.0, mesh.surface_level);
  q.coupling = Eigen::MatrixX3d::Zero(N, 3);
  int n = 0;
  for (Eigen::Index k = 0; k < modes.lambda.size(); ++k) {
    const int m = modes.m[k];
    const double moment = meridian_surface_moment(mesh, modes.u.col(k), 2);
    for (int sine = 0; sine < (m == 0 ? 1 : 2); ++sine, ++n) {
      e.meridian_index[n] = int(k);
      e.sine[n] = sine;
      e.amplitude[n] = 1.0 / std::sqrt((m == 0 ? 2.0 : 1.0) * std::numbers::pi);
      e.first_moment[n] = moment;
      s.lambda[n] = modes.lambda[k];
      s.group[n] = int(k);
      az.m[n] = m;
      az.radial_index[n] = modes.radial_index[k];
      // rho int zeta alpha dA = rho c_1 pi int u r^2 dr along e1 (cos) or e2 (sin).
      if (m == 1)
        q.coupling.row(n) = rho * e.amplitude[n] * std::numbers::pi * moment *
                            (sine ? mesh.frame.e2 : mesh.frame.e1).transpose();
    }
  }
  s.azimuthal = az;
  q.lambda = s.lambda;
  q.omega = (g * s.lambda.array()).sqrt().matrix();
  q.frequency_hz = q.omega / (2 * std::numbers::pi);
  q.modal_mass = rho * s.lambda.cwiseInverse();
  q.modal_stiffness = Eigen::VectorXd::Constant(N, rho * g);
  q.slosh_mass.resize(N, 3);
  for (int j = 0; j < 3; ++j) q.slosh_mass.col(j) = q.coupling.col(j).array().square() / q.modal_mass.array();
  return e;
}

}  // namespace sloshfem
