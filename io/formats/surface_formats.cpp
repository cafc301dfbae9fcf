// OBJ and PLY (ASCII, binary little- and big-endian) surface parsers; polygons are split into
// triangle fans. Validation (welding, closedness, orientation) is read_surface_file's.
#include "io/formats/surface_formats.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem, const std::string& expected) {
  throw InputError(path + ": " + problem + " (expected " + expected + ")");
}

// A count or index read as a double, for messages: whole numbers without a fraction.
std::string format_count(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

bool parse_number(std::string_view s, double& x) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size() && std::isfinite(x);
}

bool parse_integer(std::string_view s, long long& n) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), n);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// Next whitespace-separated word of `line` from `at` on, with `at` moved past it; empty at the end.
std::string_view next_word(std::string_view line, std::size_t& at) {
  while (at < line.size() && std::isspace(static_cast<unsigned char>(line[at]))) ++at;
  const std::size_t start = at;
  while (at < line.size() && !std::isspace(static_cast<unsigned char>(line[at]))) ++at;
  return line.substr(start, at - start);
}

// A vertex number a polygon uses twice, or nothing. A polygon that comes back to one of its
// vertices splits into zero-area or crossing fan triangles: it is refused as it is read, before
// its fan is built (a face of 8e6 copies of one vertex would otherwise make 8e6 triangles).
std::optional<long long> repeated_vertex(const std::vector<long long>& polygon) {
  if (polygon.size() <= 16) {
    for (std::size_t a = 0; a < polygon.size(); ++a)
      for (std::size_t b = a + 1; b < polygon.size(); ++b)
        if (polygon[a] == polygon[b]) return polygon[a];
    return std::nullopt;
  }
  std::vector<long long> sorted = polygon;
  std::sort(sorted.begin(), sorted.end());
  const auto it = std::adjacent_find(sorted.begin(), sorted.end());
  if (it == sorted.end()) return std::nullopt;
  return *it;
}

// Refuses a polygon of fewer than 3 distinct vertices, or one whose fan would take the surface
// past limits::kMaxSurfaceTriangles; `triangles` counts the fan triangles accepted so far.
void check_polygon(const std::string& path, const std::string& where, const std::vector<long long>& polygon,
                   std::size_t triangles, long long base) {
  if (polygon.size() < 3)
    fail(path, where + " has fewer than 3 vertices", "polygons of 3 or more vertices");
  if (const auto v = repeated_vertex(polygon))
    fail(path, where + " uses vertex " + std::to_string(*v + base) + " twice",
         "polygons whose vertices are all different");
  if (polygon.size() - 2 > limits::kMaxSurfaceTriangles - triangles)
    fail(path, where + " takes the surface past " + std::to_string(limits::kMaxSurfaceTriangles) + " triangles",
         "a surface of at most " + std::to_string(limits::kMaxSurfaceTriangles) + " triangles");
}

// Fan (p0, p_k, p_k+1) of a polygon of vertex numbers, in its orientation.
void add_polygon(const std::vector<Eigen::Vector3d>& vertices, const std::vector<long long>& polygon,
                 std::vector<Eigen::Vector3d>& corners) {
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    corners.push_back(vertices[static_cast<std::size_t>(polygon[0])]);
    corners.push_back(vertices[static_cast<std::size_t>(polygon[k])]);
    corners.push_back(vertices[static_cast<std::size_t>(polygon[k + 1])]);
  }
}

// Fan triangles of all `f` statements of an OBJ text, counted on the words alone, so that the
// triangle limit is checked and the corners reserved before any face is built.
std::size_t obj_fan_triangles(std::string_view text) {
  std::size_t triangles = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    std::size_t pos = 0;
    if (next_word(line, pos) != "f") continue;
    std::size_t corners = 0;
    while (!next_word(line, pos).empty()) ++corners;
    if (corners >= 3) triangles += corners - 2;
  }
  return triangles;
}

}  // namespace

