// Builders of the TankShape values the tests mesh and query (fem/tank.hpp): one line per tank
// in a test instead of a struct filled field by field. Axes are normalised; origins are the
// tank's reference point in the body frame (docs/file-formats.md, `tank.origin`).
#pragma once
#include <Eigen/Core>
#include <limits>

#include "fem/tank.hpp"

namespace sloshfem::test_support {

inline TankShape cylinder(double R, double L, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(),
                          const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  TankShape s;
  s.kind = ShapeKind::cylinder;
  s.radius = R;
  s.length = L;
  s.origin = origin;
  s.axis = axis.normalized();
  return s;
}

inline TankShape sphere(double R, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  TankShape s;
  s.kind = ShapeKind::sphere;
  s.radius = R;
  s.origin = origin;
  return s;
}

inline TankShape ellipsoid(const Eigen::Vector3d& semi_axes, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(),
                           const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  TankShape s;
  s.kind = ShapeKind::ellipsoid;
  s.semi_axes = semi_axes;
  s.origin = origin;
  s.axis = axis.normalized();
  return s;
}

inline TankShape box(const Eigen::Vector3d& size, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(),
                     const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  TankShape s;
  s.kind = ShapeKind::box;
  s.size = size;
  s.origin = origin;
  s.axis = axis.normalized();
  return s;
}

inline Dome dome(DomeKind kind, double height_ratio = 0.0) {
  Dome d;
  d.kind = kind;
  d.height_ratio = height_ratio;
  return d;
}

inline TankShape capsule(double R, double L, const Dome& bottom, const Dome& top,
                         const Eigen::Vector3d& origin = Eigen::Vector3d::Zero(),
                         const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  TankShape s;
  s.kind = ShapeKind::capsule;
  s.radius = R;
  s.length = L;
  s.bottom = bottom;
  s.top = top;
  s.origin = origin;
  s.axis = axis.normalized();
  return s;
}

// A ring baffle on the wall of an upright tank, `width` wide and `thickness` thick, its mid-plane
// `depth` below a free surface at height `surface`; `wall_radius` is the tank's radius there.
inline Internal ring_baffle(double surface, double depth, double width, double thickness, double wall_radius = 1.0) {
  Internal ring;
  ring.kind = InternalKind::ring_baffle;
  ring.inner_radius = wall_radius - width;
  ring.outer_radius = std::numeric_limits<double>::infinity();
  ring.bottom = surface - depth - 0.5 * thickness;
  ring.top = surface - depth + 0.5 * thickness;
  return ring;
}

// A tube inner_radius <= r <= outer_radius from `bottom` up through the tank's top.
inline Internal tube(double inner_radius, double outer_radius, double bottom) {
  Internal t;
  t.kind = InternalKind::tube;
  t.inner_radius = inner_radius;
  t.outer_radius = outer_radius;
  t.bottom = bottom;
  t.top = std::numeric_limits<double>::infinity();
  return t;
}

}  // namespace sloshfem::test_support
