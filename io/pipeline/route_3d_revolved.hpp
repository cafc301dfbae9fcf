// The 3-D route's revolved mesh (docs/performance.md, "Revolved meshes on the 3-D path"): on a
// tank of revolution whose apparent gravity is along its axis and whose internals are all coaxial
// (ring baffles, discs, tubes: the tanks the meridian path takes, TankAnalysis::revolved_domain),
// the 3-D mesh is the meridian path's graded triangulation revolved over equal sectors into curved
// P3 tetrahedra (fem/revolved_mesh.hpp) instead of CGAL's isotropic Mesh_3 one. Near an internal's
// rim the tetrahedra are fine across the rim and long along it, which restores the order-6 rate
// that isotropic grading cannot give at an edge singularity. The FE assembly, the eigensolver and
// the coupling run unchanged.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "io/pipeline/pipeline.hpp"
#include "modal/axisymmetric_modes.hpp"
#include "modal/meridian_estimate.hpp"

namespace sloshfem {

// The revolved mesh's meridian section (scaled_meridian_mesh of io/pipeline/pipeline_axisymmetric.hpp
// at `scale`) and its part of the eigenvalue error. That part is the meridian (2-D) error of the
// section (ring baffle: 1.169e-5 on the section, 1.16e-5 revolved over 16 sectors), so it is
// measured: the section's meridian modes against the meridian route's run on the tank at a
// thousandth of the request.
struct RevolvedSection {
  double scale = 1.0, ratio = 1.5;  // ratio: the estimate partner's sectors and section scale
  Eigen::VectorXi m, radial;        // azimuthal numbers and radial indices of the meridian modes, ascending in lambda
  // Their eigenvalues on the section, on the partner's section (scale * ratio) and in the reference
  // (NaN where one lacks the mode), and the section's relative errors |fine / reference - 1|.
  Eigen::VectorXd fine, coarse, reference, estimate;
  // The leading meridian modes that make up the requested 3-D modes (the others, solved for the
  // partner's extra modes, are not aimed at).
  Eigen::Index covered = 0;
  bool reference_trusted = false;  // the reference's own estimate is trusted on every covered mode
  // The largest section error of the covered modes (infinite where one has no reference).
  double worst_estimate() const {
    double worst = 0.0;
    for (Eigen::Index k = 0; k < covered; ++k)
      worst = std::isfinite(estimate[k]) ? std::max(worst, estimate[k]) : std::numeric_limits<double>::infinity();
    return worst;
  }
};

// The meridian route's own run on the tank at a thousandth of problem.mesh.accuracy (order auto,
// with its order-raised estimate) for `modes` 3-D modes and the partner's extra ones; empty when it
// fails (the mesh stage then takes m_max from revolved_max_azimuthal_number and leaves the estimate
// untrusted).
std::optional<TankAnalysis> meridian_reference(const TankProblem& problem, int modes);

// The section for a section error of `target` on the first `modes` 3-D modes, against the meridian
// route's `reference` modes and their `reference_error` (solved for `modes` + the partner's extra
// modes): the error at scale 1 gives a first scale (errors go like scale^6), and each scale
// whose error is over the target steps down by sqrt(ratio); fills `coarse` at scale * ratio.
RevolvedSection size_revolved_section(const TankAnalysis& m, const MeridianModes& reference,
                                      const MeridianErrorEstimate& reference_error, int modes, double ratio,
                                      double target);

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

// The mesh stage of the 3-D route on a.revolved_domain: the meridian route's run at a thousandth of
// mesh.accuracy (m_max and the section's reference), the sectors for half of mesh.accuracy
// (revolved_sectors), the meridian section for a third of it (size_revolved_section, with the
// partner's ratio of sectors), the section revolved; fills a.mesh, a.space (P3, built here:
// TankAnalysis::revolved_sectors tells the FE stage), a.revolved_section, a.mesh_summary (the
// section's surface and bulk sizes) and the timing. `check` gets the predicted counts before the
// revolved mesh is built (the memory and time guards; it throws to refuse).
void mesh_revolved(TankAnalysis& a, const std::function<void(const MeshEstimate&)>& check);

// Sectors of the estimate's partner for `sectors`: about kRevolvedCoarsening times fewer.
int revolved_partner_sectors(int sectors);

// Starts the error estimate's coarse partner on its own thread (a.coarse_modes): the sectors of
// revolved_partner_sectors and the section a.revolved_section->ratio times coarser (its
// CoarseModes::surface_size is the fine one's times that ratio). No coupling is kept for the shape
// bars: coupling-stage bars say the coarse coupling is missing.
void start_revolved_coarse_modes(TankAnalysis& a);

// The eigenvalues' relative error estimates as the sum of the section's part (a.revolved_section,
// matched to each 3-D mode by azimuthal number and nearest eigenvalue) and the sectors' part, by
// Richardson at order kSectorErrorOrder (4.5) against the partner once the partner's section shift is
// taken out (revolved_error_estimates, modal/error_estimate.hpp). Trusted where the meridian
// reference's own estimate is; throws NumericalError when the partner could not be solved.
void estimate_revolved_errors(TankAnalysis& a);

}  // namespace sloshfem
