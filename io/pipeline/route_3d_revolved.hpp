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
#include <functional>

#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// The revolved mesh's meridian section (scaled_meridian_mesh of io/pipeline/pipeline_axisymmetric.hpp
// at `scale`) and its part of the eigenvalue error, found on the section alone: the meridian
// route's modes on it, on the section `ratio` times finer and on the one `ratio` times coarser (the
// estimate's partner's section). The section's part of the 3-D error is the meridian error of its
// section (ring baffle: 1.169e-5 on the section, 1.16e-5 revolved over 16 sectors).
struct RevolvedSection {
  double scale = 1.0, ratio = 1.5;
  Eigen::VectorXi m;                  // azimuthal numbers of the meridian modes, ascending in lambda
  Eigen::VectorXd finer, fine, coarse;  // their eigenvalues at scale / ratio, scale and scale * ratio
  // Per meridian mode: the observed order p = log((coarse - fine) / (fine - finer)) / log(ratio)
  // (NaN where the shifts are negligible: p = 6 is taken) and the relative estimate
  // (coarse - fine) / (ratio^p - 1) / fine.
  Eigen::VectorXd estimate, observed_order;
  // Whether every covered mode whose shift is not negligible has an observed order in
  // [kMinSectionOrder, kMaxSectionOrder] (3 to 8): its shifts then follow a power law.
  bool asymptotic = false;
  // The leading meridian modes that make up the requested 3-D modes (the others, solved for the
  // partner's extra modes, are neither checked nor aimed at).
  Eigen::Index covered = 0;
  double worst_estimate() const { return covered > 0 ? estimate.head(covered).maxCoeff() : 0.0; }
};

// The section for a section error of `target` on the first `modes` 3-D modes (solved for
// `modes` + kPartnerExtraModes, the partner's count): a probe at scale 1
// and `ratio` gives the scale for the target (its error goes like scale^6); a scale whose observed
// order is off, or whose estimate is over 1.25 target, is reduced by sqrt(ratio) (down to ratio^-3);
// one below half the target is then stepped up at its smallest observed order where that larger
// one passes the same checks.
RevolvedSection size_revolved_section(const TankAnalysis& m, int modes, double ratio, double target);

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

// The mesh stage of the 3-D route on a.revolved_domain: the sectors for half of mesh.accuracy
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
// Richardson at order kSectorErrorOrder against the partner once the partner's section shift is
// taken out (revolved_error_estimates, modal/error_estimate.hpp). Trusted where the section's
// observed orders are asymptotic; throws NumericalError when the partner could not be solved.
void estimate_revolved_errors(TankAnalysis& a);

}  // namespace sloshfem
