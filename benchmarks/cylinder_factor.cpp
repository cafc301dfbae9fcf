// The pinned-Neumann factorisation of the P3 cylinder (R = h = 1, 10 modes, the 3-D path's graded
// mesh at a given accuracy) under several fill-reducing orderings and memory set-ups, CHOLMOD called
// directly: per variant the ordering and symbolic time, nnz(L), the flop count, the numeric
// factorisation's wall and CPU time (this process, user + sys) and its minor page faults.
//   build/bin/cylinder_factor [--accuracy E] [--threads T] [--repeat K] [VARIANT...]
//   VARIANT: ORDERING or ORDERING-malloc, ORDERING: vertex (the route's vertex_graph_ordering, the
//            default) | amd | metis | nesdis | default (CHOLMOD's own choice, all three on the P3
//            graph) | camd | ndvertex (both from CHOLMOD's nested dissection of the vertex graph,
//            see vertex_components_camd); the memory: the
//            library's (large blocks populated at once, fem/cholmod_factor.cpp), -malloc plain
//            malloc (before that change); vertex-huge: huge-page mappings advised, faulting in on first
//            touch; vertex-hugepop: the same populated at once (MADV_POPULATE_WRITE); vertex-touched:
//            malloc, L's values allocated and written once before the numeric factorisation, which
//            is then timed alone
#include <cholmod.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "fem/assembly.hpp"
#include "fem/ordering.hpp"
#include "io/pipeline/blas_info.hpp"
#include "io/pipeline/pipeline.hpp"
#include "tests/tank_shapes.hpp"

using namespace sloshfem;

namespace {

using Long = SuiteSparse_long;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Usage {
  double cpu = 0.0;
  long faults = 0;
};

Usage usage_now() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  const auto s = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return {s(u.ru_utime) + s(u.ru_stime), u.ru_minflt};
}

// Blocks of at least kLarge bytes for CHOLMOD through anonymous mappings advised for transparent huge
// pages (the "vertex-huge" variant); the others through malloc.
constexpr std::size_t kLarge = std::size_t(16) << 20, kHuge = std::size_t(2) << 20;
std::mutex large_mutex;
std::map<void*, std::pair<void*, std::size_t>> large_blocks;  // aligned pointer -> (mapping, length)
bool populate_large = false;  // vertex-hugepop: the advised mapping populated at once

void* large_malloc(std::size_t size) {
  if (size < kLarge) return std::malloc(size);
  const std::size_t length = size + kHuge;
  void* map = mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (map == MAP_FAILED) return nullptr;
  auto* aligned = reinterpret_cast<void*>((reinterpret_cast<std::uintptr_t>(map) + kHuge - 1) & ~(kHuge - 1));
  madvise(aligned, size, MADV_HUGEPAGE);
  if (populate_large) madvise(aligned, size, MADV_POPULATE_WRITE);
  const std::lock_guard<std::mutex> lock(large_mutex);
  large_blocks[aligned] = {map, length};
  return aligned;
}
void* large_calloc(std::size_t n, std::size_t size) {
  if (n * size < kLarge) return std::calloc(n, size);
  return large_malloc(n * size);  // fresh anonymous pages are zero
}
void large_free(void* p) {
  {
    const std::lock_guard<std::mutex> lock(large_mutex);
    const auto it = large_blocks.find(p);
    if (it != large_blocks.end()) {
      munmap(it->second.first, it->second.second);
      large_blocks.erase(it);
      return;
    }
  }
  std::free(p);
}
void* large_realloc(void* p, std::size_t size) {
  std::size_t old = 0;
  {
    const std::lock_guard<std::mutex> lock(large_mutex);
    const auto it = large_blocks.find(p);
    if (it != large_blocks.end()) old = it->second.second - kHuge;
  }
  if (old == 0 && size < kLarge) return std::realloc(p, size);
  if (old == 0 && p != nullptr) old = malloc_usable_size(p);
  void* q = large_malloc(size);
  if (q == nullptr) return nullptr;
  if (p != nullptr) std::memcpy(q, p, std::min(old, size));
  large_free(p);
  return q;
}

