// Tank-file parser: walks the YAML tree key by key, so every message can name the file, the
// full key path and what was expected there.
#include "io/formats/liquid_table.hpp"
#include "io/formats/tank_file.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/internals_file.hpp"
#include "io/formats/profile_file.hpp"
#include "io/formats/surface_file.hpp"
#include "io/formats/yaml_reader.hpp"
#include "io/formats/body_block.hpp"

namespace sloshfem {
namespace {

using yaml::child;
using yaml::contains;
using yaml::describe;
using yaml::element;
using yaml::flow;
using yaml::is_plain;
using yaml::join;
using yaml::Keys;

const Keys kTopKeys = {"tank",     "fill",       "liquid",    "gravity", "body", "mesh", "analysis",
                       "excitation", "simulation", "internals"};
const Keys kTankKeys = {"shape",      "radius",       "length",       "semi_axes", "size",          "domes", "file",
                        "top_radius", "major_radius", "minor_radius", "profile",   "interpolation", "origin", "axis"};

struct ShapeSpec {
  std::string_view name;
  ShapeKind kind;
  Keys size_keys;  // the keys this shape needs besides shape, origin, axis
};

const std::array<ShapeSpec, 9> kShapes = {{
    {"cylinder", ShapeKind::cylinder, {"radius", "length"}},
    {"sphere", ShapeKind::sphere, {"radius"}},
    {"ellipsoid", ShapeKind::ellipsoid, {"semi_axes"}},
    {"box", ShapeKind::box, {"size"}},
    {"capsule", ShapeKind::capsule, {"radius", "length", "domes"}},
    {"surface", ShapeKind::surface, {"file"}},
    {"revolution", ShapeKind::revolution, {"profile", "interpolation"}},
    {"cone", ShapeKind::cone, {"radius", "top_radius", "length", "domes"}},
    {"torus", ShapeKind::torus, {"major_radius", "minor_radius"}},
}};

// Sizing of a tank file without mesh.size: graded, bulk and surface sizes chosen at meshing.
MeshOptions automatic_mesh_options() {
  MeshOptions m;
  m.size = 0.0;
  m.order = 0;  // auto: P2 on the 3-D path, chosen for mesh.accuracy on the meridian path
  m.graded = true;
  m.surface_size = 0.0;
  return m;
}

std::string read_text(const std::string& file) {
  return read_input_file(file, "tank file", limits::kMaxTankFileBytes, "a readable YAML tank file of at most 1 MiB");
}

class TankParser : private yaml::Reader {
 public:
  explicit TankParser(std::string file) : yaml::Reader(std::move(file)) {}

  // Parses the text of the tank file into a problem, surface file included.
  TankProblem parse(const std::string& text) const {
    const YAML::Node root = load(text, "a map with keys " + join(kTopKeys));
    const std::string root_expected = "a map with keys " + join(kTopKeys);
    check_map(root, "", kTopKeys, root_expected);
    TankProblem problem;
    problem.source_file = file();
    problem.shape = shape(required(root, "", "tank", "a map with shape and its size fields"));
    problem.fill = fill(required(root, "", "fill", "a map with height or fraction"));
    const YAML::Node liquid = required(root, "", "liquid", "a map {density: rho}");
    check_map(liquid, "liquid", {"density", "name", "kinematic_viscosity", "surface_tension"},
              "a map {density: rho, name, kinematic_viscosity: nu, surface_tension: sigma}");
    problem.density = positive_in_range(required(liquid, "liquid", "density", "a density > 0 in kg/m^3"),
                                        "liquid.density", limits::kDensity, "a density > 0 in kg/m^3");
    liquid_properties(liquid, problem);
    if (const YAML::Node g = root["gravity"]) {
      problem.gravity = vector3(g, "gravity");
      if (problem.gravity.norm() == 0.0)
        fail("gravity", flow(g) + " has zero length",
             "a non-zero apparent acceleration [gx, gy, gz] in m/s^2");
      if (const auto range = out_of_range(problem.gravity.norm(), limits::kGravity))
        fail("gravity", flow(g) + " has length " + *range,
             "an apparent acceleration [gx, gy, gz] of " + supported_range(limits::kGravity));
    }
    if (const YAML::Node b = root["body"]) problem.body = read_body_block(*this, b);
    const YAML::Node m = root["mesh"];
    problem.mesh = m ? mesh(m) : automatic_mesh_options();
    if (const YAML::Node a = root["analysis"]) {
      check_map(a, "analysis", {"modes", "method"}, "a map {modes: N, method: auto | 3d | axisymmetric}");
      if (const YAML::Node method = a["method"]) problem.method = analysis_method(method);
      if (const YAML::Node n = a["modes"]) {
        const long long modes = integer(n, "analysis.modes", "a number of modes >= 1");
        if (modes < 1 || modes > limits::kMaxModes)
          fail("analysis.modes", describe(n) + " is out of range",
               "a number of modes in [1, " + std::to_string(limits::kMaxModes) + "]");
        problem.modes = static_cast<int>(modes);
      }
    }
    read_simulation_block(*this, root);  // validated with the rest, used by `simulate`
    // Last, so that the cheap YAML checks report first.
    if (problem.shape.kind == ShapeKind::surface) load_surface(problem.shape);
    if (const YAML::Node n = root["internals"]) problem.internals = parse_internals(n, file());
    return problem;
  }

