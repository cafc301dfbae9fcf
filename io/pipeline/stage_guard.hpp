// Checks decided before the pipeline's expensive stages, and the guard that turns a library's
// failure inside a stage (CGAL assertion, std::bad_alloc, a raw exception) into one line naming
// the stage (docs/hardening.md).
#pragma once
#include <functional>
#include <string>

#include "fem/liquid_mesh.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

struct TankAnalysis;

// Everything about the fill that needs the geometry but not the mesh: the fill lies inside the
// tank (free_surface_plane), and the liquid depth along gravity is at least limits::kLength.low
// and at least the mesh edge length it will be meshed with (mesh.size for a uniform mesh,
// mesh.surface_size for a graded one), since the mesher cannot fit a layer thinner than its
// elements. Throws InputError naming fill.* (or the command-line option that set the fill).
void check_before_meshing(const TankProblem& problem);
// The same with the problem's geometry (tank_geometry(problem)) already built: the liquid domain
// of a tank with internals costs CGAL booleans, so load_tank builds it once for both.
void check_before_meshing(const TankProblem& problem, const TankGeometry& geometry);

// After the FE stage: the eigen-solver needs count <= n_G - 2 free-surface dofs (3-D path), or the
// meridian eigen-solves enough modes over their azimuthal numbers. Throws InputError naming
// analysis.modes (or --modes, problem.modes_source) and the limit for this mesh.
void check_mode_count(const TankAnalysis& a);

// "<file>: analysis.modes: " or "command line: --modes: " (problem.modes_source), the start of a
// message about the mode count.
std::string modes_blame(const TankProblem& problem);

// Mesh_3 meshes carried up to 9 times the free-surface dofs estimate_mesh predicts for them (a layer
// as deep as mesh.size, box edges; 45 meshes of the bundled tanks, P1 and P2, docs/hardening.md):
// a mode count needing more than this many times the estimate is out of reach of the settings.
inline constexpr double kSurfaceDofsMargin = 16.0;

// Before meshing (3-D path): InputError naming analysis.modes (or --modes) when problem.modes + 2
// exceeds kSurfaceDofsMargin times the free-surface dofs estimate_mesh predicts, so that only a
// count no mesh of these settings could carry is refused; check_mode_count stays the exact test.
// Does nothing without a free surface or for TankAnalysis::mesh_only.
// `sizing` names the setting that sized the mesh, with its value ("mesh.size 0.5").
void check_estimated_mode_count(const TankAnalysis& a, const MeshEstimate& estimate, const std::string& sizing);

// Before meshing (3-D path): InputError naming the fill when the free surface is narrower than a
// quarter of its edge length `surface_size`: width 2 A / P (area over perimeter: the width of a
// strip, the radius of a disc), as in a nearly full horizontal cylinder or sphere or a slot-like
// tank; no mesh narrower than that was seen to work (docs/hardening.md). Not for mesh_only.
void check_free_surface_width(const TankAnalysis& a, double surface_size, const std::string& sizing);

// Routes CGAL warnings (printed to stderr by default, several lines each) to a counter that
// run_guarded reports in one line. Call once at start-up.
void install_library_handlers();

// Runs `stage`; InputError, DataError, NumericalError and Cancelled pass through, std::bad_alloc and every other
// exception (CGAL's Failure_exception included) become a NumericalError "<stage>: ...". CGAL
// warnings raised during the stage are printed as one line "warning: <stage>: ..." unless quiet.
void run_guarded(const std::string& stage, const std::function<void()>& run, bool quiet);

}  // namespace sloshfem
