// Mesh size graded with depth below the free surface. The sloshing modes decay like
// exp(-k d) at depth d (wavenumber k), so P2 eigenvalue errors come from a layer a few 1/k
// thick under Gamma0: the mesh is fine there and coarsens below.
//
// The P2 eigenvalue error density of a mode of wavenumber k is ~ h(d)^4 exp(-2 k d). The grading
// h(d) = h_s exp(k d / 4) keeps the integrated error at twice the uniform-h_s value (exponent
// 4/4 - 2 = -1 instead of -2) while the volume node count, ~ int h^-3, no longer grows with the
// depth; faster gradings measured more nodes for the same error (docs/performance.md). Over the
// modes of the accuracy set (k_1..k_N) the size is the smallest of these laws, with h_s = c / k for
// each mode; c comes from the error model of fem/mesh_error_model.hpp, measured on these meshes.
#pragma once

namespace sloshfem {

// Default eigenvalue accuracy of the automatic grading (relative, mesh.accuracy).
inline constexpr double kDefaultAccuracy = 1e-4;
// Uniform P2 meshes of Mesh_3 (box 1.2 x 0.8 x 0.5, measured): relative error of a mode of
// wavenumber k about kErrorCoefficient (k h)^4; the meridian path sizes its meshes with it.
inline constexpr double kErrorCoefficient = 9e-3;
// The accuracy applies to the first kAccuracyModes sloshing modes (counted with multiplicity: about
// six distinct modes in a tank of revolution, the lateral ones among them). The set does not depend
// on how many modes are requested, so asking for more never refines the mesh of the first ones;
// the later modes get the accuracy the mesh gives them, and their own error estimate.
inline constexpr int kAccuracyModes = 10;

// Sizing of a graded mesh: edge length surface_size on Gamma0, growing with depth for the
// wavenumbers [k_min, k_max], never above bulk_size.
struct DepthGrading {
  double bulk_size = 0.0;
  double surface_size = 0.0;
  double k_min = 0.0, k_max = 0.0;
};

// Wavenumber of the n-th sloshing mode (n >= 1) of a free surface of the given area and
// perimeter, by Weyl's law with the Neumann boundary term: A k^2 / (4 pi) + P k / (4 pi) = n + 1
// (the constant mode is counted). Within a few % for the cylinder and the box.
double weyl_wavenumber(int n, double area, double perimeter);

// Weight of a contact line where the wall meets the free surface at the liquid's interior angle
// `omega` [rad] in the perimeter P of weyl_wavenumber. The two-term asymptotics of sloshing eigenvalues
// (Levitin, Parnovski, Polterovich and Sher, "Sloshing, Steklov and corners") give such a line
// pi / (2 omega) times the boundary term of a vertical wall: an overhanging wall (a dome filled above
// its equator) lowers the count and raises k_N. Only omega > pi/2 is weighted (the weight is at most 1):
// below it the Neumann term already over-estimates k_N (by 8 % on the half-full sphere) and the
// sizing stays as measured.
double contact_line_weight(double omega);

// k_N h_s at which the graded meshes' error model of the element order (fem/mesh_error_model.hpp;
// orders 1 and 2 share P2's) gives kAccuracyMargin times `accuracy`.
double surface_size_times_wavenumber(double accuracy, int order = 2);

// Grading that resolves the first `modes` sloshing modes of a free surface (area, perimeter) to the
// relative eigenvalue `accuracy`: surface_size <= 0 chooses surface_size_times_wavenumber(accuracy)
// / k_N; the result's surface_size never exceeds bulk_size.
DepthGrading depth_grading(int modes, double area, double perimeter, double bulk_size, double surface_size,
                           double accuracy = kDefaultAccuracy, int order = 2);

// Edge length at depth d >= 0 below the free surface:
// min(bulk, min over k in [k_min, k_max] of surface_size (k_max / k) exp(k d / 4)).
double graded_size(const DepthGrading& grading, double depth);

// Bulk size of the automatic sizing: 5% of the tank's bounding-box diagonal, and at most a
// quarter of the liquid depth so that the layer is several cells thick.
double automatic_bulk_size(double size_scale, double liquid_depth);

}  // namespace sloshfem
