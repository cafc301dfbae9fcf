// Capsule family (cylinder, sphere, capsule): a barrel closed by flat ends or half-ellipsoid domes.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "fem/geometry/numerics.hpp"
#include "fem/geometry/placed_shape.hpp"
#include "fem/geometry/shapes.hpp"
#include "fem/geometry/tessellation.hpp"

namespace sloshfem::geometry {
namespace {

// Bodies of revolution about the tank z axis: a barrel of radius R on 0 <= z <= L closed by a
// flat end or a half-ellipsoid dome (height c, rho(z)^2/R^2 + (dz/c)^2 = 1) at each end.
// Cylinder: two flat ends; sphere: L = 0 and two domes of height R; capsule: anything.

class CapsuleShape final : public PlacedShape {
 public:
  CapsuleShape(double radius, double length, double bottom_height, double top_height, const Vector3d& origin,
               const Matrix3d& rot)
      : PlacedShape(origin, rot),
        R_(radius),
        L_(length),
        cb_(bottom_height),
        ct_(top_height),
        zbot_(-bottom_height),
        ztop_(length + top_height),
        volume_(kPi * radius * radius * (length + 2.0 / 3.0 * (bottom_height + top_height))),
        lc_(std::max(radius, std::max(bottom_height, length + top_height))),
        snap_tol_(1e-6 * std::sqrt(8.0 * radius * radius + (ztop_ - zbot_) * (ztop_ - zbot_))) {}

  bool axisymmetric() const override { return true; }

 private:
  // Section radius at height z (0 outside the tank).
  double rho(double z) const {
    if (z < 0.0) {
      if (cb_ == 0.0 || z <= -cb_) return 0.0;
      const double u = z / cb_;
      return R_ * std::sqrt((1.0 - u) * (1.0 + u));
    }
    if (z > L_) {
      if (ct_ == 0.0 || z >= L_ + ct_) return 0.0;
      const double u = (z - L_) / ct_;
      return R_ * std::sqrt((1.0 - u) * (1.0 + u));
    }
    return R_;
  }

  // Closest point to (r, dz) of the quarter ellipse {(R cos t, -c sin t), 0 <= t <= pi/2}
  // (a bottom dome about its junction centre). Below the junction plane the full-ellipse
  // closest point lies on this quarter. Above it, the squared distance D(t) has
  // D'(t)/2R ~ g(t) = R r sin t + c dz cos t - (R^2 - c^2) sin t cos t, positive at t = 0;
  // g/cos t is convex, so besides t = 0 (and the apex) the only local minimum is the root of g
  // after the minimum t* of g/cos t (cos^3 t* = R r / (R^2 - c^2)), present only for c < R.
  Vector2d dome_point(double r, double dz, double c) const {
    if (dz <= 0.0) {
      const Vector2d x = closest_on_ellipse(R_, c, Vector2d(r, -dz));
      return {x.x(), -x.y()};
    }
    const Vector2d q(r, dz);
    Vector2d best(R_, 0.0);
    auto consider = [&](const Vector2d& p) {
      if ((p - q).squaredNorm() < (best - q).squaredNorm()) best = p;
    };
    consider(Vector2d(0.0, -c));
    if (c < R_) {
      const double k = R_ * R_ - c * c, cube = R_ * r / k;
      if (cube < 1.0) {
        auto g = [&](double t) { return R_ * r * std::sin(t) + c * dz * std::cos(t) - k * std::sin(t) * std::cos(t); };
        double lo = std::acos(std::cbrt(cube)), hi = 0.5 * kPi;
        if (g(lo) < 0.0) {
          for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
            const double mid = 0.5 * (lo + hi);
            (g(mid) < 0.0 ? lo : hi) = mid;
          }
          const double t = 0.5 * (lo + hi);
          consider(Vector2d(R_ * std::cos(t), -c * std::sin(t)));
        }
      }
    }
    return best;
  }

  // Exact closest wall point in the meridian half-plane (r >= 0, z): the nearest of the
  // closest points on the barrel line, the bottom end and the top end.
  Vector2d closest_meridian(double r, double z) const {
    const Vector2d q(r, z);
    Vector2d best(R_, std::clamp(z, 0.0, L_));
    auto consider = [&](const Vector2d& p) {
      if ((p - q).squaredNorm() < (best - q).squaredNorm()) best = p;
    };
    consider(cb_ > 0.0 ? dome_point(r, z, cb_) : Vector2d(std::min(r, R_), 0.0));
    if (ct_ > 0.0) {
      const Vector2d p = dome_point(r, L_ - z, ct_);
      consider(Vector2d(p.x(), L_ - p.y()));
    } else {
      consider(Vector2d(std::min(r, R_), L_));
    }
    return best;
  }

