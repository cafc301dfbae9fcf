#include "fem/restricted_solve.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

// The generic Fortran BLAS interface (libblas.so.3, OpenBLAS on Debian once installed).
extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
}

namespace sloshfem {

namespace {

// Longest bin when `works` (descending) are dealt largest first to the lighter of two bins.
double two_bin_makespan(std::vector<double> works) {
  std::sort(works.begin(), works.end(), std::greater<>());
  double bins[2] = {0.0, 0.0};
  for (const double w : works) bins[bins[1] < bins[0] ? 1 : 0] += w;
  return std::max(bins[0], bins[1]);
}

// The supernodal elimination tree: the factor position of each unknown (the inverse
// permutation), the supernode of each factor column, and each supernode's parent (-1: a root).
struct SupernodeTree {
  std::vector<long> position, column_supernode, parent;
};

SupernodeTree supernode_tree(const SupernodalFactorView& L) {
  const long n = L.size, ns = L.supernodes;
  SupernodeTree t{std::vector<long>(n), std::vector<long>(n), std::vector<long>(ns, -1)};
  for (long k = 0; k < n; ++k) t.position[L.permutation[k]] = k;
  for (long s = 0; s < ns; ++s)
    for (long k = L.super[s]; k < L.super[s + 1]; ++k) t.column_supernode[k] = s;
  for (long s = 0; s < ns; ++s) {
    const long cols = L.super[s + 1] - L.super[s];
    if (L.row_start[s + 1] - L.row_start[s] > cols) t.parent[s] = t.column_supernode[L.rows[L.row_start[s] + cols]];
  }
  return t;
}

// The reach of R: a supernode is visited when it holds an unknown of R or is an ancestor of one.
std::vector<char> reach(const SupernodeTree& t, const Eigen::VectorXi& unknowns, long n, long ns) {
  std::vector<char> visited(ns, 0), seen(n, 0);
  for (Eigen::Index i = 0; i < unknowns.size(); ++i) {
    if (unknowns(i) < 0 || unknowns(i) >= n || seen[unknowns(i)]++)
      throw std::invalid_argument("RestrictedSolver: unknown " + std::to_string(unknowns(i)) +
                                  " is repeated or outside [0, " + std::to_string(n) + ")");
    for (long s = t.column_supernode[t.position[unknowns(i)]]; s >= 0 && !visited[s]; s = t.parent[s]) visited[s] = 1;
  }
  return visited;
}

// The independent subtrees the solve runs in parallel (their roots, ascending) and the supernodes
// above them, solved by one thread.
struct PartPlan {
  std::vector<long> roots, top;
};

// `candidates`: the roots of the visited forest; `subtree`: the work of each visited subtree.
PartPlan plan_parts(std::vector<long> candidates, const std::vector<std::vector<long>>& children,
                    const std::vector<double>& work, const std::vector<double>& subtree, double visited_work) {
  // Split the heaviest subtree into its root (solved above the parts, by one thread) and its
  // children while that shortens the estimated two-thread time; keep the best split seen with at
  // most kMaxParts parts (each part carries an update block as tall as the top rows). The plan
  // depends on the factor only, never on `threads`, so the arithmetic does not either.
  constexpr std::size_t kMaxParts = 16;
  auto estimate = [&](const std::vector<long>& roots, double top_work) {
    std::vector<double> works;
    works.reserve(roots.size());
    for (const long r : roots) works.push_back(subtree[r]);
    return top_work + two_bin_makespan(works);
  };
  std::vector<long> top;
  double top_work = 0.0;
  double best = estimate(candidates, top_work);
  std::vector<long> best_candidates = candidates, best_top = top;
  for (int step = 0; step < 256 && !candidates.empty() && candidates.size() <= 4 * kMaxParts; ++step) {
    const auto heaviest = std::max_element(candidates.begin(), candidates.end(), [&](long a, long b) {
      return subtree[a] < subtree[b] || (subtree[a] == subtree[b] && a > b);
    });
    const long root = *heaviest;
    if (subtree[root] < visited_work / 64.0) break;
    candidates.erase(heaviest);
    top.push_back(root);
    top_work += work[root];
    candidates.insert(candidates.end(), children[root].begin(), children[root].end());
    const double cost = estimate(candidates, top_work);
    if (cost < best && candidates.size() <= kMaxParts) {
      best = cost;
      best_candidates = candidates;
      best_top = top;
    }
  }
  std::sort(best_candidates.begin(), best_candidates.end());
  return {best_candidates, best_top};
}

}  // namespace

RestrictedSolver::RestrictedSolver(const CholmodFactor& factor, const Eigen::VectorXi& unknowns, int threads)
    : L_(factor.supernodal_view()), threads_(std::max(1, threads)) {
  const long ns = L_.supernodes;
  const SupernodeTree tree = supernode_tree(L_);
  const std::vector<long>& position = tree.position;
  const std::vector<long>& column_supernode = tree.column_supernode;
  const std::vector<long>& parent = tree.parent;
  const std::vector<char> visited = reach(tree, unknowns, L_.size, ns);

  compact_start_.assign(ns, -1);
  below_start_.assign(ns + 1, 0);
  std::vector<double> work(ns, 0.0), subtree(ns, 0.0);
  double total_work = 0.0, visited_work = 0.0;
  for (long s = 0; s < ns; ++s) {
    const long cols = L_.super[s + 1] - L_.super[s], rows = L_.row_start[s + 1] - L_.row_start[s];
    work[s] = double(cols) * double(rows);
    total_work += work[s];
    if (!visited[s]) continue;
    visited_work += work[s];
    compact_start_[s] = compact_size_;
    compact_size_ += cols;
  }
  visited_fraction_ = total_work > 0.0 ? visited_work / total_work : 1.0;
  for (long s = 0; s < ns; ++s) {
    below_start_[s] = long(below_rows_.size());
    if (!visited[s]) continue;
    const long cols = L_.super[s + 1] - L_.super[s];
    for (long p = L_.row_start[s] + cols; p < L_.row_start[s + 1]; ++p) {
      const long row = L_.rows[p], owner = column_supernode[row];
      below_rows_.push_back(compact_start_[owner] + row - L_.super[owner]);
    }
  }
  below_start_[ns] = long(below_rows_.size());

  // Children come before parents in a postordered factor, so one ascending pass sums the subtrees.
  std::vector<std::vector<long>> children(ns);
  std::vector<long> candidates;
  for (long s = 0; s < ns; ++s) {
    if (!visited[s]) continue;
    subtree[s] += work[s];
    if (parent[s] >= 0) {
      subtree[parent[s]] += subtree[s];
      children[parent[s]].push_back(s);
    } else {
      candidates.push_back(s);
    }
  }

  const PartPlan plan = plan_parts(candidates, children, work, subtree, visited_work);
  const std::vector<long>& best_candidates = plan.roots;
  const std::vector<long>& best_top = plan.top;
  std::vector<long> part_of(ns, -1);
  std::vector<char> in_top(ns, 0);
  for (const long s : best_top) in_top[s] = 1;
  for (size_t p = 0; p < best_candidates.size(); ++p) part_of[best_candidates[p]] = long(p);
  for (long s = ns - 1; s >= 0; --s)
    if (visited[s] && !in_top[s] && part_of[s] < 0) part_of[s] = part_of[parent[s]];
  parts_.resize(best_candidates.size());
  top_index_.assign(compact_size_, -1);
  for (long s = 0; s < ns; ++s) {
    if (!visited[s]) continue;
    if (in_top[s]) {
      top_.supernodes.push_back(s);
      for (long c = 0; c < L_.super[s + 1] - L_.super[s]; ++c) {
        top_index_[compact_start_[s] + c] = long(top_rows_.size());
        top_rows_.push_back(compact_start_[s] + c);
      }
    } else {
      parts_[part_of[s]].supernodes.push_back(s);
    }
  }
  std::vector<int> by_work(parts_.size());
  std::iota(by_work.begin(), by_work.end(), 0);
  std::stable_sort(by_work.begin(), by_work.end(),
                   [&](int a, int b) { return subtree[best_candidates[a]] > subtree[best_candidates[b]]; });
  bins_.assign(2, {});
  double bin_work[2] = {0.0, 0.0};
  for (const int p : by_work) {
    const int bin = bin_work[1] < bin_work[0] ? 1 : 0;
    bins_[bin].push_back(p);
    bin_work[bin] += subtree[best_candidates[p]];
  }
  for (auto& bin : bins_) std::sort(bin.begin(), bin.end());

  unknown_rows_.resize(unknowns.size());
  for (Eigen::Index i = 0; i < unknowns.size(); ++i) {
    const long k = position[unknowns(i)], owner = column_supernode[k];
    unknown_rows_[i] = compact_start_[owner] + k - L_.super[owner];
  }
}

// L y = b on one part's supernodes, ascending. Updates of rows above the part go to top_update
// (a row per top row, k wide) instead of X; with top_update null every row is in X.
void RestrictedSolver::forward(const Part& part, double* X, double* top_update, long k,
                               std::vector<double>& scratch) const {
  for (const long s : part.supernodes) {
    const long cols = L_.super[s + 1] - L_.super[s], rows = L_.row_start[s + 1] - L_.row_start[s];
    const long below = rows - cols;
    // X is row-major, so a block of its rows is the column-major k x cols matrix Y = Xs^T and
    // L_ss^-1 Xs is Y L_ss^-T.
    const double* panel = L_.values + L_.value_start[s];
    double* Y = X + compact_start_[s] * k;
    const int m = int(k), nc = int(cols), nr = int(rows), nb = int(below);
    const double one = 1.0, zero = 0.0;
    dtrsm_("R", "L", "T", "N", &m, &nc, &one, panel, &nr, Y, &m);
    if (below == 0) continue;
    if (long(scratch.size()) < below * k) scratch.resize(below * k);
    dgemm_("N", "T", &m, &nb, &nc, &one, Y, &m, panel + cols, &nr, &zero, scratch.data(), &m);
    const long* target = below_rows_.data() + below_start_[s];
    for (long i = 0; i < below; ++i) {
      const long t = top_update != nullptr ? top_index_[target[i]] : -1;
      double* row = t >= 0 ? top_update + t * k : X + target[i] * k;
      const double* u = scratch.data() + i * k;
      for (long j = 0; j < k; ++j) row[j] -= u[j];
    }
  }
}

// L^T x = y on one part's supernodes, descending; every row below a panel is already final.
void RestrictedSolver::backward(const Part& part, double* X, long k, std::vector<double>& scratch) const {
  for (auto it = part.supernodes.rbegin(); it != part.supernodes.rend(); ++it) {
    const long s = *it;
    const long cols = L_.super[s + 1] - L_.super[s], rows = L_.row_start[s + 1] - L_.row_start[s];
    const long below = rows - cols;
    const double* panel = L_.values + L_.value_start[s];
    double* Y = X + compact_start_[s] * k;
    const int m = int(k), nc = int(cols), nr = int(rows), nb = int(below);
    const double one = 1.0, minus_one = -1.0;
    if (below > 0) {
      if (long(scratch.size()) < below * k) scratch.resize(below * k);
      const long* source = below_rows_.data() + below_start_[s];
      for (long i = 0; i < below; ++i) std::copy_n(X + source[i] * k, k, scratch.data() + i * k);
      dgemm_("N", "N", &m, &nc, &nb, &minus_one, scratch.data(), &m, panel + cols, &nr, &one, Y, &m);
    }
    dtrsm_("R", "L", "N", "N", &m, &nc, &one, panel, &nr, Y, &m);
  }
}

Eigen::MatrixXd RestrictedSolver::solve(const Eigen::MatrixXd& B) const {
  if (B.rows() != Eigen::Index(unknown_rows_.size()))
    throw std::invalid_argument("RestrictedSolver::solve: load has " + std::to_string(B.rows()) + " rows, expected " +
                                std::to_string(unknown_rows_.size()));
  const long k = long(B.cols());
  Eigen::MatrixXd result(B.rows(), k);
  if (k == 0) return result;
  std::vector<double> X(compact_size_ * k, 0.0);
  for (size_t i = 0; i < unknown_rows_.size(); ++i)
    for (long j = 0; j < k; ++j) X[unknown_rows_[i] * k + j] = B(Eigen::Index(i), j);
  const long top_size = long(top_rows_.size());
  std::vector<std::vector<double>> updates(parts_.size(), std::vector<double>(top_size * k, 0.0));

  auto run_bins = [&](auto&& task) {
    auto run = [&](int bin) {
      std::vector<double> scratch;
      for (const int p : bins_[bin]) task(p, scratch);
    };
    if (threads_ > 1 && !bins_[1].empty()) {
      std::thread second(run, 1);
      run(0);
      second.join();
    } else {
      run(0);
      run(1);
    }
  };
  run_bins([&](int p, std::vector<double>& scratch) { forward(parts_[p], X.data(), updates[p].data(), k, scratch); });
  for (const auto& update : updates)
    for (long t = 0; t < top_size; ++t)
      for (long j = 0; j < k; ++j) X[top_rows_[t] * k + j] += update[t * k + j];
  std::vector<double> scratch;
  forward(top_, X.data(), nullptr, k, scratch);
  backward(top_, X.data(), k, scratch);
  run_bins([&](int p, std::vector<double>& part_scratch) { backward(parts_[p], X.data(), k, part_scratch); });

  for (size_t i = 0; i < unknown_rows_.size(); ++i)
    for (long j = 0; j < k; ++j) result(Eigen::Index(i), j) = X[unknown_rows_[i] * k + j];
  return result;
}

}  // namespace sloshfem
