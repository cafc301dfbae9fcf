// Solves with a supernodal Cholesky factor for loads carried by a fixed set R of unknowns and
// returns the solution on R only: the forward and backward substitutions then visit only the
// supernodes R reaches in the elimination tree, split into independent subtrees that run on two
// threads. This is the shift-invert operator of the sloshing eigensolver (loads and traces on
// Gamma0).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "fem/cholmod_factor.hpp"

namespace sloshfem {

class RestrictedSolver {
 public:
  // factor: supernodal, outlives this object; unknowns: R, distinct indices of the factorised
  // matrix. threads: 1 or more (the subtrees are planned for two; more threads do not help).
  RestrictedSolver(const CholmodFactor& factor, const Eigen::VectorXi& unknowns, int threads = 2);

  // Inputs: B  |R| x k, the load on R (rows in the order of `unknowns`, zero elsewhere).
  // Output: (A^-1 E B) restricted to R, |R| x k. The arithmetic does not depend on `threads`.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

  // Share of the factor's stored entries the substitutions visit (in (0, 1]).
  double visited_fraction() const { return visited_fraction_; }
  // Independent subtrees the substitutions are split into (0: all in one sequential part).
  int parts() const { return int(parts_.size()); }

 private:
  struct Part {
    std::vector<long> supernodes;  // ascending: children before parents
  };
  void forward(const Part& part, double* X, double* top_update, long k, std::vector<double>& scratch) const;
  void backward(const Part& part, double* X, long k, std::vector<double>& scratch) const;

  SupernodalFactorView L_;
  int threads_;
  double visited_fraction_ = 0.0;
  long compact_size_ = 0;                 // visited factor columns
  std::vector<long> compact_start_;       // per supernode: first compact row of its columns (-1: not visited)
  std::vector<long> below_start_;         // per visited supernode (indexed like L_): offset into below_rows_
  std::vector<long> below_rows_;          // compact rows below each visited panel's diagonal block
  std::vector<long> top_index_;           // per compact row: its row in a part's top update, -1 inside a part
  std::vector<long> top_rows_;            // compact rows of the top supernodes
  Part top_;                              // supernodes above the parts, solved by one thread
  std::vector<Part> parts_;               // independent subtrees
  std::vector<std::vector<int>> bins_;    // parts of each thread (two bins)
  std::vector<long> unknown_rows_;        // compact row of each unknown of R
};

}  // namespace sloshfem
