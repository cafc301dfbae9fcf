// METIS, which CHOLMOD runs for nested dissection, draws from one process-wide random generator
// (GKlib's) that each call reseeds: two threads ordering at once interleave their draws and get
// orderings that depend on timing (39 of 40 concurrent orderings of a 30^3 grid differed from the
// sequential one). Every CHOLMOD call that may run METIS holds this lock, so the error estimate's
// coarse solve and the fine one, or the levels of a parallel sweep, order as they would alone.
#pragma once
#include <mutex>

namespace sloshfem {

std::mutex& metis_mutex();

}  // namespace sloshfem
