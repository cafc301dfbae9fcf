#include "io/formats/vehicle_file.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"
#include "io/formats/tank_file.hpp"
#include "io/formats/yaml_reader.hpp"
#include "io/formats/body_block.hpp"

namespace sloshfem {
namespace {

using yaml::child;
using yaml::join;
using yaml::Keys;

const Keys kTopKeys = {"vehicle", "body", "acceleration", "tanks", "schedule"};
const Keys kEntryKeys = {"name", "file", "tank", "position", "axis", "rotation", "fill"};
const Keys kInlineForbidden = {"fill", "gravity", "body", "excitation", "simulation"};

class VehicleParser : private yaml::Reader {
 public:
  explicit VehicleParser(std::string file) : yaml::Reader(std::move(file)) {}

  VehicleSpec parse(const std::string& text) const {
    const YAML::Node root = load(text, "a map with keys " + join(kTopKeys));
    check_map(root, "", kTopKeys);
    VehicleSpec v;
    v.source_file = file();
    v.name = std::filesystem::path(file()).stem().string();
    if (const YAML::Node info = root["vehicle"]) {
      check_map(info, "vehicle", {"name"});
      if (info["name"]) v.name = scalar(info["name"], "vehicle.name", "a name");
    }
    v.body = read_body_block(*this, required(root, "", "body", "a map {mass, cg, inertia}"));
    if (const YAML::Node a = root["acceleration"]) v.acceleration = acceleration(a, "acceleration");
    const YAML::Node tanks = required(root, "", "tanks", "a list of tank entries");
    if (!tanks.IsSequence() || tanks.size() == 0) fail("tanks", "not a non-empty list", "a list of tank entries");
    std::set<std::string> names;
    for (std::size_t i = 0; i < tanks.size(); ++i) {
      const std::string name = entry_name(tanks[i], i);
      if (!names.insert(name).second)
        fail("tanks[" + std::to_string(i) + "].name", "'" + name + "' is used twice", "a name unique within the vehicle");
      v.tanks.push_back(tank(tanks[i], "tanks[" + std::to_string(i) + "] (" + name + ")", name));
    }
    if (const YAML::Node s = root["schedule"]) v.schedule = schedule(s, v);
    return v;
  }

 private:
  void check_map(const YAML::Node& node, const std::string& path, const Keys& allowed) const {
    Reader::check_map(node, path, allowed, "a map with keys " + join(allowed));
  }

  std::string scalar(const YAML::Node& node, const std::string& path, const std::string& expected) const {
    if (!node.IsScalar()) fail(path, "not a scalar", expected);
    return node.Scalar();
  }

  Eigen::Vector3d acceleration(const YAML::Node& node, const std::string& path) const {
    const Eigen::Vector3d a = vector3(node, path);
    if (a.norm() == 0.0) fail(path, "zero vector", "a non-zero apparent acceleration [ax, ay, az] in m/s^2");
    if (const auto range = out_of_range(a.norm(), limits::kGravity))
      fail(path, yaml::flow(node) + " has length " + *range,
           "an apparent acceleration [ax, ay, az] of " + supported_range(limits::kGravity));
    return a;
  }

  FillSpec fill(const YAML::Node& node, const std::string& path) const {
    const std::string expected = "a map with exactly one of height (m, > 0) and fraction (0, 1]";
    check_map(node, path, {"height", "fraction"});
    const YAML::Node h = node["height"], f = node["fraction"];
    if (bool(h) == bool(f)) fail(path, h ? "both height and fraction given" : "neither height nor fraction", expected);
    FillSpec spec;
    spec.by_fraction = bool(f);
    spec.value = number(h ? h : f, child(path, h ? "height" : "fraction"), expected);
    if (h) in_range(h, child(path, "height"), limits::kLength, expected);
    if (!(spec.value > 0) || (spec.by_fraction && spec.value > 1))
      fail(child(path, h ? "height" : "fraction"), "out of range", expected);
    return spec;
  }

