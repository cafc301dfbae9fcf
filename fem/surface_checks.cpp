#include "fem/surface_checks.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <boost/iterator/function_output_iterator.hpp>

#include <algorithm>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {

std::optional<std::pair<int, int>> first_self_intersection(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<Kernel::Point_3>;
  Mesh mesh;
  std::vector<Mesh::Vertex_index> vertices;
  vertices.reserve(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v) vertices.push_back(mesh.add_vertex({V(v, 0), V(v, 1), V(v, 2)}));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    // Face indices follow insertion order, so face f of the mesh is triangle f of F.
    if (mesh.add_face(vertices[F(f, 0)], vertices[F(f, 1)], vertices[F(f, 2)]) == Mesh::null_face())
      throw GeometryError(GeometryField::surface, "triangle " + std::to_string(f + 1) +
                                                      " cannot be added to an oriented manifold surface");
  }
  std::optional<std::pair<int, int>> first;
  const auto keep_first = [&first](const std::pair<Mesh::Face_index, Mesh::Face_index>& pair) {
    const int a = static_cast<int>(pair.first.idx()), b = static_cast<int>(pair.second.idx());
    const std::pair<int, int> ordered(std::min(a, b), std::max(a, b));
    if (!first || ordered < *first) first = ordered;
  };
  CGAL::Polygon_mesh_processing::self_intersections<CGAL::Sequential_tag>(
      faces(mesh), mesh, boost::make_function_output_iterator(keep_first));
  return first;
}

}  // namespace sloshfem
