// Measures of a tetrahedral liquid mesh: volume moments, the free surface's section, element angles.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "fem/liquid_mesh.hpp"

namespace sloshfem {

double tet_volume6(const Eigen::MatrixX3d& V, const Eigen::Vector4i& t) {
  const Eigen::Vector3d a = V.row(t[0]);
  return (Eigen::Vector3d(V.row(t[1])) - a).cross(Eigen::Vector3d(V.row(t[2])) - a).dot(Eigen::Vector3d(V.row(t[3])) - a);
}

Moments mesh_moments(const LiquidMesh& mesh) {
  Moments m;
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) {
    const Eigen::Vector4i tet = mesh.tetrahedra.row(t);
    const double volume = tet_volume6(mesh.vertices, tet) / 6.0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d x = mesh.vertices.row(tet[i]);
      sum += x;
      outer += x * x.transpose();
    }
    // Exact for linear tets: int x x^T = V/20 (sum_i x_i x_i^T + s s^T), s = sum_i x_i.
    m.volume += volume;
    m.first += volume * sum / 4.0;
    m.second += volume / 20.0 * (outer + sum * sum.transpose());
  }
  return m;
}

SectionProperties mesh_free_surface_section(const LiquidMesh& mesh) {
  SectionProperties s;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < mesh.facets.rows(); ++f) {
    if (mesh.facet_tags[f] != int(BoundaryTag::free_surface)) continue;
    const Eigen::Vector3d a = mesh.vertices.row(mesh.facets(f, 0)), b = mesh.vertices.row(mesh.facets(f, 1)),
                          c = mesh.vertices.row(mesh.facets(f, 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    s.area += area;
    first += area * (a + b + c) / 3.0;
  }
  if (s.area > 0) s.centroid = first / s.area;
  return s;
}

std::pair<double, double> dihedral_angle_range(const LiquidMesh& mesh) {
  constexpr int pairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  double lo = 180.0, hi = 0.0;
  for (Eigen::Index t = 0; t < mesh.tetrahedra.rows(); ++t) {
    std::array<Eigen::Vector3d, 4> x;
    for (int i = 0; i < 4; ++i) x[i] = mesh.vertices.row(mesh.tetrahedra(t, i));
    for (const auto& e : pairs) {
      // Dihedral angle at edge (i, j): angle between the two faces containing it.
      int others[2], n = 0;
      for (int k = 0; k < 4; ++k)
        if (k != e[0] && k != e[1]) others[n++] = k;
      const Eigen::Vector3d axis = (x[e[1]] - x[e[0]]).normalized();
      Eigen::Vector3d u = x[others[0]] - x[e[0]], w = x[others[1]] - x[e[0]];
      u -= u.dot(axis) * axis;
      w -= w.dot(axis) * axis;
      const double angle = std::acos(std::clamp(u.normalized().dot(w.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
      lo = std::min(lo, angle);
      hi = std::max(hi, angle);
    }
  }
  return {lo, hi};
}

}  // namespace sloshfem
