// OBJ and PLY parsers for read_surface_file (io/formats/surface_file.hpp): triangle soups, three
// consecutive corners per triangle, polygons split into fans in their orientation.
#pragma once
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace sloshfem {

// Wavefront OBJ: the first statement is an OBJ keyword (v, vt, vn, f, o, g, s, mtllib, usemtl).
bool looks_like_obj(std::string_view text);
// `v x y z [w]` and `f i[/t][/n] ...` (1-based or negative indices); texture, normal, group and
// material statements are ignored. Throws InputError "<path>: line N: ..." on malformed lines.
void parse_obj(const std::string& path, std::string_view text, std::vector<Eigen::Vector3d>& corners);

// Stanford PLY: the file starts with the line `ply`.
bool looks_like_ply(std::string_view bytes);
// ASCII, binary little- or big-endian PLY; vertex x, y, z and face vertex_indices (or
// vertex_index) lists are read, other elements and properties skipped. Throws InputError on a
// malformed header, truncated data or bad indices.
void parse_ply(const std::string& path, const std::string& bytes, std::vector<Eigen::Vector3d>& corners);

}  // namespace sloshfem
