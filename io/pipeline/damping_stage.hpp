// The damping and flat-surface stage (docs/damping.md): per-mode boundary-layer damping
// estimates from the FE modes when the liquid's viscosity is known, the classical correlations
// where they apply, and the Bond / Galilei / Froude numbers.
#pragma once
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// Fills analysis.flow_regime and, with problem.kinematic_viscosity, analysis.damping: the integrals
// of the 3-D modes on the 3-D path, those of the meridian modes (fem/meridian_viscous.hpp) on the
// meridian path. Needs the modes stage.
void run_damping_stage(TankAnalysis& analysis);

}  // namespace sloshfem
