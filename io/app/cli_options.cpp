#include "io/app/cli_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "fem/errors.hpp"
#include "fem/number_format.hpp"
#include "io/app/sweep_shards.hpp"
#include "io/formats/tank_file.hpp"
#include "io/pipeline/memory_guard.hpp"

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

int parse_integer(const std::string& option, const std::string& text, int low, int high) {
  const double value = parse_number(option, text);
  const std::string expected = " (expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "])";
  if (value != std::floor(value)) throw InputError("command line: " + option + ": '" + text + "' is not an integer" + expected);
  if (value < low || value > high) throw InputError("command line: " + option + ": '" + text + "' is out of range" + expected);
  return int(value);
}

AnalysisMethod parse_method(const std::string& text) {
  const auto method = analysis_method_named(text);
  if (!method) throw InputError("command line: --method: '" + text + "' (expected auto, 3d or axisymmetric)");
  return *method;
}

double parse_fill_fraction(const std::string& text) {
  const double f = parse_number("--fill-fraction", text);
  if (!(f > 0 && f <= 1))
    throw InputError("command line: --fill-fraction: " + text +
                     " is outside (0, 1] (expected a liquid volume fraction in (0, 1])");
  return f;
}

bool parse_by(const std::string& text) {
  if (text != "height" && text != "fraction")
    throw InputError("command line: --by: '" + text + "' (expected height or fraction)");
  return text == "fraction";
}

std::vector<double> parse_gravity_levels(const std::string& text) {
  std::vector<double> levels;
  std::stringstream list(text);
  for (std::string item; std::getline(list, item, ',');)
    levels.push_back(parse_quantity("--gravity-levels", item, limits::kGravityLevel, "accelerations > 0 in m/s^2"));
  return levels;
}

// The commands that read the tank-file overrides (load_tank), and those that write into --out.
constexpr std::string_view kTankCommands = "mesh modes analyze simulate sweep vehicle";
constexpr std::string_view kOutCommands = "mesh modes analyze simulate sweep vehicle merge";

