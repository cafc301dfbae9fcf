// Coordinates CGAL cannot take (issue 14): its exact fallback converts doubles to GMP rationals,
// and GMP raises SIGFPE on an infinite value, which a tank scaled by 1e154 produced inside the
// clip. The mesher refuses such coordinates with a NumericalError; the process survives.
#include <gtest/gtest.h>

#include <limits>

#include "fem/cgal_mesher.hpp"
#include "fem/errors.hpp"

namespace sloshfem {
namespace {

// Octahedron of radius r about the origin, outward.
TriangleSurface octahedron(double r) {
  TriangleSurface s;
  s.V.resize(6, 3);
  s.V << r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r, 0, 0, 0, r, 0, 0, -r;
  s.F.resize(8, 3);
  s.F << 0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5;
  return s;
}

TEST(CgalCoordinates, HugeOrInfiniteCoordinatesAreANumericalErrorNotASignal) {
  SurfacePlane plane;
  EXPECT_GT(clip_below_plane(octahedron(1e5), plane).F.rows(), 0);  // the largest supported size
  EXPECT_THROW(clip_below_plane(octahedron(1e154), plane), NumericalError);
  EXPECT_THROW(clip_below_plane(octahedron(std::numeric_limits<double>::infinity()), plane), NumericalError);
  plane.offset = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(clip_below_plane(octahedron(1.0), plane), NumericalError);
}

}  // namespace
}  // namespace sloshfem
