// Reader for tank walls given as triangle-surface files (docs/file-formats.md, shape `surface`):
// ASCII STL, binary STL, OFF, OBJ and PLY, welded and checked to be a closed, outward-oriented surface.
#pragma once
#include <Eigen/Core>
#include <string>

namespace sloshfem {

// Reads and validates a closed, outward-oriented triangle surface. The format is recognised by
// content, not by extension: binary STL when the file size is 84 + 50 n for the n announced in
// its header, else PLY (first line `ply`), OFF (first word `OFF`), OBJ (first word an OBJ
// keyword) or ASCII STL (first word `solid`). STL normals are
// ignored: orientation comes from the vertex order. Coincident vertices are welded (exact match,
// then closer than 1e-9 times the bounding-box diagonal); unused OFF vertices are dropped.
// Inputs:
//   path  surface file, named in every message
// Outputs:
//   V  #V by 3 vertex positions, numbered in order of first use by F
//   F  #F by 3 vertex indices per triangle, in file order, counter-clockwise seen from outside
// Throws InputError on an unreadable, truncated or malformed file, no triangles, degenerate
// triangles, an open, non-manifold or inverted surface, overlapping components, separate bodies
// (cavities inside one body are allowed), a self-intersection (the first triangle pair is named),
// coordinates outside limits::kCoordinate, or a file that is not regular or is over
// limits::kMaxSurfaceFileBytes (io/formats/input_limits.hpp).
void read_surface_file(const std::string& path, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

// read_surface_file on the bytes of a file already read; `path` only names it in messages.
void parse_surface(const std::string& path, const std::string& bytes, Eigen::MatrixX3d& V, Eigen::MatrixX3i& F);

}  // namespace sloshfem
