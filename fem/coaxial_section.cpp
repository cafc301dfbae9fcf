// Exact meridian-section forms of the liquid domain's checks and moments (fem/coaxial_section.hpp).
#include "fem/coaxial_section.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fem/errors.hpp"
#include "fem/geometry/shapes.hpp"
#include "fem/meridian_mesh.hpp"

namespace sloshfem {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Probes of one wall radius per height over the tank, as the meridian path's (axisymmetric_refusal).
constexpr int kProbes = 64;
// Samples of the wall radius along a wetted part's heights, at most this fraction of the tank's
// size apart (and at least kProbes of them).
constexpr double kSampleSpacing = 0.005;

MeridianFrame meridian_of(const CoaxialFrame& f) {
  MeridianFrame m;
  m.origin = f.origin;
  m.e1 = f.rot.col(0);
  m.e2 = f.rot.col(1);
  m.up = f.rot.col(2);
  return m;
}

CoaxialFrame frame_of(const TankShape& shape) { return {shape.origin, tank_frame_rotation(shape.axis)}; }

// Whether the wall radius exceeds r at every sample strictly inside the heights (a, b).
bool wall_beyond(const TankGeometry& tank, const MeridianFrame& m, double a, double b, double r) {
  const int n = std::max(kProbes, int(std::ceil((b - a) / (kSampleSpacing * tank.size_scale()))));
  for (int k = 0; k < n; ++k)
    if (!(meridian_wall_radius(tank, m, a + (b - a) * (k + 0.5) / n) > r)) return false;
  return true;
}

// A flat end of the tank at height z, of radius above r (probing just inside it, `inward`).
bool flat_end(const TankGeometry& tank, const CoaxialFrame& f, double z, double inward, double r) {
  const double L = tank.size_scale();
  return std::isfinite(r) && meridian_wall_radius(tank, meridian_of(f), z + inward * 1e-9 * L) > r * (1 + 1e-9) &&
         std::abs(tank.implicit(f.point(r, z))) <= 1e-9 * L;
}

// The checks of coaxial_section_applies on the internals, with the tank's one radius per height known.
bool internals_fit(const TankGeometry& tank, const CoaxialFrame& f, const std::vector<Internal>& internals) {
  const TankExtent e = tank_extent(tank, f.origin, f.rot);
  const MeridianFrame m = meridian_of(f);
  for (const Internal& in : internals) {
    const bool through_bottom = in.bottom <= e.bottom && in.top > e.bottom;
    const bool through_top = in.top >= e.top && in.bottom < e.top;
    if ((through_bottom && !flat_end(tank, f, e.bottom, 1.0, in.outer_radius)) ||
        (through_top && !flat_end(tank, f, e.top, -1.0, in.outer_radius)))
      return false;
    const bool inside = std::isfinite(in.outer_radius) && std::isfinite(in.bottom) && std::isfinite(in.top);
    const double a = std::max(in.bottom, e.bottom), b = std::min(in.top, e.top);
    if (inside || !(b > a)) continue;
    const double r = std::isfinite(in.outer_radius) ? in.outer_radius : in.inner_radius;
    if (r > 0.0 && !wall_beyond(tank, m, a, b, r)) return false;
  }
  return true;
}

}  // namespace

double CoaxialFrame::height(const SurfacePlane& plane) const {
  const double len = plane.up.norm();
  const double sign = plane.up.dot(axis()) > 0.0 ? 1.0 : -1.0;
  return sign * plane.offset / len - axis().dot(origin);
}

bool CoaxialFrame::axial(const SurfacePlane& plane) const {
  return std::abs(std::abs(plane.up.dot(axis())) / plane.up.norm() - 1.0) <= 1e-12;
}

bool coaxial_section_applies(const TankGeometry& tank, const TankShape& shape, const std::vector<Internal>& internals,
                             const Eigen::Vector3d& up) {
  if (internals.empty() || !tank.axisymmetric() || !(up.norm() > 0.0) || !std::isfinite(up.norm())) return false;
  for (const Internal& in : internals)
    if (in.kind == InternalKind::solid) return false;
  const CoaxialFrame f = frame_of(shape);
  const Eigen::Vector3d axis = tank.axis_direction().normalized(), offset = f.origin - tank.axis_origin();
  const double L = tank.size_scale();
  if (std::abs(std::abs(axis.dot(f.axis())) - 1.0) > 1e-12 || (offset - offset.dot(axis) * axis).norm() > 1e-12 * L ||
      std::abs(std::abs(axis.dot(up.normalized())) - 1.0) > 1e-12)
    return false;
  const TankExtent e = tank_extent(tank, f.origin, f.rot);
  try {
    for (int k = 1; k < kProbes; ++k)
      meridian_wall_radius(tank, meridian_of(f), e.bottom + (e.top - e.bottom) * k / kProbes);
    return internals_fit(tank, f, internals);
  } catch (const DataError&) {
    return false;
  }
}

