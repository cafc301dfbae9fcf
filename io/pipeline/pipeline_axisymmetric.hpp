// The meridian (azimuthal Fourier) route of the analysis chain, for tanks of revolution whose
// axis is along the apparent gravity: the stages of io/pipeline/pipeline.hpp dispatch here and fill the
// same TankAnalysis fields (modes and quantities in 3-D body-frame terms, Stokes-Zhukovsky,
// coupling, timings, a revolved 3-D mesh for the pictures), so everything downstream is shared.
#pragma once
#include <string>

#include "coupling/axisymmetric_coupling.hpp"
#include "fem/meridian_mesh.hpp"
#include "fem/meridian_revolve.hpp"
#include "io/pipeline/pipeline.hpp"
#include "modal/axisymmetric_modes.hpp"

namespace sloshfem {

struct MeridianAnalysis {
  MeridianMesh mesh;               // the computational meridian mesh
  MeridianMesh coarse, coarsest;   // sizes x 2 and x 4, for the Richardson error estimate
  MeridianMesh display;            // the picture mesh, revolved into TankAnalysis::mesh
  RevolvedMesh revolved;
  int sectors = 0;                 // angles of the revolved mesh
  MeridianModes modes, coarse_modes, coarsest_modes;
  MeridianModeExpansion expansion;
  MeridianStokesZhukovsky stokes_zhukovsky;
};

// Why the meridian route cannot run this tank (empty when it can): the shape is not a body of
// revolution, its axis is not parallel to the gravity within 1e-12, or the meridian section is
// not bounded by one wall radius per height.
std::string axisymmetric_refusal(const TankGeometry& geometry, const SurfacePlane& plane, const std::string& source_file);

// Chooses the route for a.problem.method (auto: axisymmetric exactly when the tank has no
// internals and axisymmetric_refusal is empty) and records it in a.method, with the reason in
// a.method_reason. Throws InputError naming the reason when axisymmetric is
// asked for a tank the meridian route cannot run.
bool use_axisymmetric_method(TankAnalysis& a);

// The stages of the meridian route (same contracts as run_*_stage).
void run_meridian_mesh_stage(TankAnalysis& a, const ProgressFunction& progress);
void run_meridian_fe_stage(TankAnalysis& a, const ProgressFunction& progress);
void run_meridian_modes_stage(TankAnalysis& a, const ProgressFunction& progress);
// Stokes-Zhukovsky quantities and LiquidCoupling only; run_coupling_stage builds the rest.
void run_meridian_coupling_stage(TankAnalysis& a, const ProgressFunction& progress);

}  // namespace sloshfem
