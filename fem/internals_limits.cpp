// Up-front limits on internals (fem/internals_limits.hpp).
#include "fem/internals_limits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "fem/errors.hpp"
#include "fem/geometry/numerics.hpp"
#include "fem/number_format.hpp"

namespace sloshfem {
namespace {

[[noreturn]] void fail(int index, const std::string& problem) { throw InternalError(index, problem); }

// Distance from the liquid-facing edges and faces of an annular internal to the tank wall, at 16
// azimuths on its finite circles (edges) and mid-faces; points outside the tank are left to the
// inside checks of make_liquid_domain. Infinite when no point is inside.
double gap_to_wall(const TankGeometry& tank, const Internal& in, const Eigen::Vector3d& origin,
                   const Eigen::Matrix3d& rot) {
  std::vector<double> radii, heights;
  if (in.inner_radius > 0.0) radii.push_back(in.inner_radius);
  if (std::isfinite(in.outer_radius)) {
    radii.push_back(in.outer_radius);
    radii.push_back(0.5 * (in.inner_radius + in.outer_radius));
  }
  if (std::isfinite(in.bottom)) heights.push_back(in.bottom);
  if (std::isfinite(in.top)) heights.push_back(in.top);
  double gap = std::numeric_limits<double>::infinity();
  for (double r : radii)
    for (double z : heights)
      for (int j = 0; j < 16; ++j) {
        const double a = 2.0 * std::numbers::pi * j / 16;
        const Eigen::Vector3d p = origin + rot * Eigen::Vector3d(r * std::cos(a), r * std::sin(a), z);
        if (tank.implicit(p) < 0.0) gap = std::min(gap, (tank.project_to_wall(p) - p).norm());
      }
  return gap;
}

// Distance between two annular internals (axis-aligned rings in (r, z)): negative when they
// overlap (minus the smaller penetration), 0 when they touch.
double annular_separation(const Internal& a, const Internal& b) {
  const double dz = std::max(b.bottom - a.top, a.bottom - b.top);
  const double dr = std::max(b.inner_radius - a.outer_radius, a.inner_radius - b.outer_radius);
  if (dz < 0.0 && dr < 0.0) return std::max(dz, dr);
  return std::hypot(std::max(dz, 0.0), std::max(dr, 0.0));
}

// Refuses an annular internal whose sizes contradict each other.
void check_consistent(const Internal& in, int k) {
  const auto num = [](double x) { return format_number(x); };
  if (!(in.inner_radius >= 0.0) || !std::isfinite(in.inner_radius))
    fail(k, "inner radius " + num(in.inner_radius) + " (expected a finite radius >= 0)");
  if (!(in.outer_radius > in.inner_radius))
    fail(k, "outer radius " + num(in.outer_radius) + " (expected larger than the inner radius " +
                num(in.inner_radius) + ")");
  if (!(in.top > in.bottom)) fail(k, "top " + num(in.top) + " (expected above the bottom " + num(in.bottom) + ")");
  if (std::isinf(in.bottom) && std::isinf(in.top) && std::isinf(in.outer_radius))
    fail(k, "it fills the whole tank (expected a finite outer radius or a finite end)");
}

// The smallest of an annular internal's own dimensions, with its name.
std::pair<double, std::string> smallest_dimension(const Internal& in) {
  std::pair<double, std::string> least{std::numeric_limits<double>::infinity(), ""};
  const auto take = [&](double x, const char* what) {
    if (x < least.first) least = {x, what};
  };
  if (std::isfinite(in.top - in.bottom)) take(in.top - in.bottom, "thickness");
  if (in.inner_radius > 0.0) take(in.inner_radius, "inner radius");
  if (std::isfinite(in.outer_radius)) take(in.outer_radius - in.inner_radius, "radial width");
  return least;
}

// Points of an annular internal that must lie inside the tank: the circles where its finite faces
// meet (the baffle's inner edges; a tube's outer edge at a finite end, or half-way up the tank).
std::vector<Eigen::Vector3d> anchor_points(const Internal& in, const TankExtent& e, const Eigen::Vector3d& origin,
                                    const Eigen::Matrix3d& rot) {
  std::vector<Eigen::Vector2d> rz;
  const double zmid = 0.5 * (std::max(in.bottom, e.bottom) + std::min(in.top, e.top));
  const std::vector<double> heights = {std::isinf(in.bottom) ? zmid : in.bottom, std::isinf(in.top) ? zmid : in.top};
  for (const double z : heights) {
    if (in.inner_radius > 0.0) rz.emplace_back(in.inner_radius, z);
    if (std::isfinite(in.outer_radius)) rz.emplace_back(in.outer_radius, z);
    if (in.inner_radius == 0.0 && std::isinf(in.outer_radius)) rz.emplace_back(0.0, z);
  }
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector2d& p : rz)
    for (int j = 0; j < 16; ++j) {
      const double a = 2.0 * std::numbers::pi * j / 16;
      points.push_back(origin + rot * Eigen::Vector3d(p.x() * std::cos(a), p.x() * std::sin(a), p.y()));
    }
  return points;
}

// The edge circles of every annular internal inside the tank, checked for all of them before any
// is tessellated: 100 rings with the last above the top took 25 s to be refused.
void check_anchors(const TankGeometry& tank, const std::vector<Internal>& internals, const TankExtent& extent,
                   const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot) {
  const double tol = 1e-9 * tank.size_scale();
  for (std::size_t k = 0; k < internals.size(); ++k) {
    const Internal& in = internals[k];
    if (in.kind == InternalKind::solid) continue;
    const bool inside = std::isfinite(in.outer_radius) && std::isfinite(in.bottom) && std::isfinite(in.top);
    for (const Eigen::Vector3d& p : anchor_points(in, extent, origin, rot)) {
      if (tank.implicit(p) < -tol) continue;
      if (inside) refuse_sticking_out(int(k), in.kind, p);
      fail(int(k), "the " + internal_kind_name(in.kind) + "'s edge at " + geometry::vec(p) +
                       " is not inside the tank (expected its inner edge, or a tube's outer surface, inside)");
    }
  }
}

}  // namespace

