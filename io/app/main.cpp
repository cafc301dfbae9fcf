#include <malloc.h>

#include "io/app/cli.hpp"

int main(int argc, char** argv) {
  // The solves allocate and free large temporaries (sparse factors, dense surface blocks, mode
  // arrays) many times. Above glibc's default mmap threshold each is a fresh mapping whose pages
  // fault in again: a quarter of a baffled meridian run's CPU time was system time. Up to 256 MiB
  // they stay in the heap and are reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return sloshfem::run_cli(argc, argv);
}