bool looks_like_obj(std::string_view text) {
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const auto w = words(text.substr(at, end - at));
    at = end + 1;
    if (w.empty() || w[0].front() == '#') continue;
    for (std::string_view key : {"v", "vt", "vn", "f", "o", "g", "s", "mtllib", "usemtl"})
      if (w[0] == key) return true;
    return false;
  }
  return false;
}

void parse_obj(const std::string& path, std::string_view text, std::vector<Eigen::Vector3d>& corners) {
  const std::string face = "f i j k ... with vertex numbers from 1 (or negative, counted back)";
  if (const std::size_t fan = obj_fan_triangles(text); fan > limits::kMaxSurfaceTriangles)
    fail(path, "OBJ faces split into " + std::to_string(fan) + " triangles",
         "a surface of at most " + std::to_string(limits::kMaxSurfaceTriangles) + " triangles");
  else
    corners.reserve(corners.size() + 3 * fan);
  std::vector<Eigen::Vector3d> vertices;
  std::vector<long long> polygon;
  int number = 0;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++number;
    const std::string where = "line " + std::to_string(number);
    std::size_t pos = 0;
    const std::string_view key = next_word(line, pos);
    if (key.empty() || key.front() == '#') continue;
    if (key == "v") {
      const auto w = words(line);
      Eigen::Vector3d p;
      if (w.size() < 4 || w.size() > 5 || !parse_number(w[1], p.x()) || !parse_number(w[2], p.y()) ||
          !parse_number(w[3], p.z()))
        fail(path, where + ": malformed vertex", "v x y z with finite numbers");
      vertices.push_back(p);
    } else if (key == "f") {
      polygon.clear();
      const long long n = static_cast<long long>(vertices.size());
      for (std::string_view w = next_word(line, pos); !w.empty(); w = next_word(line, pos)) {
        long long i = 0;
        if (!parse_integer(w.substr(0, w.find('/')), i) || i == 0)
          fail(path, where + ": \"" + std::string(w.substr(0, 40)) + "\" is not a vertex number", face);
        const long long index = i > 0 ? i - 1 : n + i;
        if (index < 0 || index >= n)
          fail(path,
               where + ": vertex " + std::to_string(i) + " is not defined yet (" + std::to_string(n) +
                   " vertices so far)",
               face);
        polygon.push_back(index);
      }
      check_polygon(path, where + ": the face", polygon, corners.size() / 3, 1);
      add_polygon(vertices, polygon, corners);
    } else {
      static const std::vector<std::string_view> ignored = {"vt", "vn",     "vp",     "o", "g",
                                                            "s",  "mtllib", "usemtl", "l", "p"};
      if (std::find(ignored.begin(), ignored.end(), key) == ignored.end())
        fail(path, where + ": unknown OBJ statement \"" + std::string(key.substr(0, 40)) + "\"",
             "v, f and OBJ attribute statements");
    }
  }
}

namespace {

struct PlyProperty {
  std::string name, type, count_type;  // count_type non-empty for a list
};

struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> properties;
};

