// The 3-D route's revolved mesh (docs/performance.md, "Revolved meshes on the 3-D path"): on a
// tank of revolution whose apparent gravity is along its axis and whose internals are all coaxial
// (ring baffles, discs, tubes: the tanks the meridian path takes, TankAnalysis::revolved_domain),
// the 3-D mesh is the meridian path's graded triangulation revolved over equal sectors into curved
// P3 tetrahedra (fem/revolved_mesh.hpp) instead of CGAL's isotropic Mesh_3 one. Near an internal's
// rim the tetrahedra are fine across the rim and long along it, which restores the order-6 rate
// that isotropic grading cannot give at an edge singularity. The FE assembly, the eigensolver and
// the coupling run unchanged.
#pragma once
#include <functional>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// Sectors for the relative eigenvalue error `accuracy` on modes up to azimuthal number m_max (the
// mesh stage takes it from a coarse meridian solve of the tank, else from
// revolved_max_azimuthal_number): the
// P3 interpolation of cos(m theta) over sectors of angle dtheta costs about kRevolvedAzimuthalError
// (m dtheta)^6 of the eigenvalue, held to half the request (the meridian sizes take the rest).
int revolved_sectors(double accuracy, int max_azimuthal_number);

// Largest azimuthal number among the first `modes` sloshing modes of the tank's free surface:
// the largest m whose first root of J_m' (McMahon's expansion) stays within k_N R, k_N the Weyl
// wavenumber of mode `modes` (fem/mesh_sizing.hpp) and R the free surface's equivalent radius.
int revolved_max_azimuthal_number(const TankGeometry& geometry, const SurfacePlane& plane, int modes);

// The mesh stage of the 3-D route on a.revolved_domain: the meridian mesh for 10 times
// mesh.accuracy (at most 1e-2), revolved over revolved_sectors; fills a.mesh, a.space (P3, built
// here: TankAnalysis::revolved_sectors tells the FE stage), a.mesh_summary (the meridian's surface
// and bulk sizes) and the timing. `check` gets the predicted counts before the revolved mesh is
// built (the memory and time guards; it throws to refuse).
void mesh_revolved(TankAnalysis& a, const std::function<void(const MeshEstimate&)>& check);

// Starts the error estimate's coarse partner on its own thread (a.coarse_modes): every meridian
// size kRevolvedCoarsening times larger and the sectors fewer by the same ratio (its
// CoarseModes::surface_size is the fine one's times the ratio actually used). No coupling is kept
// for the shape bars: coupling-stage bars say the coarse coupling is missing.
void start_revolved_coarse_modes(TankAnalysis& a);

// Richardson estimates of the eigenvalues at the order 2p = 6 against the coarse partner, marked
// not trusted (the note says why: measured 0.03 to 0.64 of the true errors on a ring baffle,
// benchmarks/revolved_modes.cpp --ratio 1.5); throws NumericalError when the partner could not
// be solved.
void estimate_revolved_errors(TankAnalysis& a);

}  // namespace sloshfem
