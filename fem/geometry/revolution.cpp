// Bodies of revolution about the tank z axis given by a meridian profile (fem/geometry/profile):
// user profiles (straight or spline), cones and frustums with optional domes, tori.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "fem/geometry/numerics.hpp"
#include "fem/geometry/placed_shape.hpp"
#include "fem/geometry/profile.hpp"
#include "fem/geometry/shapes.hpp"
#include "fem/geometry/tessellation.hpp"

namespace sloshfem::geometry {
namespace {

// Radius r cut by u <= t, minus the inner radius: moments of the annuli of a slice.
DiskSegment annuli_segment(const std::vector<double>& radii, double t) {
  DiskSegment sum;
  for (std::size_t k = 0; k + 1 < radii.size(); k += 2) {
    const DiskSegment outer = disk_segment(radii[k + 1], t), inner = disk_segment(radii[k], t);
    sum.area += outer.area - inner.area;
    sum.su += outer.su - inner.su;
    sum.iuu += outer.iuu - inner.iuu;
    sum.ivv += outer.ivv - inner.ivv;
  }
  return sum;
}

class ProfileShape final : public PlacedShape {
 public:
  ProfileShape(Profile profile, const Vector3d& origin, const Matrix3d& rot)
      : PlacedShape(origin, rot), p_(std::move(profile)) {
    zbot_ = -profile_support(p_, 0.0, -1.0);
    ztop_ = profile_support(p_, 0.0, 1.0);
    rmax_ = profile_support(p_, 1.0, 0.0);
    volume_ = 2.0 * kPi * section_area_moment(p_).y();
    lc_ = std::max({rmax_, std::abs(zbot_), std::abs(ztop_)});
    snap_tol_ = 1e-6 * std::sqrt(8.0 * rmax_ * rmax_ + (ztop_ - zbot_) * (ztop_ - zbot_));
    rims_ = profile_rims(p_);
  }

  bool axisymmetric() const override { return true; }

 private:
  // The slice at z is inside between radii 2k and 2k+1.
  bool inside(double r, double z) const {
    const std::vector<double> radii = slice_radii(p_, z);
    const auto below = static_cast<std::size_t>(std::upper_bound(radii.begin(), radii.end(), r) - radii.begin());
    return below % 2 == 1 && below < radii.size();
  }

  double implicit_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    const double dist = (closest_on_profile(p_, Vector2d(r, y.z())) - Vector2d(r, y.z())).norm();
    return inside(r, y.z()) ? -dist : dist;
  }

  // Within the tolerance of a rim circle in both r and z: onto the rim (as the capsule family).
  Vector3d project_tank(const Vector3d& y) const override {
    const double r = std::hypot(y.x(), y.y());
    Vector2d p = closest_on_profile(p_, Vector2d(r, y.z()));
    for (const Vector2d& rim : rims_)
      if (std::abs(r - rim.x()) <= snap_tol_ && std::abs(y.z() - rim.y()) <= snap_tol_) p = rim;
    const Vector2d dir = r > 0.0 ? Vector2d(y.x() / r, y.y() / r) : Vector2d(1.0, 0.0);
    return {p.x() * dir.x(), p.x() * dir.y(), p.y()};
  }

  // Rings on the profile samples; poles of open profiles are single vertices, and the last
  // ring of a closed profile is stitched back to the first.
  void tessellate_tank(double h, MatrixX3d& V, MatrixX3i& F) const override {
    const std::vector<Vector2d> prof = profile_samples(p_, h);
    revolve_profile(prof, h, p_.open, V, F);
  }

  // Breakpoints of the slice integrals: the piece ends and the heights where the plane is
  // tangent to a slice circle.
  std::vector<double> breaks(double s, double nz, double d) const {
    std::vector<double> pts;
    for (const ProfilePiece& q : p_.pieces) pts.push_back(q.start().y());
    if (s == 0.0) {
      pts.push_back(d / nz);
    } else {
      const std::vector<double> t = tangency_heights(p_, s, nz, d);
      pts.insert(pts.end(), t.begin(), t.end());
    }
    return pts;
  }

  // Slices z = const: annuli cut by u <= t(z), u along e = (n_x, n_y)/s, t = (d - n_z z)/s,
  // with the closed-form segment moments integrated over z (as the capsule family).
  Moments moments_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    const Vector2d e = s > 0.0 ? Vector2d(n.x() / s, n.y() / s) : Vector2d(1.0, 0.0);
    return sliced_moments(
        [&](double z) {
          return annuli_segment(slice_radii(p_, z), s > 0.0 ? (d - nz * z) / s : (nz * z <= d ? kInf : -kInf));
        },
        e, breaks(s, nz, d), zbot_, ztop_, lc_, volume_);
  }

