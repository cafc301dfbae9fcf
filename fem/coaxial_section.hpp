// Exact forms on the meridian half-section of what the liquid domain (fem/liquid_domain.hpp)
// otherwise decides with booleans of tessellations, for a tank of revolution whose internals are
// all annular (ring baffles, discs, tubes: coaxial with the tank by construction) and whose axis
// is along the apparent gravity: the internals that stick out of the tank, those that cut the
// liquid into pieces, and the moments and free-surface sections of the wetted parts of internals
// that reach the wall or run through an end (docs/geometry.md, "Internals on the meridian section").
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "fem/geometry.hpp"
#include "fem/internals_limits.hpp"
#include "fem/tank.hpp"

namespace sloshfem {

// Where the exact forms hold: `internals` not empty and all annular; `tank` a body of revolution
// whose axis is shape.axis through shape.origin, along `up` to 1e-12; one wall radius per height
// over the whole tank (probed, as the meridian path does); no internal through an end of the tank
// that is not flat and wider than it; and the wall clear of the radii the wetted parts' forms
// assume (a ring reaching the wall keeps its opening inside the tank, a tube through an end its
// outer face). Everything else keeps the 3-D booleans.
bool coaxial_section_applies(const TankGeometry& tank, const TankShape& shape, const std::vector<Internal>& internals,
                             const Eigen::Vector3d& up);

// The tank frame of the internals: origin shape.origin, rotation tank_frame_rotation(shape.axis).
struct CoaxialFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis() const { return rot.col(2); }
  Eigen::Vector3d point(double r, double z) const { return origin + rot * Eigen::Vector3d(r, 0.0, z); }
  // Tank-frame height of the plane {x : plane.up . x = plane.offset} (plane.up along the axis).
  double height(const SurfacePlane& plane) const;
  // Whether plane.up is along the axis to 1e-12.
  bool axial(const SurfacePlane& plane) const;
};

// Throws InternalError (as make_liquid_domain's tessellated check does) for an internal wholly
// inside the tank (finite radii and ends) whose outer face leaves it somewhere between its edge
// circles: the wall radius is sampled along the face at spacing `spacing` or finer.
void check_coaxial_inside(const TankGeometry& tank, const CoaxialFrame& frame, const std::vector<Internal>& internals,
                          double spacing);

// The first internal that cuts the liquid of tank-frame heights below `level` (+infinity: the whole
// tank; `up_along_axis` false: the liquid above it) into pieces, and the number of pieces; index
// -1 when the liquid is in one piece. The internals are apart from each other and from the tank's
// ends by check_internals_up_front, so (Janiszewski) only one internal alone separates the liquid,
// at the heights of its rectangle: the liquid below it, above it, inside its opening and outside
// its outer face, joined where they meet.
struct CoaxialSplit {
  int index = -1;
  int pieces = 1;  // pieces of the liquid without the internals after `index`
  int total = 1;   // pieces of the liquid without all of them
};
CoaxialSplit coaxial_split(const TankGeometry& tank, const CoaxialFrame& frame, const std::vector<Internal>& internals,
                           double level, bool up_along_axis);

// The wetted part of an annular internal that reaches the wall (a ring baffle: the tank's slab of
// its heights minus the core inside its opening) or runs through a flat end (a tube: its annulus
// between the end and its other end), exactly.
class CoaxialWetted {
 public:
  CoaxialWetted(const Internal& in, const TankExtent& extent, const CoaxialFrame& frame);
  // Moments of the wetted part below an axial `plane`.
  Moments clipped_moments(const TankGeometry& tank, const CoaxialFrame& frame, const SurfacePlane& plane) const;
  // Area and centroid of the wetted part's section by an axial `plane`.
  SectionProperties section(const TankGeometry& tank, const CoaxialFrame& frame, const SurfacePlane& plane) const;

 private:
  double bottom_ = 0.0, top_ = 0.0;  // tank-frame heights of the part inside the tank
  bool slab_ = false;                // the tank's slab minus solid_ (null: no opening), else solid_
  std::unique_ptr<TankGeometry> solid_;
};

}  // namespace sloshfem
