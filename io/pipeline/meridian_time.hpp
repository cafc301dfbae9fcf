// The time budget of the meridian path (TankAnalysis::time_limit), decided before the section is
// meshed, as route_3d.cpp's predicted_run_seconds does for the 3-D path (docs/hardening.md, "Time
// budget of the meridian path").
#pragma once
#include "fem/meridian_mesh.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// The unknowns behind a meridian analysis's cost, predicted from its sizing before meshing.
struct MeridianWork {
  double triangles = 0.0;          // of the section (estimated_meridian_triangles)
  int order = 2;                   // of the solve; the error estimate's solve has order + 1
  double surface_nodes = 0.0;      // n_G of the solve on Gamma0
  double azimuthal_numbers = 0.0;  // m = 0, 1, ... solved for the requested modes
  int modes = 0;                   // 3-D modes requested
};

// Predicted work of analysis `a` meshed with `options` into about `triangles` triangles: n_G is
// the free-surface radius over the surface edge length, times the order, and the azimuthal numbers
// reach k_max R (the wavenumber of the last requested mode times the free-surface radius; the m-th
// family starts near k R = m on a disc).
MeridianWork meridian_work(const TankAnalysis& a, const MeridianFrame& frame, const MeridianMeshOptions& options,
                           double triangles);

// Predicted wall time [s] of mesh + modes + error estimate + coupling on the meridian path (mesh
// only when `mesh_only`): per azimuthal number, for the solve and its order-raised partner, the
// dense surface eigenproblem (n_G^3) and the potentials of its modes (nodes times modes).
double predicted_meridian_seconds(const MeridianWork& w, bool mesh_only);

// OverTimeLimit before meshing when predicted_meridian_seconds exceeds a.time_limit (no check
// when it is 0), blaming --modes / analysis.modes when ten modes would fit, else the sizing.
void check_meridian_time(const TankAnalysis& a, const MeridianWork& w);

}  // namespace sloshfem
