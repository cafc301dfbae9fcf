// The commands of the sloshfem command line, one function each (io/app/cli.cpp dispatches), and
// what the single-tank and the many-run commands share.
#pragma once
#include "io/app/cli_options.hpp"
#include "io/pipeline/pipeline.hpp"

namespace sloshfem {

// The last part of every run's progress: the output files.
constexpr double kWritingStart = 0.95;

// The tank file with the command-line overrides, checked as far as it can be without a mesh.
TankAnalysis load_tank(const CommandLine& cl);

int run_mesh(const CommandLine& cl);
int run_modes(const CommandLine& cl);
int run_analyze(const CommandLine& cl);
int run_simulate(const CommandLine& cl);
int run_validate(const CommandLine& cl);
// `sweep`: parameter tables over fill levels, possibly one shard of them.
int run_sweep_command(const CommandLine& cl);
// `vehicle`: the nominal analysis, or with --schedule the (possibly sharded) burn-schedule tables.
int run_vehicle(const CommandLine& cl);
// `merge`: the tables of a sharded run from its shard directories, as the unsharded run writes them.
int run_merge(const CommandLine& cl);

}  // namespace sloshfem