int type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// Reads one value of a PLY type, from ASCII tokens or binary bytes.
class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& bytes, std::size_t at, int format)
      : path_(path), bytes_(bytes), at_(at), format_(format) {}

  double next(const std::string& type) {
    if (format_ == 0) {
      while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
      std::size_t end = at_;
      while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
      double x = 0.0;
      if (at_ == end) fail(path_, "PLY data ends early", "as many values as the header announces");
      if (!parse_number(std::string_view(bytes_).substr(at_, end - at_), x))
        fail(path_, "PLY value \"" + bytes_.substr(at_, std::min<std::size_t>(end - at_, 20)) + "\" is not a number",
             "numbers as the header announces");
      at_ = end;
      return x;
    }
    return next_binary(type);
  }

  // Bytes not read yet.
  std::size_t remaining() const { return bytes_.size() - at_; }
  // The fewest bytes one value of `type` takes: its size in binary, a digit and a separator in ASCII.
  std::size_t least_bytes(const std::string& type) const {
    return format_ == 0 ? 2 : static_cast<std::size_t>(type_size(type));
  }

 private:
  double next_binary(const std::string& type) {
    const int size = type_size(type);
    if (at_ + size > bytes_.size()) fail(path_, "binary PLY data ends early", "as many values as the header announces");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + at_, static_cast<std::size_t>(size));
    at_ += static_cast<std::size_t>(size);
    const bool swap = (format_ == 2) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(raw, raw + size);
    auto as = [&](auto value) {
      std::memcpy(&value, raw, sizeof value);
      return static_cast<double>(value);
    };
    if (type == "char" || type == "int8") return as(std::int8_t{});
    if (type == "uchar" || type == "uint8") return as(std::uint8_t{});
    if (type == "short" || type == "int16") return as(std::int16_t{});
    if (type == "ushort" || type == "uint16") return as(std::uint16_t{});
    if (type == "int" || type == "int32") return as(std::int32_t{});
    if (type == "uint" || type == "uint32") return as(std::uint32_t{});
    if (type == "float" || type == "float32") return as(float{});
    return as(double{});
  }

  const std::string& path_;
  const std::string& bytes_;
  std::size_t at_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};


// Refuses an element whose announced items cannot fit in the bytes left, before any is read or
// stored: every item takes at least the least bytes of each of its values (a list its count).
void check_element_fits(const std::string& path, const PlyElement& e, const PlyReader& reader) {
  std::size_t least = 0;
  for (const PlyProperty& prop : e.properties)
    least += reader.least_bytes(prop.count_type.empty() ? prop.type : prop.count_type);
  // One separator fewer than values: the last ASCII value may end the file.
  if (static_cast<double>(e.count) * static_cast<double>(least) > static_cast<double>(reader.remaining()) + 1.0)
    fail(path,
         "PLY element " + e.name + " announces " + std::to_string(e.count) + " items, more than the " +
             std::to_string(reader.remaining()) + " bytes left can hold",
         "element counts that match the file");
}

// Reads one scalar, or one list (its items into `items` when given, else skipped); a list count
// and list items must be whole numbers, and the count must fit in the bytes left.
double read_ply_value(const std::string& path, const PlyProperty& prop, PlyReader& reader,
                      std::vector<long long>* items) {
  if (prop.count_type.empty()) return reader.next(prop.type);
  const double n = reader.next(prop.count_type);
  if (!(n >= 0 && n == std::floor(n)))
    fail(path, "PLY list of " + format_count(n) + " items", "a whole list length >= 0");
  if (n * static_cast<double>(reader.least_bytes(prop.type)) > static_cast<double>(reader.remaining()) + 1.0)
    fail(path, "PLY data ends early: a list of " + format_count(n) + " items in " +
                   std::to_string(reader.remaining()) + " bytes left",
         "as many values as the header announces");
  for (long long k = 0; k < static_cast<long long>(n); ++k) {
    const double x = reader.next(prop.type);
    if (!items) continue;
    if (x != std::floor(x)) fail(path, "PLY vertex index " + format_count(x), "whole vertex indices");
    items->push_back(static_cast<long long>(x));
  }
  return n;
}

void read_ply_vertices(const std::string& path, const PlyElement& e, PlyReader& reader,
                       std::vector<Eigen::Vector3d>& vertices) {
  if (!std::any_of(e.properties.begin(), e.properties.end(), [](auto& p) { return p.name == "z"; }))
    fail(path, "PLY vertices have no x, y, z", "vertex properties x, y, z");
  vertices.reserve(static_cast<std::size_t>(e.count));
  for (long long i = 0; i < e.count; ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (const PlyProperty& prop : e.properties) {
      const double x = read_ply_value(path, prop, reader, nullptr);
      if (prop.count_type.empty() && (prop.name == "x" || prop.name == "y" || prop.name == "z"))
        p[prop.name[0] - 'x'] = x;
    }
    if (!p.allFinite()) fail(path, "PLY vertex " + std::to_string(i) + " is not finite", "finite coordinates");
    vertices.push_back(p);
  }
}

