#include "io/cli_options.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "fem/errors.hpp"
#include "io/input_limits.hpp"
#include "io/machine_resources.hpp"

namespace sloshfem {
namespace {

// The tank file's number grammar (YAML 1.2 core schema), so 0x10 or "inf" mean the same in both.
double parse_number(const std::string& option, const std::string& text) {
  double value = 0;
  if (!parse_yaml_float(text, value) || !std::isfinite(value))
    throw InputError("command line: " + option + ": '" + text +
                     "' is not a number (expected a finite decimal number such as 0.25 or 1e-3)");
  return value;
}

// A number for `option` whose magnitude is in the supported range of q.
double parse_quantity(const std::string& option, const std::string& text, const Quantity& q, const std::string& what) {
  const double value = parse_number(option, text);
  if (!(value > 0)) throw InputError("command line: " + option + ": '" + text + "' is not positive (expected " + what + ")");
  if (const auto problem = out_of_range(value, q))
    throw InputError("command line: " + option + ": " + *problem + " (expected " + what + ", " + supported_range(q) + ")");
  return value;
}

int parse_integer(const std::string& option, const std::string& text, int low, int high) {
  const double value = parse_number(option, text);
  const std::string expected = " (expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "])";
  if (value != std::floor(value)) throw InputError("command line: " + option + ": '" + text + "' is not an integer" + expected);
  if (value < low || value > high) throw InputError("command line: " + option + ": '" + text + "' is out of range" + expected);
  return int(value);
}


}  // namespace

CommandLine parse_command_line(int argc, char** argv) {
  static const std::vector<std::string> valued = {"--out", "--size", "--surface-size", "--order", "--modes", "--fill-height",
                                                  "--fill-fraction", "--fill", "--by", "--gravity-levels", "--shard",
                                                  "--accuracy", "--max-memory", "--method", "--level-time"};
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      cl.help = true;
    } else if (arg == "--version") {
      cl.version = true;
    } else if (arg == "--quick" || arg == "--schedule") {
      cl.options[arg] = "";
    } else if (arg == "--quiet" || arg == "-q") {
      cl.quiet = true;
    } else if (std::find(valued.begin(), valued.end(), arg) != valued.end()) {
      if (i + 1 >= argc) throw InputError("command line: " + arg + " needs a value");
      cl.options[arg] = argv[++i];
    } else if (arg.rfind("--", 0) == 0) {
      throw InputError("command line: unknown option " + arg + " (see sloshfem --help)");
    } else if (cl.command.empty()) {
      cl.command = arg;
    } else {
      cl.positional.push_back(arg);
    }
  }
  return cl;
}

