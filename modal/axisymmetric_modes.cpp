#include "modal/axisymmetric_modes.hpp"

#include <Eigen/SparseCholesky>
#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <vector>

#include "fem/errors.hpp"
#include "fem/meridian_fe.hpp"

namespace sloshfem {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// P (n x #N) selecting the rows `keep`.
SparseMatrix selection(const Eigen::VectorXi& keep, Eigen::Index n_all) {
  std::vector<Eigen::Triplet<double>> t;
  for (Eigen::Index k = 0; k < keep.size(); ++k) t.emplace_back(int(k), keep[k], 1.0);
  SparseMatrix P(keep.size(), n_all);
  P.setFromTriplets(t.begin(), t.end());
  return P;
}

// Spectra operator y = (S_m - sigma M_G)^{-1} x on Gamma0: one solve of the shifted meridian
// system with the load on the surface unknowns, then its trace (as in modal/sloshing_modes.cpp).
class MeridianShiftInvert {
 public:
  using Scalar = double;
  MeridianShiftInvert(const Eigen::SimplicialLDLT<SparseMatrix>& K, const Eigen::VectorXi& surface, Eigen::Index n)
      : K_(K), surface_(surface), n_(n) {}
  Eigen::Index rows() const { return surface_.size(); }
  Eigen::Index cols() const { return surface_.size(); }
  void set_shift(double) {}
  void perform_op(const double* x_in, double* y_out) const {
    Eigen::VectorXd load = Eigen::VectorXd::Zero(n_);
    for (Eigen::Index k = 0; k < surface_.size(); ++k) load[surface_[k]] = x_in[k];
    const Eigen::VectorXd y = K_.solve(load);
    for (Eigen::Index k = 0; k < surface_.size(); ++k) y_out[k] = y[surface_[k]];
    ++applications;
  }
  mutable int applications = 0;

 private:
  const Eigen::SimplicialLDLT<SparseMatrix>& K_;
  const Eigen::VectorXi& surface_;
  Eigen::Index n_;
};

struct AzimuthalSolve {
  Eigen::VectorXd lambda;
  Eigen::MatrixXd u;  // #N x k
  double residual = 0.0;
  int applications = 0;
};

// Lowest `wanted` nonconstant modes of azimuthal number m.
AzimuthalSolve solve_azimuthal(const MeridianMesh& mesh, const SparseMatrix& B_all, int m, int wanted,
                               const MeridianModeOptions& options) {
  const Eigen::VectorXi free = meridian_free_nodes(mesh, m);
  const SparseMatrix P = selection(free, mesh.nodes.rows());
  const SparseMatrix A = P * meridian_stiffness(mesh, m) * P.transpose();
  const SparseMatrix B = P * B_all * P.transpose();
  std::vector<char> is_surface(mesh.nodes.rows(), 0);
  for (Eigen::Index k = 0; k < mesh.surface_nodes.size(); ++k) is_surface[mesh.surface_nodes[k]] = 1;
  std::vector<int> surface_list;
  for (Eigen::Index k = 0; k < free.size(); ++k)
    if (is_surface[free[k]]) surface_list.push_back(int(k));
  const Eigen::VectorXi surface = Eigen::Map<Eigen::VectorXi>(surface_list.data(), Eigen::Index(surface_list.size()));
  const Eigen::Index nG = surface.size();
  const SparseMatrix PG = selection(surface, free.size());
  const SparseMatrix M_G = PG * B * PG.transpose();

  const double radius = mesh.nodes(mesh.surface_nodes[mesh.surface_nodes.size() - 1], 0);
  const double sigma = -1.0 / radius;
  Eigen::SimplicialLDLT<SparseMatrix> K(A - sigma * B);
  if (K.info() != Eigen::Success)
    throw NumericalError("meridian modes: factorisation of the shifted system failed for m = " + std::to_string(m));
  const int constant = m == 0 ? 1 : 0;
  const Eigen::Index nev = std::min<Eigen::Index>(wanted + constant, nG - 2);
  if (nev < 1 + constant) throw NumericalError("meridian modes: too few free-surface nodes for m = " + std::to_string(m));
  const Eigen::Index ncv = std::min<Eigen::Index>(nG, std::max<Eigen::Index>(2 * nev + 1, nev + 20));
  MeridianShiftInvert op(K, surface, free.size());
  Spectra::SparseSymMatProd<double> mass(M_G);
  Spectra::SymGEigsShiftSolver<MeridianShiftInvert, Spectra::SparseSymMatProd<double>, Spectra::GEigsMode::ShiftInvert>
      solver(op, mass, nev, ncv, sigma);
  solver.init();
  solver.compute(Spectra::SortRule::LargestMagn, options.max_restarts, options.tolerance,
                 Spectra::SortRule::SmallestAlge);
  if (solver.info() != Spectra::CompInfo::Successful) {
    std::ostringstream message;
    message << "meridian modes: shift-invert Lanczos did not converge for m = " << m << " (" << nev << " modes)";
    throw NumericalError(message.str());
  }
  const Eigen::VectorXd values = solver.eigenvalues();
  const Eigen::MatrixXd Z = solver.eigenvectors();
  if (m == 0 && !(std::abs(values[0]) <= 1e-8 * std::abs(values[nev - 1])))
    throw NumericalError("meridian modes: the m = 0 problem has no zero eigenvalue (lowest " +
                         std::to_string(values[0]) + "): the stiffness kernel is not the constants");
  AzimuthalSolve out;
  out.applications = op.applications;
  const Eigen::Index k = nev - constant;
  out.lambda = values.segment(constant, k);
  out.u = Eigen::MatrixXd::Zero(mesh.nodes.rows(), k);
  for (Eigen::Index j = 0; j < k; ++j) {
    const Eigen::VectorXd zeta = Z.col(j + constant);
    Eigen::VectorXd load = Eigen::VectorXd::Zero(free.size());
    const Eigen::VectorXd mz = M_G * zeta;
    for (Eigen::Index s = 0; s < nG; ++s) load[surface[s]] = mz[s];
    // (A - sigma B) u = (lambda - sigma) B u, and B u only sees the trace zeta.
    const Eigen::VectorXd u = (out.lambda[j] - sigma) * K.solve(load);
    const Eigen::VectorXd Bu = B * u;
    out.residual = std::max(out.residual, (A * u - out.lambda[j] * Bu).norm() / (out.lambda[j] * Bu.norm()));
    out.u(free, j) = u;
  }
  return out;
}

struct Candidate {
  double lambda;
  int m, radial;
  Eigen::VectorXd u;
};

}  // namespace

