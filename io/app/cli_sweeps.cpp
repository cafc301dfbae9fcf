// The commands that run many analyses: fill sweeps, vehicles and their burn schedules (both
// shardable across processes), and the merge of shard directories.
#include <algorithm>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "fem/errors.hpp"
#include "io/app/cli_commands.hpp"
#include "io/formats/input_limits.hpp"
#include "io/results/output_files.hpp"
#include "io/pipeline/progress.hpp"
#include "io/pipeline/stage_guard.hpp"
#include "io/app/sweep.hpp"
#include "io/app/sweep_shards.hpp"
#include "io/app/vehicle.hpp"
#include "io/formats/vehicle_file.hpp"

namespace sloshfem {
namespace {

// The sweep's levels and tables from --fill, --by and --gravity-levels (checked by the option table).
SweepOptions sweep_options(const CommandLine& cl) {
  SweepOptions options;
  options.fills = *cl.fills;
  options.by_fraction = cl.by_fraction;
  options.gravity_levels = cl.gravity_levels;
  options.threads = int(std::max(1u, std::thread::hardware_concurrency()));
  return options;
}

}  // namespace

int run_sweep_command(const CommandLine& cl) {
  if (!cl.fills) throw InputError("command line: sweep needs --fill A:B:STEP");
  TankAnalysis a = load_tank(cl);
  const SweepOptions options = sweep_options(cl);
  // Every level before the first is solved, so that a bad level is blamed on the command line at once.
  for (const double fill : options.fills) {
    TankProblem level = a.problem;
    level.fill = {options.by_fraction, fill};
    level.fill_source = "--fill";
    run_guarded("input checks", [&] { check_before_meshing(level); }, cl.quiet);
  }
  std::vector<std::string> inputs = {cl.positional[0]};
  if (a.problem.shape.kind == ShapeKind::surface) inputs.push_back(a.problem.shape.surface_file);
  ShardRun run;
  run.kind = "sweep";
  run.input_hash = run_input_hash(cl, inputs);
  run.shard = cl.shard.value_or(Shard{});
  run.levels = options.fills.size();
  run.context = {{"tank", a.problem.source_file},
                 {"gravity", {a.problem.gravity.x(), a.problem.gravity.y(), a.problem.gravity.z()}},
                 {"by_fraction", options.by_fraction},
                 {"fills", options.fills},
                 {"gravity_levels", options.gravity_levels}};
  const std::string directory = output_directory(cl, cl.positional[0]);
  // Refuses an unusable --out before any level runs (an uncommitted OutputDirectory leaves it as it
  // was); the tables are written by write_sweep_outputs.
  { const OutputDirectory check(directory); }
  ProgressDisplay display(progress_style(cl.quiet));
  const auto bar = display.span(0, kWritingStart);
  std::mutex mesh_lock;
  std::vector<nlohmann::json> payloads;
  run_guarded("sweep", [&] { payloads = run_shard_levels(
      directory, run, options.threads,
      [&](std::size_t i) {
        return sweep_level_json(run_sweep_level(a.problem, options.by_fraction, options.fills[i], &mesh_lock));
      },
      [&](std::size_t done, std::size_t total) {
        if (bar) bar("sweep: " + std::to_string(done) + " of " + std::to_string(total) + " fill levels done",
            total ? double(done) / double(total) : 1.0);
      }); }, cl.quiet);
  display.update("writing output files", kWritingStart);
  if (run.shard.count == 1) {
    std::vector<SweepLevel> levels;
    for (std::size_t i = 0; i < payloads.size(); ++i)
      levels.push_back(sweep_level_from_json(payloads[i], "level " + std::to_string(i)));
    write_sweep_outputs(directory, tabulate_sweep(levels, a.problem, options), a.problem, options);
  }
  write_shard_manifest(directory, run);
  display.finish();
  if (!cl.quiet)
    std::cerr << "sloshfem sweep: " << payloads.size() << " fill levels"
              << (run.shard.count > 1 ? " (shard " + cl.given.at("--shard") + ", tables by sloshfem merge)" : "")
              << " -> " << directory << "\n";
  return 0;
}

int run_vehicle(const CommandLine& cl) {
  if (cl.positional.size() != 1) throw InputError("command line: vehicle expects one VEHICLE.yaml argument");
  if (cl.fill_height || cl.fill_fraction)
    throw InputError("command line: vehicle: the fills are per tank (expected them in the vehicle file)");
  VehicleSpec spec = read_vehicle_file(cl.positional[0]);
  std::vector<std::string> inputs = {cl.positional[0]};
  for (VehicleTank& t : spec.tanks) {
    apply_overrides(cl, t.problem);
    inputs.insert(inputs.end(), t.input_files.begin(), t.input_files.end());
  }
  const std::string directory = output_directory(cl, cl.positional[0]);
  ProgressDisplay display(progress_style(cl.quiet));
  if (!cl.schedule) {
    if (cl.shard) throw InputError("command line: --shard: only with --schedule for vehicle");
    const VehicleAnalysis v =
        analyse_vehicle(spec, nominal_fills(spec), spec.acceleration, display.span(0, kWritingStart));
    display.update("writing output files", kWritingStart);
    write_vehicle_outputs(directory, spec, v);
    display.finish();
    if (!cl.quiet)
      std::cerr << "sloshfem vehicle: " << spec.tanks.size() << " tanks, " << v.reduced.num_modes
                << " sloshing dofs -> " << directory << "\n";
    return 0;
  }
  if (spec.schedule.empty())
    throw InputError(cl.positional[0] + ": schedule: missing (expected a list of {time, fill, acceleration} for --schedule)");
  ShardRun run;
  run.kind = "schedule";
  run.input_hash = run_input_hash(cl, inputs);
  run.shard = cl.shard.value_or(Shard{});
  run.levels = spec.schedule.size();
  run.context = schedule_context(spec);
  const auto bar = display.span(0, kWritingStart);
  std::mutex mesh_lock;
  const auto payloads = run_shard_levels(
      directory, run, int(std::max(1u, std::thread::hardware_concurrency())),
      [&](std::size_t i) {
        const SchedulePoint& p = spec.schedule[i];
        return schedule_point_json(spec, analyse_vehicle(spec, p.fills, p.acceleration, {}, &mesh_lock), p);
      },
      [&](std::size_t done, std::size_t total) {
        if (bar) bar("schedule: " + std::to_string(done) + " of " + std::to_string(total) + " points done",
            total ? double(done) / double(total) : 1.0);
      });
  display.update("writing output files", kWritingStart);
  if (run.shard.count == 1) write_schedule_outputs(directory, payloads, run.context);
  write_shard_manifest(directory, run);
  display.finish();
  if (!cl.quiet) std::cerr << "sloshfem vehicle --schedule: " << payloads.size() << " points -> " << directory << "\n";
  return 0;
}

int run_merge(const CommandLine& cl) {
  if (!cl.out) throw InputError("command line: merge needs --out DIR");
  const std::string& out = *cl.out;
  const MergedRun merged = merge_shard_directories(cl.positional);
  const nlohmann::json& context = merged.run.context;
  try {
    if (merged.run.kind == "sweep") {
      TankProblem base;
      base.source_file = context.at("tank").get<std::string>();
      const auto g = context.at("gravity").get<std::vector<double>>();
      base.gravity = Eigen::Vector3d(g.at(0), g.at(1), g.at(2));
      SweepOptions options;
      options.by_fraction = context.at("by_fraction").get<bool>();
      options.fills = context.at("fills").get<std::vector<double>>();
      options.gravity_levels = context.at("gravity_levels").get<std::vector<double>>();
      std::vector<SweepLevel> levels;
      for (std::size_t i = 0; i < merged.levels.size(); ++i)
        levels.push_back(sweep_level_from_json(merged.levels[i], "level " + std::to_string(i)));
      write_sweep_outputs(out, tabulate_sweep(levels, base, options), base, options);
    } else if (merged.run.kind == "schedule") {
      write_schedule_outputs(out, merged.levels, context);
    } else {
      throw InputError(cl.positional[0] + ": shard.json: kind '" + merged.run.kind + "' (expected sweep or schedule)");
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(cl.positional[0] + ": shard.json: context: " + e.what());
  }
  write_shard_manifest(out, merged.run);
  if (!cl.quiet)
    std::cerr << "sloshfem merge: " << cl.positional.size() << " shards, " << merged.levels.size() << " levels -> "
              << out << "\n";
  return 0;
}

}  // namespace sloshfem