  AnalysisMethod analysis_method(const YAML::Node& node) const {
    const std::string expected = "auto, 3d or axisymmetric";
    if (const auto method = analysis_method_named(node.IsScalar() ? node.Scalar() : std::string())) return *method;
    fail("analysis.method", describe(node) + " is not a method", expected);
  }

  SimulationSpec simulation_of(const std::string& text) const {
    return read_simulation_block(*this, load(text, "a map with keys " + join(kTopKeys)));
  }

 private:
  // liquid.name (the table of io/formats/liquid_table.hpp), then the explicit kinematic_viscosity and
  // surface_tension, which override the table's.
  void liquid_properties(const YAML::Node& liquid, TankProblem& problem) const {
    if (const YAML::Node n = liquid["name"]) {
      std::string names;
      for (const auto& l : liquid_table()) names += (names.empty() ? "" : ", ") + l.name;
      const std::string expected = "one of " + names;
      problem.liquid_name = name(n, "liquid.name", expected);
      const auto props = find_liquid(problem.liquid_name);
      if (!props) fail("liquid.name", "'" + problem.liquid_name + "' is not a known liquid", expected);
      problem.kinematic_viscosity = props->kinematic_viscosity;
      problem.surface_tension = props->surface_tension;
    }
    if (const YAML::Node n = liquid["kinematic_viscosity"])
      problem.kinematic_viscosity =
          positive(n, "liquid.kinematic_viscosity", "a kinematic viscosity > 0 in m^2/s");
    if (const YAML::Node n = liquid["surface_tension"])
      problem.surface_tension = positive(n, "liquid.surface_tension", "a surface tension > 0 in N/m");
  }

