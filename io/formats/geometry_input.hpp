// The tank geometry and free-surface plane of a problem, with fem's GeometryErrors turned into
// one-line messages that name the tank-file key or the command-line option (io owns those names).
#pragma once
#include <memory>
#include <string>

#include "fem/geometry.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// Tank-file key of a geometry field ("tank.radius", "fill.height").
std::string tank_file_key(GeometryField field);

// TankGeometry::create(problem.shape) minus the internals (make_liquid_domain); a GeometryError
// becomes InputError "<file>: <key>: <problem>" (for a surface, the surface file follows the key).
// Unless `meridian` is false or analysis.method is 3d, a tank the meridian path takes with its
// internals gets a coaxial domain (fem/liquid_domain.hpp): checked on its section, no booleans.
std::unique_ptr<TankGeometry> tank_geometry(const TankProblem& problem, bool meridian = true);

// free_surface_plane for the problem's gravity and fill; a fill set on the command line
// (problem.fill_source) is blamed as "command line: <option>: <problem>".
SurfacePlane tank_free_surface(const TankProblem& problem, const TankGeometry& geometry);

}  // namespace sloshfem
