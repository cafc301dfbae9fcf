// The 3-D mesher's automatic grading towards singular contact lines (a dome filled above its
// equator, a tilted wall): the size field joined to the mesh's, and its cells for the mesh estimate
// (docs/performance.md, "Contact lines above a dome's equator").
#pragma once
#include <vector>

#include "fem/cgal_mesher.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "fem/singular_edges.hpp"

namespace sloshfem {

// Zone of the grading around the contact lines: kContactZoneWavelengths / k_max (k_max the highest
// graded mode's wavenumber), at most half the liquid's depth along gravity.
double contact_line_zone(const TankGeometry& geometry, const SurfacePlane& plane, double k_max);

// Joins contact_line_size_field of the singular contact lines among `edges` (found on the liquid's
// boundary) to `size`, with the free-surface size summary.surface_size at the line; where the zone is
// too small to grade them, their exponent goes into summary.ungraded_singular_exponent instead (the
// estimate then extrapolates with their order).
void grade_contact_lines(const TankGeometry& geometry, const SurfacePlane& plane, const std::vector<SingularEdge>& edges,
                         double k_max, const MeshingOptions& options, SizeField& size, MeshingSummary& summary);

// For estimate_mesh: contact_line_grading_integral of the lines that grade_contact_lines would grade,
// found on the wall tessellated at `spacing` and clipped by the plane (their angles come from the
// exact wall, so a coarse tessellation serves).
double contact_grading_integral(const TankGeometry& geometry, const SurfacePlane& plane, double spacing, double k_max,
                                int order, double surface_size, const SizeField& outer);

}  // namespace sloshfem