  TankShape shape(const YAML::Node& node) const {
    TankShape s;
    Keys names;
    for (const ShapeSpec& spec : kShapes) names.push_back(spec.name);
    const std::string shapes = "one of " + join(names);
    if (!node.IsMap()) fail("tank", describe(node) + " is not a map", "a map with shape and its size fields");
    const std::string kind = name(required(node, "tank", "shape", shapes), "tank.shape", shapes);
    const auto spec = std::ranges::find(kShapes, kind, &ShapeSpec::name);
    if (spec == kShapes.end()) fail("tank.shape", "\"" + kind + "\" is not a known shape", shapes);
    check_map(node, "tank", kTankKeys, "one of " + join(kTankKeys));
    Keys allowed = {"shape"};
    allowed.insert(allowed.end(), spec->size_keys.begin(), spec->size_keys.end());
    allowed.insert(allowed.end(), {"origin", "axis"});
    for (const auto& entry : node)
      if (!contains(allowed, entry.first.Scalar()))
        fail(child("tank", entry.first.Scalar()), "not used by shape " + kind, "only " + join(allowed));

    s.kind = spec->kind;
    const std::string for_shape = ", for shape " + kind;
    switch (s.kind) {
      case ShapeKind::cylinder:
      case ShapeKind::capsule:
        s.radius = positive_in_range(required(node, "tank", "radius", "a radius > 0 in m" + for_shape), "tank.radius",
                                     limits::kLength, "a radius > 0 in m");
        s.length = positive_in_range(required(node, "tank", "length", "a barrel length > 0 in m" + for_shape),
                                     "tank.length", limits::kLength, "a barrel length > 0 in m");
        if (const YAML::Node domes = node["domes"]) {
          check_map(domes, "tank.domes", {"bottom", "top"}, "a map {bottom: ..., top: ...}");
          if (const YAML::Node d = domes["bottom"]) s.bottom = dome(d, "tank.domes.bottom");
          if (const YAML::Node d = domes["top"]) s.top = dome(d, "tank.domes.top");
        }
        break;
      case ShapeKind::sphere:
        s.radius = positive_in_range(required(node, "tank", "radius", "a radius > 0 in m" + for_shape), "tank.radius",
                                     limits::kLength, "a radius > 0 in m");
        break;
      case ShapeKind::ellipsoid:
        s.semi_axes = positive_vector3(
            required(node, "tank", "semi_axes", "[a, b, c], each > 0 in m" + for_shape), "tank.semi_axes");
        if (const double ratio = s.semi_axes.maxCoeff() / s.semi_axes.minCoeff(); ratio > limits::kMaxEllipsoidAspect)
          fail("tank.semi_axes", format_point(s.semi_axes) + " has an aspect ratio of " + format_number(ratio),
               "the largest semi-axis at most " + format_number(limits::kMaxEllipsoidAspect) +
                   " times the smallest (flatter or longer ellipsoids are not solved in a predictable time)");
        break;
      case ShapeKind::box:
        s.size = positive_vector3(required(node, "tank", "size", "[a, b, c], each > 0 in m" + for_shape),
                                  "tank.size");
        break;
      case ShapeKind::surface:
        s.surface_file = name(required(node, "tank", "file", "an STL, OFF, OBJ or PLY file name" + for_shape),
                              "tank.file", "an STL, OFF, OBJ or PLY file name");
        break;
      case ShapeKind::revolution:
      case ShapeKind::cone:
      case ShapeKind::torus:
        revolution_shape(node, s, for_shape);
        break;
    }
    if (const YAML::Node origin = node["origin"]) s.origin = point(origin, "tank.origin");
    if (const YAML::Node axis = node["axis"]) {
      const Eigen::Vector3d a = vector3(axis, "tank.axis");
      if (a.norm() == 0.0)
        fail("tank.axis", flow(axis) + " has zero length", "a non-zero direction [x, y, z]");
      s.axis = a.normalized();
    }
    return s;
  }

