// Reader for revolution profiles given as a file of meridian points (tank shape `revolution`), and
// the simplification of long profiles (sampled curves) to a stated geometric tolerance.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace sloshfem {

// Reads a text file of points (z, r), one per line: two numbers separated by blanks, a comma or
// a semicolon; blank lines and lines starting with `#` are skipped (an r(z) contour table).
// The file must be a regular file of at most limits::kMaxProfileFileBytes (checked before a byte
// is read), with at most limits::kMaxProfilePoints points, each coordinate within
// limits::kCoordinate. Throws InputError "<path>: line N: <problem> (expected ...)" on an
// unreadable file, a line that is not two numbers, a coordinate out of range, or no points.
std::vector<Eigen::Vector2d> read_profile_file(const std::string& path);
// The same on the file's text (`path` names it in messages).
std::vector<Eigen::Vector2d> parse_profile_text(const std::string& path, const std::string& text);

// Profiles of more points than this are simplified (simplify_profile); shorter ones are taken as
// given, every point being a corner or a spline knot the user placed.
inline constexpr std::size_t kProfileSimplifyAbove = 1000;
// Geometric tolerance of the simplification, relative to the profile's bounding-box diagonal. A
// wall moved by delta changes the sloshing eigenvalues by about delta / L relative, so 1e-5 stays
// a tenth of the default eigenvalue accuracy (1e-4).
inline constexpr double kProfileRelativeTolerance = 1e-5;

// The points of `zr` that the Douglas-Peucker algorithm keeps at `tolerance` (m): every dropped point
// lies within `tolerance` of the polyline through the kept ones; the first and last points are kept.
std::vector<Eigen::Vector2d> simplify_profile(const std::vector<Eigen::Vector2d>& zr, double tolerance);

// Most points a profile may keep after simplification: every later stage (the exact geometry, the
// meridian mesher) costs at least linear time in them.
inline constexpr std::size_t kMaxSimplifiedProfilePoints = 10000;

// simplify_profile at kProfileRelativeTolerance times the bounding-box diagonal when `zr` has more
// than kProfileSimplifyAbove points, else `zr` itself; InputError (without a file name) when more
// than kMaxSimplifiedProfilePoints remain (a zigzag no tolerance can thin).
std::vector<Eigen::Vector2d> simplified_long_profile(const std::vector<Eigen::Vector2d>& zr);

}  // namespace sloshfem
