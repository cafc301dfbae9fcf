#include "io/formats/internals_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <string_view>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/surface_file.hpp"
#include "io/formats/yaml_reader.hpp"

namespace sloshfem {
namespace {

using yaml::describe;
using yaml::join;
using yaml::Keys;

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TypeSpec {
  std::string_view name;
  InternalKind kind;
  Keys keys;  // allowed besides `type`
};

const TypeSpec kTypes[] = {
    {"ring_baffle", InternalKind::ring_baffle, {"height", "thickness", "inner_radius", "outer_radius"}},
    {"disc", InternalKind::disc, {"height", "thickness", "outer_radius", "inner_radius"}},
    {"tube", InternalKind::tube, {"outer_radius", "inner_radius", "bottom", "top"}},
    {"solid", InternalKind::solid, {"file"}},
};
constexpr std::string_view kTypeNames = "ring_baffle, disc, tube or solid";

class InternalsParser : private yaml::Reader {
 public:
  explicit InternalsParser(std::string file) : yaml::Reader(std::move(file)) {}

  std::vector<Internal> parse(const YAML::Node& node) const {
    const std::string expected = "a list of internals, each a map with type " + std::string(kTypeNames);
    if (!node.IsSequence() || node.size() == 0) fail("internals", describe(node) + " is not a list of internals", expected);
    std::vector<Internal> out;
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(internal(node[i], internal_key(int(i))));
    return out;
  }

 private:
  Internal internal(const YAML::Node& node, const std::string& path) const {
    if (!node.IsMap()) fail(path, describe(node) + " is not a map", "a map with type " + std::string(kTypeNames));
    const YAML::Node type = node["type"];
    if (!type) fail(path + ".type", "missing", std::string(kTypeNames));
    const std::string name = type.IsScalar() ? type.Scalar() : std::string();
    const auto spec = std::ranges::find(kTypes, name, &TypeSpec::name);
    if (spec == std::end(kTypes)) fail(path + ".type", describe(type) + " is not an internal type", std::string(kTypeNames));
    std::set<std::string> seen;
    for (const auto& entry : node) {
      const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string();
      if (!seen.insert(key).second) fail(path + "." + key, "duplicate key", "each key once");
      if (key != "type" && std::ranges::find(spec->keys, key) == spec->keys.end())
        fail(path + "." + key, "unknown key for type " + name, "one of type, " + join(spec->keys));
    }
    Internal in;
    in.kind = spec->kind;
    switch (in.kind) {
      case InternalKind::ring_baffle:
      case InternalKind::disc: {
        const double z = coordinate(required(node, path, "height", "the height of the mid-plane in m"), path + ".height",
                                "the height of the mid-plane along the tank axis in m");
        const double t = length(required(node, path, "thickness", "a thickness > 0 in m"), path + ".thickness",
                                "a thickness > 0 in m");
        in.bottom = z - 0.5 * t;
        in.top = z + 0.5 * t;
        const bool ring = in.kind == InternalKind::ring_baffle;
        const YAML::Node inner = node["inner_radius"];
        if (ring && !inner) fail(path + ".inner_radius", "missing", "the radius of the baffle's opening > 0 in m");
        if (inner) in.inner_radius = (ring ? length(inner, path + ".inner_radius", "a radius > 0 in m")
                                           : non_negative(inner, path + ".inner_radius", "a radius >= 0 in m"));
        const YAML::Node outer = node["outer_radius"];
        if (!ring && !outer) fail(path + ".outer_radius", "missing", "the disc's radius > 0 in m");
        in.outer_radius = outer ? length(outer, path + ".outer_radius", "a radius > 0 in m") : kInf;
        break;
      }
      case InternalKind::tube: {
        in.outer_radius = length(required(node, path, "outer_radius", "the tube's outer radius > 0 in m"),
                                 path + ".outer_radius", "a radius > 0 in m");
        if (const YAML::Node inner = node["inner_radius"])
          in.inner_radius = non_negative(inner, path + ".inner_radius", "a radius >= 0 in m");
        in.bottom = -kInf;
        in.top = kInf;
        if (const YAML::Node b = node["bottom"]) in.bottom = coordinate(b, path + ".bottom", "a height in m");
        if (const YAML::Node t = node["top"]) in.top = coordinate(t, path + ".top", "a height in m");
        if (!(in.top > in.bottom))
          fail(path + ".top", describe(node["top"]) + " is not above bottom " + describe(node["bottom"]),
               "top > bottom");
        break;
      }
      case InternalKind::solid: {
        const YAML::Node f = required(node, path, "file", "a closed STL, OFF, OBJ or PLY surface file");
        if (!f.IsScalar() || f.Scalar().empty())
          fail(path + ".file", describe(f) + " is not a file name", "a closed STL, OFF, OBJ or PLY surface file");
        std::filesystem::path surface(f.Scalar());
        if (surface.is_relative()) surface = std::filesystem::path(file()).parent_path() / surface;
        in.surface_file = surface.lexically_normal().string();
        try {
          read_surface_file(in.surface_file, in.surface_vertices, in.surface_triangles);
        } catch (const InputError& e) {
          throw InputError(file() + ": " + path + ".file: " + e.what());
        }
        break;
      }
    }
    if (in.kind != InternalKind::solid && !(in.outer_radius > in.inner_radius))
      fail(path + ".inner_radius", describe(node["inner_radius"]) + " is not below outer_radius " +
                                       describe(node["outer_radius"]),
           "inner_radius < outer_radius");
    return in;
  }

  double coordinate(const YAML::Node& node, const std::string& path, const std::string& expected) const {
    return in_range(node, path, limits::kCoordinate, expected);
  }

  double non_negative(const YAML::Node& node, const std::string& path, const std::string& expected) const {
    const double x = coordinate(node, path, expected);
    if (x < 0.0) fail(path, describe(node) + " is negative", expected);
    return x;
  }

  double length(const YAML::Node& node, const std::string& path, const std::string& expected) const {
    return positive_in_range(node, path, limits::kLength, expected);
  }
};

}  // namespace

std::vector<Internal> parse_internals(const YAML::Node& node, const std::string& file) {
  return InternalsParser(file).parse(node);
}

std::string internal_key(int index) { return index < 0 ? "internals" : "internals[" + std::to_string(index) + "]"; }

}  // namespace sloshfem