void check_coaxial_inside(const TankGeometry& tank, const CoaxialFrame& frame, const std::vector<Internal>& internals,
                          double spacing) {
  const double tol = 1e-9 * tank.size_scale();
  for (std::size_t k = 0; k < internals.size(); ++k) {
    const Internal& in = internals[k];
    if (!(std::isfinite(in.outer_radius) && std::isfinite(in.bottom) && std::isfinite(in.top))) continue;
    // In a section of one wall radius per height, the outer face inside means the whole internal is.
    const int n = std::max(16, int(std::ceil((in.top - in.bottom) / spacing)));
    for (int j = 0; j <= n; ++j) {
      const Eigen::Vector3d p = frame.point(in.outer_radius, in.bottom + (in.top - in.bottom) * j / n);
      if (!(tank.implicit(p) < -tol)) refuse_sticking_out(int(k), in.kind, p);
    }
  }
}

CoaxialSplit coaxial_split(const TankGeometry& tank, const CoaxialFrame& frame, const std::vector<Internal>& internals,
                           double level, bool up_along_axis) {
  const TankExtent e = tank_extent(tank, frame.origin, frame.rot);
  const double lo = up_along_axis ? e.bottom : std::max(e.bottom, level);
  const double hi = up_along_axis ? std::min(e.top, level) : e.top;
  const double tol = 1e-9 * tank.size_scale();
  CoaxialSplit split;
  int total = 1;
  for (std::size_t k = 0; k < internals.size(); ++k) {
    const Internal& in = internals[k];
    if (!(std::min(in.top, hi) > std::max(in.bottom, lo) + tol)) continue;
    const bool below = in.bottom > lo + tol, above = in.top < hi - tol;
    const int sides = (in.inner_radius > tol ? 1 : 0) + (std::isfinite(in.outer_radius) ? 1 : 0);
    // The opening and the outside each join the liquid below and above the internal.
    const int pieces = below || above ? int(below) + int(above) - (below && above && sides > 0 ? 1 : 0) : sides;
    if (pieces <= 1) continue;
    total += pieces - 1;
    if (split.index < 0) split = {int(k), total, total};
  }
  if (split.index >= 0) split.total = total;
  return split;
}

CoaxialWetted::CoaxialWetted(const Internal& in, const TankExtent& extent, const CoaxialFrame& frame)
    : bottom_(std::max(in.bottom, extent.bottom)), top_(std::min(in.top, extent.top)), slab_(std::isinf(in.outer_radius)) {
  const double r0 = in.inner_radius, r1 = slab_ ? r0 : in.outer_radius;
  if (slab_ && !(r0 > 0.0)) return;
  const std::vector<Eigen::Vector2d> zr =
      slab_ || !(r0 > 0.0) ? std::vector<Eigen::Vector2d>{{bottom_, 0.0}, {bottom_, r1}, {top_, r1}, {top_, 0.0}}
                           : std::vector<Eigen::Vector2d>{{bottom_, r0}, {bottom_, r1}, {top_, r1}, {top_, r0}};
  solid_ = geometry::make_revolution(zr, false, frame.origin, frame.rot);
}

Moments CoaxialWetted::clipped_moments(const TankGeometry& tank, const CoaxialFrame& frame,
                                       const SurfacePlane& plane) const {
  Moments m;
  if (slab_) {
    const double c = frame.height(plane);
    const bool along = plane.up.dot(frame.axis()) > 0.0;
    const double lo = along ? bottom_ : std::max(bottom_, c), hi = along ? std::min(top_, c) : top_;
    const double base = frame.axis().dot(frame.origin);
    if (hi > lo) {
      const Moments upper = tank.clipped_moments({frame.axis(), hi + base});
      const Moments lower = tank.clipped_moments({frame.axis(), lo + base});
      m.volume = upper.volume - lower.volume;
      m.first = upper.first - lower.first;
      m.second = upper.second - lower.second;
    }
  }
  if (solid_) {
    const Moments s = solid_->clipped_moments(plane);
    const double sign = slab_ ? -1.0 : 1.0;
    m.volume += sign * s.volume;
    m.first += sign * s.first;
    m.second += sign * s.second;
  }
  return m;
}

SectionProperties CoaxialWetted::section(const TankGeometry& tank, const CoaxialFrame& frame,
                                         const SurfacePlane& plane) const {
  const double c = frame.height(plane);
  if (!(c > bottom_ && c < top_)) return {};
  if (!slab_) return solid_->section(plane);
  const SectionProperties t = tank.section(plane);
  const SectionProperties core = solid_ ? solid_->section(plane) : SectionProperties{};
  const double area = t.area - core.area;
  if (!(area > 0.0)) return {};
  return {area, (t.area * t.centroid - core.area * core.centroid) / area};
}

}  // namespace sloshfem