void apply_overrides(const CommandLine& cl, TankProblem& problem) {
  // Before --size and --surface-size, which override the automatic sizing it selects.
  if (auto it = cl.options.find("--accuracy"); it != cl.options.end()) {
    problem.mesh.accuracy = parse_number("--accuracy", it->second);
    if (!(problem.mesh.accuracy >= 1e-8 && problem.mesh.accuracy <= 0.1))
      throw InputError("command line: --accuracy: expected a relative eigenvalue error in [1e-8, 0.1]");
    problem.mesh.graded = true;
    problem.mesh.size = 0.0;
    problem.mesh.surface_size = 0.0;
  }
  if (auto it = cl.options.find("--size"); it != cl.options.end()) {
    problem.mesh.size = parse_quantity("--size", it->second, limits::kLength, "a mesh size > 0 in m");
    problem.mesh.graded = false;
  }
  // After --size: both together give a graded mesh with bulk size H.
  if (auto it = cl.options.find("--surface-size"); it != cl.options.end()) {
    problem.mesh.surface_size =
        parse_quantity("--surface-size", it->second, limits::kLength, "a free-surface edge length > 0 in m");
    if (problem.mesh.size > 0 && problem.mesh.surface_size > problem.mesh.size)
      throw InputError("command line: --surface-size: " + it->second + " is larger than mesh.size " +
                       format_number(problem.mesh.size) + " (expected at most mesh.size)");
    problem.mesh.graded = true;
  }
  if (auto it = cl.options.find("--order"); it != cl.options.end()) {
    problem.mesh.order = parse_integer("--order", it->second, 1, 2);
  }
  if (auto it = cl.options.find("--modes"); it != cl.options.end()) {
    problem.modes = parse_integer("--modes", it->second, 1, limits::kMaxModes);
    problem.modes_source = "--modes";
  }
  if (auto it = cl.options.find("--method"); it != cl.options.end()) {
    const std::map<std::string, AnalysisMethod> methods = {
        {"auto", AnalysisMethod::automatic}, {"3d", AnalysisMethod::three_d}, {"axisymmetric", AnalysisMethod::axisymmetric}};
    if (!methods.count(it->second))
      throw InputError("command line: --method: '" + it->second + "' (expected auto, 3d or axisymmetric)");
    problem.method = methods.at(it->second);
  }
  const bool height = cl.options.count("--fill-height"), fraction = cl.options.count("--fill-fraction");
  if (height && fraction) throw InputError("command line: give --fill-height or --fill-fraction, not both");
  if (height) {
    problem.fill = {false, parse_quantity("--fill-height", cl.options.at("--fill-height"), limits::kLength,
                                          "a liquid depth > 0 in m")};
    problem.fill_source = "--fill-height";
  }
  if (fraction) {
    const double f = parse_number("--fill-fraction", cl.options.at("--fill-fraction"));
    if (!(f > 0 && f <= 1))
      throw InputError("command line: --fill-fraction: " + cl.options.at("--fill-fraction") +
                       " is outside (0, 1] (expected a liquid volume fraction in (0, 1])");
    problem.fill = {true, f};
    problem.fill_source = "--fill-fraction";
  }
}

std::string output_directory(const CommandLine& cl, const std::string& input_file) {
  if (auto it = cl.options.find("--out"); it != cl.options.end()) return it->second;
  return (std::filesystem::path("out") / std::filesystem::path(input_file).stem()).string();
}

std::string run_input_hash(const CommandLine& cl) {
  std::vector<std::string> parts = {cl.command, SLOSHFEM_VERSION};
  for (const std::string& digest : input_file_digests()) parts.push_back(digest);
  for (const auto& [option, value] : cl.options)
    if (option != "--out" && option != "--shard") parts.push_back(option + "=" + value);
  return content_hash(parts);
}

Shard shard_option(const CommandLine& cl) {
  const auto it = cl.options.find("--shard");
  return it == cl.options.end() ? Shard{} : parse_shard(it->second);
}

SweepOptions sweep_options(const CommandLine& cl) {
  SweepOptions options;
  options.fills = parse_fill_range(cl.options.at("--fill"));
  if (auto it = cl.options.find("--by"); it != cl.options.end()) {
    if (it->second != "height" && it->second != "fraction")
      throw InputError("command line: --by: '" + it->second + "' (expected height or fraction)");
    options.by_fraction = it->second == "fraction";
  }
  for (const double fill : options.fills) {
    const std::string level = "command line: --fill: level " + format_number(fill);
    if (options.by_fraction && !(fill > 0 && fill <= 1))
      throw InputError(level + " is outside (0, 1] (expected volume fractions in (0, 1]: --by fraction is the "
                               "default; use --by height for depths in m)");
    if (!options.by_fraction)
      if (const auto problem = out_of_range(fill, limits::kLength); problem || !(fill > 0))
        throw InputError(level + " is not a supported depth (expected depths > 0 in m, " +
                         supported_range(limits::kLength) + ")");
  }
  if (auto it = cl.options.find("--gravity-levels"); it != cl.options.end()) {
    std::stringstream list(it->second);
    for (std::string item; std::getline(list, item, ',');)
      options.gravity_levels.push_back(
          parse_quantity("--gravity-levels", item, limits::kGravityLevel, "accelerations > 0 in m/s^2"));
  }
  options.threads = available_workers();
  if (auto it = cl.options.find("--level-time"); it != cl.options.end())
    options.level_seconds = parse_quantity("--level-time", it->second, limits::kTime, "a time budget per level in s");
  return options;
}

}  // namespace sloshfem
