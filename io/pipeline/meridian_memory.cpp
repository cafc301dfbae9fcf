#include "io/pipeline/meridian_memory.hpp"

#include <cstdio>
#include <string>

#include "fem/errors.hpp"
#include "fem/number_format.hpp"
#include "io/pipeline/memory_guard.hpp"
#include "io/pipeline/stage_guard.hpp"

namespace sloshfem {

// Peak resident memory of a meridian analysis of that many triangles of order p, the order-raised
// estimate solve and the picture mesh included. Measured for P2 with the former two coarser
// estimate meshes (48 MB at 12,371 triangles, 177 MB at 50,205 and 608 MB at 200,554:
// cylinder.yaml, --size 0.02 / 0.01 / 0.005, about 3.2 kB per triangle for 1.31 times the P2
// nodes), scaled by the nodes of the solve and its raised partner, p^2 + (p + 1)^2 per triangle.
double predicted_meridian_peak_bytes(double triangles, int order) {
  const double nodes = double(order * order + (order + 1) * (order + 1)) / (1.3125 * 4.0);
  return 30e6 + 3.2e3 * nodes * triangles;
}

// InputError before meshing when the meridian mesh would not fit in memory (the 3-D guard of
// io/pipeline/pipeline.cpp, for the section).
void check_meridian_memory(const TankAnalysis& a, double triangles, int order) {
  const double limit = double(a.memory_limit > 0 ? a.memory_limit : available_memory_bytes());
  const double peak = predicted_meridian_peak_bytes(triangles, order);
  if (peak <= limit) return;
  const MeshOptions& mesh = a.problem.mesh;
  const std::string field = mesh.size > 0           ? "mesh.size: " + format_number(mesh.size)
                            : mesh.surface_size > 0 ? "mesh.surface_size: " + format_number(mesh.surface_size)
                                                    : "mesh.accuracy: " + format_number(mesh.accuracy);
  char count[64];
  std::snprintf(count, sizeof count, "%.3g", triangles);
  throw InputError(a.problem.source_file + ": " + field + " needs about " + count +
                   " meridian triangles and " + format_bytes(peak) + " of memory before meshing, more than the " +
                   format_bytes(limit) + (a.memory_limit > 0 ? " of --max-memory" : " available") +
                   " (expected a coarser mesh setting)");
}

// Bytes per picture-mesh vertex and mode held by the mode shapes on the revolved mesh: the
// potential, the section values it is evaluated from and the text of modes.vtu. Measured 67 B on
// the capsule and 116 B on the half-full sphere (peak resident memory from 50 to 200 modes; the
// sphere's section also grows with the modes), rounded up: 900 modes on the sphere peaked at
// 1.38 GB where the section alone predicted 60 MB.
constexpr double kPictureBytesPerVertexAndMode = 180.0;

// InputError before the eigen-solves when the section and the mode shapes on the picture mesh
// (`picture_vertices`, 0 without one) would not fit in memory, blaming the mode count.
void check_meridian_mode_memory(const TankAnalysis& a, const MeridianMesh& section, Eigen::Index picture_vertices) {
  if (a.mesh_only || picture_vertices == 0) return;
  const double limit = double(a.memory_limit > 0 ? a.memory_limit : available_memory_bytes());
  const double shapes = kPictureBytesPerVertexAndMode * double(picture_vertices) * a.problem.modes;
  const double peak = predicted_meridian_peak_bytes(double(section.triangles.rows()), section.order) + shapes;
  if (peak <= limit) return;
  throw InputError(modes_blame(a.problem) + std::to_string(a.problem.modes) + " modes need about " +
                   format_bytes(peak) + " of memory, " + format_bytes(shapes) + " of it for their shapes on the " +
                   std::to_string(picture_vertices) + "-vertex picture mesh, more than the " + format_bytes(limit) +
                   (a.memory_limit > 0 ? " of --max-memory" : " available") + " (expected fewer modes)");
}

}  // namespace sloshfem
