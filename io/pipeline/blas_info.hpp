// Which BLAS the running process actually calls: the library that provides dgemm_ (found with
// dladdr, symbolic links resolved) and, for OpenBLAS, its thread count. results.json `software`
// records it, because the factorisation time depends on it by a factor of three.
#pragma once
#include <string>

namespace sloshfem {

struct BlasInfo {
  std::string library;  // resolved path of the shared object that defines dgemm_ ("" if none)
  std::string vendor;   // "OpenBLAS", "ATLAS", "reference", or "unknown"
  int threads = 0;      // OpenBLAS's thread count; 0 when the library does not tell
};

BlasInfo loaded_blas();

// Gives OpenBLAS `threads` threads, unless the environment fixes the count (OPENBLAS_NUM_THREADS,
// GOTO_NUM_THREADS or OMP_NUM_THREADS) or the BLAS is not OpenBLAS. Returns whether it set it.
bool set_blas_threads_unless_fixed(int threads);

// One OpenBLAS thread per two cores and concurrent analysis: each analysis runs its error
// estimate's coarse solve beside the fine one, so more would oversubscribe the cores (on 2
// cores, 2 threads made `modes` 6 % slower in wall time and 54 % costlier in CPU, spinning).
int default_blas_threads(int concurrent_analyses = 1);

}  // namespace sloshfem
