// The meridian path's time budget (io/pipeline/meridian_time.hpp).
#include "io/pipeline/meridian_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "fem/liquid_domain.hpp"
#include "fem/mesh_sizing.hpp"
#include "fem/number_format.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {

MeridianWork meridian_work(const TankAnalysis& a, const MeridianFrame& frame, const MeridianMeshOptions& options,
                           double triangles) {
  MeridianWork w;
  w.triangles = triangles;
  w.order = options.order;
  w.modes = a.problem.modes;
  if (!a.has_free_surface) return w;
  const double surface = a.plane.offset - frame.origin.dot(frame.up);
  const double radius =
      meridian_wall_radius(bare_tank(*a.geometry), frame, surface - 1e-9 * a.geometry->size_scale());
  // Mesh_2 splits a constrained boundary below its size bound: the free surface had 1.1 to 1.5
  // (mean 1.4) times radius / surface_size edges in the nine runs of predicted_meridian_seconds.
  constexpr double kMesh2SurfaceEdgeDensity = 1.4;
  w.surface_nodes = options.order * kMesh2SurfaceEdgeDensity * radius / options.grading.surface_size + 1.0;
  w.azimuthal_numbers = options.grading.k_max * radius + 1.0;
  return w;
}

double predicted_meridian_seconds(const MeridianWork& w, bool mesh_only) {
  // Fitted (relative least squares) to the modes stage of nine runs on the shared 2-core machine
  // under load 3 to 6 (docs/hardening.md, "Time budget of the meridian path": the sphere at 100 to
  // 900 modes and at 1e-8 with 100, the cylinder at 300 and 900, the capsule at 500, the conical
  // bulkhead at 300): within a factor 1.6 of the measured time from 6 s up, and under-reading the
  // few-second runs, whose fixed costs this leaves out. Meshing is not the cost here.
  constexpr double kMesh2TrianglesPerSecond = 4e4;
  constexpr double kDenseSecondsPerCube = 6e-9, kPotentialSecondsPerNodeMode = 3.5e-8;
  const double meshing = w.triangles / kMesh2TrianglesPerSecond;
  if (mesh_only || !(w.surface_nodes > 0.0)) return 1.0 + meshing;
  double modes = 0.0;
  for (const int q : {w.order, w.order + 1}) {
    const double nodes = 0.5 * q * q * w.triangles, surface = w.surface_nodes * q / w.order;
    const double per_m = std::min(std::ceil(0.5 * w.modes), surface);
    modes += w.azimuthal_numbers *
             (kDenseSecondsPerCube * surface * surface * surface + kPotentialSecondsPerNodeMode * nodes * per_m);
  }
  return 1.0 + meshing + modes;
}

void check_meridian_time(const TankAnalysis& a, const MeridianWork& w) {
  if (!(a.time_limit > 0)) return;
  const double seconds = predicted_meridian_seconds(w, a.mesh_only);
  if (seconds <= a.time_limit) return;
  // The mode count is to blame when ten modes would fit: the m-range of N modes grows like
  // sqrt(N) (Weyl's law on the free surface), and the mesh sized for N modes is kept.
  MeridianWork ten = w;
  ten.modes = std::min(w.modes, kAccuracyModes);
  ten.azimuthal_numbers = 1.0 + (w.azimuthal_numbers - 1.0) * std::sqrt(double(ten.modes) / std::max(w.modes, 1));
  const bool modes_drive = !a.mesh_only && predicted_meridian_seconds(ten, false) <= a.time_limit;
  const MeshOptions& mesh = a.problem.mesh;
  const std::string sizing = mesh.size > 0           ? "mesh.size: " + format_number(mesh.size)
                             : mesh.surface_size > 0 ? "mesh.surface_size: " + format_number(mesh.surface_size)
                                                     : "mesh.accuracy: " + format_number(mesh.accuracy);
  char counts[200];
  std::snprintf(counts, sizeof counts,
                "%.3g meridian triangles of order %d, %.3g free-surface nodes and %.3g azimuthal numbers, predicted "
                "%.3g s",
                w.triangles, w.order, w.surface_nodes, w.azimuthal_numbers, seconds);
  const std::string blame = modes_drive ? modes_blame(a.problem) + std::to_string(a.problem.modes) + " modes need"
                                        : a.problem.source_file + ": " + sizing + " needs";
  throw OverTimeLimit(blame + " about " + counts + ", over the time budget of " + format_number(a.time_limit) +
                      " s (expected " + (modes_drive ? "fewer modes" : "a coarser mesh setting") +
                      ", or a larger budget: --time-limit, --level-time in sweeps)");
}

}  // namespace sloshfem
