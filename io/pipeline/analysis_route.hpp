// The two FE routes of an analysis behind one interface: the 3-D volume mesh
// (io/pipeline/route_3d.cpp) and the meridian problems of a tank of revolution whose axis is along
// the apparent gravity (io/pipeline/pipeline_axisymmetric.cpp). run_analysis (io/pipeline/pipeline.hpp)
// chooses the route once, at the mesh stage, stores it in TankAnalysis::route, and runs the parts
// both routes share around the route's own: the checks before the modes, the damping stage, and the
// reduced model with everything built on it.
#pragma once
#include "coupling/damping.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// Free-surface unknowns of a route's mesh and the most sloshing modes its eigen-solver can give.
struct ModeCapacity {
  long long surface_dofs = 0;
  long long max_modes = 0;
};

class AnalysisRoute {
 public:
  virtual ~AnalysisRoute() = default;
  // After the geometry and the plane: the liquid mesh, has_free_surface, the resolved sizes and
  // the mesh's timing; the checks before meshing that depend on the route.
  virtual void mesh(TankAnalysis& a, const ProgressFunction& progress) const = 0;
  // The FE space and operators of the route.
  virtual void fe(TankAnalysis& a, const ProgressFunction& progress) const = 0;
  // Sloshing modes in 3-D body-frame terms (modes, quantities, lambda_error_estimate when asked),
  // before the damping stage; the owner has checked the free surface and the mode count.
  virtual void modes(TankAnalysis& a, const ProgressFunction& progress) const = 0;
  // The Stokes-Zhukovsky quantities and the LiquidCoupling; the owner builds the rest.
  virtual void liquid_coupling(TankAnalysis& a, const ProgressFunction& progress) const = 0;
  // What the mesh built by `mesh` and `fe` can carry (check_mode_count).
  virtual ModeCapacity mode_capacity(const TankAnalysis& a) const = 0;
  // The dissipation integrals of the modes for the boundary-layer damping estimate.
  virtual void dissipation_integrals(const TankAnalysis& a, ModeDissipationIntegrals& in) const = 0;
};

const AnalysisRoute& three_d_route();
const AnalysisRoute& meridian_route();

}  // namespace sloshfem