TankExtent tank_extent(const TankGeometry& tank, const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot) {
  TankExtent e;
  double rx = 0.0, ry = 0.0;
  for (const double s : {1.0, -1.0}) {
    rx = std::max(rx, tank.support_max(s * rot.col(0)) - s * rot.col(0).dot(origin));
    ry = std::max(ry, tank.support_max(s * rot.col(1)) - s * rot.col(1).dot(origin));
  }
  e.radius = std::hypot(rx, ry);
  e.bottom = tank.support_min(rot.col(2)) - rot.col(2).dot(origin);
  e.top = tank.support_max(rot.col(2)) - rot.col(2).dot(origin);
  e.margin = 0.05 * tank.size_scale();
  return e;
}

[[noreturn]] void refuse_sticking_out(int index, InternalKind kind, const Eigen::Vector3d& p) {
  fail(index, "the " + internal_kind_name(kind) + " sticks out of the tank at " + geometry::vec(p) +
                  " (expected it inside the tank; a ring baffle without outer_radius reaches the wall)");
}

void check_internals_up_front(const TankGeometry& tank, const Eigen::Vector3d& origin, const Eigen::Matrix3d& rot,
                              const std::vector<Internal>& internals) {
  if (internals.size() > kMaxInternals)
    fail(-1, std::to_string(internals.size()) + " internals (expected at most " + std::to_string(kMaxInternals) + ")");
  const double least = kMinFeatureRatio * tank.size_scale();
  const std::string expected = " (expected at least " + format_number(least) + " m, " + format_number(kMinFeatureRatio) +
                               " of the tank's size " + format_number(tank.size_scale()) + " m)";
  for (std::size_t k = 0; k < internals.size(); ++k) {
    const Internal& in = internals[k];
    if (in.kind == InternalKind::solid) continue;
    check_consistent(in, int(k));
    const std::string what = "the " + internal_kind_name(in.kind) + "'s ";
    if (const auto [size, name] = smallest_dimension(in); size < least)
      fail(int(k), what + name + " " + format_number(size) + " m is too small next to the tank" + expected);
    if (const double gap = gap_to_wall(tank, in, origin, rot); gap < least)
      fail(int(k), what + "gap to the tank wall is " + format_number(gap) + " m" + expected +
                       "; a ring baffle without outer_radius reaches the wall");
    for (std::size_t j = 0; j < k; ++j) {
      if (internals[j].kind == InternalKind::solid) continue;
      const double gap = annular_separation(internals[j], in);
      const std::string other = "internal " + std::to_string(j);
      const std::string apart = " (expected separate internals, at least " + format_number(least) + " m apart)";
      if (gap < 0.0) fail(int(k), "the " + internal_kind_name(in.kind) + " overlaps " + other + apart);
      if (gap == 0.0) fail(int(k), "the " + internal_kind_name(in.kind) + " touches " + other + apart);
      if (gap < least) fail(int(k), "the " + internal_kind_name(in.kind) + " comes within " + format_number(gap) + " m of " + other + apart);
    }
  }
  check_anchors(tank, internals, tank_extent(tank, origin, rot), origin, rot);
}

void check_clearance(const TankGeometry& tank, const std::vector<Internal>& internals, std::size_t j, std::size_t k,
                     const TankGeometry& solid_j, const Eigen::MatrixX3d& points_j, const TankGeometry& solid_k,
                     const Eigen::MatrixX3d& points_k) {
  if (internals[j].kind != InternalKind::solid && internals[k].kind != InternalKind::solid) return;
  double clearance = std::numeric_limits<double>::infinity();
  const auto sample = [&](const TankGeometry& solid, const Eigen::MatrixX3d& points) {
    for (Eigen::Index v = 0; v < points.rows(); ++v)
      if (tank.implicit(points.row(v).transpose()) < 0.0)
        clearance = std::min(clearance, solid.implicit(points.row(v).transpose()));
  };
  sample(solid_j, points_k);
  sample(solid_k, points_j);
  const double least = kMinFeatureRatio * tank.size_scale();
  if (clearance >= least) return;
  const std::string what = "the " + internal_kind_name(internals[k].kind), other = "internal " + std::to_string(j);
  const std::string apart = " (expected separate internals, at least " + format_number(least) + " m apart)";
  if (clearance <= 1e-9 * tank.size_scale()) fail(int(k), what + " touches " + other + apart);
  fail(int(k), what + " comes within " + format_number(clearance) + " m of " + other + apart);
}

}  // namespace sloshfem
