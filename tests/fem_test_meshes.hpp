// Structured tetrahedral meshes and an exact cylinder geometry for the fem tests: no CGAL,
// fully deterministic, small enough for unit tests.
#pragma once
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"

namespace sloshfem::test {

// Orients the tetrahedra positively, extracts the boundary facets (faces of exactly one
// tetrahedron) counter-clockwise seen from outside, and tags those with all three vertices on
// z = surface_z as free surface (when has_free_surface), the rest as wall.
inline LiquidMesh finish_mesh(const Eigen::MatrixX3d& V, std::vector<std::array<int, 4>> tets, bool has_free_surface,
                              double surface_z) {
  LiquidMesh mesh;
  mesh.vertices = V;
  mesh.has_free_surface = has_free_surface;
  mesh.plane.up = Eigen::Vector3d::UnitZ();
  mesh.plane.offset = surface_z;
  mesh.tetrahedra.resize(static_cast<Eigen::Index>(tets.size()), 4);
  // Faces opposite vertex 0, 1, 2, 3 of a positively oriented tetrahedron, outward.
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 3>>> faces;
  for (std::size_t t = 0; t < tets.size(); ++t) {
    auto& T = tets[t];
    const Eigen::Vector3d p0 = V.row(T[0]);
    Eigen::Matrix3d J;
    J << V.row(T[1]).transpose() - p0, V.row(T[2]).transpose() - p0, V.row(T[3]).transpose() - p0;
    if (J.determinant() < 0) std::swap(T[2], T[3]);
    for (int k = 0; k < 4; ++k) mesh.tetrahedra(static_cast<Eigen::Index>(t), k) = T[k];
    for (const auto& f : kFaces) {
      std::array<int, 3> face{T[f[0]], T[f[1]], T[f[2]]}, key = face;
      std::sort(key.begin(), key.end());
      auto [it, inserted] = faces.try_emplace(key, 0, face);
      ++it->second.first;
    }
  }
  std::vector<std::array<int, 3>> boundary;
  for (const auto& [key, entry] : faces)
    if (entry.first == 1) boundary.push_back(entry.second);
  mesh.facets.resize(static_cast<Eigen::Index>(boundary.size()), 3);
  mesh.facet_tags.resize(static_cast<Eigen::Index>(boundary.size()));
  for (std::size_t f = 0; f < boundary.size(); ++f) {
    bool top = has_free_surface;
    for (int k = 0; k < 3; ++k) {
      mesh.facets(static_cast<Eigen::Index>(f), k) = boundary[f][k];
      top = top && std::abs(V(boundary[f][k], 2) - surface_z) < 1e-12;
    }
    mesh.facet_tags(static_cast<Eigen::Index>(f)) =
        static_cast<int>(top ? BoundaryTag::free_surface : BoundaryTag::wall);
  }
  return mesh;
}

// Box [0,a] x [0,b] x [0,c] cut into n1 x n2 x n3 cubes of 6 Kuhn tetrahedra each (the paths
// from corner 000 to 111, conforming because every cube uses the same diagonal). The top face
// z = c is the free surface unless has_free_surface is false (completely filled cavity).
inline LiquidMesh box_mesh(double a, double b, double c, int n1, int n2, int n3, bool has_free_surface = true) {
  const auto index = [&](int i, int j, int k) { return i + (n1 + 1) * (j + (n2 + 1) * k); };
  Eigen::MatrixX3d V((n1 + 1) * (n2 + 1) * (n3 + 1), 3);
  for (int k = 0; k <= n3; ++k)
    for (int j = 0; j <= n2; ++j)
      for (int i = 0; i <= n1; ++i) V.row(index(i, j, k)) << a * i / n1, b * j / n2, c * k / n3;
  constexpr int kPermutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  std::vector<std::array<int, 4>> tets;
  for (int k = 0; k < n3; ++k)
    for (int j = 0; j < n2; ++j)
      for (int i = 0; i < n1; ++i)
        for (const auto& p : kPermutations) {
          std::array<int, 3> corner{i, j, k};
          std::array<int, 4> T{};
          T[0] = index(corner[0], corner[1], corner[2]);
          for (int s = 0; s < 3; ++s) {
            ++corner[p[s]];
            T[s + 1] = index(corner[0], corner[1], corner[2]);
          }
          tets.push_back(T);
        }
  return finish_mesh(V, std::move(tets), has_free_surface, c);
}

// Upright cylinder r <= R, 0 <= z <= H (free surface z = H): a disc of `rings` concentric
// rings (ring k has 6k points at radius R k / rings, triangulated ring to ring by angle),
// extruded in `layers` prism layers, each prism cut into 3 tetrahedra. The quad diagonals run
// from the larger-index bottom vertex to the smaller-index top vertex, so neighbouring prisms
// agree and the mesh is conforming.
inline LiquidMesh cylinder_mesh(double R, double H, int rings, int layers) {
  std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
  std::vector<int> ring_start{0};
  for (int k = 1; k <= rings; ++k) {
    ring_start.push_back(static_cast<int>(points.size()));
    for (int j = 0; j < 6 * k; ++j) {
      const double angle = 2.0 * std::numbers::pi * j / (6.0 * k);
      points.emplace_back(R * k / rings * std::cos(angle), R * k / rings * std::sin(angle));
    }
  }
  std::vector<std::array<int, 3>> triangles;
  for (int k = 1; k <= rings; ++k) {
    const int m1 = k == 1 ? 1 : 6 * (k - 1), m2 = 6 * k;
    const auto inner = [&](int i) { return ring_start[k - 1] + i % m1; };
    const auto outer = [&](int i) { return ring_start[k] + i % m2; };
    int i1 = 0, i2 = 0;
    // Advance on the ring whose next point comes first in angle (exact integer comparison of
    // (i1 + 1) / m1 and (i2 + 1) / m2); the centre (m1 = 1) only fans.
    while (i1 < (k == 1 ? 0 : m1) || i2 < m2) {
      const bool outer_next = k == 1 || i1 == m1 || (i2 < m2 && (i2 + 1) * m1 <= (i1 + 1) * m2);
      if (outer_next) {
        triangles.push_back({inner(i1), outer(i2), outer(i2 + 1)});
        ++i2;
      } else {
        triangles.push_back({inner(i1), outer(i2), inner(i1 + 1)});
        ++i1;
      }
    }
  }
  const int n2d = static_cast<int>(points.size());
  Eigen::MatrixX3d V(n2d * (layers + 1), 3);
  for (int l = 0; l <= layers; ++l)
    for (int p = 0; p < n2d; ++p) V.row(l * n2d + p) << points[p](0), points[p](1), H * l / layers;
  std::vector<std::array<int, 4>> tets;
  for (int l = 0; l < layers; ++l)
    for (auto tri : triangles) {
      std::sort(tri.begin(), tri.end());
      const int a = l * n2d + tri[0], b = l * n2d + tri[1], c = l * n2d + tri[2];
      const int a1 = a + n2d, b1 = b + n2d, c1 = c + n2d;
      tets.push_back({a, b, c, a1});
      tets.push_back({b, c, a1, b1});
      tets.push_back({c, a1, b1, c1});
    }
  return finish_mesh(V, std::move(tets), true, H);
}

// Upright frustum r <= R0 + slope z, 0 <= z <= H: the cylinder mesh of radius R0 with every
// vertex moved radially by the factor (R0 + slope z) / R0 (the outer ring stays on the wall).
inline LiquidMesh frustum_mesh(double R0, double slope, double H, int rings, int layers) {
  LiquidMesh mesh = cylinder_mesh(R0, H, rings, layers);
  for (Eigen::Index v = 0; v < mesh.vertices.rows(); ++v)
    mesh.vertices.row(v).head<2>() *= (R0 + slope * mesh.vertices(v, 2)) / R0;
  return mesh;
}

// Exact upright frustum r <= R0 + slope z, 0 <= z <= height (the tank; the liquid may fill less
// of it). project_to_wall is the nearest wall point: the chords of the sharp bottom rim stay on
// the bottom, as with the production geometry's tiny snapping tolerance.
class ExactFrustum : public TankGeometry {
 public:
  ExactFrustum(double bottom_radius, double slope, double height)
      : R0_(bottom_radius), slope_(slope), H_(height) {}

