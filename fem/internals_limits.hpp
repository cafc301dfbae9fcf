// Limits on a tank's internal hardware that are decided before any tessellation, boolean or mesh
// (docs/geometry.md, "Limits on internals"): the count of internals and the smallest feature an
// annular internal may have next to the tank's size.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// At most this many internals: each adds booleans with the liquid surface and an overlap check
// with every other one, and a realistic tank has a handful of baffles.
inline constexpr std::size_t kMaxInternals = 32;
// The smallest feature of an annular internal (thickness, radial width, opening radius, the gap
// to the wall or to another annular internal) at least this fraction of the tank's size (its
// bounding-box diagonal). The mesh near an internal has edges of about twice its smallest
// feature (kInternalSizeFraction), so a feature of 1e-8 of the tank asks for a mesh no machine
// holds; the mesh-size estimate then decides the cost of what this admits.
inline constexpr double kMinFeatureRatio = 1e-3;

// Throws InternalError (index -1 for the count) when there are more than kMaxInternals internals,
// when an annular internal of `tank` (placed by `origin` and the tank-frame rotation `rot`) has a
// feature below kMinFeatureRatio * tank.size_scale(), or when two annular internals overlap, touch
// or come closer than that. Analytic and sampled at 16 azimuths: no tessellation.
void check_internals_up_front(const TankGeometry& tank, const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot,
                              const std::vector<Internal>& internals);

}  // namespace sloshfem
