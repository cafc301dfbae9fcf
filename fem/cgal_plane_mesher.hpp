// Quality triangulation of a planar region (CGAL's 2-D constrained Delaunay mesher), in its own
// translation unit so that the 3-D mesher's unit does not grow: the free surface of a thin liquid
// layer is meshed with it before the layer is extruded (fem/thin_layer.hpp).
#pragma once
#include <Eigen/Core>
#include <array>
#include <vector>

namespace sloshfem {

struct PlaneTriangulation {
  Eigen::MatrixX2d V;               // #V x 2
  Eigen::MatrixX3i F;               // #F x 3, counter-clockwise
  std::vector<char> on_constraint;  // #V: the vertex lies on one of the input segments
};

// Triangulation of the bounded regions enclosed by `segments` (index pairs into `points`), refined
// until no edge is longer than `max_edge` and no angle smaller than about 20.7 degrees (CGAL shape
// bound 0.125). Refinement adds points on the segments as well as inside. Regions enclosed twice
// (holes) are meshed too: the caller keeps the triangles of its own domain. Crossing segments are
// allowed (their intersections are computed).
PlaneTriangulation mesh_planar_region(const Eigen::MatrixX2d& points, const std::vector<std::array<int, 2>>& segments,
                                      double max_edge);

}  // namespace sloshfem