  double radius(double z) const { return R0_ + slope_ * z; }
  double implicit(const Eigen::Vector3d& x) const override {
    // Distance-like: the side term is scaled by the cosine of the wall angle.
    return std::max({(x.head<2>().norm() - radius(x(2))) / std::hypot(1.0, slope_), -x(2), x(2) - H_});
  }
  Eigen::Vector3d project_to_wall(const Eigen::Vector3d& x) const override {
    const double r = x.head<2>().norm();
    const Eigen::Vector2d radial = r > 0.0 ? Eigen::Vector2d(x.head<2>() / r) : Eigen::Vector2d::UnitX();
    // Nearest point of the side generator (R0, 0) -> (R0 + slope H, H) in the meridian plane.
    const Eigen::Vector2d a(R0_, 0.0), g(slope_ * H_, H_), p(r, x(2));
    const double s = std::clamp((p - a).dot(g) / g.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector2d side = a + s * g;
    const double rb = std::min(r, R0_);
    const double side_distance = (p - side).norm(), bottom_distance = std::hypot(r - rb, x(2));
    if (side_distance <= bottom_distance) return {side(0) * radial(0), side(0) * radial(1), side(1)};
    return {rb * radial(0), rb * radial(1), 0.0};
  }
  void tessellate(double, Eigen::MatrixX3d&, Eigen::MatrixX3i&) const override {
    throw std::logic_error("ExactFrustum::tessellate is not used by the fem tests");
  }
  Moments clipped_moments(const SurfacePlane&) const override {
    throw std::logic_error("ExactFrustum::clipped_moments is not used by the fem tests");
  }
  SectionProperties section(const SurfacePlane&) const override {
    throw std::logic_error("ExactFrustum::section is not used by the fem tests");
  }
  double support_min(const Eigen::Vector3d& up) const override { return -support_max(-up); }
  double support_max(const Eigen::Vector3d& up) const override {
    const double horizontal = up.head<2>().norm();
    return std::max(R0_ * horizontal, radius(H_) * horizontal + up(2) * H_);
  }
  double size_scale() const override { return std::hypot(2.0 * std::max(R0_, radius(H_)), H_); }
  bool axisymmetric() const override { return true; }
  Eigen::Vector3d axis_origin() const override { return Eigen::Vector3d::Zero(); }
  Eigen::Vector3d axis_direction() const override { return Eigen::Vector3d::UnitZ(); }

 private:
  double R0_, slope_, H_;
};

class ExactCylinder : public ExactFrustum {
 public:
  ExactCylinder(double radius, double height) : ExactFrustum(radius, 0.0, height) {}
};

}  // namespace sloshfem::test
