#include "fem/meridian_holes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fem/errors.hpp"

namespace sloshfem {

// options.holes clipped to the liquid between z_lo and level (holes outside it dropped); DataError
// for a hole through an end of the tank that is not flat and wider than the hole there.
std::vector<ClippedHole> clip_holes(const MeridianMeshOptions& options, double z_lo, double level, double r_bottom,
                                    double r_top, bool free_surface, double L) {
  const double tol = 1e-9 * L;
  std::vector<ClippedHole> out;
  for (const MeridianHole& h : options.holes) {
    ClippedHole c{h.r_inner, h.r_outer, std::max(h.z_bottom, z_lo), std::min(h.z_top, level)};
    if (!(c.z1 > c.z0 + tol)) continue;
    c.bottom_side = h.z_bottom > z_lo + tol;
    c.top_side = h.z_top < level - tol;
    c.inner_side = h.r_inner > tol;
    c.outer_side = std::isfinite(h.r_outer);
    const bool bottom_ok = c.bottom_side || (c.outer_side && r_bottom > h.r_outer + tol);
    const bool top_ok = c.top_side || free_surface || (c.outer_side && r_top > h.r_outer + tol);
    if (!bottom_ok || !top_ok)
      throw DataError("an internal runs through an end of the tank that is not flat and wider than it "
                      "(expected it to end on a flat end face, or inside the liquid)");
    out.push_back(c);
  }
  return out;
}

// The liquid-side corners of a hole where two of its faces meet (interior angle 270 degrees,
// exponent 2/3), graded as slit ends (exponent 1/2) when a face at the corner is shorter than the
// grading zone.
void add_rim_corners(const ClippedHole& h, double zone, std::vector<MeridianCorner>& out) {
  auto add = [&](double r, double z, bool a, bool b, double across) {
    if (!a || !b) return;
    MeridianCorner c;
    c.point = {r, z};
    c.angle = 1.5 * std::numbers::pi;
    c.exponent = std::numbers::pi / c.angle;
    c.grading_exponent = across < zone ? 0.5 : c.exponent;
    c.kind = "rim";
    out.push_back(c);
  };
  const double height = h.z1 - h.z0, width = h.outer_side ? h.r1 - h.r0 : std::numeric_limits<double>::infinity();
  const double across = std::min(height, width);
  add(h.r0, h.z0, h.inner_side, h.bottom_side, across);
  add(h.r0, h.z1, h.inner_side, h.top_side, across);
  add(h.r1, h.z0, h.outer_side, h.bottom_side, across);
  add(h.r1, h.z1, h.outer_side, h.top_side, across);
}

HoleEnds hole_ends(const std::vector<ClippedHole>& holes, double z_lo, double level) {
  HoleEnds out;
  for (const ClippedHole& h : holes) {
    auto across = [&](std::vector<Eigen::Vector2d>& where, double z) {
      if (h.inner_side) where.emplace_back(h.r0, z);
      if (h.outer_side) where.emplace_back(h.r1, z);
    };
    if (!h.bottom_side) across(out.bottom, z_lo);
    if (!h.top_side) across(out.top, level);
    if (!h.inner_side) {
      if (h.bottom_side) out.axis.emplace_back(0.0, h.z0);
      if (h.top_side) out.axis.emplace_back(0.0, h.z1);
    }
  }
  return out;
}

void add_segment(std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const MeridianMeshOptions& grading, double level) {
  const double h = meridian_graded_size(grading, level - std::max(a.y(), b.y()));
  const int n = std::max(1, int(std::ceil((b - a).norm() / h)));
  for (int k = 0; k < n; ++k) polygon.push_back(a + (b - a) * (double(k) / n));
}

// (Mesh_2 refined Gamma0 of a tube through the free surface down to spacings of 1e-17 at the
// tube's inner face, and the m = 0 surface eigenproblem then lost its zero eigenvalue.)
void add_segment_through(std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         std::vector<Eigen::Vector2d> stops, const MeridianMeshOptions& grading, double level,
                         double tol) {
  const double length = (b - a).norm();
  auto at = [&](const Eigen::Vector2d& p) { return (p - a).dot(b - a) / length; };
  std::sort(stops.begin(), stops.end(), [&](const Eigen::Vector2d& p, const Eigen::Vector2d& q) { return at(p) < at(q); });
  Eigen::Vector2d from = a;
  for (const Eigen::Vector2d& p : stops)
    if (at(p) > at(from) + tol && at(p) < length - tol) {
      add_segment(polygon, from, p, grading, level);
      from = p;
    }
  add_segment(polygon, from, b, grading, level);
}

}  // namespace sloshfem
