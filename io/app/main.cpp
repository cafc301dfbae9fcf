#include <malloc.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstdlib>

#include "io/app/cli.hpp"

namespace {

// Backs the heap with transparent huge pages where the kernel leaves them to madvise (Debian's
// default): glibc's tunable glibc.malloc.hugetlb=1 does this, but only from the environment. The
// heap is grown once by a block just below the mmap threshold, marked MADV_HUGEPAGE and freed; it
// stays the heap's top (below the trim threshold), so the solves' allocations are carved from it
// and fault in 2 MiB at a time: on the sphere filled to 1.75 R (`modes --accuracy 1e-8 --modes
// 40`) 25,000 page faults became about 1,200. Only address space is reserved, nothing is touched, so it
// is skipped under an address-space limit (ulimit -v), whose headroom the memory guard reads.
void reserve_huge_page_heap(std::size_t bytes) {
  rlimit limit{};
  if (getrlimit(RLIMIT_AS, &limit) != 0 || limit.rlim_cur != RLIM_INFINITY) return;
  void* block = std::malloc(bytes);
  if (block == nullptr) return;
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t lo = (start + kHugePage - 1) & ~(kHugePage - 1), hi = (start + bytes) & ~(kHugePage - 1);
  if (hi > lo) madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
  std::free(block);
}

}  // namespace

int main(int argc, char** argv) {
  // The solves allocate and free large temporaries (sparse factors, dense surface blocks, mode
  // arrays) many times. Above glibc's default mmap threshold each is a fresh mapping whose pages
  // fault in again: a quarter of a baffled meridian run's CPU time was system time. Up to 256 MiB
  // they stay in the heap and are reused.
  constexpr int kHeapThreshold = 256 << 20;
  mallopt(M_MMAP_THRESHOLD, kHeapThreshold);
  mallopt(M_TRIM_THRESHOLD, kHeapThreshold);
  // Worker threads keep arenas of their own: one shared arena (M_ARENA_MAX 1) cut the sphere's page
  // faults at 1.75 R but cost more in lock contention between the meridian path's two workers
  // (40 modes at 1e-8: 1.03 to 1.18 s wall with it, 0.80 to 0.91 s without; docs/performance.md).
  reserve_huge_page_heap(std::size_t(kHeapThreshold) - (std::size_t{4} << 20));
  return sloshfem::run_cli(argc, argv);
}
