// report.html: one self-contained modal report of a results.json (issue 7, deliverable 2) for a GNC
// or loads engineer. Inline CSS and inline SVG only: no script, no font, no image, no network.
//
// Every section is rendered from the blocks present in `results` (schema `sloshfem.results/1`,
// schemas/results.schema.json); a missing block, a missing key or a value of the wrong type never
// throws: the section says "not computed" (or shows what it could read). Every string taken from
// the JSON is HTML-escaped; every number is formatted with 5 significant digits (SI units); a
// non-finite number or a JSON null prints as an em dash; entries of a vector or matrix below 1e-8
// of its largest entry (and slosh masses below 1e-8 m_L) are mesh rounding noise and print as 0.
//
// D(omega) is C (i omega - A)^-1 B + D of the `state_space` block, evaluated by coupling's
// frequency_response (coupling/state_space.hpp) on a fine grid.
//
// The module lives in io/report/: format (the one number formatter, HTML escaping), json_view
// (tolerant JSON access), html (tables), svg, plots, sketch (equivalent-model sketch),
// tank_section (make_report_geometry), sections_* (one function per section) and report_html.
//
// Wiring in the CLI (io/pipeline/pipeline.hpp TankAnalysis a, after the modes stage):
//   const ReportGeometry g = make_report_geometry(*a.geometry, a.mesh, a.space.surface_nodes, a.modes.zeta);
//   out.write("report.html", render_report_html(results, g));
//
// Sections: summary; inputs echoed; liquid and free surface; mesh summary and quality; sloshing
// modes table and modal solver; free-surface elevation of the first 4 modes (coloured triangles,
// diverging colour map, legend); I_l vs frozen inertia (the Lomen comparison) and the
// Stokes-Zhukovsky quantities; reduced model and coupled modes; equivalent mechanical models
// (spring-mass and pendulum tables, fit quality, a to-scale sketch of the tank section with the
// fixed mass, the slosh masses and the pendulum hinges); dynamic mass D(omega) (log magnitude of
// a lateral and a pitch entry versus frequency, poles marked) and the state-space sizes; analytic
// validation; timings and software; any other top-level block, listed generically.
#pragma once
#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "io/report/format.hpp"

namespace sloshfem {

// Geometry the JSON does not carry, for the plots. Every field may be left empty (0 rows / NaN):
// the corresponding plot then says "not available" and the rest of the report is unchanged.
struct ReportGeometry {
  // --- Free surface Gamma0 (elevation plots).
  // n x 2: in-plane coordinates of the free-surface P1 vertices [m], (u, v) = (surface_axes.col(0) . x,
  // surface_axes.col(1) . x) for the body-frame position x.
  Eigen::MatrixX2d surface_points;
  // t x 3: free-surface triangles, row indices into surface_points (any orientation).
  Eigen::MatrixX3i surface_triangles;
  // n x K: column k is the elevation of mode k + 1 at surface_points (any normalisation; each plot is
  // scaled by its own max |elevation|). K may be smaller than the number of modes in the JSON.
  Eigen::MatrixXd surface_elevation;
  // Body-frame unit directions of the u and v axes of the plots: by default lateral_x (body x
  // projected normal to up) and up x lateral_x, the lateral axes of the equivalent models.
  Eigen::Matrix<double, 3, 2> surface_axes = (Eigen::Matrix<double, 3, 2>() << 1, 0, 0, 1, 0, 0).finished();

  // --- Tank section (equivalent-model sketch), in the plane through the liquid cg containing the
  // tank axis and the gravity direction (any lateral direction when they are parallel).
  // m x 2: closed polyline of the tank wall in that plane, (lateral, up) coordinates [m] =
  // (profile_lateral . x, profile_up . x); the last point need not repeat the first.
  Eigen::MatrixX2d tank_profile;
  // Up coordinate (profile_up . x) of the free-surface plane [m]; NaN: not drawn.
  double free_surface_height = std::numeric_limits<double>::quiet_NaN();
  // Body-frame unit directions of the sketch axes; body-frame positions of results.json (masses,
  // hinges, cg) are projected onto them.
  Eigen::Vector3d profile_lateral = Eigen::Vector3d::UnitX();
  Eigen::Vector3d profile_up = Eigen::Vector3d::UnitZ();
};

// Builds the ReportGeometry of an analysis from plain fem values.
// Inputs: geometry  exact tank (implicit function, for the section outline, traced by bisection
// along 720 rays from the liquid cg in the section plane; exact for star-shaped sections);
// mesh  liquid mesh (its free-surface facets and mesh.plane); surface_nodes  n_G sorted node indices
// of the free surface (FeSpace::surface_nodes: the mesh vertices keep their indices, P2 edge nodes
// come after them and are ignored); zeta  n_G x N free-surface mode shapes in the row order of
// surface_nodes (SloshModes::zeta), may be empty; max_modes  columns of zeta kept (default 4).
// Output: the P1 free surface (vertices of the tagged facets, compactly renumbered), the elevation
// of the first min(N, max_modes) modes at those vertices, the tank section and the free-surface
// height. A filled cavity (no free surface) gives an empty surface and a NaN height.
ReportGeometry make_report_geometry(const TankGeometry& geometry, const LiquidMesh& mesh,
                                    const Eigen::VectorXi& surface_nodes = Eigen::VectorXi(),
                                    const Eigen::MatrixXd& zeta = Eigen::MatrixXd(), int max_modes = 4);

// The whole report as one HTML document (UTF-8). Never throws on the content of `results`
// (only std::bad_alloc can escape).
std::string render_report_html(const nlohmann::json& results, const ReportGeometry& geometry = ReportGeometry());

}  // namespace sloshfem