  Eigen::Matrix3d orientation(const YAML::Node& entry, const std::string& path) const {
    const YAML::Node axis = entry["axis"], rotation = entry["rotation"];
    if (axis && rotation) fail(path, "both axis and rotation given", "at most one of axis and rotation");
    if (axis) {
      const Eigen::Vector3d a = vector3(axis, child(path, "axis"));
      if (a.norm() == 0) fail(child(path, "axis"), "zero vector", "the body direction of the tank z axis");
      return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), a.normalized()).toRotationMatrix();
    }
    if (rotation) {
      const std::string expected = "a proper rotation matrix (orthonormal, det +1) whose columns are the tank axes";
      const Eigen::Matrix3d R = matrix3(rotation, child(path, "rotation"), expected);
      if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-9 || R.determinant() < 0)
        fail(child(path, "rotation"), "not a proper rotation", expected);
      // Re-orthonormalise the rounding of the written digits away.
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
      return svd.matrixU() * svd.matrixV().transpose();
    }
    return Eigen::Matrix3d::Identity();
  }

  std::string entry_name(const YAML::Node& entry, std::size_t i) const {
    const std::string path = "tanks[" + std::to_string(i) + "]";
    if (!entry.IsMap()) fail(path, "not a map", "a tank entry {name, file | tank, position, axis | rotation, fill}");
    const std::string name = scalar(required(entry, path, "name", "a tank name"), child(path, "name"), "a tank name");
    const bool plain = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!plain) fail(child(path, "name"), "'" + name + "'", "a name of letters, digits, _ and -");
    return name;
  }

  VehicleTank tank(const YAML::Node& entry, const std::string& path, const std::string& name) const {
    check_map(entry, path, kEntryKeys);
    VehicleTank t;
    t.name = name;
    const YAML::Node file_entry = entry["file"], inline_tank = entry["tank"];
    if (bool(file_entry) == bool(inline_tank))
      fail(path, file_entry ? "both file and tank given" : "neither file nor tank given",
           "exactly one of file (a tank file) and tank (an inline tank)");
    const FillSpec f = fill(required(entry, path, "fill", "a map {height} or {fraction}"), child(path, "fill"));
    if (file_entry) {
      std::filesystem::path p = scalar(file_entry, child(path, "file"), "a tank file path");
      if (p.is_relative()) p = std::filesystem::path(file()).parent_path() / p;
      t.tank_file = p.lexically_normal().string();
      try {
        t.problem = read_tank_file(t.tank_file);
      } catch (const InputError& e) {
        throw InputError(file() + ": " + child(path, "file") + ": " + e.what());
      }
      t.input_files.push_back(t.tank_file);
    } else {
      if (!inline_tank.IsMap()) fail(child(path, "tank"), "not a map", "the keys of a tank file");
      for (std::string_view key : kInlineForbidden)
        if (inline_tank[std::string(key)])
          fail(child(path, "tank." + std::string(key)), "not allowed in an inline tank",
               "fill in the entry, the acceleration and body in the vehicle");
      YAML::Node copy = YAML::Clone(inline_tank);
      copy["fill"] = YAML::Clone(entry["fill"]);
      t.problem = parse_tank_text(file() + ": " + child(path, "tank"), YAML::Dump(copy));
      t.input_files.push_back(file());
    }
    if (t.problem.shape.kind == ShapeKind::surface) t.input_files.push_back(t.problem.shape.surface_file);
    t.problem.fill = f;
    t.problem.body.reset();
    if (const YAML::Node p = entry["position"]) t.placement.position = point(p, child(path, "position"));
    t.placement.rotation = orientation(entry, path);
    return t;
  }

  std::vector<SchedulePoint> schedule(const YAML::Node& node, const VehicleSpec& v) const {
    if (!node.IsSequence() || node.size() == 0) fail("schedule", "not a non-empty list", "a list of {time, fill, acceleration}");
    // As many rows as a sweep has levels at most (the cap of sharded runs), checked before any is read.
    if (node.size() > limits::kMaxLevels)
      fail("schedule", std::to_string(node.size()) + " rows", "at most " + std::to_string(limits::kMaxLevels) + " rows");
    std::vector<SchedulePoint> points;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = "schedule[" + std::to_string(i) + "]";
      check_map(node[i], path, {"time", "fill", "acceleration"});
      SchedulePoint p;
      p.time = in_range(required(node[i], path, "time", "a time in s"), child(path, "time"), limits::kStartTime,
                        "a time in s");
      if (!points.empty() && !(p.time > points.back().time))
        fail(child(path, "time"), "not after the previous row's", "strictly increasing times");
      p.acceleration = node[i]["acceleration"] ? acceleration(node[i]["acceleration"], child(path, "acceleration"))
                                                : v.acceleration;
      const std::string fp = child(path, "fill");
      const YAML::Node fills = required(node[i], path, "fill", "a map {<tank name>: {height | fraction}}");
      Keys names;
      for (const VehicleTank& t : v.tanks) names.push_back(t.name);
      check_map(fills, fp, names);
      for (const VehicleTank& t : v.tanks) {
        const YAML::Node f = fills[t.name];
        if (!f) fail(child(fp, t.name), "missing", "the fill of every tank");
        p.fills.push_back(fill(f, child(fp, t.name)));
        if (!points.empty() && p.fills.back().by_fraction != points.front().fills[p.fills.size() - 1].by_fraction)
          fail(child(fp, t.name), p.fills.back().by_fraction ? "a fraction here, a height in schedule[0]"
                                                             : "a height here, a fraction in schedule[0]",
               "the same kind of fill for a tank along the schedule (one table column)");
      }
      points.push_back(std::move(p));
    }
    return points;
  }

};

}  // namespace

VehicleSpec read_vehicle_file(const std::string& path) {
  return parse_vehicle_text(path, read_input_file(path, "vehicle file", limits::kMaxTankFileBytes,
                                                  "a readable YAML vehicle file of at most 1 MiB"));
}

VehicleSpec parse_vehicle_text(const std::string& path, const std::string& text) { return VehicleParser(path).parse(text); }

}  // namespace sloshfem
