#include "fem/meridian_revolve.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include "fem/fe_space.hpp"
#include "fem/reference_tables.hpp"

namespace sloshfem {

RevolvedMesh revolve_meridian_mesh(const MeridianMesh& m, const SurfacePlane& plane, int sectors) {
  const int nv = m.vertex_count;
  const double L = m.nodes.cwiseAbs().maxCoeff();
  std::vector<int> first(nv);
  std::vector<char> axis(nv);
  int count = 0;
  for (int v = 0; v < nv; ++v) {
    first[v] = count;
    axis[v] = m.nodes(v, 0) <= 1e-12 * L;
    count += axis[v] ? 1 : sectors;
  }
  RevolvedMesh out;
  out.mesh.vertices.resize(count, 3);
  out.meridian_point.resize(count, 2);
  out.theta.resize(count);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < (axis[v] ? 1 : sectors); ++k) {
      const double theta = 2 * std::numbers::pi * k / sectors;
      out.mesh.vertices.row(first[v] + k) = m.frame.point(m.nodes(v, 0), theta, m.nodes(v, 1)).transpose();
      out.meridian_point.row(first[v] + k) = m.nodes.row(v);
      out.theta[first[v] + k] = theta;
    }
  auto node = [&](int v, int k) { return axis[v] ? first[v] : first[v] + k % sectors; };
  std::vector<std::array<int, 4>> tets;
  const auto& X = out.mesh.vertices;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    std::array<int, 3> c = {m.triangles(t, 0), m.triangles(t, 1), m.triangles(t, 2)};
    std::sort(c.begin(), c.end());  // the same diagonal on every shared quad face
    for (int k = 0; k < sectors; ++k) {
      const std::array<std::array<int, 4>, 3> split = {{{node(c[0], k), node(c[1], k), node(c[2], k), node(c[2], k + 1)},
                                                        {node(c[0], k), node(c[1], k), node(c[1], k + 1), node(c[2], k + 1)},
                                                        {node(c[0], k), node(c[0], k + 1), node(c[1], k + 1), node(c[2], k + 1)}}};
      for (std::array<int, 4> tet : split) {
        const Eigen::Vector3d a = X.row(tet[0]), b = X.row(tet[1]), cc = X.row(tet[2]), d = X.row(tet[3]);
        const double det = (b - a).cross(cc - a).dot(d - a);
        if (std::abs(det) <= 1e-14 * L * L * L) continue;
        if (det < 0) std::swap(tet[0], tet[1]);
        tets.push_back(tet);
      }
    }
  }
  out.mesh.tetrahedra.resize(Eigen::Index(tets.size()), 4);
  // Every face as (sorted vertices, oriented vertices), sorted: a boundary face is the one face
  // of its key. One sorted array rather than a map node per face: the revolve fell from 5.4 % to
  // 3.4 % of `modes` on the sphere filled to 1.75 R at 1e-8 (same facets, same order).
  std::vector<std::pair<std::array<int, 3>, std::array<int, 3>>> faces;
  faces.reserve(4 * tets.size());
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& q = tets[t];
    out.mesh.tetrahedra.row(Eigen::Index(t)) << q[0], q[1], q[2], q[3];
    for (const std::array<int, 3>& f : {std::array<int, 3>{q[0], q[2], q[1]}, std::array<int, 3>{q[0], q[1], q[3]},
                                        std::array<int, 3>{q[0], q[3], q[2]}, std::array<int, 3>{q[1], q[2], q[3]}}) {
      std::array<int, 3> key = f;
      std::sort(key.begin(), key.end());
      faces.emplace_back(key, f);
    }
  }
  std::sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::array<int, 3>> boundary;
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].first == faces[i].first) ++j;
    if (j == i + 1) boundary.push_back(faces[i].second);
    i = j;
  }
  out.mesh.facets.resize(Eigen::Index(boundary.size()), 3);
  out.mesh.facet_tags.resize(Eigen::Index(boundary.size()));
  for (std::size_t f = 0; f < boundary.size(); ++f) {
    out.mesh.facets.row(Eigen::Index(f)) << boundary[f][0], boundary[f][1], boundary[f][2];
    bool surface = m.has_free_surface;
    for (int v : boundary[f]) surface = surface && std::abs(out.meridian_point(v, 1) - m.surface_level) <= 1e-12 * L;
    out.mesh.facet_tags[Eigen::Index(f)] = int(surface ? BoundaryTag::free_surface : BoundaryTag::wall);
  }
  out.mesh.has_free_surface = m.has_free_surface;
  out.mesh.plane = plane;
  return out;
}

