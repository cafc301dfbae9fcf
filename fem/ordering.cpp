#include "fem/ordering.hpp"

#include <cholmod.h>

#include <algorithm>
#include <mutex>
#include <numeric>
#include <string>
#include <tuple>
#include <vector>

#include "fem/errors.hpp"
#include "fem/metis_lock.hpp"

namespace sloshfem {

namespace {

using Long = SuiteSparse_long;

// Local vertex pairs of the six edges of a tetrahedron, whose nodes follow the vertices (fe_space.hpp order).
constexpr int kEdgeVertices[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};


std::vector<Long> metis_vertex_order(const Eigen::MatrixXi& elements, int vertices) {
  cholmod_common common;
  cholmod_l_start(&common);
  common.print = 0;
  std::vector<Long> perm(vertices);
  cholmod_sparse* graph = nullptr;
  bool ok = false;
  try {
    graph = vertex_graph(elements, vertices, &common);
    const std::lock_guard<std::mutex> lock(metis_mutex());
    ok = cholmod_l_metis(graph, nullptr, 0, /*postorder=*/1, perm.data(), &common) != 0 &&
         common.status == CHOLMOD_OK;
  } catch (...) {
    cholmod_l_finish(&common);
    throw;
  }
  cholmod_l_free_sparse(&graph, &common);
  const int status = common.status;
  cholmod_l_finish(&common);
  if (!ok) throw NumericalError("vertex_graph_ordering: METIS failed (CHOLMOD status " + std::to_string(status) + ")");
  return perm;
}

}  // namespace

cholmod_sparse* vertex_graph(const Eigen::MatrixXi& elements, int vertices, cholmod_common* common) {
  std::vector<std::vector<Long>> rows(vertices);
  for (Eigen::Index t = 0; t < elements.rows(); ++t)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const int a = elements(t, i), b = elements(t, j);
        if (a <= b) rows[b].push_back(a);
      }
  Long nnz = 0;
  for (auto& column : rows) {
    std::sort(column.begin(), column.end());
    column.erase(std::unique(column.begin(), column.end()), column.end());
    nnz += Long(column.size());
  }
  cholmod_sparse* graph = cholmod_l_allocate_sparse(vertices, vertices, nnz, 1, 1, 1, CHOLMOD_PATTERN, common);
  if (graph == nullptr) throw NumericalError("vertex_graph_ordering: CHOLMOD could not allocate the vertex graph");
  auto* p = static_cast<Long*>(graph->p);
  auto* i = static_cast<Long*>(graph->i);
  p[0] = 0;
  for (int column = 0; column < vertices; ++column) {
    std::copy(rows[column].begin(), rows[column].end(), i + p[column]);
    p[column + 1] = p[column] + Long(rows[column].size());
  }
  return graph;
}

Eigen::VectorXi vertex_graph_ordering(const FeSpace& space) {
  const Eigen::Index n = space.nodes.rows();
  // Edge and face nodes follow the mesh vertices (fe_space.hpp), so the first of them counts the vertices.
  const int vertices = space.order >= 2 ? int(space.elements.rightCols(space.elements.cols() - 4).minCoeff()) : int(n);
  const std::vector<Long> vertex_perm = metis_vertex_order(space.elements, vertices);
  std::vector<Long> rank(vertices);
  for (int k = 0; k < vertices; ++k) rank[vertex_perm[k]] = k;
  // Sort key of every node: (rank of its earliest vertex, 0 for the vertex itself or 1 + rank of the
  // latest one for an edge or face node). All tetrahedra around an edge or face lie on one side of
  // a separator or in it, so placing the node with its earliest vertex keeps separators separating.
  std::vector<std::tuple<Long, Long, int>> key(n);
  for (int v = 0; v < vertices; ++v) key[v] = {rank[v], 0, v};
  for (Eigen::Index node = vertices; node < n; ++node) key[node] = {vertices, 0, int(node)};
  const int per = space.order - 1;
  for (Eigen::Index t = 0; t < space.elements.rows() && space.order >= 2; ++t) {
    for (int e = 0; e < 6; ++e) {
      const Long ra = rank[space.elements(t, kEdgeVertices[e][0])];
      const Long rb = rank[space.elements(t, kEdgeVertices[e][1])];
      for (int j = 0; j < per; ++j) {
        const int node = space.elements(t, 4 + per * e + j);
        key[node] = {std::min(ra, rb), 1 + std::max(ra, rb), node};
      }
    }
    for (int f = 0; f < 4 && space.order == 3; ++f) {
      Long lo = vertices, hi = 0;
      for (int i : kTetFaces[f]) {
        lo = std::min(lo, rank[space.elements(t, i)]);
        hi = std::max(hi, rank[space.elements(t, i)]);
      }
      const int node = space.elements(t, 16 + f);
      key[node] = {lo, 1 + hi, node};
    }
  }
  std::sort(key.begin(), key.end());
  Eigen::VectorXi perm(n);
  for (Eigen::Index k = 0; k < n; ++k) perm(k) = std::get<2>(key[k]);
  return perm;
}

}  // namespace sloshfem