// Upper triangle of A with `shift` added to the diagonal entry `pinned` (the pinned-Neumann matrix).
cholmod_sparse* pinned_upper(const Eigen::SparseMatrix<double>& A, int pinned, double shift, cholmod_common* c) {
  Long nnz = 0;
  for (int j = 0; j < A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it) nnz += it.row() <= j;
  cholmod_sparse* M = cholmod_l_allocate_sparse(A.rows(), A.cols(), nnz, 1, 1, 1, CHOLMOD_REAL, c);
  auto* p = static_cast<Long*>(M->p);
  auto* i = static_cast<Long*>(M->i);
  auto* x = static_cast<double*>(M->x);
  Long k = 0;
  for (int j = 0; j < A.outerSize(); ++j) {
    p[j] = k;
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, j); it; ++it)
      if (it.row() <= j) {
        i[k] = it.row();
        x[k] = it.value() + (it.row() == j && j == pinned ? shift : 0.0);
        ++k;
      }
  }
  p[A.outerSize()] = k;
  return M;
}

constexpr int kEdgeVertices[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};

// "camd": CHOLMOD's nested dissection (cholmod_l_nested_dissection) of the vertex graph gives each
// vertex a component of the separator tree (postordered: children first); every node takes the
// first component of its vertices, and CAMD orders the P3 graph of M within those constraint sets.
// "ndvertex": the route's extension of a vertex order (fem/ordering.cpp: each edge or face node after
// the earliest of its vertices) applied to that nested dissection's vertex order instead of METIS's.
std::vector<Long> vertex_components_camd(const FeSpace& space, cholmod_sparse* M, cholmod_common* c, double& seconds_nd,
                                         bool extend_vertex_order) {
  const Eigen::Index n = space.nodes.rows();
  const int vertices = int(space.elements.rightCols(space.elements.cols() - 4).minCoeff());
  cholmod_sparse* G = vertex_graph(space.elements, vertices, c);
  const auto start = Clock::now();
  std::vector<Long> vperm(vertices), cparent(vertices), cmember(vertices);
  const Long components = cholmod_l_nested_dissection(G, nullptr, 0, vperm.data(), cparent.data(), cmember.data(), c);
  seconds_nd = seconds_since(start);
  cholmod_l_free_sparse(&G, c);
  for (Long k = 0; k < components; ++k)
    if (cparent[k] >= 0 && cparent[k] <= k) std::printf("component tree not postordered at %ld\n", long(k));
  std::vector<Long> member(n, components);
  for (int v = 0; v < vertices; ++v) member[v] = cmember[v];
  const int per = space.order - 1;
  for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
    for (int e = 0; e < 6; ++e) {
      const Long m = std::min(cmember[space.elements(t, kEdgeVertices[e][0])], cmember[space.elements(t, kEdgeVertices[e][1])]);
      for (int j = 0; j < per; ++j) member[space.elements(t, 4 + per * e + j)] = m;
    }
    for (int f = 0; f < 4 && space.order == 3; ++f) {
      Long m = components;
      for (int v : kTetFaces[f]) m = std::min(m, cmember[space.elements(t, v)]);
      member[space.elements(t, 16 + f)] = m;
    }
  }
  if (extend_vertex_order) {
    std::vector<Long> rank(vertices);
    for (int k = 0; k < vertices; ++k) rank[vperm[k]] = k;
    std::vector<std::tuple<Long, Long, int>> key(n);
    for (int v = 0; v < vertices; ++v) key[v] = {rank[v], 0, v};
    for (Eigen::Index t = 0; t < space.elements.rows(); ++t) {
      for (int e = 0; e < 6; ++e) {
        const Long ra = rank[space.elements(t, kEdgeVertices[e][0])], rb = rank[space.elements(t, kEdgeVertices[e][1])];
        for (int j = 0; j < per; ++j) key[space.elements(t, 4 + per * e + j)] = {std::min(ra, rb), 1 + std::max(ra, rb), int(space.elements(t, 4 + per * e + j))};
      }
      for (int f = 0; f < 4 && space.order == 3; ++f) {
        Long lo = vertices, hi = 0;
        for (int v : kTetFaces[f]) lo = std::min(lo, rank[space.elements(t, v)]), hi = std::max(hi, rank[space.elements(t, v)]);
        key[space.elements(t, 16 + f)] = {lo, 1 + hi, int(space.elements(t, 16 + f))};
      }
    }
    std::sort(key.begin(), key.end());
    std::vector<Long> order(n);
    for (Eigen::Index k = 0; k < n; ++k) order[k] = std::get<2>(key[k]);
    return order;
  }
  std::vector<Long> perm(n);
  if (!cholmod_l_camd(M, nullptr, 0, member.data(), perm.data(), c)) std::printf("camd failed %d\n", c->status);
  return perm;
}

