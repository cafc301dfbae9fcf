// Reader for revolution profiles given as a file of meridian points (tank shape `revolution`).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace sloshfem {

// Reads a text file of points (z, r), one per line: two numbers separated by blanks, a comma or
// a semicolon; blank lines and lines starting with `#` are skipped (an r(z) contour table).
// Throws InputError "<path>: line N: <problem> (expected ...)" on an unreadable file, a line
// that is not two numbers, or no points.
std::vector<Eigen::Vector2d> read_profile_file(const std::string& path);

}  // namespace sloshfem
