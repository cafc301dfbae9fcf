#include "fem/cholmod_factor.hpp"

#include <cholmod.h>
#include <malloc.h>
#include <omp.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "fem/errors.hpp"
#include "fem/metis_lock.hpp"

namespace sloshfem {

std::mutex& metis_mutex() {
  static std::mutex mutex;
  return mutex;
}

namespace {

using Long = SuiteSparse_long;

// The calling thread's OpenMP regions on one thread while it lives. CHOLMOD 3 (SuiteSparse 5.12)
// clears every large supernode of L in an OpenMP region with a fixed CHOLMOD_OMP_NUM_THREADS = 4
// threads, beside the factorisation's own BLAS threads; on two cores the extra threads spin and
// take time from the BLAS ones (P3 cylinder, 72,866 dofs, two BLAS threads, machine shared: 1.8
// to 2.3 s CPU per factorisation in 11 of 12 runs, 3.2 s once, instead of 2.2 to 4.6 s in 6
// runs), and the meridian path's many small factorisations paid for a region per supernode. With
// dyn-var set and nthreads-var 1, libgomp gives those regions the calling thread alone. Both are
// settings of the calling thread only (another thread factorising keeps its own), restored after.
struct OneOpenMpThread {
  int threads = omp_get_max_threads(), dynamic = omp_get_dynamic();
  OneOpenMpThread() {
    omp_set_dynamic(1);
    omp_set_num_threads(1);
  }
  OneOpenMpThread(const OneOpenMpThread&) = delete;
  OneOpenMpThread& operator=(const OneOpenMpThread&) = delete;
  ~OneOpenMpThread() {
    omp_set_num_threads(threads);
    omp_set_dynamic(dynamic);
  }
};

// CHOLMOD's blocks of at least kPopulatedBlock bytes (in practice the values of a large supernodal
// factor) come from anonymous mappings populated at once (MAP_POPULATE): the kernel maps every page
// in one call instead of taking a fault per 4 KiB page on first touch, when the numeric
// factorisation clears each supernode of L. On this project's 2-core virtual machine a fault costs
// about 9 us: the 256 MiB factor of the 72,866-dof P3 cylinder at 1e-6 took 88,000 faults, 0.77 s
// inside the factorisation on its calling thread, against 0.07 s to populate its mapping
// (benchmarks/cylinder_factor.cpp, docs/performance.md). The bound is the sloshfem binary's mmap
// threshold (io/app/main.cpp): smaller blocks stay in its heap, backed by transparent huge pages and
// reused. Fresh mappings hold zeros, which calloc needs.
constexpr std::size_t kPopulatedBlock = std::size_t(256) << 20;

struct PopulatedBlocks {
  std::mutex mutex;
  std::unordered_map<void*, std::size_t> length;  // mapping -> its length in bytes
};

PopulatedBlocks& populated_blocks() {
  static PopulatedBlocks blocks;
  return blocks;
}

// Length of the populated mapping at p, 0 when p came from malloc.
std::size_t populated_length(void* p) {
  PopulatedBlocks& blocks = populated_blocks();
  const std::lock_guard<std::mutex> lock(blocks.mutex);
  const auto it = blocks.length.find(p);
  return it == blocks.length.end() ? 0 : it->second;
}

// malloc for CHOLMOD: a populated mapping from kPopulatedBlock bytes (malloc's block if the
// mapping fails), recorded so that populated_free unmaps it.
void* populated_malloc(std::size_t size) {
  if (size < kPopulatedBlock) return std::malloc(size);
  void* p = mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
  if (p == MAP_FAILED) return std::malloc(size);
  PopulatedBlocks& blocks = populated_blocks();
  const std::lock_guard<std::mutex> lock(blocks.mutex);
  blocks.length[p] = size;
  return p;
}

// calloc for CHOLMOD: count * size zeroed bytes (null on overflow), populated as populated_malloc.
void* populated_calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > std::size_t(-1) / size) return nullptr;
  if (count * size < kPopulatedBlock) return std::calloc(count, size);
  void* p = populated_malloc(count * size);
  // A fallback to malloc is not zeroed; a fresh mapping is.
  if (p != nullptr && populated_length(p) == 0) std::memset(p, 0, count * size);
  return p;
}

