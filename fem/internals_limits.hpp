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

// Tank-frame extent of a tank placed by `origin` and `rot`: the radius of a cylinder about the axis
// holding it, its axial range, and the margin by which an internal's infinite radius or end is
// carried past it.
struct TankExtent {
  double radius = 0.0, bottom = 0.0, top = 0.0, margin = 0.0;
};
TankExtent tank_extent(const TankGeometry& tank, const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot);

// Throws InternalError for internal `index` of kind `kind`, whose point `p` lies outside the tank.
[[noreturn]] void refuse_sticking_out(int index, InternalKind kind, const Eigen::Vector3d& p);

// Throws InternalError (index -1 for the count) when there are more than kMaxInternals internals,
// when an annular internal of `tank` (placed by `origin` and the tank-frame rotation `rot`) has a
// feature below kMinFeatureRatio * tank.size_scale(), or when two annular internals overlap, touch
// or come closer than that, or when an annular internal's edge circles are not inside the tank.
// Analytic and sampled at 16 azimuths: no tessellation.
void check_internals_up_front(const TankGeometry& tank, const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot,
                              const std::vector<Internal>& internals);

// Throws InternalError for internal k when internal j < k or k is a `solid` and the two come
// within kMinFeatureRatio * tank.size_scale() of each other, as two annular internals may not
// (check_internals_up_front): "touches" at a clearance of 1e-9 of the tank's size or less. The
// clearance is sampled: each solid's exact signed distance at the other's tessellation vertices
// `points_j`, `points_k` (those inside the tank). Overlaps are refused before, by their volume.
void check_clearance(const TankGeometry& tank, const std::vector<Internal>& internals, std::size_t j, std::size_t k,
                     const TankGeometry& solid_j, const Eigen::MatrixX3d& points_j, const TankGeometry& solid_k,
                     const Eigen::MatrixX3d& points_k);

}  // namespace sloshfem
