#include "io/formats/simulation_file.hpp"

#include <climits>
#include <cmath>
#include <filesystem>
#include <string>

#include "fem/errors.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {
namespace {

using yaml::child;
using yaml::describe;
using yaml::element;
using yaml::Keys;

class SimulationParser : private yaml::Reader {
 public:
  explicit SimulationParser(const yaml::Reader& reader) : yaml::Reader(reader) {}

  SimulationSpec simulation(const YAML::Node& root) const {
    SimulationSpec spec;
    if (const YAML::Node e = root["excitation"]) {
      if (e.IsSequence()) {
        for (std::size_t i = 0; i < e.size(); ++i) spec.excitations.push_back(excitation(e[i], element("excitation", i)));
      } else {
        spec.excitations.push_back(excitation(e, "excitation"));
      }
    }
    if (const YAML::Node node = root["simulation"]) {
      const std::string expected = "a map {time_step, end_time, output_every, gravity_stiffness, modes}";
      check_map(node, "simulation", {"time_step", "end_time", "output_every", "gravity_stiffness", "modes"}, expected);
      if (const YAML::Node n = node["time_step"])
        spec.time_step = positive_in_range(n, "simulation.time_step", limits::kTime, "a time step > 0 in s");
      if (const YAML::Node n = node["end_time"])
        spec.end_time = positive_in_range(n, "simulation.end_time", limits::kTime, "a duration > 0 in s");
      if (const YAML::Node n = node["output_every"]) {
        const long long k = integer(n, "simulation.output_every", "an integer >= 1");
        if (k < 1 || k > INT_MAX) fail("simulation.output_every", describe(n) + " is out of range", "an integer >= 1");
        spec.output_every = int(k);
      }
      if (const YAML::Node n = node["gravity_stiffness"]) spec.gravity_stiffness = boolean(n, "simulation.gravity_stiffness");
      if (const YAML::Node n = node["modes"]) {
        const long long k = integer(n, "simulation.modes", "a number of retained modes >= 0");
        if (k < 0 || k > limits::kMaxModes)
          fail("simulation.modes", describe(n) + " is out of range",
               "a number of modes in [0, " + std::to_string(limits::kMaxModes) + "]");
        spec.modes = int(k);
      }
      check_step_count(spec);
    }
    return spec;
  }

 private:
  // The integration length simulate will need, decided here rather than after meshing.
  void check_step_count(const SimulationSpec& spec) const {
    if (spec.time_step == 0.0 || spec.end_time == 0.0) return;
    if (spec.time_step > spec.end_time)
      fail("simulation.time_step", format_number(spec.time_step) + " is longer than end_time " +
                                       format_number(spec.end_time),
           "a time step <= simulation.end_time");
    const double steps = std::ceil(spec.end_time / spec.time_step);
    if (steps > double(limits::kMaxSteps))
      fail("simulation", "end_time / time_step = " + format_number(steps) + " steps, over the limit of " +
                             std::to_string(limits::kMaxSteps),
           "at most " + std::to_string(limits::kMaxSteps) + " steps");
    if (steps / spec.output_every > double(limits::kMaxOutputRows))
      fail("simulation.output_every",
           std::to_string(spec.output_every) + " keeps " + format_number(std::ceil(steps / spec.output_every)) +
               " of " + format_number(steps) + " steps, over the limit of " + std::to_string(limits::kMaxOutputRows),
           "at most " + std::to_string(limits::kMaxOutputRows) + " output rows: a larger output_every");
  }

  Excitation excitation(const YAML::Node& node, const std::string& path) const {
    const std::string expected = "a map {type, point, start, amplitude, f0, f1, duration, law, file}";
    if (!node.IsMap()) fail(path, describe(node) + " is not a map", expected);
    const YAML::Node type = required(node, path, "type", "step, sine_sweep or table");
    const std::string kind = name(type, child(path, "type"), "step, sine_sweep or table");
    Keys allowed = {"type", "point", "start"};
    Excitation e;
    if (kind == "step") {
      e.kind = ExcitationKind::step;
      allowed.insert(allowed.end(), {"amplitude"});
    } else if (kind == "sine_sweep") {
      e.kind = ExcitationKind::sine_sweep;
      allowed.insert(allowed.end(), {"amplitude", "f0", "f1", "duration", "law"});
    } else if (kind == "table") {
      e.kind = ExcitationKind::table;
      allowed.insert(allowed.end(), {"file"});
    } else {
      fail(child(path, "type"), describe(type) + " is not an excitation type", "step, sine_sweep or table");
    }
    check_map(node, path, allowed, expected);
    e.point = point(required(node, path, "point", "the body point [x, y, z] where R acts"), child(path, "point"));
    if (const YAML::Node n = node["start"])
      e.start_time = in_range(n, child(path, "start"), limits::kStartTime, "a start time in s");
    if (e.kind != ExcitationKind::table) {
      const YAML::Node amplitude = required(node, path, "amplitude", "a force [Rx, Ry, Rz] in N");
      e.amplitude = vector3(amplitude, child(path, "amplitude"));
      for (std::size_t i = 0; i < 3; ++i)
        in_range(amplitude[i], element(child(path, "amplitude"), i), limits::kForce, "a force component in N");
    }
    if (e.kind == ExcitationKind::sine_sweep) {
      e.f0 = in_range(required(node, path, "f0", "a start frequency >= 0 in Hz"), child(path, "f0"),
                      limits::kFrequency, "a frequency in Hz");
      e.f1 = in_range(required(node, path, "f1", "an end frequency >= 0 in Hz"), child(path, "f1"),
                      limits::kFrequency, "a frequency in Hz");
      e.duration = positive_in_range(required(node, path, "duration", "a sweep duration > 0 in s"),
                                     child(path, "duration"), limits::kTime, "a sweep duration > 0 in s");
      if (const YAML::Node law = node["law"]) {
        const std::string l = name(law, child(path, "law"), "linear or logarithmic");
        if (l == "linear") e.sweep_law = SweepLaw::linear;
        else if (l == "logarithmic") e.sweep_law = SweepLaw::logarithmic;
        else fail(child(path, "law"), describe(law) + " is not a sweep law", "linear or logarithmic");
      }
    }
    if (e.kind == ExcitationKind::table) {
      std::filesystem::path csv(name(required(node, path, "file", "a CSV file t, Rx, Ry, Rz"), child(path, "file"),
                                     "a CSV file name"));
      if (csv.is_relative()) csv = std::filesystem::path(file()).parent_path() / csv;
      std::string text;
      try {
        text = read_input_file(csv.string(), "force table", limits::kMaxTableFileBytes,
                               "a readable CSV file t, Rx, Ry, Rz of at most 16 MiB");
      } catch (const InputError& error) {
        fail(child(path, "file"), error.what(), "a readable CSV file t, Rx, Ry, Rz");
      }
      e.table = parse_force_table_csv(text, csv.string());
    }
    try {
      validate_excitation(e);
    } catch (const InputError& error) {
      throw InputError(file() + ": " + path + ": " + error.what());
    }
    return e;
  }

};

}  // namespace

SimulationSpec read_simulation_block(const yaml::Reader& reader, const YAML::Node& root) {
  return SimulationParser(reader).simulation(root);
}

}  // namespace sloshfem