  // A plane normal to the axis cuts annuli; a tilted one is swept by chords as in the capsule
  // family: p(sigma) = d n + sigma m, u = d s - n_z sigma, z = d n_z + s sigma.
  SectionProperties section_tank(const Vector3d& n, double d) const override {
    const double s = std::hypot(n.x(), n.y()), nz = n.z();
    if (s == 0.0) {
      const double z = d / nz;
      const std::vector<double> radii = slice_radii(p_, z);
      double area = 0.0;
      for (std::size_t k = 0; k + 1 < radii.size(); k += 2)
        area += kPi * (radii[k + 1] - radii[k]) * (radii[k + 1] + radii[k]);
      if (!(area > 0.0)) return {};
      return {area, Vector3d(0.0, 0.0, z)};
    }
    const Vector2d e(n.x() / s, n.y() / s);
    const Vector3d m = -nz * Vector3d(e.x(), e.y(), 0.0) + s * Vector3d::UnitZ();
    double lo = (zbot_ - d * nz) / s, hi = (ztop_ - d * nz) / s;
    if (nz != 0.0) {
      const double a = (d * s - rmax_) / nz, b = (d * s + rmax_) / nz;
      lo = std::max(lo, std::min(a, b));
      hi = std::min(hi, std::max(a, b));
    } else if (std::abs(d * s) >= rmax_) {
      return {};
    }
    if (!(lo < hi)) return {};
    std::vector<double> pts;
    for (double z : breaks(s, nz, d)) pts.push_back((z - d * nz) / s);
    auto chord = [&](double sg) {
      const double z = d * nz + s * sg, u = std::abs(d * s - nz * sg);
      if (z < zbot_ || z > ztop_) return Vector2d(0.0, 0.0);
      const std::vector<double> radii = slice_radii(p_, z);
      double w2 = 0.0;
      for (std::size_t k = 0; k + 1 < radii.size(); k += 2) {
        if (radii[k + 1] > u) w2 += 2.0 * std::sqrt((radii[k + 1] - u) * (radii[k + 1] + u));
        if (radii[k] > u) w2 -= 2.0 * std::sqrt((radii[k] - u) * (radii[k] + u));
      }
      return Vector2d(w2, w2 * sg);
    };
    const double span = std::sqrt(4.0 * rmax_ * rmax_ + (ztop_ - zbot_) * (ztop_ - zbot_));
    const Vector2d floor = 1e-15 * 2.0 * rmax_ * std::max(2.0 * rmax_, ztop_ - zbot_) / span * Vector2d(1.0, lc_);
    const Vector2d I = integrate<2>(
        chord, breakpoints(pts, lo, hi), [&](double sg) { return chord(sg)(0) > 0.0; }, floor);
    if (!(I(0) > 0.0)) return {};
    return {I(0), d * n + m * (I(1) / I(0))};
  }

  double support_tank(const Vector3d& n) const override { return profile_support(p_, std::hypot(n.x(), n.y()), n.z()); }

  Profile p_;
  double zbot_ = 0.0, ztop_ = 0.0, rmax_ = 0.0;  // axial extent and largest radius
  double volume_ = 0.0, lc_ = 0.0;               // volume and length scale (quadrature tolerances)
  double snap_tol_ = 0.0;                        // rim snapping distance, 1e-6 x tank-frame bounding diagonal
  std::vector<Vector2d> rims_;                   // (r, z) of the sharp rim circles
};

}  // namespace

std::unique_ptr<TankGeometry> make_revolution(const std::vector<Vector2d>& zr, bool spline, const Vector3d& origin,
                                              const Matrix3d& rot) {
  bool open = true;
  const std::vector<Vector2d> rz = check_profile_points(zr, spline, open);
  return std::make_unique<ProfileShape>(profile_through(rz, open, spline), origin, rot);
}

std::unique_ptr<TankGeometry> make_cone(double bottom_radius, double top_radius, double length, double bottom_height,
                                        double top_height, const Vector3d& origin, const Matrix3d& rot) {
  Profile p;
  const Vector2d foot(bottom_radius, 0.0), head(top_radius, length);
  if (bottom_height > 0.0)
    add_arc(p, Vector2d::Zero(), bottom_radius, bottom_height, -0.5 * kPi, 0.0, false);
  else if (bottom_radius > 0.0)
    add_segment(p, Vector2d::Zero(), foot, false);
  add_segment(p, foot, head, bottom_radius > 0.0);
  if (top_height > 0.0)
    add_arc(p, Vector2d(0.0, length), top_radius, top_height, 0.0, 0.5 * kPi, true);
  else if (top_radius > 0.0)
    add_segment(p, head, Vector2d(0.0, length), true);
  return std::make_unique<ProfileShape>(std::move(p), origin, rot);
}

std::unique_ptr<TankGeometry> make_torus(double major_radius, const Vector2d& semi_axes, const Vector3d& origin,
                                         const Matrix3d& rot) {
  Profile p;
  p.open = false;
  add_arc(p, Vector2d(major_radius, 0.0), semi_axes.x(), semi_axes.y(), -0.5 * kPi, 1.5 * kPi, false);
  return std::make_unique<ProfileShape>(std::move(p), origin, rot);
}

}  // namespace sloshfem::geometry