  // Shapes of revolution: a meridian profile (list of [z, r] or a file of them), a cone or
  // frustum (radius at z = 0, top_radius at z = length, either may be 0), or a torus
  // (minor_radius a circle's radius or [radial, axial] semi-axes of an elliptic section).
  void revolution_shape(const YAML::Node& node, TankShape& s, const std::string& for_shape) const {
    if (s.kind == ShapeKind::revolution) {
      const std::string expected = "a list of points [z, r] or a profile file name";
      const YAML::Node profile = required(node, "tank", "profile", expected + for_shape);
      if (profile.IsSequence()) {
        for (std::size_t i = 0; i < profile.size(); ++i) {
          const std::string path = element("tank.profile", i);
          if (!profile[i].IsSequence() || profile[i].size() != 2)
            fail(path, describe(profile[i]) + " is not a point", "a point [z, r] in m");
          s.profile.emplace_back(in_range(profile[i][0], path + "[0]", limits::kCoordinate, "a height z in m"),
                                 in_range(profile[i][1], path + "[1]", limits::kCoordinate, "a radius r >= 0 in m"));
        }
      } else {
        std::filesystem::path profile_path(name(profile, "tank.profile", expected));
        if (profile_path.is_relative()) profile_path = std::filesystem::path(file()).parent_path() / profile_path;
        try {
          s.profile = read_profile_file(profile_path.lexically_normal().string());
        } catch (const InputError& e) {
          throw InputError(file() + ": tank.profile: " + e.what());
        }
      }
      // A sampled curve of 1e5 points cost the meridian solver minutes for a geometry a few hundred
      // points describe to 1e-5 of its size (io/profile_file.hpp).
      try {
        s.profile = simplified_long_profile(s.profile);
      } catch (const InputError& e) {
        fail("tank.profile", e.what(),
             "a profile that " + std::to_string(kMaxSimplifiedProfilePoints) + " points describe to 1e-5 of its size");
      }
      if (const YAML::Node interp = node["interpolation"]) {
        const std::string kind = name(interp, "tank.interpolation", "linear or spline");
        if (kind != "linear" && kind != "spline")
          fail("tank.interpolation", describe(interp) + " is not an interpolation", "linear or spline");
        s.interpolation = kind == "spline" ? ProfileInterpolation::spline : ProfileInterpolation::linear;
      }
    } else if (s.kind == ShapeKind::cone) {
      const std::string radius = "an end radius >= 0 in m";
      s.radius = end_radius(required(node, "tank", "radius", radius + for_shape), "tank.radius");
      s.top_radius = end_radius(required(node, "tank", "top_radius", radius + for_shape), "tank.top_radius");
      s.length = positive_in_range(required(node, "tank", "length", "a length > 0 in m" + for_shape), "tank.length",
                                   limits::kLength, "a length > 0 in m");
      if (const YAML::Node domes = node["domes"]) {
        check_map(domes, "tank.domes", {"bottom", "top"}, "a map {bottom: ..., top: ...}");
        if (const YAML::Node d = domes["bottom"]) s.bottom = dome(d, "tank.domes.bottom");
        if (const YAML::Node d = domes["top"]) s.top = dome(d, "tank.domes.top");
      }
    } else {
      s.major_radius = positive_in_range(required(node, "tank", "major_radius", "the axis-to-section-centre distance > 0 in m"),
                                         "tank.major_radius", limits::kLength, "the axis-to-section-centre distance > 0 in m");
      const std::string expected = "a section radius > 0 in m, or [radial, axial] semi-axes";
      const YAML::Node minor = required(node, "tank", "minor_radius", expected + for_shape);
      if (minor.IsSequence()) {
        if (minor.size() != 2) fail("tank.minor_radius", describe(minor) + " is not 2 semi-axes", expected);
        s.minor_semi_axes = {positive_in_range(minor[0], "tank.minor_radius[0]", limits::kLength, expected),
                             positive_in_range(minor[1], "tank.minor_radius[1]", limits::kLength, expected)};
      } else {
        const double a = positive_in_range(minor, "tank.minor_radius", limits::kLength, expected);
        s.minor_semi_axes = {a, a};
      }
    }
  }

  // A cone's end radius: 0 (an apex) or a length in limits::kLength.
  double end_radius(const YAML::Node& node, const std::string& path) const {
    const double r = non_negative(node, path, "an end radius >= 0 in m");
    if (r == 0.0) return r;
    return positive_in_range(node, path, limits::kLength, "an end radius: 0 (an apex) or a length in m");
  }

  Dome dome(const YAML::Node& node, const std::string& path) const {
    const std::string expected = "flat, hemispherical or {ellipsoidal: k} with k = dome height / radius > 0";
    if (node.IsScalar()) {
      const std::string& s = node.Scalar();
      if (s == "flat") return {DomeKind::flat, 0.0};
      if (s == "hemispherical") return {DomeKind::hemispherical, 1.0};
      if (s == "ellipsoidal") fail(path, "ellipsoidal needs its height ratio", expected);
      fail(path, describe(node) + " is not a dome kind", expected);
    }
    check_map(node, path, {"ellipsoidal"}, expected);
    const std::string k_path = child(path, "ellipsoidal");
    const double k = positive_in_range(required(node, path, "ellipsoidal", expected), k_path, limits::kDomeRatio,
                                       "a height ratio k = dome height / radius > 0");
    return {DomeKind::ellipsoidal, k};
  }

  FillSpec fill(const YAML::Node& node) const {
    const std::string expected = "exactly one of fill.height (m) and fill.fraction (0, 1]";
    check_map(node, "fill", {"height", "fraction"}, "a map with " + expected);
    const YAML::Node height = node["height"], fraction = node["fraction"];
    if (height && fraction) fail("fill", "both height and fraction are given", expected);
    if (!height && !fraction) fail("fill", "neither height nor fraction is given", expected);
    FillSpec f;
    if (height) {
      f.value = positive_in_range(height, "fill.height", limits::kLength, "a liquid depth > 0 in m");
    } else {
      f.by_fraction = true;
      f.value = number(fraction, "fill.fraction", "a volume fraction in (0, 1]");
      if (f.value <= 0.0 || f.value > 1.0)
        fail("fill.fraction", describe(fraction) + " is outside (0, 1]", "a volume fraction in (0, 1]");
    }
    return f;
  }