  double implicit_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    const double dist = (closest_meridian(r, y.z()) - Vector2d(r, y.z())).norm();
    const bool inside = y.z() > zbot_ && y.z() < ztop_ && r < rho(y.z());
    return inside ? -dist : dist;
  }

  Vector3d project_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    Vector2d p = closest_meridian(r, y.z());
    // Within the tolerance of both faces of a flat-end rim: onto the rim circle.
    if (std::abs(r - R_) <= snap_tol_) {
      if (cb_ == 0.0 && std::abs(y.z()) <= snap_tol_) p = Vector2d(R_, 0.0);
      if (ct_ == 0.0 && std::abs(y.z() - L_) <= snap_tol_) p = Vector2d(R_, L_);
    }
    const Vector2d dir = r > 0.0 ? Vector2d(y.x() / r, y.y() / r) : Vector2d(1.0, 0.0);
    return {p.x() * dir.x(), p.x() * dir.y(), p.y()};
  }

  // Rings of vertices on profile points spaced by about h along the meridian; the rims and
  // barrel/dome junctions are profile points, so sharp rims are rings of mesh edges.
  void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const override {
    std::vector<Vector2d> prof;
    auto add_line = [&](const Vector2d& a, const Vector2d& b) {
      const int m = piece_count((b - a).norm(), h, 1);
      for (int j = 1; j <= m; ++j) prof.push_back(j == m ? b : Vector2d(a + (b - a) * (double(j) / m)));
    };
    // Dome arc c(t), t in [0, pi/2], with its exact end point.
    auto add_arc = [&](const auto& curve, const Vector2d& end) {
      const ArcTable table(curve, 0.0, 0.5 * kPi);
      const int m = piece_count(table.length(), h, 2);
      for (int j = 1; j <= m; ++j) prof.push_back(j == m ? end : curve(table.param(table.length() * j / m)));
    };
    if (cb_ > 0.0) {
      prof.emplace_back(0.0, -cb_);
      add_arc([&](double t) { return Vector2d(R_ * std::sin(t), -cb_ * std::cos(t)); }, Vector2d(R_, 0.0));
    } else {
      prof.emplace_back(0.0, 0.0);
      add_line(Vector2d(0.0, 0.0), Vector2d(R_, 0.0));
    }
    if (L_ > 0.0) add_line(Vector2d(R_, 0.0), Vector2d(R_, L_));
    if (ct_ > 0.0)
      add_arc([&](double t) { return Vector2d(R_ * std::cos(t), L_ + ct_ * std::sin(t)); }, Vector2d(0.0, L_ + ct_));
    else
      add_line(Vector2d(R_, L_), Vector2d(0.0, L_));

    revolve_profile(prof, h, true, V, F);
  }

  // Slices z = const: the disk of radius rho(z) cut by u <= t(z), u = (n_x x + n_y y)/s along
  // e = (n_x, n_y)/s, t = (d - n_z z)/s; the closed-form segment moments are integrated over z
  // between breakpoints at the barrel/dome junctions and where the plane is tangent to a
  // section circle (t = +-rho: linear on the barrel, a quadratic on a dome).
  Moments moments_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    std::vector<double> pts{0.0, L_};
    if (s == 0.0) {
      pts.push_back(d / nz);
    } else {
      if (nz != 0.0) {
        pts.push_back((d - s * R_) / nz);
        pts.push_back((d + s * R_) / nz);
      }
      // Dome about zc: with zeta = z - zc, delta = d - n_z zc, (delta - n_z zeta)^2 =
      // s^2 R^2 (1 - zeta^2 / c^2) has zeta = (delta n_z +- s R sqrt(n_z^2 + (s^2 R^2 - delta^2)/c^2))
      // / (n_z^2 + s^2 R^2 / c^2), well conditioned also for nearly axial planes.
      for (const auto& [zc, c] : {std::pair{0.0, cb_}, std::pair{L_, ct_}}) {
        if (c == 0.0) continue;
        const double delta = d - nz * zc, sR = s * R_;
        append_roots(zc, delta * nz, sR * sR * (nz * nz + (sR - delta) * (sR + delta) / (c * c)),
                     nz * nz + sR * sR / (c * c), pts);
      }
    }
    const Vector2d e = s > 0.0 ? Vector2d(n.x() / s, n.y() / s) : Vector2d(1.0, 0.0);
    return sliced_moments(
        [&](double z) { return disk_segment(rho(z), s > 0.0 ? (d - nz * z) / s : (nz * z <= d ? kInf : -kInf)); }, e,
        pts, zbot_, ztop_, lc_, volume_);
  }

  // The cut plane is swept by chords along e_perp = (-e_y, e_x, 0): p(sigma) = d n + sigma m,
  // m = -n_z e + s z_hat the unit in-plane direction normal to the chords, so that
  // u(sigma) = d s - n_z sigma and z(sigma) = d n_z + s sigma; the chord half-length is
  // sqrt(rho(z)^2 - u^2). Well conditioned for every tilt, unlike slicing in z.
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    const Vector2d e = s > 0.0 ? Vector2d(n.x() / s, n.y() / s) : Vector2d(1.0, 0.0);
    const Vector3d ex(e.x(), e.y(), 0.0);
    const Vector3d m = -nz * ex + s * Vector3d::UnitZ();
    double lo = -kInf, hi = kInf;
    if (nz != 0.0) {
      const double a = (d * s - R_) / nz, b = (d * s + R_) / nz;
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    } else if (std::abs(d * s) >= R_) {
      return {};
    }
    if (s > 0.0) {
      lo = std::max(lo, (zbot_ - d * nz) / s);
      hi = std::min(hi, (ztop_ - d * nz) / s);
    } else if (d * nz <= zbot_ || d * nz >= ztop_) {
      return {};
    }
    if (!(lo < hi)) return {};
    std::vector<double> pts;
    if (s > 0.0) {
      pts.push_back(-d * nz / s);
      pts.push_back((L_ - d * nz) / s);
    }
    const double R2 = R_ * R_;
    // Dome about zc, measured from the plane point zc z_hat + delta n nearest to its centre
    // (sigma = sigma' + zc s, delta = d - n_z zc): c^2 u^2 + R^2 (z - zc)^2 = R^2 c^2 becomes
    // sigma' = (-delta s n_z (R^2 - c^2) +- R c sqrt(c^2 n_z^2 + R^2 s^2 - delta^2)) / (c^2 n_z^2 + R^2 s^2).
    for (const auto& [zc, c] : {std::pair{0.0, cb_}, std::pair{L_, ct_}}) {
      if (c == 0.0) continue;
      const double delta = d - nz * zc, c2 = c * c, support = std::hypot(c * nz, R_ * s);
      append_roots(zc * s, -delta * s * nz * (R2 - c2), R2 * c2 * (support - delta) * (support + delta),
                   c2 * nz * nz + R2 * s * s, pts);
    }
    auto chord = [&](double sg) {
      const double z = d * nz + s * sg, u = std::abs(d * s - nz * sg), r = rho(z);
      if (z < zbot_ || z > ztop_ || u >= r) return Vector2d(0.0, 0.0);
      const double w2 = 2.0 * std::sqrt((r - u) * (r + u));
      return Vector2d(w2, w2 * sg);
    };
    const double span = std::sqrt(4.0 * R2 + (ztop_ - zbot_) * (ztop_ - zbot_));
    const Vector2d floor = 1e-15 * 2.0 * R_ * std::max(2.0 * R_, ztop_ - zbot_) / span * Vector2d(1.0, lc_);
    const Vector2d I = integrate<2>(
        chord, breakpoints(pts, lo, hi), [&](double sg) { return chord(sg)(0) > 0.0; }, floor);
    if (!(I(0) > 0.0)) return {};
    return {I(0), d * n + m * (I(1) / I(0))};
  }

  // Rim/junction circles at z = 0 and L, or a dome's ellipsoid support point when it lies on
  // the dome half; flat ends attain their maximum on the rim.
  double support_tank(const Vector3d& n) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    double best = std::max(s * R_, nz * L_ + s * R_);
    if (ct_ > 0.0 && nz > 0.0) best = std::max(best, nz * L_ + std::hypot(R_ * s, ct_ * nz));
    if (cb_ > 0.0 && nz < 0.0) best = std::max(best, std::hypot(R_ * s, cb_ * nz));
    return best;
  }

  double R_, L_, cb_, ct_;  // radius, barrel length, bottom / top dome heights (0: flat end)
  double zbot_, ztop_;      // axial extent
  double volume_, lc_;      // total volume and axial length scale (quadrature tolerances)
  double snap_tol_;         // rim snapping distance, 1e-6 x tank-frame bounding diagonal
};

}  // namespace

std::unique_ptr<TankGeometry> make_capsule(double radius, double length, double bottom_height, double top_height,
                                           const Vector3d& origin, const Matrix3d& rot) {
  return std::make_unique<CapsuleShape>(radius, length, bottom_height, top_height, origin, rot);
}

}  // namespace sloshfem::geometry