// SuiteSparse's allocation hooks for a variant: the library's own (fem/cholmod_factor.cpp: large
// blocks populated at once), plain malloc (main before the change), or huge-page mappings.
struct Hooks {
  void* (*malloc_func)(std::size_t);
  void* (*calloc_func)(std::size_t, std::size_t);
  void* (*realloc_func)(void*, std::size_t);
  void (*free_func)(void*);
};

Hooks current_hooks() {
  return {SuiteSparse_config.malloc_func, SuiteSparse_config.calloc_func, SuiteSparse_config.realloc_func,
          SuiteSparse_config.free_func};
}

void set_hooks(const Hooks& h) {
  SuiteSparse_config.malloc_func = h.malloc_func;
  SuiteSparse_config.calloc_func = h.calloc_func;
  SuiteSparse_config.realloc_func = h.realloc_func;
  SuiteSparse_config.free_func = h.free_func;
}

void run_variant(const std::string& name, const TankAnalysis& a, const Eigen::SparseMatrix<double>& A) {
  const Hooks library = current_hooks();
  const bool plain = name.find("-malloc") != std::string::npos || name == "vertex-touched";
  if (plain) set_hooks({std::malloc, std::calloc, std::realloc, std::free});
  populate_large = name == "vertex-hugepop";
  if (name == "vertex-huge" || populate_large) set_hooks({large_malloc, large_calloc, large_realloc, large_free});
  cholmod_common c;
  cholmod_l_start(&c);
  c.print = 0;
  c.supernodal = CHOLMOD_SUPERNODAL;
  cholmod_sparse* M = pinned_upper(A, int(a.space.surface_nodes(0)), A.diagonal().mean(), &c);
  const auto start = Clock::now();
  cholmod_factor* L = nullptr;
  const std::string ordering = name.substr(0, name.find('-'));
  double nd_seconds = 0.0;
  if (ordering == "camd" || ordering == "ndvertex") {
    const std::vector<Long> perm = vertex_components_camd(a.space, M, &c, nd_seconds, ordering == "ndvertex");
    std::printf("(nested dissection of the vertex graph %.3f s)\n", nd_seconds);
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 1;
    L = cholmod_l_analyze_p(M, const_cast<Long*>(perm.data()), nullptr, 0, &c);
  } else if (ordering == "vertex") {
    const Eigen::VectorXi order = vertex_graph_ordering(a.space);
    std::vector<Long> perm(order.data(), order.data() + order.size());
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_GIVEN;
    c.postorder = 1;
    L = cholmod_l_analyze_p(M, perm.data(), nullptr, 0, &c);
  } else {
    if (ordering != "default") {
      c.nmethods = 1;
      c.method[0].ordering = ordering == "amd" ? CHOLMOD_AMD : ordering == "metis" ? CHOLMOD_METIS : CHOLMOD_NESDIS;
    }
    c.postorder = 1;
    L = cholmod_l_analyze(M, &c);
  }
  const double analyse = seconds_since(start);
  const double lnz = c.lnz, flops = c.fl;
  double touch = 0.0;
  if (L != nullptr && name == "vertex-touched") {
    const auto t = Clock::now();
    cholmod_l_change_factor(CHOLMOD_REAL, 1, 1, 1, 1, L, &c);
    std::memset(L->x, 0, L->xsize * sizeof(double));
    touch = seconds_since(t);
  }
  const Usage before = usage_now();
  const auto numeric_start = Clock::now();
  if (L != nullptr) cholmod_l_factorize(M, L, &c);
  const double numeric = seconds_since(numeric_start);
  const Usage after = usage_now();
  std::printf("| %s | %.3f | %.1f | %.2f | %.3f | %.3f | %ld | %.3f | %d |\n", name.c_str(), analyse, lnz / 1e6,
              flops / 1e9, numeric, after.cpu - before.cpu, after.faults - before.faults, touch, c.status);
  std::fflush(stdout);
  cholmod_l_free_factor(&L, &c);
  cholmod_l_free_sparse(&M, &c);
  cholmod_l_finish(&c);
  set_hooks(library);
}

}  // namespace

