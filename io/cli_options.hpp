// The sloshfem command line: its words, the overrides it applies to a tank file, and what
// identifies a run for sharding and restarts (README.md "Commands").
#pragma once
#include <map>
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/sweep.hpp"
#include "io/sweep_shards.hpp"

namespace sloshfem {

struct CommandLine {
  std::string command;
  std::vector<std::string> positional;
  std::map<std::string, std::string> options;
  bool quiet = false;
  bool help = false;
  bool version = false;
};


// Splits argv into the command, its positional arguments and its options; unknown options and
// options without their value are InputErrors naming them.
CommandLine parse_command_line(int argc, char** argv);

// Applies --accuracy, --size, --surface-size, --order, --modes, --method and the fill options
// on top of the tank file, each value checked as the tank file's field would be.
void apply_overrides(const CommandLine& cl, TankProblem& problem);

// --out, or out/<stem of the input file>.
std::string output_directory(const CommandLine& cl, const std::string& input_file);

// Identity of a run for sharding and restarts: the bytes of every input file read so far
// (input_file_digests: the tank or vehicle file and every profile, surface, internals and table
// file they name) and every option that can change a number (all but --out, --shard, --quiet).
std::string run_input_hash(const CommandLine& cl);

// --shard K/N, or the single shard 1/1.
Shard shard_option(const CommandLine& cl);

// --fill A:B:STEP as heights (--by height) or volume fractions (--by fraction, the default), each
// level checked against the supported range here, with --by and --gravity-levels.
SweepOptions sweep_options(const CommandLine& cl);

}  // namespace sloshfem
