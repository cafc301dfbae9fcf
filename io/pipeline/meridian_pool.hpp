// The meridian solve of a larger mode count kept for the coupling stage's rounds (pipeline.cpp):
// where the reduced model asks for twice and four times the modes (the highest mode still couples,
// or fewer than three m = 1 families are in), the rounds' modes are the leading ones of one solve
// instead of a solve per round (docs/performance.md, "Meridian mode rounds").
#pragma once
#include <vector>

#include "modal/axisymmetric_modes.hpp"
#include "modal/meridian_estimate.hpp"

namespace sloshfem {

// A fine solve for `count` 3-D modes and its order-raised estimate.
struct MeridianModePool {
  int count = 0;
  MeridianModes modes;
  MeridianErrorEstimate estimate;
};

// The columns of `modes` (ascending, as solve_meridian_modes gives them) a solve for `count` 3-D
// modes keeps: the leading ones up to `count`, the last pair completed. A solve for `count` has
// every one of them among its candidates (count m = 0 modes, (count + 1) / 2 of each m >= 1, the
// azimuthal numbers up to the first whose lowest mode lies above the count-th), so the two agree
// family for family.
std::vector<Eigen::Index> leading_meridian_columns(const MeridianModes& modes, int count);

// `modes` restricted to `columns` (eigenvalues, families, potentials); the rest (the m = 1
// solutions, the residual and factorisation counts of the solve) as they are.
MeridianModes meridian_columns(const MeridianModes& modes, const std::vector<Eigen::Index>& columns);

// The estimate of the modes `columns`, with its raised solve restricted to them.
MeridianErrorEstimate estimate_columns(const MeridianErrorEstimate& estimate, const std::vector<Eigen::Index>& columns);

}  // namespace sloshfem
