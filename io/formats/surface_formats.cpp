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
#include <sstream>
#include <string_view>
#include <vector>

#include "fem/errors.hpp"

namespace sloshfem {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& problem, const std::string& expected) {
  throw InputError(path + ": " + problem + " (expected " + expected + ")");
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

// Fan (p0, p_k, p_k+1) of a polygon, in its orientation.
void add_polygon(const std::vector<Eigen::Vector3d>& polygon, std::vector<Eigen::Vector3d>& corners) {
  for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
    corners.push_back(polygon[0]);
    corners.push_back(polygon[k]);
    corners.push_back(polygon[k + 1]);
  }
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
  std::vector<Eigen::Vector3d> vertices;
  int number = 0;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const auto w = words(text.substr(at, end - at));
    at = end + 1;
    ++number;
    const std::string where = "line " + std::to_string(number);
    if (w.empty() || w[0].front() == '#') continue;
    if (w[0] == "v") {
      Eigen::Vector3d p;
      if (w.size() < 4 || w.size() > 5 || !parse_number(w[1], p.x()) || !parse_number(w[2], p.y()) ||
          !parse_number(w[3], p.z()))
        fail(path, where + ": malformed vertex", "v x y z with finite numbers");
      vertices.push_back(p);
    } else if (w[0] == "f") {
      if (w.size() < 4) fail(path, where + ": a face with fewer than 3 vertices", face);
      std::vector<Eigen::Vector3d> polygon;
      for (std::size_t k = 1; k < w.size(); ++k) {
        long long i = 0;
        if (!parse_integer(w[k].substr(0, w[k].find('/')), i) || i == 0)
          fail(path, where + ": \"" + std::string(w[k]) + "\" is not a vertex number", face);
        const long long n = static_cast<long long>(vertices.size());
        const long long index = i > 0 ? i - 1 : n + i;
        if (index < 0 || index >= n)
          fail(path,
               where + ": vertex " + std::to_string(i) + " is not defined yet (" + std::to_string(n) +
                   " vertices so far)",
               face);
        polygon.push_back(vertices[static_cast<std::size_t>(index)]);
      }
      add_polygon(polygon, corners);
    } else {
      static const std::vector<std::string_view> ignored = {"vt", "vn",     "vp",     "o", "g",
                                                            "s",  "mtllib", "usemtl", "l", "p"};
      if (std::find(ignored.begin(), ignored.end(), w[0]) == ignored.end())
        fail(path, where + ": unknown OBJ statement \"" + std::string(w[0]) + "\"",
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

 private:
  const std::string& path_;
  const std::string& bytes_;
  std::size_t at_;
  int format_;  // 0 ascii, 1 binary little endian, 2 binary big endian
};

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
    const bool vertex = e.name == "vertex", face = e.name == "face";
    if (vertex && !(std::any_of(e.properties.begin(), e.properties.end(), [](auto& p) { return p.name == "z"; })))
      fail(path, "PLY vertices have no x, y, z", "vertex properties x, y, z");
    for (long long i = 0; i < e.count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      std::vector<Eigen::Vector3d> polygon;
      for (const PlyProperty& prop : e.properties) {
        if (prop.count_type.empty()) {
          const double x = reader.next(prop.type);
          if (vertex && (prop.name == "x" || prop.name == "y" || prop.name == "z")) p[prop.name[0] - 'x'] = x;
          continue;
        }
        const double n = reader.next(prop.count_type);
        if (!(n >= 0 && n < 1e6)) fail(path, "PLY list of " + std::to_string(n) + " items", "a list length >= 0");
        for (int k = 0; k < static_cast<int>(n); ++k) {
          const double index = reader.next(prop.type);
          if (!face || (prop.name != "vertex_indices" && prop.name != "vertex_index")) continue;
          if (!(index >= 0 && index < static_cast<double>(vertices.size())))
            fail(path,
                 "PLY face " + std::to_string(i) + " uses vertex " + std::to_string(static_cast<long long>(index)),
                 "indices below the vertex count " + std::to_string(vertices.size()));
          polygon.push_back(vertices[static_cast<std::size_t>(index)]);
        }
      }
      if (vertex) {
        if (!p.allFinite()) fail(path, "PLY vertex " + std::to_string(i) + " is not finite", "finite coordinates");
        vertices.push_back(p);
      }
      if (face) {
        if (polygon.size() < 3)
          fail(path, "PLY face " + std::to_string(i) + " has fewer than 3 vertices", "polygons of 3 or more vertices");
        add_polygon(polygon, corners);
        have_faces = true;
      }
    }
  }
  if (!have_faces) fail(path, "PLY file has no face element", "element face with vertex_indices");
}

}  // namespace sloshfem
