#include "fem/neumann.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "fem/assembly.hpp"
#include "fem/errors.hpp"
#include "fem/ordering.hpp"

namespace sloshfem {

namespace {

const Eigen::SparseMatrix<double>& matching_stiffness(const Eigen::SparseMatrix<double>& A, const FeSpace& space) {
  if (A.rows() != space.nodes.rows())
    throw std::invalid_argument("NeumannSolver: stiffness has " + std::to_string(A.rows()) +
                                " rows, the space has " + std::to_string(space.nodes.rows()) + " nodes");
  return A;
}

// METIS on the P2 (or P3) graph took as long as the numeric factorisation (1.46 s CPU against 1.41 s,
// 75k-dof cylinder); on the vertex graph it takes 0.12 s, with 1 % more nonzeros in L and 14 %
// fewer flops. P1 has no smaller graph, so CHOLMOD keeps its own choice there.
PinnedStiffnessFactor pinned_factor(const Eigen::SparseMatrix<double>& A, const FeSpace& space,
                                    PinnedStiffnessFactor::Ordering ordering) {
  if (ordering == PinnedStiffnessFactor::Ordering::free && space.order >= 2)
    return PinnedStiffnessFactor(matching_stiffness(A, space), space.surface_nodes, vertex_graph_ordering(space));
  return PinnedStiffnessFactor(matching_stiffness(A, space), space.surface_nodes, ordering);
}

Eigen::VectorXd gauge_weights(const FeSpace& space, const Eigen::SparseMatrix<double>& surface_mass) {
  if (space.surface_nodes.size() == 0) return volume_weights(space);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(space.nodes.rows());
  w(space.surface_nodes) = surface_mass * Eigen::VectorXd::Ones(space.surface_nodes.size());
  return w;
}

}  // namespace

double neumann_defect(const Eigen::Ref<const Eigen::VectorXd>& b) {
  const double total = b.cwiseAbs().sum();
  return total > 0.0 ? std::abs(b.sum()) / total : 0.0;
}

NeumannSolver::NeumannSolver(const FeSpace& space, const Eigen::SparseMatrix<double>& A,
                             PinnedStiffnessFactor::Ordering ordering)
    : NeumannSolver(space, pinned_factor(A, space, ordering)) {}

NeumannSolver::NeumannSolver(const FeSpace& space, const Eigen::SparseMatrix<double>& A,
                             const Eigen::VectorXi& elimination_order)
    : NeumannSolver(space, PinnedStiffnessFactor(matching_stiffness(A, space), space.surface_nodes, elimination_order)) {}

NeumannSolver::NeumannSolver(const FeSpace& space, PinnedStiffnessFactor factor)
    : factor_(std::move(factor)),
      surface_nodes_(space.surface_nodes),
      surface_mass_(free_surface_mass_restricted(space)),
      gauge_(gauge_weights(space, surface_mass_)),
      gauge_measure_(gauge_.sum()) {}

Eigen::MatrixXd NeumannSolver::solve(const Eigen::MatrixXd& b) const {
  if (b.rows() != gauge_.size())
    throw std::invalid_argument("NeumannSolver::solve: load has " + std::to_string(b.rows()) +
                                " rows, expected " + std::to_string(gauge_.size()));
  Eigen::MatrixXd compatible = b;
  for (Eigen::Index k = 0; k < b.cols(); ++k) {
    const double defect = neumann_defect(b.col(k));
    if (defect > kNeumannCompatibility)
      throw NumericalError("incompatible Neumann data: column " + std::to_string(k) + " has |sum b| / sum |b| = " +
                           std::to_string(defect) + " > 1e-10 (int g dS must vanish)");
    // Remove the rounding-level mean so that the load lies exactly in range(A) = 1^perp.
    compatible.col(k).array() -= b.col(k).mean();
  }
  Eigen::MatrixXd u = factor_.solve(compatible);
  // u_g = 0 after the pin; shift to the gauge: gauge_ . u = 0.
  const Eigen::RowVectorXd offsets = (gauge_.transpose() * u) / gauge_measure_;
  u.rowwise() -= offsets;
  return u;
}

Eigen::MatrixXd NeumannSolver::solve_psi(const Eigen::MatrixXd& eta) const {
  if (!has_free_surface()) throw NumericalError("NeumannSolver::solve_psi: the liquid domain has no free surface");
  if (eta.rows() != surface_nodes_.size())
    throw std::invalid_argument("NeumannSolver::solve_psi: eta has " + std::to_string(eta.rows()) +
                                " rows, expected n_G = " + std::to_string(surface_nodes_.size()));
  // B_G eta: the Neumann datum eta on Gamma0 tested against the basis, = M_G eta embedded.
  const Eigen::MatrixXd surface_load = surface_mass_ * eta;
  for (Eigen::Index k = 0; k < eta.cols(); ++k) {
    const double defect = neumann_defect(surface_load.col(k));
    if (defect > kNeumannCompatibility)
      throw NumericalError("NeumannSolver::solve_psi: eta column " + std::to_string(k) +
                           " does not have zero mean over Gamma0 (|int eta| / sum |M_G eta| = " +
                           std::to_string(defect) + " > 1e-10); psi[eta] exists only for int eta = 0");
  }
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(gauge_.size(), eta.cols());
  b(surface_nodes_, Eigen::all) = surface_load;
  return solve(b);
}

}  // namespace sloshfem
