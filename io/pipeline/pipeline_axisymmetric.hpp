// The meridian (azimuthal Fourier) route of the analysis chain, for tanks of revolution whose
// axis is along the apparent gravity: run_analysis (io/pipeline/pipeline.hpp) dispatches here, and
// the route fills the same TankAnalysis fields (modes and quantities in 3-D body-frame terms,
// Stokes-Zhukovsky, coupling, timings, a revolved 3-D mesh for the pictures), so everything
// downstream is shared.
#pragma once
#include <optional>
#include <string>

#include "coupling/axisymmetric_coupling.hpp"
#include "fem/meridian_mesh.hpp"
#include "fem/meridian_revolve.hpp"
#include "io/pipeline/meridian_pool.hpp"
#include "io/pipeline/pipeline.hpp"
#include "modal/axisymmetric_modes.hpp"
#include "modal/meridian_estimate.hpp"

namespace sloshfem {

struct MeridianAnalysis {
  MeridianMesh mesh;               // the computational meridian mesh
  int graded_order = 0;            // the order its corners are graded for
  bool order_auto = false;         // its order was chosen for mesh.accuracy (mesh.order auto)
  MeridianMesh display;            // the picture mesh, revolved into TankAnalysis::mesh
  RevolvedMesh revolved;
  int sectors = 0;                 // angles of the revolved mesh
  MeridianModes modes;
  MeridianErrorEstimate estimate;  // the order-raised solve behind the error estimates
  MeridianModeExpansion expansion;
  MeridianStokesZhukovsky stokes_zhukovsky;
  // Modes the coupling stage's rounds may ask for (0: none beyond analysis.modes), and the solve
  // for that many while a round may still take its leading modes.
  int pool_modes = 0;
  std::optional<MeridianModePool> pool;
};

// Why the meridian route cannot run this tank (empty when it can): the shape is not a body of
// revolution, its axis is not parallel to the gravity within 1e-12, or the meridian section is
// not bounded by one wall radius per height.
std::string axisymmetric_refusal(const TankGeometry& geometry, const SurfacePlane& plane);

// Chooses the route for a.problem.method (auto: axisymmetric exactly when the tank has no
// internals and axisymmetric_refusal is empty) and records it in a.method, with the reason in
// a.method_reason. Throws InputError naming the reason when axisymmetric is
// asked for a tank the meridian route cannot run.
bool use_axisymmetric_method(TankAnalysis& a);

// The order-`order` meridian section of the 3-D route's revolved mesh (fem/revolved_mesh.hpp) for
// a.problem.mesh.accuracy (a.geometry the coaxial domain, a.plane and a.has_free_surface set, as
// after the meridian route's mesh stage): the meridian route's surface and bulk sizes and wall
// turning times `scale`, the corners graded for `order` over zones that do not depend on the sizes,
// and the element at a rim held to corner_accuracy times scale^(2 order), so that the section's part
// of the eigenvalue error goes like scale^(2 order) (docs/performance.md, "Revolved meshes").
MeridianMesh scaled_meridian_mesh(const TankAnalysis& a, int order, double scale);

// The stages of the meridian route are the MeridianRoute of io/pipeline/pipeline_axisymmetric.cpp
// (meridian_route(), io/pipeline/analysis_route.hpp), run by run_analysis.

}  // namespace sloshfem
