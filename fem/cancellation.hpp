// Cooperative cancellation of a computation that runs on another thread: its owner raises an
// atomic flag, and the computation checks it at its check points (between stages, inside its long
// loops) and throws Cancelled, so that it ends promptly and releases what it holds.
#pragma once
#include <atomic>
#include <string>

#include "fem/errors.hpp"

namespace sloshfem {

// Throws Cancelled naming `where` when `flag` is raised; a null flag is never raised.
inline void check_cancelled(const std::atomic<bool>* flag, const char* where) {
  if (flag && flag->load(std::memory_order_relaxed)) throw Cancelled(std::string(where) + ": cancelled");
}

}  // namespace sloshfem
