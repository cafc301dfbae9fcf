// Wall time of a computation, for the timings every stage records.
#pragma once
#include <chrono>

namespace sloshfem {

// Seconds of steady-clock time since `start`.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace sloshfem
