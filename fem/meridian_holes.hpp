// The internals' cross-sections in the meridian section (fem/meridian_mesh.hpp, holes): clipped
// to the liquid's heights, their faces, the rim corners they add, and the section boundary's
// straight segments split at the graded size through the points where the holes' faces end on
// them. Used by fem/meridian_mesh.cpp.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "fem/meridian_mesh.hpp"

namespace sloshfem {

// A hole clipped to the liquid's heights, with the sides that are faces of the internal (a side on
// the bottom, on Gamma0 or on the axis is the section's own boundary; a ring's outer side is the wall).
struct ClippedHole {
  double r0 = 0, r1 = 0, z0 = 0, z1 = 0;  // r1 infinite: the wall
  bool bottom_side = true, top_side = true, inner_side = true, outer_side = true;
  Eigen::Vector2d seed = Eigen::Vector2d::Zero();  // a point inside, marking it out of the domain
  double wall0 = 0, wall1 = 0;  // wall radius at z0 and z1
  double outer0() const { return outer_side ? r1 : wall0; }
  double outer1() const { return outer_side ? r1 : wall1; }
  // Whether the segment of midpoint m lies on one of the hole's faces.
  bool on_face(const Eigen::Vector2d& m, double tol) const {
    const bool across = m.x() >= r0 - tol;
    const bool along = m.y() >= z0 - tol && m.y() <= z1 + tol;
    return (bottom_side && std::abs(m.y() - z0) <= tol && across && m.x() <= outer0() + tol) ||
           (top_side && std::abs(m.y() - z1) <= tol && across && m.x() <= outer1() + tol) ||
           (inner_side && std::abs(m.x() - r0) <= tol && along) || (outer_side && std::abs(m.x() - r1) <= tol && along);
  }
};

// options.holes clipped to the liquid between z_lo and level (holes outside it dropped); DataError
// for a hole through an end of the tank that is not flat and wider than the hole there.
std::vector<ClippedHole> clip_holes(const MeridianMeshOptions& options, double z_lo, double level, double r_bottom,
                                    double r_top, bool free_surface, double L);

// The liquid-side corners of a hole where two of its faces meet (interior angle 270 degrees,
// exponent 2/3), graded as slit ends (exponent 1/2) when a face at the corner is shorter than the
// grading zone.
void add_rim_corners(const ClippedHole& h, double zone, std::vector<MeridianCorner>& out);

// Where the holes' faces end on the section's own boundary: on the bottom (z_lo), on Gamma0 or the
// top end (level) and on the axis.
struct HoleEnds {
  std::vector<Eigen::Vector2d> bottom, top, axis;
};
HoleEnds hole_ends(const std::vector<ClippedHole>& holes, double z_lo, double level);

// Points of the segment a -> b, b excluded, spaced at most the graded size at the depth of its
// higher end below `level`.
void add_segment(std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const MeridianMeshOptions& grading, double level);

// add_segment with the given points of the segment (`stops`; those within tol of a or b, or off
// the segment, ignored) among the points exactly: where an internal's face ends on the section's
// boundary, a split point of the bare segment would otherwise fall a rounding error beside the
// face's end (1 - 7/10 is not 0.3) and leave Mesh_2 an edge of that length to resolve.
void add_segment_through(std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         std::vector<Eigen::Vector2d> stops, const MeridianMeshOptions& grading, double level,
                         double tol);

}  // namespace sloshfem
