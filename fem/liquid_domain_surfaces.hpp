// Surface tools of the liquid domain (fem/liquid_domain.cpp): chords, shells, volumes, the
// element-density integral along a ray, and the edges of a closed triangulation.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "fem/cgal_mesher.hpp"
#include "fem/geometry.hpp"

namespace sloshfem::domain_surfaces {

using Eigen::Vector3d;

// Length of the first run of {f < 0} along x0 + t n (t >= 0), entered within `entry` of x0 and left
// within `reach`; none when the ray does not enter or does not leave. Steps by |f| (f is a
// distance, so no run is stepped over), at least `eps`.
std::optional<double> chord_length(const std::function<double(const Vector3d&)>& f, const Vector3d& x0,
                                   const Vector3d& n, double entry, double reach, double eps);

// Area-weighted low quantile of the chords of `f` from the faces of `s` that `use` accepts, along
// the inward (sign -1) or outward (+1) face normal: the thickness of a plate or a layer, which a
// few faces near a sharp corner or a wedge (short chords there) do not decide. Infinite when no
// face gives a chord.
double typical_chord(const TriangleSurface& s, const std::function<double(const Vector3d&)>& f, double sign,
                     double entry, double reach, const std::function<bool(const Vector3d&)>& use);

// Separate closed shells of a surface bounding volume (not the inward shells of cavities).
int outer_shell_count(const TriangleSurface& s);

// Volume enclosed by a closed outward triangulation.
double enclosed_volume(const TriangleSurface& s);

// The wall of g tessellated at edge length h.
TriangleSurface tessellation(const TankGeometry& g, double h);

// Moments of a region minus a part of it.
Moments operator-(Moments a, const Moments& b);

// int_0^T w(t) [(s + t)^-3 - outer(t)^-3]_+ dt, w = 1 (weight_power 0) or t (1): the excess element
// density of the size field s + t over `outer` along a ray, by the midpoint rule in log(s + t),
// where the integrand is smooth.
double layer_integral(double s, double T, int weight_power, const std::function<double(double)>& outer);

// Unit outward normal of every face.
std::vector<Vector3d> face_normals(const TriangleSurface& s);

// An edge of a closed outward triangulation: its midpoint and length, the unit normals of its two
// faces, the angle between them (the exterior angle) and whether the surface is convex there.
struct SurfaceEdge {
  Vector3d mid, n1, n2;
  double length = 0.0, angle = 0.0;
  bool convex = true;
};

// Every edge of s shared by two faces (face normals `normal`).
std::vector<SurfaceEdge> surface_edges(const TriangleSurface& s, const std::vector<Vector3d>& normal);

}  // namespace sloshfem::domain_surfaces
