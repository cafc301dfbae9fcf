// The commands that run many analyses: fill sweeps, vehicles and their burn schedules (both
// shardable across processes), and the merge of shard directories.
#include <algorithm>
#include <filesystem>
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
#include "io/pipeline/machine_resources.hpp"

namespace sloshfem {
namespace {

// The sweep's levels and tables from --fill, --by and --gravity-levels (checked by the option table).
SweepOptions sweep_options(const CommandLine& cl) {
  SweepOptions options;
  options.fills = *cl.fills;
  options.by_fraction = cl.by_fraction;
  options.gravity_levels = cl.gravity_levels;
  options.threads = available_workers();
  if (cl.level_seconds) options.level_seconds = *cl.level_seconds;
  return options;
}

}  // namespace

int run_sweep_command(const CommandLine& cl) {
  if (!cl.fills) throw InputError("command line: sweep needs --fill A:B:STEP");
  TankAnalysis a = load_tank(cl);
  SweepOptions options = sweep_options(cl);
  options.memory_limit = a.memory_limit;
  // Every level before the first is solved, so that a bad level is blamed on the command line at once.
  for (const double fill : options.fills) {
    TankProblem level = a.problem;
    level.fill = {options.by_fraction, fill};
    level.fill_source = "--fill";
    run_guarded("input checks", [&] {
      check_before_meshing(level, *a.geometry);  // the levels share the tank and its internals
      check_mesh_limits(level, a.memory_limit);
    }, cl.quiet);
  }
  ShardRun run;
  run.kind = "sweep";
  run.input_hash = run_input_hash(cl);
  run.shard = cl.shard.value_or(Shard{});
  run.levels = options.fills.size();
  run.workers_used = options.threads;
  run.context = {{"tank", a.problem.source_file},
                 {"gravity", {a.problem.gravity.x(), a.problem.gravity.y(), a.problem.gravity.z()}},
                 {"by_fraction", options.by_fraction},
                 {"fills", options.fills},
                 {"gravity_levels", options.gravity_levels}};
  const std::string directory = output_directory(cl, cl.positional[0]);
  // Locked before the first level and until the tables are in place (an uncommitted OutputDirectory
  // leaves DIR as it was, but for the complete level files a rerun resumes from).
  OutputDirectory out(directory);
  ProgressDisplay display(progress_style(cl.quiet));
  const auto bar = display.span(0, kWritingStart);
  std::mutex mesh_lock;
  std::vector<nlohmann::json> payloads;
  run_guarded("sweep", [&] { payloads = run_shard_levels(
      directory, run, options.threads,
      [&](std::size_t i) {
        return sweep_level_json(run_sweep_level(a.problem, options.by_fraction, options.fills[i], &mesh_lock,
                                                options.level_seconds, options.memory_limit));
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
    const SweepTable table = tabulate_sweep(levels, a.problem, options);
    // Skipped levels are results too (their rows are empty): said even under --quiet.
    for (const auto& [fill, why] : table.skipped)
      std::cerr << "sloshfem sweep: level " << format_number(fill) << " skipped: " << why << "\n";
    write_sweep_outputs(out, table, a.problem, options);
  }
  write_shard_manifest(out, run);
  out.commit();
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
  for (VehicleTank& t : spec.tanks) apply_overrides(cl, t.problem);
  if (cl.max_memory) spec.memory_limit = *cl.max_memory;
  const std::string directory = output_directory(cl, cl.positional[0]);
  if (!cl.schedule && cl.shard) throw InputError("command line: --shard: only with --schedule for vehicle");
  if (cl.schedule && spec.schedule.empty())
    throw InputError(cl.positional[0] + ": schedule: missing (expected a list of {time, fill, acceleration} for --schedule)");
  // Locked (and checked) before the analysis, held until the files are in place.
  OutputDirectory out(directory);
  ProgressDisplay display(progress_style(cl.quiet));
  if (!cl.schedule) {
    const VehicleAnalysis v =
        analyse_vehicle(spec, nominal_fills(spec), spec.acceleration, display.span(0, kWritingStart));
    display.update("writing output files", kWritingStart);
    write_vehicle_outputs(out, spec, v);
    out.commit();
    display.finish();
    if (!cl.quiet)
      std::cerr << "sloshfem vehicle: " << spec.tanks.size() << " tanks, " << v.reduced.num_modes
                << " sloshing dofs -> " << directory << "\n";
    return 0;
  }
  // Every row of every tank is checked before the first row runs, as the levels of a sweep are.
  for (std::size_t i = 0; i < spec.schedule.size(); ++i)
    for (std::size_t t = 0; t < spec.tanks.size(); ++t) {
      TankProblem row = spec.tanks[t].problem;
      row.fill = spec.schedule[i].fills.at(t);
      row.body.reset();
      row.gravity = spec.tanks[t].placement.rotation.transpose() * spec.schedule[i].acceleration;
      try {
        check_before_meshing(row);
        check_mesh_limits(row, spec.memory_limit);
      } catch (const InputError& e) {
        throw InputError(cl.positional[0] + ": schedule[" + std::to_string(i) + "]: tank " + spec.tanks[t].name + ": " +
                         e.what());
      }
    }
  ShardRun run;
  run.kind = "schedule";
  run.input_hash = run_input_hash(cl);
  run.shard = cl.shard.value_or(Shard{});
  run.levels = spec.schedule.size();
  run.workers_used = available_workers();
  run.context = schedule_context(spec);
  const auto bar = display.span(0, kWritingStart);
  std::mutex mesh_lock;
  const auto payloads = run_shard_levels(
      directory, run, available_workers(),
      [&](std::size_t i) {
        const SchedulePoint& p = spec.schedule[i];
        return schedule_point_json(spec, analyse_vehicle(spec, p.fills, p.acceleration, {}, &mesh_lock), p);
      },
      [&](std::size_t done, std::size_t total) {
        if (bar) bar("schedule: " + std::to_string(done) + " of " + std::to_string(total) + " points done",
            total ? double(done) / double(total) : 1.0);
      });
  display.update("writing output files", kWritingStart);
  if (run.shard.count == 1) write_schedule_outputs(out, payloads, run.context);
  write_shard_manifest(out, run);
  out.commit();
  display.finish();
  if (!cl.quiet) std::cerr << "sloshfem vehicle --schedule: " << payloads.size() << " points -> " << directory << "\n";
  return 0;
}

int run_merge(const CommandLine& cl) {
  if (!cl.out) throw InputError("command line: merge needs --out DIR");
  // Merge inputs are never written: an --out that is one of them (or inside one) is refused before
  // anything is read or locked.
  for (const std::string& input : cl.positional) {
    std::error_code error;
    const auto in = std::filesystem::weakly_canonical(input, error);
    const auto target = std::filesystem::weakly_canonical(*cl.out, error);
    if (!error && std::mismatch(in.begin(), in.end(), target.begin(), target.end()).first == in.end())
      throw InputError("command line: --out: " + escape_for_message(*cl.out) + " is the shard directory " +
                       escape_for_message(input) + " or inside it (expected a directory apart from the merge's inputs)");
  }
  OutputDirectory out(*cl.out);
  const MergedRun merged = merge_shard_directories(cl.positional);
  const nlohmann::json& context = merged.run.context;
  try {
    if (merged.run.kind == "sweep") {
      TankProblem base;
      base.source_file = context.at("tank").get<std::string>();
      const auto g = context.at("gravity").get<std::vector<double>>();
      if (g.size() != 3) throw InputError(cl.positional[0] + ": shard.json: context.gravity: " + std::to_string(g.size()) +
                                          " numbers (expected [x, y, z])");
      base.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
      SweepOptions options;
      options.by_fraction = context.at("by_fraction").get<bool>();
      options.fills = context.at("fills").get<std::vector<double>>();
      options.gravity_levels = context.at("gravity_levels").get<std::vector<double>>();
      std::vector<SweepLevel> levels;
      for (std::size_t i = 0; i < merged.levels.size(); ++i)
        levels.push_back(sweep_level_from_json(merged.levels[i], "level " + std::to_string(i)));
      if (options.fills.size() != merged.levels.size())
        throw InputError(cl.positional[0] + ": shard.json: context.fills: " + std::to_string(options.fills.size()) +
                         " fills for " + std::to_string(merged.levels.size()) + " levels (expected one per level)");
      write_sweep_outputs(out, tabulate_sweep(levels, base, options), base, options);
    } else if (merged.run.kind == "schedule") {
      write_schedule_outputs(out, merged.levels, context);
    } else {
      throw InputError(cl.positional[0] + ": shard.json: kind '" + merged.run.kind + "' (expected sweep or schedule)");
    }
  } catch (const nlohmann::json::exception&) {
    throw InputError(cl.positional[0] + ": shard.json: context: a field is missing or of the wrong type (expected "
                     "the manifest sloshfem wrote for this run)");
  }
  write_shard_manifest(out, merged.run);
  out.commit();
  if (!cl.quiet)
    std::cerr << "sloshfem merge: " << cl.positional.size() << " shards, " << merged.levels.size() << " levels -> "
              << *cl.out << "\n";
  return 0;
}

}  // namespace sloshfem
