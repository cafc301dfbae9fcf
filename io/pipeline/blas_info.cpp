#include "io/pipeline/blas_info.hpp"
#include "io/pipeline/machine_resources.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <thread>

namespace sloshfem {

BlasInfo loaded_blas() {
  BlasInfo info;
  void* dgemm = dlsym(RTLD_DEFAULT, "dgemm_");
  Dl_info where{};
  if (dgemm == nullptr || dladdr(dgemm, &where) == 0 || where.dli_fname == nullptr) {
    info.vendor = "unknown";
    return info;
  }
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::canonical(where.dli_fname, error);
  info.library = error ? std::string(where.dli_fname) : resolved.string();
  // OpenBLAS exports its own configuration query; ATLAS and the reference BLAS do not, so they are
  // told apart by the Debian directory their alternative lives in.
  using ThreadQuery = int (*)();
  void* handle = dlopen(where.dli_fname, RTLD_NOW | RTLD_NOLOAD);
  void* threads = handle != nullptr ? dlsym(handle, "openblas_get_num_threads") : nullptr;
  if (threads != nullptr) {
    info.vendor = "OpenBLAS";
    info.threads = reinterpret_cast<ThreadQuery>(threads)();
  } else if (info.library.find("atlas") != std::string::npos) {
    info.vendor = "ATLAS";
  } else if (info.library.find("/blas/") != std::string::npos) {
    info.vendor = "reference";
  } else {
    info.vendor = "unknown";
  }
  if (handle != nullptr) dlclose(handle);
  return info;
}

bool set_blas_threads_unless_fixed(int threads) {
  for (const char* variable : {"OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS"})
    if (std::getenv(variable) != nullptr) return false;
  using ThreadSetter = void (*)(int);
  void* setter = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
  if (setter == nullptr) return false;
  reinterpret_cast<ThreadSetter>(setter)(std::max(1, threads));
  return true;
}

int default_blas_threads(int concurrent_analyses) {
  const int cores = available_workers();
  return std::max(1, cores / (2 * std::max(1, concurrent_analyses)));
}

}  // namespace sloshfem