void read_ply_faces(const std::string& path, const PlyElement& e, PlyReader& reader,
                    const std::vector<Eigen::Vector3d>& vertices, std::vector<Eigen::Vector3d>& corners) {
  std::vector<long long> polygon;
  for (long long i = 0; i < e.count; ++i) {
    polygon.clear();
    for (const PlyProperty& prop : e.properties) {
      const bool indices = prop.name == "vertex_indices" || prop.name == "vertex_index";
      read_ply_value(path, prop, reader, indices ? &polygon : nullptr);
    }
    const std::string where = "PLY face " + std::to_string(i);
    for (long long index : polygon)
      if (index < 0 || index >= static_cast<long long>(vertices.size()))
        fail(path, where + " uses vertex " + std::to_string(index),
             "indices below the vertex count " + std::to_string(vertices.size()));
    check_polygon(path, where, polygon, corners.size() / 3, 0);
    add_polygon(vertices, polygon, corners);
  }
}

}  // namespace

bool looks_like_ply(std::string_view bytes) { return bytes.starts_with("ply\n") || bytes.starts_with("ply\r\n"); }

void parse_ply(const std::string& path, const std::string& bytes, std::vector<Eigen::Vector3d>& corners) {
  const std::string header_expected = "a PLY header: format, element and property lines, end_header";
  const std::size_t header_end = bytes.find("end_header");
  if (header_end == std::string::npos) fail(path, "PLY header has no end_header", header_expected);
  std::size_t data = bytes.find('\n', header_end);
  if (data == std::string::npos) fail(path, "PLY file ends after its header", "vertex and face data");
  ++data;
  int format = -1;
  std::vector<PlyElement> elements;
  std::istringstream header(bytes.substr(0, header_end));
  std::string line;
  while (std::getline(header, line)) {
    const auto w = words(line);
    if (w.empty() || w[0] == "ply" || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format" && w.size() == 3) {
      format = w[1] == "ascii" ? 0 : w[1] == "binary_little_endian" ? 1 : w[1] == "binary_big_endian" ? 2 : -1;
    } else if (w[0] == "element" && w.size() == 3) {
      PlyElement e;
      e.name = std::string(w[1]);
      if (!parse_integer(w[2], e.count) || e.count < 0)
        fail(path, "PLY element count \"" + std::string(w[2]) + "\"", "a count >= 0");
      elements.push_back(e);
    } else if (w[0] == "property" && !elements.empty() && w.size() == 3 && type_size(std::string(w[1])) > 0) {
      elements.back().properties.push_back({std::string(w[2]), std::string(w[1]), ""});
    } else if (w[0] == "property" && !elements.empty() && w.size() == 5 && w[1] == "list" &&
               type_size(std::string(w[2])) > 0 && type_size(std::string(w[3])) > 0) {
      elements.back().properties.push_back({std::string(w[4]), std::string(w[3]), std::string(w[2])});
    } else {
      fail(path, "PLY header line \"" + line.substr(0, 40) + "\" is not understood", header_expected);
    }
  }
  if (format < 0)
    fail(path, "PLY header has no known format line", "format ascii|binary_little_endian|binary_big_endian 1.0");
  PlyReader reader(path, bytes, data, format);
  std::vector<Eigen::Vector3d> vertices;
  bool have_faces = false;
  for (const PlyElement& e : elements) {
    // An element without properties holds no bytes, whatever its count: nothing to read.
    if (e.properties.empty()) continue;
    check_element_fits(path, e, reader);
    if (e.name == "vertex") {
      read_ply_vertices(path, e, reader, vertices);
    } else if (e.name == "face") {
      read_ply_faces(path, e, reader, vertices, corners);
      have_faces = true;
    } else {
      for (long long i = 0; i < e.count; ++i)
        for (const PlyProperty& prop : e.properties) read_ply_value(path, prop, reader, nullptr);
    }
  }
  if (!have_faces) fail(path, "PLY file has no face element", "element face with vertex_indices");
}

}  // namespace sloshfem