const std::vector<OptionSpec> kOptions = {
    {"--out", "", "DIR", "output directory (default: out/<tank name>)", kOutCommands, false,
     [](OptionValues& v, const std::string& t) { v.out = t; }},
    {"--size", "", "H", "uniform mesh size [m] (the bulk size with --surface-size)", kTankCommands, true,
     [](OptionValues& v, const std::string& t) {
       v.size = parse_quantity("--size", t, limits::kLength, "a mesh size > 0 in m");
     }},
    {"--surface-size", "", "S", "mesh graded from the free surface, edge length S there [m]", kTankCommands, true,
     [](OptionValues& v, const std::string& t) {
       v.surface_size = parse_quantity("--surface-size", t, limits::kLength, "a free-surface edge length > 0 in m");
     }},
    {"--accuracy", "", "E", "automatic graded mesh for relative eigenvalue errors E [1e-4]", kTankCommands, true,
     [](OptionValues& v, const std::string& t) {
       v.accuracy = parse_number("--accuracy", t);
       if (!(*v.accuracy >= 1e-12 && *v.accuracy <= 0.1))
         throw InputError("command line: --accuracy: expected a relative eigenvalue error in [1e-12, 0.1]");
     }},
    {"--max-memory", "", "M", "refuse runs predicted to need more than M (e.g. 4G) [available memory]",
     "mesh modes analyze simulate sweep vehicle", true,
     [](OptionValues& v, const std::string& t) { v.max_memory = parse_memory_size("--max-memory", t); }},
    {"--level-time", "", "S", "skip (and report) a level predicted or still running after S s [600]", "sweep", true,
     [](OptionValues& v, const std::string& t) {
       v.level_seconds = parse_quantity("--level-time", t, limits::kTime, "a time budget per level in s");
     }},
    {"--time-limit", "", "S", "refuse a run predicted to take more than S s, before meshing [600]",
     "mesh modes analyze simulate", false,
     [](OptionValues& v, const std::string& t) {
       v.time_limit = parse_quantity("--time-limit", t, limits::kTime, "a time budget in s");
     }},
    {"--order", "", "auto|1..4", "finite-element order (4: meridian path only; auto on the 3-D path: 3 at --accuracy <= 3e-5, graded, else 2)",
     kTankCommands, true,
     [](OptionValues& v, const std::string& t) { v.order = t == "auto" ? 0 : parse_integer("--order", t, 1, 4); }},
    {"--modes", "", "N", "number of sloshing modes", kTankCommands, true,
     [](OptionValues& v, const std::string& t) { v.modes = parse_integer("--modes", t, 1, limits::kMaxModes); }},
    {"--fill-height", "", "H", "liquid depth along gravity [m]", "mesh modes analyze simulate sweep", true,
     [](OptionValues& v, const std::string& t) {
       v.fill_height = parse_quantity("--fill-height", t, limits::kLength, "a liquid depth > 0 in m");
     }},
    {"--fill-fraction", "", "F", "liquid volume fraction in (0, 1]", "mesh modes analyze simulate sweep", true,
     [](OptionValues& v, const std::string& t) { v.fill_fraction = parse_fill_fraction(t); }},
    {"--method", "", "M", "auto | 3d | axisymmetric (meridian path for tanks of revolution along gravity)",
     kTankCommands, true, [](OptionValues& v, const std::string& t) { v.method = parse_method(t); }},
    {"--state-space", "", "retained|coupled",
     "export all N retained modes [retained] or only the coupling ones (slosh mass or moment >= 1e-3 of the liquid's)",
     "analyze simulate", true,
     [](OptionValues& v, const std::string& t) {
       if (t != "retained" && t != "coupled")
         throw InputError("command line: --state-space: '" + t + "' (expected retained or coupled)");
       v.coupled_state_space = t == "coupled";
     }},
    {"--fill", "", "A:B:STEP", "fill levels A to B by STEP (at most 1000)", "sweep", true,
     [](OptionValues& v, const std::string& t) { v.fills = parse_fill_range(t); }},
    {"--by", "", "height|fraction", "--fill levels are depths [m] or volume fractions (default)", "sweep", true,
     [](OptionValues& v, const std::string& t) { v.by_fraction = parse_by(t); }},
    {"--gravity-levels", "", "g1,g2", "extra apparent accelerations [m/s^2] for the frequency table", "sweep", true,
     [](OptionValues& v, const std::string& t) { v.gravity_levels = parse_gravity_levels(t); }},
    {"--shard", "", "K/N", "shard K of N of the levels (tables by merge); reruns skip finished levels",
     "sweep vehicle", false, [](OptionValues& v, const std::string& t) { v.shard = parse_shard(t); }},
    {"--schedule", "", "", "burn-schedule tables instead of the nominal point", "vehicle", true,
     [](OptionValues& v, const std::string&) { v.schedule = true; }},
    {"--quick", "", "", "the quick benchmark table", "validate", true,
     [](OptionValues& v, const std::string&) { v.quick = true; }},
    {"--quiet", "-q", "", "no progress on stderr", "", false, [](OptionValues& v, const std::string&) { v.quiet = true; }},
    {"--help", "-h", "", "this text", "", false, [](OptionValues& v, const std::string&) { v.help = true; }},
    {"--version", "", "", "version and the BLAS library in use", "", false,
     [](OptionValues& v, const std::string&) { v.version = true; }},
};

const OptionSpec* find_option(const std::string& arg) {
  for (const OptionSpec& o : kOptions)
    if (arg == o.name || (!o.alias.empty() && arg == o.alias)) return &o;
  return nullptr;
}

