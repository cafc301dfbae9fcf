// Ring-baffle damping of the modes of a baffled upright cylinder (coupling/baffle_damping.hpp),
// added to the damping estimate of the damping stage.
#pragma once
#include "coupling/damping.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// Wave height at the wall at which the amplitude-dependent correlation is evaluated, as a fraction
// of the tank radius (docs/damping.md): zeta scales as its square root for other amplitudes.
inline constexpr double kBaffleReferenceWaveRatio = 0.1;

// For an upright circular cylinder (axis along the apparent gravity) with ring baffles reaching the
// wall, sets ModeDampingEstimate::ring_baffle on the modes of the lowest (first lateral) pair to
// the sum of Miles' correlation over the wetted baffles and adds it to their zeta; notes say where
// it was applied and when a baffle lies outside the correlation's range. No-op otherwise.
void add_ring_baffle_damping(const TankAnalysis& a, DampingEstimate& d);

}  // namespace sloshfem