// free for CHOLMOD: unmaps a populated mapping, frees anything else.
void populated_free(void* p) {
  if (p == nullptr) return;
  std::size_t length = 0;
  {
    PopulatedBlocks& blocks = populated_blocks();
    const std::lock_guard<std::mutex> lock(blocks.mutex);
    const auto it = blocks.length.find(p);
    if (it != blocks.length.end()) {
      length = it->second;
      blocks.length.erase(it);
    }
  }
  if (length > 0) {
    munmap(p, length);
  } else {
    std::free(p);
  }
}

// realloc for CHOLMOD: malloc's realloc while both sizes are below the bound; across it or on a
// mapping, a new block with the old contents copied (up to the smaller size) and the old one freed.
void* populated_realloc(void* p, std::size_t size) {
  const std::size_t old = p != nullptr ? populated_length(p) : 0;
  if (old == 0 && size < kPopulatedBlock) return std::realloc(p, size);
  void* q = populated_malloc(size);
  if (q == nullptr) return nullptr;
  if (p != nullptr) std::memcpy(q, p, std::min(old > 0 ? old : malloc_usable_size(p), size));
  populated_free(p);
  return q;
}

// SuiteSparse's allocation hooks are process-wide and must not change while a thread calls
// CHOLMOD: they are set during static initialisation, before main and any thread. A block malloc
// gave before (none in this project) is still freed by free, since it is not in the table.
const bool kPopulatedHooks = [] {
  SuiteSparse_config.malloc_func = populated_malloc;
  SuiteSparse_config.calloc_func = populated_calloc;
  SuiteSparse_config.realloc_func = populated_realloc;
  SuiteSparse_config.free_func = populated_free;
  return true;
}();

void check_status(const cholmod_common& common, const char* call) {
  if (common.status < CHOLMOD_OK)
    throw NumericalError(std::string("CholmodFactor: CHOLMOD failed in ") + call + " (status " +
                         std::to_string(common.status) + ")");
}

// Owns a cholmod_sparse allocated in `common`.
struct SparseHandle {
  cholmod_sparse* matrix = nullptr;
  cholmod_common* common = nullptr;
  ~SparseHandle() {
    if (matrix) cholmod_l_free_sparse(&matrix, common);
  }
};

// Upper triangle of the leading m x m block of A (plus `shift` on its diagonal) as a CHOLMOD
// symmetric matrix (stype = 1), so that a matrix given with both triangles and one given
// upper-only are read the same way.
void upper_block(const Eigen::SparseMatrix<double>& A, int m, cholmod_common* common,
                 SparseHandle& out, DiagonalShift shift = {}) {
  Long nnz = 0;
  for (int j = 0; j < m; ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() <= j) ++nnz;
  out.common = common;
  out.matrix = cholmod_l_allocate_sparse(m, m, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/1,
                                         CHOLMOD_REAL, common);
  check_status(*common, "cholmod_l_allocate_sparse");
  auto* p = static_cast<Long*>(out.matrix->p);
  auto* i = static_cast<Long*>(out.matrix->i);
  auto* x = static_cast<double*>(out.matrix->x);
  Long k = 0;
  bool shifted = shift.index < 0 || shift.index >= m;
  for (int j = 0; j < m; ++j) {
    p[j] = k;
    // Eigen keeps inner indices sorted, hence the CHOLMOD matrix is sorted too.
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() <= j) {
        i[k] = it.row();
        x[k] = it.value();
        if (it.row() == j && j == shift.index) {
          x[k] += shift.value;
          shifted = true;
        }
        ++k;
      }
  }
  p[m] = k;
  if (!shifted)
    throw NumericalError("CholmodFactor: diagonal entry " + std::to_string(shift.index) +
                         " to be shifted is not in the matrix's pattern");
}

}  // namespace

struct CholmodFactor::Impl {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  int n = 0;
  int tail = 0;
  double lnz = 0.0;