// The checks that involve more than one option.
void check_option_combinations(const OptionValues& v) {
  if (v.fill_height && v.fill_fraction) throw InputError("command line: give --fill-height or --fill-fraction, not both");
  if (!v.fills) return;
  for (const double fill : *v.fills) {
    const std::string level = "command line: --fill: level " + format_number(fill);
    if (v.by_fraction && !(fill > 0 && fill <= 1))
      throw InputError(level + " is outside (0, 1] (expected volume fractions in (0, 1]: --by fraction is the "
                               "default; use --by height for depths in m)");
    if (!v.by_fraction)
      if (const auto problem = out_of_range(fill, limits::kLength); problem || !(fill > 0))
        throw InputError(level + " is not a supported depth (expected depths > 0 in m, " +
                         supported_range(limits::kLength) + ")");
  }
}


}  // namespace

const std::vector<OptionSpec>& option_table() { return kOptions; }

std::string options_usage() {
  const auto word_of = [](const OptionSpec& o) {
    const std::string word = std::string(o.name) + (o.value.empty() ? "" : " " + std::string(o.value));
    return o.alias.empty() ? word : std::string(o.alias) + ", " + word;
  };
  std::size_t width = 0;
  for (const OptionSpec& o : kOptions) width = std::max(width, word_of(o).size() + 2);
  std::string text;
  for (const OptionSpec& o : kOptions) {
    std::string word = word_of(o);
    word.resize(width, ' ');
    text += "  " + word + std::string(o.help);
    if (!o.commands.empty()) text += " [" + std::string(o.commands) + "]";
    text += "\n";
  }
  return text;
}

double parse_quantity(const std::string& option, const std::string& text, const Quantity& q, const std::string& what) {
  const double value = parse_number(option, text);
  if (!(value > 0)) throw InputError("command line: " + option + ": '" + text + "' is not positive (expected " + what + ")");
  if (const auto problem = out_of_range(value, q))
    throw InputError("command line: " + option + ": " + *problem + " (expected " + what + ", " + supported_range(q) + ")");
  return value;
}

std::vector<double> parse_fill_range(const std::string& text) {
  const std::string expected = " (expected --fill A:B:STEP with A <= B and STEP > 0)";
  // Each number in the tank file's grammar (parse_yaml_float: no hex, inf or nan), as for every
  // other numeric option.
  std::vector<double> parts;
  std::size_t start = 0;
  while (parts.size() < 4) {
    const std::size_t colon = std::min(text.find(':', start), text.size());
    double x = 0;
    parts.push_back(parse_yaml_float(std::string_view(text).substr(start, colon - start), x) && std::isfinite(x)
                        ? x
                        : std::numeric_limits<double>::quiet_NaN());
    if (colon == text.size()) break;
    start = colon + 1;
  }
  const bool numbers = parts.size() == 3 && std::isfinite(parts[0]) && std::isfinite(parts[1]) && std::isfinite(parts[2]);
  if (!numbers || !(parts[2] > 0) || parts[0] > parts[1])
    throw InputError("command line: --fill: '" + escape_for_message(text) + "' is not a range" + expected);
  const double a = parts[0], b = parts[1], step = parts[2];
  // The count in floating point first: (b - a) / step overflows a long for a tiny step.
  const double intervals = std::floor((b - a) / step + 1e-9);
  if (!(intervals < 1000)) throw InputError("command line: --fill: more than 1000 levels" + expected);
  std::vector<double> fills;
  for (long k = 0; k <= long(intervals); ++k) fills.push_back(a + double(k) * step);
  return fills;
}

Shard parse_shard(const std::string& text) {
  // Decimal digits only (no sign, blanks or hex), and no count a run could not have.
  const auto slash = text.find('/');
  const auto count_of = [](std::string_view digits, long long& value) {
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string_view::npos)
      return false;
    value = std::stoll(std::string(digits));
    return true;
  };
  long long k = 0, n = 0;
  if (slash == std::string::npos || !count_of(std::string_view(text).substr(0, slash), k) ||
      !count_of(std::string_view(text).substr(slash + 1), n) || n < 1 || n > kMaxShards || k < 1 || k > n)
    throw InputError("command line: --shard: '" + escape_for_message(text) + "' (expected K/N with 1 <= K <= N <= " +
                     std::to_string(kMaxShards) + ")");
  return {int(k), int(n)};
}

