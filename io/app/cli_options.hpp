// The sloshfem command line (README.md "Commands"). One table declares every option: its name,
// the value it takes, its help line, the commands that read it, and the fields of OptionValues it
// sets; the parser and the options part of the usage text are both generated from that table, so
// an option is validated in exactly one place. Also: the overrides the options apply to a tank
// file, and what identifies a run for sharding and restarts.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fem/tank.hpp"
#include "io/formats/input_limits.hpp"

namespace sloshfem {

// Shard K of N of a run (1 <= K <= N); the whole run is the single shard 1/1.
struct Shard {
  int index = 1;  // K, 1-based
  int count = 1;  // N
};

// The values of the options given, each parsed and checked by its entry of the option table; an
// empty optional (or the default) when the option was not given.
struct OptionValues {
  std::optional<std::string> out;                      // --out DIR
  std::optional<double> size;                          // --size H [m]
  std::optional<double> surface_size;                  // --surface-size S [m]
  std::optional<double> accuracy;                      // --accuracy E
  std::optional<std::uint64_t> max_memory;             // --max-memory M [bytes]
  std::optional<int> order;                            // --order 1|2
  std::optional<int> modes;                            // --modes N
  bool coupled_state_space = false;                    // --state-space coupled
  std::optional<double> fill_height;                   // --fill-height H [m]
  std::optional<double> fill_fraction;                 // --fill-fraction F
  std::optional<AnalysisMethod> method;                // --method auto|3d|axisymmetric
  std::optional<std::vector<double>> fills;            // --fill A:B:STEP: the levels, ascending
  bool by_fraction = true;                             // --by fraction (default) | height
  std::vector<double> gravity_levels;                  // --gravity-levels g1,g2 [m/s^2]
  std::optional<Shard> shard;                          // --shard K/N
  std::optional<double> level_seconds;                 // --level-time S [s]
  std::optional<double> time_limit;                    // --time-limit S [s]
  bool quick = false;                                  // --quick
  bool schedule = false;                               // --schedule
  bool quiet = false;                                  // --quiet, -q
  bool help = false;                                   // --help, -h
  bool version = false;                                // --version
};

struct CommandLine : OptionValues {
  std::string command;
  std::vector<std::string> positional;
  // Every option given, as written ("" for a flag), by its table name.
  std::map<std::string, std::string> given;
};

// One entry of the option table.
struct OptionSpec {
  std::string_view name;      // "--size"
  std::string_view alias;     // "-q", or empty
  std::string_view value;     // the value's placeholder in the usage text ("H", "1|2"); empty: a flag
  std::string_view help;      // the usage line
  std::string_view commands;  // the commands that read it, space-separated; empty: every command
  // Whether it can change a number of the run, and so takes part in run_input_hash.
  bool hashed;
  // Parses the value text (a flag gets ""), throwing InputError "command line: <name>: ..." when it
  // is not what the option expects, and sets the option's fields.
  void (*set)(OptionValues& values, const std::string& text);
};

// The option table, in the order of the usage text.
const std::vector<OptionSpec>& option_table();

// The options part of the usage text: one line per entry of the option table.
std::string options_usage();

// Splits argv into the command, its positional arguments and its options, each option's value
// parsed by its table entry; then the checks between options (--fill-height with --fill-fraction,
// the --fill levels against --by). Unknown options and options without their value are InputErrors
// naming them.
CommandLine parse_command_line(int argc, char** argv);

// Applies --accuracy, --size, --surface-size, --order, --modes, --method and the fill options
// on top of the tank file; --surface-size is checked against the tank file's mesh.size.
void apply_overrides(const CommandLine& cl, TankProblem& problem);

// A number for `option` (the tank file's number grammar) that is positive and whose magnitude is in
// the supported range of q; InputError naming the option and `what` otherwise.
double parse_quantity(const std::string& option, const std::string& text, const Quantity& q, const std::string& what);

// "A:B:STEP" (inclusive, STEP > 0, at most 1000 levels, each number in the tank file's grammar) as
// fill values; InputError naming --fill otherwise.
std::vector<double> parse_fill_range(const std::string& text);

// "K/N" in decimal digits (1 <= K <= N <= kMaxShards); InputError naming --shard otherwise.
Shard parse_shard(const std::string& text);

// --out, or out/<stem of the input file>.
std::string output_directory(const CommandLine& cl, const std::string& input_file);

// Identity of a run for sharding and restarts: the bytes of every input file read so far
// (input_file_digests: the tank or vehicle file and every profile, surface, internals and table
// file they name) and every option whose table entry is `hashed` (all but --out, --shard, --quiet,
// --help, --version).
std::string run_input_hash(const CommandLine& cl);

}  // namespace sloshfem
