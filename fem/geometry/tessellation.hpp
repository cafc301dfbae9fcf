// Tessellation helpers shared by the shapes: arc-length spacing along curves, rings of vertices
// around the tank axis stitched into strips, and grid-triangulated box faces.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <vector>

namespace sloshfem::geometry {

// Arc-length parametrisation of a planar curve c(t), t in [t0, t1], tabulated on 4096 chords
// (only used to space vertices; the vertices themselves are evaluated exactly on the curve).
class ArcTable {
 public:
  template <class Curve>
  ArcTable(const Curve& c, double t0, double t1) {
    constexpr int kChords = 4096;
    Eigen::Vector2d prev = c(t0);
    t_.push_back(t0);
    s_.push_back(0.0);
    for (int k = 1; k <= kChords; ++k) {
      const double t = t0 + (t1 - t0) * k / kChords;
      const Eigen::Vector2d p = c(t);
      t_.push_back(t);
      s_.push_back(s_.back() + (p - prev).norm());
      prev = p;
    }
  }
  double length() const { return s_.back(); }
  // Parameter at arc length s (linear between table entries).
  double param(double s) const {
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    if (it == s_.begin()) return t_.front();
    if (it == s_.end()) return t_.back();
    const std::size_t k = static_cast<std::size_t>(it - s_.begin());
    const double f = (s - s_[k - 1]) / (s_[k] - s_[k - 1]);
    return t_[k - 1] + f * (t_[k] - t_[k - 1]);
  }

 private:
  std::vector<double> t_, s_;
};

// A ring of wall vertices around the tank z axis, counter-clockwise seen from +z, with the
// angular parameter of each vertex (the first one below one angular step); a pole has one vertex.
struct Ring {
  std::vector<int> ids;
  std::vector<double> angles;
};

// Triangles between consecutive rings a, b (a nearer the bottom pole along the profile). The
// normal theta_hat x profile_tangent then points outward. Each step advances along the ring
// whose next vertex has the smaller angle, which keeps the strip free of folds.
void stitch_rings(const Ring& a, const Ring& b, std::vector<Eigen::Vector3i>& tris);

// Copies vertex and triangle lists into the #V x 3 / #F x 3 output matrices.
void to_matrices(const std::vector<Eigen::Vector3d>& verts, const std::vector<Eigen::Vector3i>& tris,
                 Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

// The surface swept by the meridian points `profile` (r, z) about the z axis at edge length h: a
// ring of ring_count vertices on each point, every other ring turned by half a step
// (near-equilateral strips), consecutive rings stitched. `open`: the profile runs from the axis to
// the axis, its two end points are single pole vertices; otherwise it is closed away from the axis
// (a torus) and its last ring is stitched back to the first.
void revolve_profile(const std::vector<Eigen::Vector2d>& profile, double h, bool open, Eigen::MatrixX3d& V,
                     Eigen::MatrixX3i& F);

// Ring count for a circle-like ring of perimeter `perimeter` at edge length h.
int ring_count(double perimeter, double h);

// Segment count for a profile piece of length `length` at edge length h (at least `min_count`).
int piece_count(double length, double h, int min_count);

// Closed grid triangulation of the faces of the box [lo, hi] with n[i] cells along axis i,
// outward and counter-clockwise seen from outside; shared edge vertices are created once.
void box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const std::array<int, 3>& n, Eigen::MatrixX3d& V,
                 Eigen::MatrixX3i& F);

}  // namespace sloshfem::geometry
