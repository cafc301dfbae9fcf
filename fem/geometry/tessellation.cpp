#include "fem/geometry/tessellation.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "fem/geometry/numerics.hpp"

namespace sloshfem::geometry {

using Eigen::MatrixX3d;
using Eigen::MatrixX3i;
using Eigen::Vector3d;
using Eigen::Vector3i;

void stitch_rings(const Ring& a, const Ring& b, std::vector<Vector3i>& tris) {
  const int na = static_cast<int>(a.ids.size()), nb = static_cast<int>(b.ids.size());
  if (na == 1) {
    for (int j = 0; j < nb; ++j) tris.emplace_back(a.ids[0], b.ids[(j + 1) % nb], b.ids[j]);
    return;
  }
  if (nb == 1) {
    for (int i = 0; i < na; ++i) tris.emplace_back(a.ids[i], a.ids[(i + 1) % na], b.ids[0]);
    return;
  }
  auto next_angle = [](const Ring& r, int i) {
    return i + 1 < static_cast<int>(r.angles.size()) ? r.angles[i + 1] : r.angles[0] + 2.0 * kPi;
  };
  int i = 0, j = 0;
  while (i < na || j < nb) {
    if (j == nb || (i < na && next_angle(a, i) <= next_angle(b, j))) {
      tris.emplace_back(a.ids[i], a.ids[(i + 1) % na], b.ids[j % nb]);
      ++i;
    } else {
      tris.emplace_back(a.ids[i % na], b.ids[(j + 1) % nb], b.ids[j]);
      ++j;
    }
  }
}

void to_matrices(const std::vector<Vector3d>& verts, const std::vector<Vector3i>& tris, MatrixX3d& V, MatrixX3i& F) {
  V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < verts.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = verts[i].transpose();
  for (std::size_t i = 0; i < tris.size(); ++i) F.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
}

void revolve_profile(const std::vector<Vector2d>& profile, double h, bool open, MatrixX3d& V, MatrixX3i& F) {
  std::vector<Vector3d> verts;
  std::vector<Vector3i> tris;
  Ring prev, first;
  for (std::size_t k = 0; k < profile.size(); ++k) {
    Ring ring;
    const double r = profile[k].x(), z = profile[k].y();
    if (open && (k == 0 || k + 1 == profile.size())) {
      ring.ids.push_back(static_cast<int>(verts.size()));
      ring.angles.push_back(0.0);
      verts.emplace_back(0.0, 0.0, z);
    } else {
      const int n = ring_count(2.0 * kPi * r, h);
      const double shift = (k % 2) ? 0.5 : 0.0;
      for (int j = 0; j < n; ++j) {
        const double a = 2.0 * kPi * (j + shift) / n;
        ring.ids.push_back(static_cast<int>(verts.size()));
        ring.angles.push_back(a);
        verts.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
    if (k > 0) stitch_rings(prev, ring, tris);
    if (k == 0) first = ring;
    prev = std::move(ring);
  }
  if (!open) stitch_rings(prev, first, tris);
  to_matrices(verts, tris, V, F);
}

int ring_count(double perimeter, double h) { return std::max(6, static_cast<int>(std::ceil(perimeter / h))); }

int piece_count(double length, double h, int min_count) {
  return std::max(min_count, static_cast<int>(std::ceil(length / h)));
}

void box_surface(const Vector3d& lo, const Vector3d& hi, const std::array<int, 3>& n, MatrixX3d& V, MatrixX3i& F) {
  std::vector<Vector3d> verts;
  std::vector<Vector3i> tris;
  std::unordered_map<std::int64_t, int> index;
  auto coord = [&](int axis, int i) {
    return i == n[axis] ? hi[axis] : lo[axis] + (hi[axis] - lo[axis]) * i / n[axis];
  };
  auto vertex = [&](const std::array<int, 3>& g) {
    const std::int64_t key = g[0] + std::int64_t(n[0] + 1) * (g[1] + std::int64_t(n[1] + 1) * g[2]);
    const auto [it, inserted] = index.emplace(key, static_cast<int>(verts.size()));
    if (inserted) verts.emplace_back(coord(0, g[0]), coord(1, g[1]), coord(2, g[2]));
    return it->second;
  };
  for (int k = 0; k < 3; ++k) {
    const int p = (k + 1) % 3, q = (k + 2) % 3;  // e_p x e_q = e_k
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i < n[p]; ++i)
        for (int j = 0; j < n[q]; ++j) {
          std::array<int, 4> c{};
          const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
          for (int m = 0; m < 4; ++m) {
            std::array<int, 3> g{};
            g[k] = side ? n[k] : 0;
            g[p] = i + di[m];
            g[q] = j + dj[m];
            c[m] = vertex(g);
          }
          if (side) {
            tris.emplace_back(c[0], c[1], c[2]);
            tris.emplace_back(c[0], c[2], c[3]);
          } else {
            tris.emplace_back(c[0], c[2], c[1]);
            tris.emplace_back(c[0], c[3], c[2]);
          }
        }
    }
  }
  to_matrices(verts, tris, V, F);
}

}  // namespace sloshfem::geometry
