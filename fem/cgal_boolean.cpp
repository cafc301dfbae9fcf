// The only translation unit with CGAL's corefinement: exact-construction kernel, Surface_mesh in,
// Eigen arrays out.
#include "fem/cgal_boolean.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/boost/graph/Euler_operations.h>
// GCC 12 -O2 reports a false -Wmaybe-uninitialized inside CGAL 5.5's face-intersection callback
// (self_intersections.h, a temporary it constructs before use).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#pragma GCC diagnostic pop
#include <CGAL/Surface_mesh.h>

#include <queue>
#include <unordered_map>
#include <utility>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

Mesh to_mesh(const TriangleSurface& s) {
  Mesh mesh;
  std::vector<Mesh::Vertex_index> index(std::size_t(s.V.rows()));
  for (Eigen::Index i = 0; i < s.V.rows(); ++i)
    index[std::size_t(i)] = mesh.add_vertex(Point(s.V(i, 0), s.V(i, 1), s.V(i, 2)));
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    if (mesh.add_face(index[std::size_t(s.F(f, 0))], index[std::size_t(s.F(f, 1))], index[std::size_t(s.F(f, 2))]) ==
        Mesh::null_face())
      throw NumericalError("Boolean operation: an input surface is not an oriented 2-manifold (face " +
                           std::to_string(f) + ")");
  return mesh;
}

TriangleSurface to_surface(const Mesh& mesh) {
  TriangleSurface s;
  std::unordered_map<std::size_t, int> index;
  s.V.resize(Eigen::Index(mesh.number_of_vertices()), 3);
  int n = 0;
  for (auto v : mesh.vertices()) {
    const Point& p = mesh.point(v);
    s.V.row(n) << CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z());
    index[std::size_t(v)] = n++;
  }
  s.F.resize(Eigen::Index(mesh.number_of_faces()), 3);
  int f = 0;
  for (auto face : mesh.faces()) {
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) {
      if (k == 3) throw NumericalError("Boolean operation: a result face is not a triangle");
      s.F(f, k++) = index.at(std::size_t(v));
    }
    ++f;
  }
  return s;
}

// CGAL reports degenerate configurations (triple intersections, non-manifold features) by
// exceptions of its own: a numerical failure here, not a bug of the caller.
template <class Operation>
TriangleSurface boolean(const TriangleSurface& a, const TriangleSurface& b, const char* name, Operation operation) {
  Mesh A = to_mesh(a), B = to_mesh(b), out;
  bool ok = false;
  try {
    ok = operation(A, B, out);
  } catch (const std::exception& e) {
    throw NumericalError(std::string("Boolean ") + name + " of the tank and an internal failed: " + e.what());
  }
  if (!ok) throw NumericalError(std::string("Boolean ") + name + " of the tank and an internal failed (non-manifold result)");
  return to_surface(out);
}

}  // namespace

TriangleSurface refine_edges(const TriangleSurface& surface,
                             const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& split,
                             const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& place) {
  using Plain = CGAL::Simple_cartesian<double>::Point_3;
  using PlainMesh = CGAL::Surface_mesh<Plain>;
  using Edge = PlainMesh::Edge_index;
  PlainMesh mesh;
  std::vector<PlainMesh::Vertex_index> index(std::size_t(surface.V.rows()));
  for (Eigen::Index i = 0; i < surface.V.rows(); ++i)
    index[std::size_t(i)] = mesh.add_vertex(Plain(surface.V(i, 0), surface.V(i, 1), surface.V(i, 2)));
  for (Eigen::Index f = 0; f < surface.F.rows(); ++f)
    if (mesh.add_face(index[std::size_t(surface.F(f, 0))], index[std::size_t(surface.F(f, 1))],
                      index[std::size_t(surface.F(f, 2))]) == PlainMesh::null_face())
      throw NumericalError("refining a tessellation: it is not an oriented 2-manifold (face " + std::to_string(f) + ")");
  const auto position = [&](PlainMesh::Vertex_index v) {
    const Plain& p = mesh.point(v);
    return Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  // Length of e when it is to be split, else 0.
  const auto excess_length = [&](Edge e) {
    const Eigen::Vector3d a = position(mesh.vertex(e, 0)), b = position(mesh.vertex(e, 1));
    return split(a, b) ? (b - a).norm() : 0.0;
  };
  std::priority_queue<std::pair<double, Edge>> queue;
  const auto push = [&](Edge e) {
    if (const double length = excess_length(e); length > 0.0) queue.emplace(length, e);
  };
  for (const Edge e : mesh.edges()) push(e);
  while (!queue.empty()) {
    const auto [length, e] = queue.top();
    queue.pop();
    if (excess_length(e) != length) continue;  // split (shortened) since it was queued
    const auto h = mesh.halfedge(e);
    const Eigen::Vector3d mid = place(0.5 * (position(mesh.source(h)) + position(mesh.target(h))));
    const auto split_half = CGAL::Euler::split_edge(h, mesh);  // source(h) -> new vertex, then h
    const auto v = mesh.target(split_half);
    mesh.point(v) = Plain(mid.x(), mid.y(), mid.z());
    CGAL::Euler::split_face(split_half, mesh.next(h), mesh);
    CGAL::Euler::split_face(mesh.opposite(h), mesh.next(mesh.opposite(split_half)), mesh);
    for (const auto around : CGAL::halfedges_around_target(v, mesh)) {
      push(mesh.edge(around));
      push(mesh.edge(mesh.next(around)));
    }
  }
  TriangleSurface out;
  out.V.resize(Eigen::Index(mesh.number_of_vertices()), 3);
  for (const auto v : mesh.vertices()) out.V.row(Eigen::Index(std::size_t(v))) = position(v).transpose();
  out.F.resize(Eigen::Index(mesh.number_of_faces()), 3);
  Eigen::Index f = 0;
  for (const auto face : mesh.faces()) {
    int k = 0;
    for (const auto v : CGAL::vertices_around_face(mesh.halfedge(face), mesh)) out.F(f, k++) = int(std::size_t(v));
    ++f;
  }
  return out;
}

TriangleSurface boolean_difference(const TriangleSurface& a, const TriangleSurface& b) {
  return boolean(a, b, "difference", [](Mesh& A, Mesh& B, Mesh& out) {
    return PMP::corefine_and_compute_difference(A, B, out);
  });
}

TriangleSurface boolean_intersection(const TriangleSurface& a, const TriangleSurface& b) {
  return boolean(a, b, "intersection", [](Mesh& A, Mesh& B, Mesh& out) {
    return PMP::corefine_and_compute_intersection(A, B, out);
  });
}

}  // namespace sloshfem