CommandLine parse_command_line(int argc, char** argv) {
  CommandLine cl;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (const OptionSpec* option = find_option(arg)) {
      std::string text;
      if (!option->value.empty()) {
        if (i + 1 >= argc) throw InputError("command line: " + arg + " needs a value");
        text = argv[++i];
      }
      // The same option twice is refused, not decided by its last value.
      if (const auto it = cl.given.find(std::string(option->name)); it != cl.given.end())
        throw InputError("command line: " + std::string(option->name) + " is given twice ('" +
                         escape_for_message(it->second) + "' and '" + escape_for_message(text) +
                         "') (expected each option once)");
      option->set(cl, text);
      cl.given[std::string(option->name)] = text;
    } else if (arg.rfind("--", 0) == 0) {
      throw InputError("command line: unknown option " + arg + " (see sloshfem --help)");
    } else if (cl.command.empty()) {
      cl.command = arg;
    } else {
      cl.positional.push_back(arg);
    }
  }
  check_option_combinations(cl);
  // An option the command does not read is refused rather than ignored (--schedule on analyze).
  for (const auto& [name, text] : cl.given) {
    const OptionSpec& o = *find_option(name);
    if (o.commands.empty() || cl.command.empty()) continue;
    std::istringstream commands{std::string(o.commands)};
    bool read = false;
    for (std::string c; commands >> c;) read = read || c == cl.command;
    if (!read)
      throw InputError("command line: " + name + " is not an option of " + escape_for_message(cl.command) +
                       " (expected it with " + std::string(o.commands) + ")");
  }
  return cl;
}

void apply_overrides(const CommandLine& cl, TankProblem& problem) {
  // Before --size and --surface-size, which override the automatic sizing it selects.
  if (cl.accuracy) {
    problem.mesh.accuracy = *cl.accuracy;
    problem.mesh.graded = true;
    problem.mesh.size = 0.0;
    problem.mesh.surface_size = 0.0;
  }
  if (cl.size) {
    problem.mesh.size = *cl.size;
    problem.mesh.graded = false;
  }
  // After --size: both together give a graded mesh with bulk size H.
  if (cl.surface_size) {
    problem.mesh.surface_size = *cl.surface_size;
    if (problem.mesh.size > 0 && problem.mesh.surface_size > problem.mesh.size)
      throw InputError("command line: --surface-size: " + cl.given.at("--surface-size") + " is larger than mesh.size " +
                       format_number(problem.mesh.size) + " (expected at most mesh.size)");
    problem.mesh.graded = true;
  }
  if (cl.order) problem.mesh.order = *cl.order;
  if (cl.modes) {
    problem.modes = *cl.modes;
    problem.modes_source = "--modes";
  }
  if (cl.method) problem.method = *cl.method;
  if (cl.fill_height) {
    problem.fill = {false, *cl.fill_height};
    problem.fill_source = "--fill-height";
  }
  if (cl.fill_fraction) {
    problem.fill = {true, *cl.fill_fraction};
    problem.fill_source = "--fill-fraction";
  }
}

std::string output_directory(const CommandLine& cl, const std::string& input_file) {
  if (cl.out) return *cl.out;
  return (std::filesystem::path("out") / std::filesystem::path(input_file).stem()).string();
}

std::string run_input_hash(const CommandLine& cl) {
  std::vector<std::string> parts = {cl.command, SLOSHFEM_VERSION};
  for (const std::string& digest : input_file_digests()) parts.push_back(digest);
  for (const auto& [option, value] : cl.given)
    if (find_option(option)->hashed) parts.push_back(option + "=" + value);
  return content_hash(parts);
}

}  // namespace sloshfem