MeridianModes solve_meridian_modes(const MeridianMesh& mesh, const MeridianModeOptions& options) {
  if (!mesh.has_free_surface || mesh.surface_nodes.size() < 3)
    throw NumericalError("meridian modes: the section has no free surface");
  const SparseMatrix B = meridian_surface_mass(mesh);
  std::vector<Candidate> all;
  MeridianModes out;
  // count-th smallest 3-D eigenvalue among the candidates (infinite while fewer).
  auto threshold = [&] {
    std::vector<std::pair<double, int>> sorted;
    sorted.reserve(all.size());
    for (const Candidate& c : all) sorted.emplace_back(c.lambda, c.m == 0 ? 1 : 2);
    std::sort(sorted.begin(), sorted.end());
    int total = 0;
    for (const auto& [l, w] : sorted)
      if ((total += w) >= options.count) return l;
    return std::numeric_limits<double>::infinity();
  };
  for (int m = 0; m <= options.max_m; ++m) {
    const int wanted = m == 0 ? options.count : (options.count + 1) / 2;
    const AzimuthalSolve s = solve_azimuthal(mesh, B, m, wanted, options);
    out.max_relative_residual = std::max(out.max_relative_residual, s.residual);
    out.operator_applications += s.applications;
    const double limit = threshold();
    if (m > 0 && s.lambda[0] > limit) break;
    for (Eigen::Index k = 0; k < s.lambda.size(); ++k) all.push_back({s.lambda[k], m, int(k), s.u.col(k)});
    if (m == options.max_m)
      throw NumericalError("meridian modes: azimuthal numbers up to " + std::to_string(m) + " do not give " +
                           std::to_string(options.count) + " modes");
  }
  std::sort(all.begin(), all.end(),
            [](const Candidate& a, const Candidate& b) { return a.lambda != b.lambda ? a.lambda < b.lambda : a.m < b.m; });
  int total = 0;
  std::size_t keep = 0;
  while (keep < all.size() && total < options.count) total += all[keep++].m == 0 ? 1 : 2;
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
  return out;
}

int three_d_mode_count(const MeridianModes& modes) {
  int n = 0;
  for (Eigen::Index k = 0; k < modes.m.size(); ++k) n += modes.m[k] == 0 ? 1 : 2;
  return n;
}

Eigen::VectorXd meridian_error_estimate(const MeridianModes& fine, const MeridianModes& coarse,
                                        const MeridianModes* coarsest) {
  auto find = [](const MeridianModes& modes, int m, int radial) -> double {
    for (Eigen::Index k = 0; k < modes.m.size(); ++k)
      if (modes.m[k] == m && modes.radial_index[k] == radial) return modes.lambda[k];
    return std::numeric_limits<double>::quiet_NaN();
  };
  Eigen::VectorXd estimate(fine.lambda.size());
  for (Eigen::Index k = 0; k < fine.lambda.size(); ++k) {
    const double l1 = fine.lambda[k], l2 = find(coarse, fine.m[k], fine.radial_index[k]);
    double p = 4.0;
    if (coarsest) {
      const double l4 = find(*coarsest, fine.m[k], fine.radial_index[k]);
      const double ratio = std::abs(l4 - l2) / std::abs(l2 - l1);
      // [3, 4], not [2, 4]: the coarsest mesh may not be asymptotic yet for a higher mode, and an
      // order observed at 2 there made the estimate 3.2 times the true error (m = 4 on the bundled
      // cylinder). With 3 as the floor the estimate stays within 15/7 above and 7/3 below the
      // error for any true order between 2 and 4.
      if (std::isfinite(ratio) && ratio > 0) p = std::clamp(std::log2(ratio), 3.0, 4.0);
    }
    estimate[k] = std::abs(l1 - l2) / ((std::pow(2.0, p) - 1.0) * l1);
  }
  return estimate;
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