  // mesh.size alone: uniform, as before grading existed; no mesh.size or a surface_size: graded
  // from the free surface (fem/mesh_sizing.hpp), automatic where a size is not given.
  MeshOptions mesh(const YAML::Node& node) const {
    const std::string expected = "a map {accuracy, size, surface_size, order, curved}";
    check_map(node, "mesh", {"accuracy", "size", "surface_size", "order", "curved"}, expected);
    MeshOptions m = automatic_mesh_options();
    if (const YAML::Node accuracy = node["accuracy"]) {
      const std::string what = "a relative eigenvalue error in [1e-12, 0.1]";
      m.accuracy = positive(accuracy, "mesh.accuracy", what);
      if (m.accuracy < 1e-12 || m.accuracy > 0.1)
        fail("mesh.accuracy", describe(accuracy) + " is out of range", what);
    }
    if (const YAML::Node size = node["size"]) {
      m.size = positive_in_range(size, "mesh.size", limits::kLength, "a target edge length > 0 in m");
      m.graded = false;
    }
    if (const YAML::Node surface = node["surface_size"]) {
      const std::string what = "an edge length at the free surface > 0 in m, at most mesh.size, or auto";
      m.graded = true;
      if (!(is_plain(surface) && surface.Scalar() == "auto")) m.surface_size = positive_in_range(surface, "mesh.surface_size", limits::kLength, what);
      if (m.size > 0 && m.surface_size > m.size)
        fail("mesh.surface_size", describe(surface) + " is larger than mesh.size " + describe(node["size"]), what);
    }
    if (const YAML::Node order = node["order"]) {
      const char* what = "auto, 1, 2 or 3 (3-D path), or 2, 3, 4 (meridian path)";
      if (!(is_plain(order) && order.Scalar() == "auto")) {
        const long long o = integer(order, "mesh.order", what);
        if (o < 1 || o > 4) fail("mesh.order", describe(order) + " is not 1, 2, 3 or 4", what);
        m.order = static_cast<int>(o);
      }
    }
    if (const YAML::Node curved = node["curved"]) m.curved = boolean(curved, "mesh.curved");
    return m;
  }

  // Reads the surface named in tank.file, relative to the tank file's directory.
  void load_surface(TankShape& s) const {
    std::filesystem::path surface(s.surface_file);
    if (surface.is_relative()) surface = std::filesystem::path(file()).parent_path() / surface;
    s.surface_file = surface.lexically_normal().string();
    try {
      read_surface_file(s.surface_file, s.surface_vertices, s.surface_triangles);
    } catch (const InputError& e) {
      throw InputError(file() + ": tank.file: " + e.what());
    }
  }

};

}  // namespace

const std::string& shape_name(ShapeKind kind) {
  static const std::vector<std::string> names = shape_names();
  const auto spec = std::ranges::find(kShapes, kind, &ShapeSpec::kind);
  return names[std::size_t(spec - kShapes.begin())];
}

std::vector<std::string> shape_names() {
  std::vector<std::string> names;
  for (const ShapeSpec& s : kShapes) names.emplace_back(s.name);
  return names;
}

std::string analysis_method_name(AnalysisMethod method) {
  switch (method) {
    case AnalysisMethod::automatic: return "auto";
    case AnalysisMethod::three_d: return "3d";
    case AnalysisMethod::axisymmetric: return "axisymmetric";
  }
  return "auto";
}

std::optional<AnalysisMethod> analysis_method_named(const std::string& name) {
  for (const AnalysisMethod m : {AnalysisMethod::automatic, AnalysisMethod::three_d, AnalysisMethod::axisymmetric})
    if (analysis_method_name(m) == name) return m;
  return std::nullopt;
}

TankProblem read_tank_file(const std::string& path) { return TankParser(path).parse(read_text(path)); }

TankProblem parse_tank_text(const std::string& path, const std::string& text) { return TankParser(path).parse(text); }

SimulationSpec read_simulation_spec(const std::string& path) {
  const TankParser parser(path);
  const std::string text = read_text(path);
  parser.parse(text);
  return parser.simulation_of(text);
}

}  // namespace sloshfem