  Impl() {
    cholmod_l_start(&common);
    // Failures are reported by exceptions carrying CHOLMOD's status, not by CHOLMOD's printing.
    common.print = 0;
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.quick_return_if_not_posdef = 1;
  }
  ~Impl() {
    if (factor) cholmod_l_free_factor(&factor, &common);
    cholmod_l_finish(&common);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // Fill-reducing ordering of the leading block (CHOLMOD's default strategy: AMD, and METIS
  // when AMD fills badly; on a 98k-node P2 box with its top face as tail, METIS needs 3x fewer
  // flops than AMD) followed by its elimination-tree postorder, then the tail in its given
  // order. Postordering the whole matrix instead could interleave leading subtrees with tail
  // columns and break the Schur-complement property.
  std::vector<Long> tail_last_ordering(const Eigen::SparseMatrix<double>& A) {
    const int m = n - tail;
    std::vector<Long> perm(n);
    std::iota(perm.begin(), perm.end(), Long{0});
    if (m > 0) {
      SparseHandle leading;
      upper_block(A, m, &common, leading);
      common.nmethods = 0;
      common.postorder = 1;
      // Only the permutation is wanted: a simplicial analysis is the cheap one.
      common.supernodal = CHOLMOD_SIMPLICIAL;
      cholmod_factor* symbolic = nullptr;
      {
        const std::lock_guard<std::mutex> lock(metis_mutex());
        symbolic = cholmod_l_analyze(leading.matrix, &common);
      }
      common.supernodal = CHOLMOD_SUPERNODAL;
      check_status(common, "cholmod_l_analyze (leading block)");
      const auto* p = static_cast<const Long*>(symbolic->Perm);
      std::copy(p, p + m, perm.begin());
      cholmod_l_free_factor(&symbolic, &common);
    }
    return perm;
  }

  void factorise(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi* elimination_order = nullptr,
                 DiagonalShift shift = {}) {
    SparseHandle full;
    upper_block(A, n, &common, full, shift);
    if (elimination_order != nullptr) {
      std::vector<Long> perm(elimination_order->data(), elimination_order->data() + n);
      common.nmethods = 1;
      common.method[0].ordering = CHOLMOD_GIVEN;
      common.postorder = 1;
      factor = cholmod_l_analyze_p(full.matrix, perm.data(), nullptr, 0, &common);
    } else if (tail > 0) {
      std::vector<Long> perm = tail_last_ordering(A);
      common.nmethods = 1;
      common.method[0].ordering = CHOLMOD_GIVEN;
      common.postorder = 0;
      factor = cholmod_l_analyze_p(full.matrix, perm.data(), nullptr, 0, &common);
    } else {
      const std::lock_guard<std::mutex> lock(metis_mutex());
      factor = cholmod_l_analyze(full.matrix, &common);
    }
    check_status(common, "cholmod_l_analyze");
    lnz = common.lnz;
    if (tail > 0) {
      const auto* p = static_cast<const Long*>(factor->Perm);
      for (int k = n - tail; k < n; ++k)
        if (p[k] != k)
          throw NumericalError("CholmodFactor: CHOLMOD did not keep the fixed tail last");
    }
    numeric(full);
  }

  // Numeric factorisation of `full` into the analysed `factor`.
  void numeric(const SparseHandle& full) {
    {
      const OneOpenMpThread one_thread;
      cholmod_l_factorize(full.matrix, factor, &common);
    }
    if (common.status == CHOLMOD_NOT_POSDEF) {
      const auto column = static_cast<Long>(factor->minor);
      const Long unknown = static_cast<const Long*>(factor->Perm)[column];
      throw NumericalError("CholmodFactor: matrix not positive definite at column " +
                           std::to_string(column) + " of the factor (unknown " +
                           std::to_string(unknown) + ")");
    }
    check_status(common, "cholmod_l_factorize");
  }
};

CholmodFactor::CholmodFactor(const Eigen::SparseMatrix<double>& A, int fixed_tail)
    : impl_(std::make_unique<Impl>()) {
  if (A.rows() != A.cols())
    throw NumericalError("CholmodFactor: matrix is " + std::to_string(A.rows()) + " x " +
                         std::to_string(A.cols()) + ", not square");
  if (fixed_tail < 0 || fixed_tail > A.rows())
    throw NumericalError("CholmodFactor: fixed_tail " + std::to_string(fixed_tail) +
                         " outside [0, " + std::to_string(A.rows()) + "]");
  impl_->n = static_cast<int>(A.rows());
  impl_->tail = fixed_tail;
  impl_->factorise(A);
}

CholmodFactor::CholmodFactor(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXi& elimination_order,
                             DiagonalShift shift)
    : impl_(std::make_unique<Impl>()) {
  const Eigen::Index n = A.rows();
  if (A.cols() != n || elimination_order.size() != n)
    throw std::invalid_argument("CholmodFactor: matrix is " + std::to_string(n) + " x " + std::to_string(A.cols()) +
                                " with an elimination order of " + std::to_string(elimination_order.size()));
  std::vector<char> seen(n, 0);
  for (Eigen::Index k = 0; k < n; ++k) {
    const int unknown = elimination_order(k);
    if (unknown < 0 || unknown >= n || seen[unknown]++)
      throw std::invalid_argument("CholmodFactor: the elimination order is not a permutation (entry " +
                                  std::to_string(k) + " is " + std::to_string(unknown) + ")");
  }
  impl_->n = static_cast<int>(n);
  impl_->factorise(A, &elimination_order, shift);
}

CholmodFactor::~CholmodFactor() = default;
CholmodFactor::CholmodFactor(CholmodFactor&&) noexcept = default;
CholmodFactor& CholmodFactor::operator=(CholmodFactor&&) noexcept = default;

void CholmodFactor::refactorise(const Eigen::SparseMatrix<double>& A) {
  if (A.rows() != impl_->n || A.cols() != impl_->n)
    throw NumericalError("CholmodFactor::refactorise: matrix is " + std::to_string(A.rows()) + " x " +
                         std::to_string(A.cols()) + ", factor has " + std::to_string(impl_->n));
  SparseHandle full;
  upper_block(A, impl_->n, &impl_->common, full);
  impl_->numeric(full);
}

int CholmodFactor::size() const { return impl_->n; }
int CholmodFactor::fixed_tail() const { return impl_->tail; }
double CholmodFactor::factor_nonzeros() const { return impl_->lnz; }

Eigen::MatrixXd CholmodFactor::solve(const Eigen::MatrixXd& B) const {
  if (B.rows() != impl_->n)
    throw NumericalError("CholmodFactor::solve: right-hand side has " + std::to_string(B.rows()) +
                         " rows, factor has " + std::to_string(impl_->n));
  if (B.cols() == 0) return Eigen::MatrixXd(B.rows(), 0);
  // A view of B: cholmod_l_solve only reads it.
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(B.rows());
  rhs.ncol = static_cast<size_t>(B.cols());
  rhs.nzmax = rhs.nrow * rhs.ncol;
  rhs.d = rhs.nrow;
  rhs.x = const_cast<double*>(B.data());
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* x = cholmod_l_solve(CHOLMOD_A, impl_->factor, &rhs, &impl_->common);
  check_status(impl_->common, "cholmod_l_solve");
  Eigen::MatrixXd X = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x->x), B.rows(),
                                                        B.cols());
  cholmod_l_free_dense(&x, &impl_->common);
  return X;
}

