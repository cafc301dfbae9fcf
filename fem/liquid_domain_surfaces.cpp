// Surface tools of the liquid domain (fem/liquid_domain_surfaces.hpp).
#include "fem/liquid_domain_surfaces.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace sloshfem::domain_surfaces {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Length of the first run of {f < 0} along x0 + t n (t >= 0), entered within `entry` of x0 and left
// within `reach`; none when the ray does not enter or does not leave. Steps by |f| (f is a
// distance, so no run is stepped over), at least `eps`.
std::optional<double> chord_length(const std::function<double(const Vector3d&)>& f, const Vector3d& x0,
                                   const Vector3d& n, double entry, double reach, double eps) {
  double t = 0.0, entered = -1.0;
  for (int it = 0; it < 2000 && t <= reach; ++it) {
    const double v = f(x0 + t * n);
    if (entered < 0.0) {
      if (v < 0.0)
        entered = t;
      else if (t > entry)
        return std::nullopt;
    } else if (v >= 0.0) {
      return t - entered;
    }
    t += std::max(std::abs(v), eps);
  }
  return std::nullopt;
}

// Area-weighted low quantile of the chords of `f` from the faces of `s` that `use` accepts, along
// the inward (sign -1) or outward (+1) face normal: the thickness of a plate or a layer, which a
// few faces near a sharp corner or a wedge (short chords there) do not decide. Infinite when no
// face gives a chord.
double typical_chord(const TriangleSurface& s, const std::function<double(const Vector3d&)>& f, double sign,
                     double entry, double reach, const std::function<bool(const Vector3d&)>& use) {
  constexpr double kQuantile = 0.05;
  std::vector<std::pair<double, double>> chords;  // (length, area)
  double total = 0.0;
  for (Eigen::Index k = 0; k < s.F.rows(); ++k) {
    const Vector3d a = s.V.row(s.F(k, 0)), b = s.V.row(s.F(k, 1)), c = s.V.row(s.F(k, 2));
    const Vector3d normal = (b - a).cross(c - a);
    const double area = 0.5 * normal.norm();
    const Vector3d centre = (a + b + c) / 3.0;
    if (!(area > 0.0) || !use(centre)) continue;
    const std::optional<double> chord = chord_length(f, centre, sign * normal.normalized(), entry, reach, 1e-4 * entry);
    if (!chord) continue;
    chords.emplace_back(*chord, area);
    total += area;
  }
  std::sort(chords.begin(), chords.end());
  double below = 0.0;
  for (const auto& [length, area] : chords)
    if ((below += area) >= kQuantile * total) return length;
  return kInf;
}

// Separate closed shells of a surface bounding volume (not the inward shells of cavities).
int outer_shell_count(const TriangleSurface& s) {
  std::vector<int> parent(std::size_t(s.V.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int i) {
    while (parent[std::size_t(i)] != i) i = parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])];
    return i;
  };
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int k = 1; k < 3; ++k) parent[std::size_t(find(s.F(f, 0)))] = find(s.F(f, k));
  std::vector<double> volume(parent.size(), 0.0);
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    volume[std::size_t(find(s.F(f, 0)))] += a.dot(b.cross(c)) / 6.0;
  }
  return int(std::count_if(volume.begin(), volume.end(), [](double v) { return v > 0.0; }));
}

double enclosed_volume(const TriangleSurface& s) {
  double volume = 0.0;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

TriangleSurface tessellation(const TankGeometry& g, double h) {
  TriangleSurface s;
  g.tessellate(h, s.V, s.F);
  return s;
}

Moments operator-(Moments a, const Moments& b) {
  a.volume -= b.volume;
  a.first -= b.first;
  a.second -= b.second;
  return a;
}

// int_0^T w(t) [(s + t)^-3 - outer(t)^-3]_+ dt, w = 1 (weight_power 0) or t (1): the excess element
// density of the size field s + t over `outer` along a ray, by the midpoint rule in log(s + t),
// where the integrand is smooth.
double layer_integral(double s, double T, int weight_power, const std::function<double(double)>& outer) {
  constexpr int kPoints = 48;
  if (!(T > 0.0) || !(s > 0.0)) return 0.0;
  const double u0 = std::log(s), du = (std::log(s + T) - u0) / kPoints;
  double sum = 0.0;
  for (int i = 0; i < kPoints; ++i) {
    const double r = std::exp(u0 + (i + 0.5) * du), t = r - s;
    const double excess = std::pow(r, -3.0) - std::pow(outer(t), -3.0);
    if (excess > 0.0) sum += (weight_power == 1 ? t : 1.0) * excess * r * du;
  }
  return sum;
}

std::vector<Vector3d> face_normals(const TriangleSurface& s) {
  std::vector<Vector3d> normal(std::size_t(s.F.rows()));
  for (Eigen::Index f = 0; f < s.F.rows(); ++f) {
    const Vector3d a = s.V.row(s.F(f, 0)), b = s.V.row(s.F(f, 1)), c = s.V.row(s.F(f, 2));
    normal[std::size_t(f)] = (b - a).cross(c - a).normalized();
  }
  return normal;
}


std::vector<SurfaceEdge> surface_edges(const TriangleSurface& s, const std::vector<Vector3d>& normal) {
  std::map<std::pair<int, int>, int> first;  // vertex pair, low index first -> first face
  std::vector<SurfaceEdge> edges;
  for (Eigen::Index f = 0; f < s.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = s.F(f, k), b = s.F(f, (k + 1) % 3);
      const auto [it, inserted] = first.try_emplace({std::min(a, b), std::max(a, b)}, int(f));
      if (inserted) continue;
      SurfaceEdge e;
      const Vector3d pa = s.V.row(a), pb = s.V.row(b);
      e.mid = 0.5 * (pa + pb);
      e.length = (pb - pa).norm();
      e.n1 = normal[std::size_t(it->second)];
      e.n2 = normal[std::size_t(f)];
      e.angle = std::acos(std::clamp(e.n1.dot(e.n2), -1.0, 1.0));
      const Vector3d centre2 = (s.V.row(s.F(f, 0)) + s.V.row(s.F(f, 1)) + s.V.row(s.F(f, 2))).transpose() / 3.0;
      e.convex = (centre2 - e.mid).dot(e.n1) < 0.0;  // the second face lies behind the first one's plane
      edges.push_back(e);
    }
  return edges;
}

}  // namespace sloshfem::domain_surfaces
