// Exact tank geometry in the body frame: implicit function, projection onto the
// true wall, tessellation for meshing, and exact moments of the tank cut by a
// half-space (the liquid below a free-surface plane). Umbrella header of fem/geometry/: the
// shape families, their numerics and the factory live there.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fem/errors.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// Volume moments of a solid region Q: volume = |Q|, first = int_Q x, second = int_Q x x^T.
struct Moments {
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Eigen::Vector3d centroid() const { return first / volume; }
  // Inertia tensor per unit density about point p: int_Q (|x-p|^2 I - (x-p)(x-p)^T).
  Eigen::Matrix3d inertia_about(const Eigen::Vector3d& p) const;
};

// Free-surface plane {x : up . x = offset}; the liquid is {x in tank : up . x <= offset}.
struct SurfacePlane {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // unit, = -gravity / |gravity|
  double offset = 0.0;
};

struct SectionProperties;  // defined below, returned by TankGeometry::section

class TankGeometry {
 public:
  virtual ~TankGeometry() = default;
  // Builds the exact geometry of a shape placed by its origin/axis (throws GeometryError on bad data).
  static std::unique_ptr<TankGeometry> create(const TankShape& shape);

  // Signed implicit function in the body frame: < 0 inside, > 0 outside, 0 on the wall
  // (Lipschitz, close to a distance near the wall).
  virtual double implicit(const Eigen::Vector3d& x) const = 0;
  // A point of the exact wall close to x (x is within a few mesh sizes of the wall). Points on
  // or next to a sharp edge land on the edge.
  virtual Eigen::Vector3d project_to_wall(const Eigen::Vector3d& x) const = 0;
  // Closed, outward-oriented triangulation of the wall with edge length about h and sharp
  // edges kept as mesh edges. V #V x 3, F #F x 3. h must be finite and > 0 (std::invalid_argument).
  virtual void tessellate(double h, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F) const = 0;
  // Exact moments of {x in tank : up . x <= offset} (whole tank when offset >= max).
  virtual Moments clipped_moments(const SurfacePlane& plane) const = 0;
  // min and max of up . x over the tank.
  virtual double support_min(const Eigen::Vector3d& up) const = 0;
  virtual double support_max(const Eigen::Vector3d& up) const = 0;
  // Length scale of the tank (bounding-box diagonal) for relative tolerances.
  virtual double size_scale() const = 0;
  // Shape is a body of revolution about `axis` (for mode classification by azimuthal number).
  virtual bool axisymmetric() const = 0;
  virtual Eigen::Vector3d axis_origin() const = 0;
  virtual Eigen::Vector3d axis_direction() const = 0;
  // Area and centroid of {x in tank : up . x = offset} (used by free_surface_section). This
  // default differentiates clipped_moments numerically; the shapes of create() are exact.
  virtual SectionProperties section(const SurfacePlane& plane) const;
};

// Free-surface plane for a fill spec: height h above the lowest wetted point along `up`, or
// the plane whose liquid volume is fraction * tank volume (root-finding to 1e-9 relative).
// fraction 1 gives offset = support_max (no free surface). Throws GeometryError (fields
// fill_height / fill_fraction / gravity) when the fill lies outside the tank.
SurfacePlane free_surface_plane(const TankGeometry& geometry, const Eigen::Vector3d& gravity,
                                const FillSpec& fill);

// Exact area and centroid of the free surface {x in tank : up . x = offset}.
struct SectionProperties {
  double area = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};
SectionProperties free_surface_section(const TankGeometry& geometry, const SurfacePlane& plane);

// Rotation taking the unit z axis to `axis` by the smallest angle (tank frame -> body frame).
Eigen::Matrix3d tank_frame_rotation(const Eigen::Vector3d& axis);

}  // namespace sloshfem
