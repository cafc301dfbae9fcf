// The sloshfem command line: its words, the overrides it applies to a tank file, and what
// identifies a run for sharding and restarts (README.md "Commands").
#pragma once
#include <map>
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/formats/input_limits.hpp"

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

// A number for `option` (the tank file's number grammar) that is positive and whose magnitude is in
// the supported range of q; InputError naming the option and `what` otherwise.
double parse_quantity(const std::string& option, const std::string& text, const Quantity& q, const std::string& what);

// --out, or out/<stem of the input file>.
std::string output_directory(const CommandLine& cl, const std::string& input_file);

// Identity of a run for sharding and restarts: the input files' bytes and every option that can
// change a number (all but --out, --shard, --quiet).
std::string run_input_hash(const CommandLine& cl, const std::vector<std::string>& files);

}  // namespace sloshfem