SupernodalFactorView CholmodFactor::supernodal_view() const {
  static_assert(sizeof(Long) == sizeof(long), "SupernodalFactorView reads SuiteSparse_long as long");
  const cholmod_factor* L = impl_->factor;
  if (!L->is_super) throw std::logic_error("CholmodFactor::supernodal_view: the factor is not supernodal");
  SupernodalFactorView view;
  view.size = static_cast<long>(L->n);
  view.supernodes = static_cast<long>(L->nsuper);
  view.super = static_cast<const long*>(L->super);
  view.row_start = static_cast<const long*>(L->pi);
  view.value_start = static_cast<const long*>(L->px);
  view.rows = static_cast<const long*>(L->s);
  view.values = static_cast<const double*>(L->x);
  view.permutation = static_cast<const long*>(L->Perm);
  return view;
}

Eigen::MatrixXd CholmodFactor::trailing_factor() const {
  const int n = impl_->n, t = impl_->tail, first = n - t;
  Eigen::MatrixXd Ltt = Eigen::MatrixXd::Zero(t, t);
  if (t == 0) return Ltt;
  // Read the supernodes in place: supernode s holds columns super[s]..super[s+1]-1 as a dense
  // column-major (rows x cols) panel at x + px[s], its row indices at s + pi[s] (the first
  // `cols` of them are the panel's own columns). Rows above the diagonal of the panel's
  // triangular head are workspace, not entries of L.
  const cholmod_factor* L = impl_->factor;
  const auto* super = static_cast<const Long*>(L->super);
  const auto* pi = static_cast<const Long*>(L->pi);
  const auto* px = static_cast<const Long*>(L->px);
  const auto* rows = static_cast<const Long*>(L->s);
  const auto* values = static_cast<const double*>(L->x);
  for (size_t s = 0; s < L->nsuper; ++s) {
    const Long k1 = super[s], k2 = super[s + 1];
    if (k2 <= first) continue;
    const Long nrows = pi[s + 1] - pi[s];
    for (Long j = std::max<Long>(k1, first); j < k2; ++j) {
      const double* column = values + px[s] + (j - k1) * nrows;
      for (Long r = j - k1; r < nrows; ++r) Ltt(rows[pi[s] + r] - first, j - first) = column[r];
    }
  }
  return Ltt;
}

}  // namespace sloshfem