Eigen::MatrixXd evaluate_meridian_fields(const MeridianMesh& m, const Eigen::MatrixXd& u, const Eigen::MatrixX2d& points) {
  const Eigen::Index T = m.triangles.rows();
  // Uniform bucket grid over the triangles' bounding boxes.
  const Eigen::Vector2d lo = m.nodes.colwise().minCoeff(), hi = m.nodes.colwise().maxCoeff();
  const int n = std::max(1, int(std::sqrt(double(T)) / 2));
  const Eigen::Vector2d cell = (hi - lo) / n;
  auto index = [&](const Eigen::Vector2d& p, int d) {
    return std::clamp(int((p[d] - lo[d]) / cell[d]), 0, n - 1);
  };
  std::vector<std::vector<int>> buckets(std::size_t(n) * n);
  for (Eigen::Index t = 0; t < T; ++t) {
    Eigen::Vector2d a = m.nodes.row(m.triangles(t, 0)), b = a;
    for (int k = 1; k < 3; ++k) {
      a = a.cwiseMin(Eigen::Vector2d(m.nodes.row(m.triangles(t, k))));
      b = b.cwiseMax(Eigen::Vector2d(m.nodes.row(m.triangles(t, k))));
    }
    for (int i = index(a, 0); i <= index(b, 0); ++i)
      for (int j = index(a, 1); j <= index(b, 1); ++j) buckets[std::size_t(i) * n + j].push_back(int(t));
  }
  // Reference coordinates of p in the straight triangle t.
  auto local = [&](Eigen::Index t, const Eigen::Vector2d& p) {
    const Eigen::Vector2d a = m.nodes.row(m.triangles(t, 0));
    Eigen::Matrix2d J;
    J << Eigen::Vector2d(m.nodes.row(m.triangles(t, 1))) - a, Eigen::Vector2d(m.nodes.row(m.triangles(t, 2))) - a;
    return Eigen::Vector2d(J.inverse() * (p - a));
  };
  auto outside = [](const Eigen::Vector2d& uv) {
    return std::max({0.0, -uv.x(), -uv.y(), uv.x() + uv.y() - 1.0});
  };
  Eigen::MatrixXd values(points.rows(), u.cols());
  Eigen::VectorXd N;
  Eigen::MatrixXd dN;
  for (Eigen::Index p = 0; p < points.rows(); ++p) {
    const Eigen::Vector2d x = points.row(p).transpose();
    Eigen::Index best = -1;
    Eigen::Vector2d best_uv;
    double best_out = std::numeric_limits<double>::infinity();
    for (int radius = 0; radius < n && best_out > 0; ++radius) {
      for (int i = index(x, 0) - radius; i <= index(x, 0) + radius; ++i)
        for (int j = index(x, 1) - radius; j <= index(x, 1) + radius; ++j) {
          if (i < 0 || j < 0 || i >= n || j >= n) continue;
          for (int t : buckets[std::size_t(i) * n + j]) {
            const Eigen::Vector2d uv = local(t, x);
            if (outside(uv) < best_out) {
              best_out = outside(uv);
              best = t;
              best_uv = uv;
            }
          }
        }
      if (best >= 0 && best_out < 1e-9) break;
    }
    best_uv = best_uv.cwiseMax(0.0);
    if (best_uv.sum() > 1.0) best_uv /= best_uv.sum();
    lagrange_triangle_basis(m.order, best_uv, N, dN);
    for (Eigen::Index c = 0; c < u.cols(); ++c) {
      double v = 0.0;
      for (Eigen::Index k = 0; k < N.size(); ++k) v += N[k] * u(m.triangles(best, k), c);
      values(p, c) = v;
    }
  }
  return values;
}

}  // namespace sloshfem
