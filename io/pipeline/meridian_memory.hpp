// The meridian path's memory guards: its peak resident memory predicted from the section's
// triangle count, and the refusals before meshing and before the eigen-solves (the 3-D path's are
// in io/pipeline/memory_guard.hpp).
#pragma once
#include <Eigen/Core>

#include "fem/meridian_mesh.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// Peak resident memory [bytes] of a meridian analysis of `triangles` triangles of order `order`,
// its order-raised estimate solve and picture mesh included.
double predicted_meridian_peak_bytes(double triangles, int order);

// InputError before meshing when a section of about `triangles` triangles of order `order` would
// not fit in memory (a.memory_limit, else the memory available), naming the mesh setting.
void check_meridian_memory(const TankAnalysis& a, double triangles, int order);

// InputError before the eigen-solves when the section and the mode shapes on the picture mesh
// (`picture_vertices`, 0 without one) would not fit in memory, blaming the mode count.
void check_meridian_mode_memory(const TankAnalysis& a, const MeridianMesh& section, Eigen::Index picture_vertices);

}  // namespace sloshfem
