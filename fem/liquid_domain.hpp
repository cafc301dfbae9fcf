// Liquid domain of a tank with internal hardware (ring baffles, discs, tubes, closed solids):
// the tank minus its internals, as a TankGeometry, so that the fill, the exact moments, meshing
// and curved P2 see the wetted region (docs/geometry.md, "Internal hardware").
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fem/cgal_mesher.hpp"
#include "fem/geometry.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// Geometry of `tank` (built from `shape`, whose origin and axis place the internals) minus the
// internals. Throws InternalError for an internal with inconsistent sizes, one that sticks out of
// the tank or lies outside it, two that overlap, or internals that cut the liquid into pieces.
// With `meridian_up` (the apparent gravity's up direction, given when the meridian path may take
// the tank) on a tank where coaxial_section_applies (fem/coaxial_section.hpp), a coaxial domain:
// the same checks on the meridian section, exact moments and sections by planes normal to the
// axis, and no tessellation or boolean until something 3-D asks for one.
std::unique_ptr<TankGeometry> make_liquid_domain(std::unique_ptr<TankGeometry> tank, const TankShape& shape,
                                                 const std::vector<Internal>& internals,
                                                 const std::optional<Eigen::Vector3d>& meridian_up = std::nullopt);

// Whether `geometry` is a coaxial domain of make_liquid_domain.
bool is_coaxial_domain(const TankGeometry& geometry);

// InternalError naming the internal that separates the liquid below the free surface `plane` into
// several pieces (the free surface plus internals can do so where neither alone does). No-op for a
// geometry without internals.
void check_liquid_connected(const TankGeometry& geometry, const SurfacePlane& plane);

// Edge-length bound near the internals (docs/geometry.md, "Meshing thin internals"):
// kInternalSizeFraction times the internal's local feature size s (the smaller of its own thickness
// and the liquid gap between it and the rest of the boundary below `plane`) on its surface, growing
// by kInternalSizeGrowth per unit distance from it. Empty for a geometry without internals. Twice the
// thickness meshed every R/50 ring, disc and tube tried; three times did not (a wide ring).
inline constexpr double kInternalSizeFraction = 2.0;
inline constexpr double kInternalSizeGrowth = 1.0;
SizeField internals_size_field(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface);

// The tank without its internals: the tank of a liquid domain, else `geometry` itself.
const TankGeometry& bare_tank(const TankGeometry& geometry);

// Distance from x to the nearest internal's surface (the magnitude of its implicit function, a
// distance near the surface); +infinity for a geometry without internals.
double distance_to_internals(const TankGeometry& geometry, const Eigen::Vector3d& x);

// Integral over the liquid below `plane` of s(x)^-3 - outer(x)^-3 where the internals' size field s
// is the smaller (outer empty: no bound): the element density that the refinement near the
// internals adds to a mesh of edge length `outer`, integrated along the normals of each internal's
// wetted faces and around its edges (docs/geometry.md, "Mesh estimate"). 0 without internals.
double internals_refinement_integral(const TankGeometry& geometry, const SurfacePlane& plane, bool has_free_surface,
                                     const SizeField& outer);

}  // namespace sloshfem
