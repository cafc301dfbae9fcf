// Fill-reducing elimination order of the unknowns of an FE space, computed on the mesh's vertex
// graph and extended to the edge (and P3 face) nodes, so that METIS partitions a graph with an eighth
// of the P2 unknowns and a tenth of the edges (docs/performance.md, "Ordering").
#pragma once
#include <Eigen/Core>
#include <cholmod.h>

#include "fem/fe_space.hpp"

namespace sloshfem {

// perm (#N): perm(k) is the node eliminated k-th. The vertices follow METIS nested dissection of
// the vertex graph (CHOLMOD's cholmod_metis); each edge or face node comes right after the earliest
// of its vertices, so every separator of the vertex graph stays a separator of the P2 / P3 graph.
// For P1 it is the vertex ordering itself. Throws NumericalError when METIS fails.
Eigen::VectorXi vertex_graph_ordering(const FeSpace& space);

// Upper-triangular pattern (values 1) of the vertex adjacency of the tetrahedra `elements` (their first
// four columns, vertex indices below `vertices`), diagonal included; the caller frees it with `common`.
// Throws NumericalError when CHOLMOD cannot allocate it.
cholmod_sparse* vertex_graph(const Eigen::MatrixXi& elements, int vertices, cholmod_common* common);

}  // namespace sloshfem
