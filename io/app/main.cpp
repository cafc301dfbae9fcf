#include <malloc.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "io/app/cli.hpp"

namespace {

// Whether the kernel gives transparent huge pages to regions that ask for them (madvise or always).
bool huge_pages_available() {
  std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string line;
  return std::getline(mode, line) && line.find("[never]") == std::string::npos;
}

// The heap on transparent huge pages (glibc.malloc.hugetlb=1: glibc advises every heap extension):
// the solves touch fresh memory of a few hundred MB, one page fault per 4 kB page otherwise, and
// the baffled cylinder's `modes --accuracy 1e-8` took 54,000 faults and 0.3 s more CPU time than
// with 1,500 (docs/performance.md, "Page faults"). glibc reads its tunables only at startup, so a
// run without that tunable starts itself again with it; a tunable set by the user is kept, and a
// failed exec carries on as before.
void restart_with_huge_pages(char** argv) {
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = current ? current : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos || !huge_pages_available()) return;
  const std::string value = (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  if (current)
    setenv("GLIBC_TUNABLES", current, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

}  // namespace

int main(int argc, char** argv) {
  restart_with_huge_pages(argv);
  // The solves allocate and free large temporaries (sparse factors, dense surface blocks, mode
  // arrays) many times. Above glibc's default mmap threshold each is a fresh mapping whose pages
  // fault in again: a quarter of a baffled meridian run's CPU time was system time. Up to 256 MiB
  // they stay in the heap and are reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return sloshfem::run_cli(argc, argv);
}