int main(int argc, char** argv) {
  double accuracy = 1e-6;
  int threads = 2, repeat = 1;
  std::vector<std::string> variants;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--accuracy" && i + 1 < argc) accuracy = std::atof(argv[++i]);
    else if (arg == "--threads" && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (arg == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else variants.push_back(arg);
  }
  const std::vector<std::string> orderings = {"vertex", "amd", "metis", "nesdis", "default", "camd", "ndvertex"};
  for (const std::string& v : variants) {
    const std::string base = v.size() > 7 && v.ends_with("-malloc") ? v.substr(0, v.size() - 7) : v;
    const bool known = std::find(orderings.begin(), orderings.end(), base) != orderings.end() ||
                       v == "vertex-huge" || v == "vertex-hugepop" || v == "vertex-touched";
    if (!known) {
      std::fprintf(stderr, "cylinder_factor: unknown variant '%s' (expected ORDERING or ORDERING-malloc, ORDERING one of "
                           "vertex amd metis nesdis default camd ndvertex; or vertex-huge, vertex-hugepop, vertex-touched)\n",
                   v.c_str());
      return 2;
    }
  }
  if (variants.empty()) variants = {"vertex"};
  TankAnalysis a;
  a.problem.source_file = "benchmark:cylinder";
  a.problem.shape = test_support::cylinder(1.0, 2.0);
  a.problem.fill = {false, 1.0};
  a.problem.method = AnalysisMethod::three_d;
  a.problem.mesh.order = 3;
  a.problem.mesh.accuracy = accuracy;
  a.problem.mesh.graded = true;
  a.problem.mesh.size = 0.0;
  a.problem.mesh.surface_size = 0.0;
  a.problem.modes = 10;
  a.picture_mesh = false;
  a.estimate_errors = false;
  run_analysis(a, Stage::fe);
  set_blas_threads_unless_fixed(threads);
  std::printf("P3 cylinder at %g: %ld tetrahedra, %ld dofs, %d BLAS threads\n", accuracy, long(a.mesh.tetrahedra.rows()),
              long(a.space.nodes.rows()), loaded_blas().threads);
  std::printf("| ordering | order + symbolic s | nnz(L) M | Gflop | numeric wall s | numeric CPU s | page faults | "
              "touch s | status |\n|---|---|---|---|---|---|---|---|---|\n");
  for (int r = 0; r < repeat; ++r)
    for (const std::string& v : variants) run_variant(v, a, a.A);
  return 0;
}
