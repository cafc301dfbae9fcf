// CGAL Mesh_2 behind fem/cgal_plane_mesher.hpp.
#include "fem/cgal_plane_mesher.hpp"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <map>
#include <stdexcept>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Delaunay_mesh_vertex_base_2<Kernel>;
using FaceBase = CGAL::Delaunay_mesh_face_base_2<Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<Cdt>;

}  // namespace

PlaneTriangulation mesh_planar_region(const Eigen::MatrixX2d& points, const std::vector<std::array<int, 2>>& segments,
                                      double max_edge) {
  if (!(max_edge > 0)) throw std::invalid_argument("mesh_planar_region: max_edge must be positive");
  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) handles.push_back(cdt.insert(Cdt::Point(points(i, 0), points(i, 1))));
  for (const auto& [a, b] : segments)
    if (handles[a] != handles[b]) cdt.insert_constraint(handles[a], handles[b]);
  if (cdt.number_of_faces() == 0) throw NumericalError("the free-surface outline encloses no area");
  CGAL::refine_Delaunay_mesh_2(cdt, Criteria(0.125, max_edge));

  std::map<Cdt::Vertex_handle, int> index;
  std::vector<std::array<int, 3>> faces;
  PlaneTriangulation out;
  std::vector<Eigen::Vector2d> vertices;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    std::array<int, 3> face{};
    for (int k = 0; k < 3; ++k) {
      const auto v = f->vertex(k);
      const auto [it, fresh] = index.try_emplace(v, int(vertices.size()));
      if (fresh) {
        vertices.emplace_back(v->point().x(), v->point().y());
        out.on_constraint.push_back(cdt.are_there_incident_constraints(v) ? 1 : 0);
      }
      face[k] = it->second;
    }
    faces.push_back(face);
  }
  out.V.resize(Eigen::Index(vertices.size()), 2);
  for (std::size_t i = 0; i < vertices.size(); ++i) out.V.row(Eigen::Index(i)) = vertices[i];
  out.F.resize(Eigen::Index(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) out.F(Eigen::Index(i), k) = faces[i][k];
  return out;
}

}  // namespace sloshfem
