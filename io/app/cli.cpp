#include "io/app/cli.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "io/results/equivalent_export.hpp"
#include "io/results/gnc_summary.hpp"
#include "coupling/time_integration.hpp"
#include "fem/errors.hpp"
#include "fem/geometry.hpp"
#include "fem/liquid_mesh.hpp"
#include "io/app/analytic_validation.hpp"
#include "io/formats/geometry_input.hpp"
#include "io/pipeline/blas_info.hpp"
#include "io/app/cli_commands.hpp"
#include "io/formats/input_limits.hpp"
#include "io/results/matlab_export.hpp"
#include "io/pipeline/memory_guard.hpp"
#include "io/results/output_files.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/pipeline_axisymmetric.hpp"
#include "io/pipeline/progress.hpp"
#include "io/pipeline/machine_resources.hpp"
#include "io/report/report_html.hpp"
#include "io/results/results_json.hpp"
#include "io/pipeline/stage_guard.hpp"
#include "io/formats/tank_file.hpp"
#include "io/app/validate.hpp"
#include "io/results/vtu_writer.hpp"
#include "io/results/state_space_export.hpp"

namespace sloshfem {
namespace {

// The commands, in the order of the usage text; their options are in the option table
// (io/app/cli_options.hpp).
struct CommandSpec {
  std::string_view name;
  std::string_view arguments;  // the positional arguments and required options
  std::string_view help;
  int (*run)(const CommandLine& cl);
};

const CommandSpec kCommands[] = {
    {"mesh", "TANK.yaml", "mesh the liquid, write mesh.vtu and results.json", run_mesh},
    {"modes", "TANK.yaml", "sloshing modes: results.json, mesh.vtu, modes.vtu", run_modes},
    {"analyze", "TANK.yaml", "everything: modes, alpha/beta, I_l, reduced model, D(omega), state space", run_analyze},
    {"simulate", "TANK.yaml", "time integration of the reduced model (excitation/simulation blocks)", run_simulate},
    {"sweep", "TANK.yaml --fill A:B:STEP", "parameter tables versus fill level: sweep.csv/json, sweep_report.html",
     run_sweep_command},
    {"vehicle", "VEHICLE.yaml", "several tanks on one rigid body (docs/vehicle.md); --schedule: burn schedule tables",
     run_vehicle},
    {"merge", "DIR... --out DIR", "tables of a sharded sweep or schedule from its shard directories", run_merge},
    {"validate", "", "analytic benchmark table; exit 1 if a case fails", run_validate},
};

std::string usage_text() {
  std::string text = "usage: sloshfem <command> [options]\ncommands:\n";
  for (const CommandSpec& c : kCommands) {
    std::string name(c.name), arguments(c.arguments);
    name.resize(9, ' ');
    arguments.resize(std::max<std::size_t>(arguments.size() + 1, 26), ' ');
    text += "  " + name + arguments + std::string(c.help) + "\n";
  }
  text += "options (the tank-file ones override its values; [...]: the commands that read them):\n";
  text += options_usage();
  text += "exit codes: 0 success, 1 a validation case failed, 2 bad input, 3 numerical failure, 4 internal error\n";
  return text;
}

// A bug rather than bad input or a numerical failure (fem/errors.hpp).
constexpr int kInternalErrorExit = 4;

// run_analysis up to `last` with the run's progress covering [0, end].
void analyse(const CommandLine& cl, TankAnalysis& a, Stage last, ProgressDisplay& display, double end,
             int retained_modes = 0) {
  AnalysisRun run;
  run.progress = display.span(0, end);
  run.retained_modes = retained_modes;
  run.quiet = cl.quiet;
  run_analysis(a, last, run);
}

nlohmann::json timings_json(const TankAnalysis& a) {
  nlohmann::json timings;
  for (const auto& [stage, seconds] : a.timings) timings[stage] = seconds;
  return timings;
}

void finish(const CommandLine& cl, ProgressDisplay& display, OutputDirectory& out, nlohmann::json& results,
            const TankAnalysis& a, const std::string& what) {
  results["timings"] = timings_json(a);
  add_meridian_blocks(results, a);
  out.write("results.json", json_text(results));
  out.commit();
  display.finish();
  if (!cl.quiet) std::cerr << "sloshfem " << cl.command << ": " << what << " -> " << out.directory() << "\n";
}

// Messages from libraries (CGAL's assertion text) can span lines, and values from files can hold
// terminal escapes; the contract is one plain line.
std::string one_line(const std::string& text) {
  std::string line = escape_for_message(text);
  while (!line.empty() && line.back() == ' ') line.pop_back();
  return line;
}

}  // namespace

TankAnalysis load_tank(const CommandLine& cl) {
  if (cl.positional.size() != 1) throw InputError("command line: " + cl.command + " expects one TANK.yaml argument");
  TankAnalysis a;
  a.problem = read_tank_file(cl.positional[0]);
  apply_overrides(cl, a.problem);
  run_guarded("input checks", [&] {
    a.geometry = tank_geometry(a.problem);
    check_before_meshing(a.problem, *a.geometry);
  }, cl.quiet);
  a.estimate_errors = cl.command != "mesh";
  a.complete_coupling_modes = true;  // the same modes as `sweep` and `vehicle` (pipeline.hpp)
  a.mesh_only = cl.command == "mesh";
  // Internals dominate the coarse estimate's meshing as much as the fine one's, so that solve
  // finishes late and the factorisation does not wait for it (docs/performance.md, "BLAS").
  if (a.problem.internals.empty()) a.factor_blas_threads = available_workers();
  if (cl.max_memory) a.memory_limit = *cl.max_memory;
  a.time_limit = cl.time_limit.value_or(kDefaultTimeLimit);
  a.coupled_only_state_space = cl.coupled_state_space;
  return a;
}

int run_analyze(const CommandLine& cl) {
  TankAnalysis a = load_tank(cl);
  OutputDirectory out(output_directory(cl, cl.positional[0]));
  ProgressDisplay display(progress_style(cl.quiet));
  const auto run_start = std::chrono::steady_clock::now();
  analyse(cl, a, Stage::coupling, display, kWritingStart);
  display.update("writing output files", kWritingStart);
  const auto writing_start = std::chrono::steady_clock::now();
  out.write("mesh.vtu", mesh_to_vtu(a.mesh));
  nlohmann::json results = results_header(a.problem);
  add_liquid_blocks(results, a.problem, *a.geometry, a.plane, a.mesh, a.mesh_summary);
  if (a.has_free_surface) {
    out.write("modes.vtu", mesh_to_vtu(a.mesh, mode_fields(a)));
    out.write("modes.csv", modes_csv(a));
    add_modes_block(results, a);
  }
  add_coupling_blocks(results, a);
  if (const auto rows = analytic_case_rows(a); !rows.empty()) results["validation"] = validation_json(rows);
  add_meridian_blocks(results, a);  // before the summary and the report: the path, the section mesh
  results["gnc_summary"] = gnc_summary_json(results);
  out.write("gnc_summary.csv", gnc_summary_csv(results["gnc_summary"]));
  if (!a.truncation.rows.empty()) out.write("truncation.csv", a.truncation.csv());
  if (a.dynamic_mass) out.write("dynamic_mass.csv", dynamic_mass_csv(*a.dynamic_mass, dynamic_mass_grid(*a.dynamic_mass, 400)));
  if (a.state_space) {
    const std::pair<const char*, StateSpaceMatrix> matrices[] = {
        {"state_space_A.csv", StateSpaceMatrix::A}, {"state_space_B.csv", StateSpaceMatrix::B},
        {"state_space_C.csv", StateSpaceMatrix::C}, {"state_space_D.csv", StateSpaceMatrix::D}};
    for (const auto& [name, which] : matrices) out.write(name, state_space_csv(*a.state_space, which));
  }
  // The report shows the timings of the stages, all done by now; the total is the wall clock of the
  // whole run (the concurrent coarse solve overlaps the stages, so the stages do not add up to it).
  a.timings["writing"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - writing_start).count();
  a.timings["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  results["timings"] = timings_json(a);
  if (a.state_space) out.write("sloshfem_model.m", matlab_model_script(*a.state_space, results));
  out.write("report.html",
            render_report_html(results, a.has_free_surface
                                            ? make_report_geometry(*a.geometry, a.mesh, a.space.surface_nodes, a.modes.zeta)
                                            : ReportGeometry{}));
  if (a.spring_mass) out.write("equivalent_spring_mass.csv", equivalent_model_csv(a.spring_mass->model, a.equivalent_errors ? &*a.equivalent_errors : nullptr));
  if (a.pendulum) out.write("equivalent_pendulum.csv", equivalent_model_csv(a.pendulum->model, a.equivalent_errors ? &*a.equivalent_errors : nullptr));
  finish(cl, display, out, results, a,
         "I_l / frozen inertia " + format_number(a.stokes_zhukovsky.inertia_ratio()) + ", reduced model N = " +
             std::to_string(a.reduced.num_modes));
  // After the bar's last line, which a warning would otherwise split.
  for (const auto* fit : {&a.spring_mass, &a.pendulum})
    if (*fit && !cl.quiet)
      for (const auto& warning : (*fit)->summary.warnings) std::cerr << "warning: equivalent model: " << warning << "\n";
  return 0;
}

int run_simulate(const CommandLine& cl) {
  if (cl.positional.size() != 1) throw InputError("command line: simulate expects one TANK.yaml argument");
  const SimulationSpec spec = read_simulation_spec(cl.positional[0]);
  if (!(spec.time_step > 0) || !(spec.end_time > 0))
    throw InputError(cl.positional[0] + ": simulation: time_step and end_time are required (expected a map "
                     "{time_step: dt, end_time: T})");
  TankAnalysis a = load_tank(cl);
  if (!a.problem.body)
    throw InputError(cl.positional[0] + ": body: missing (expected a body block: simulate integrates the coupled "
                     "tank + liquid motion)");
  OutputDirectory out(output_directory(cl, cl.positional[0]));
  ProgressDisplay display(progress_style(cl.quiet));
  constexpr double kIntegrationStart = 0.6;
  analyse(cl, a, Stage::coupling, display, kIntegrationStart, spec.modes);
  if (spec.gravity_stiffness != a.reduced.gravity_stiffness)
    a.reduced = build_reduced_model(a.coupling, a.reduced.num_modes, spec.gravity_stiffness);
  TimeIntegrationOptions options;
  options.time_step = spec.time_step;
  options.end_time = spec.end_time;
  options.output_every = spec.output_every;
  display.update("integrating " + std::to_string(int(std::ceil(spec.end_time / spec.time_step))) + " steps",
                 kIntegrationStart);
  TimeIntegrationSummary summary;
  TimeHistory history;
  run_guarded("time integration", [&] { history = integrate_reduced_model(a.reduced, spec.excitations, options, &summary); },
              cl.quiet);
  display.update("writing output files", kWritingStart);
  out.write("time_history.csv", time_history_csv(history));
  nlohmann::json results = results_header(a.problem);
  add_liquid_blocks(results, a.problem, *a.geometry, a.plane, a.mesh, a.mesh_summary);
  if (a.has_free_surface) add_modes_block(results, a);
  add_coupling_blocks(results, a);
  results["simulation"] = {{"time_step", spec.time_step}, {"end_time", spec.end_time},
                           {"excitations", spec.excitations.size()}, {"steps", summary.steps},
                           {"gravity_stiffness", spec.gravity_stiffness}, {"csv", "time_history.csv"},
                           {"report", summary.full_report()}};
  finish(cl, display, out, results, a, std::to_string(summary.steps) + " steps");
  return 0;
}

int run_validate(const CommandLine& cl) {
  if (!cl.positional.empty()) throw InputError("command line: validate takes no file argument");
  const auto rows = run_validation(cl.quick, !cl.quiet && ::isatty(STDERR_FILENO));
  print_validation_table(rows, std::cout);
  const auto failed = std::count_if(rows.begin(), rows.end(), [](const ValidationRow& r) { return !r.passed(); });
  std::cout << (failed ? "FAILED: " : "passed: ") << rows.size() - failed << " of " << rows.size() << " checks\n";
  return failed ? 1 : 0;
}

int run_mesh(const CommandLine& cl) {
  TankAnalysis a = load_tank(cl);
  OutputDirectory out(output_directory(cl, cl.positional[0]));
  ProgressDisplay display(progress_style(cl.quiet));
  analyse(cl, a, Stage::mesh, display, kWritingStart);
  display.update("writing output files", kWritingStart);
  out.write("mesh.vtu", mesh_to_vtu(a.mesh));
  nlohmann::json results = results_header(a.problem);
  add_liquid_blocks(results, a.problem, *a.geometry, a.plane, a.mesh, a.mesh_summary);
  finish(cl, display, out, results, a,
         std::to_string(a.mesh_summary.tetrahedra) + " tetrahedra, min dihedral " +
             format_number(a.mesh_summary.min_dihedral_deg) + " deg");
  return 0;
}

int run_modes(const CommandLine& cl) {
  TankAnalysis a = load_tank(cl);
  OutputDirectory out(output_directory(cl, cl.positional[0]));
  ProgressDisplay display(progress_style(cl.quiet));
  analyse(cl, a, Stage::modes, display, kWritingStart);
  display.update("writing output files", kWritingStart);
  out.write("mesh.vtu", mesh_to_vtu(a.mesh));
  out.write("modes.vtu", mesh_to_vtu(a.mesh, mode_fields(a)));
  nlohmann::json results = results_header(a.problem);
  add_liquid_blocks(results, a.problem, *a.geometry, a.plane, a.mesh, a.mesh_summary);
  add_modes_block(results, a);
  finish(cl, display, out, results, a,
         std::to_string(a.quantities.lambda.size()) + " modes, first " +
             format_number(a.quantities.frequency_hz[0]) + " Hz");
  return 0;
}

int run_cli(int argc, char** argv) {
  install_library_handlers();
  set_blas_threads_unless_fixed(default_blas_threads());
  try {
    const CommandLine cl = parse_command_line(argc, argv);
    if (cl.version) {
      const BlasInfo blas = loaded_blas();
      std::cout << "sloshfem " << SLOSHFEM_VERSION << "\nBLAS: " << blas.vendor << ", " << blas.threads
                << " threads, " << (blas.library.empty() ? "(none)" : blas.library) << "\n";
      return 0;
    }
    if (cl.help || cl.command.empty()) {
      std::cout << usage_text();
      return cl.help ? 0 : 2;
    }
    for (const CommandSpec& c : kCommands)
      if (cl.command == c.name) return c.run(cl);
    throw InputError("command line: unknown command '" + cl.command + "' (see sloshfem --help)");
  } catch (const InputError& e) {
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const DataError& e) {
    // Bad data io did not put a file and key to (fem/errors.hpp): still bad input.
    std::cerr << "error: " << one_line(e.what()) << "\n";
    return 2;
  } catch (const NumericalError& e) {
    std::cerr << "numerical failure: " << one_line(e.what()) << "\n";
    return 3;
  } catch (const std::exception& e) {
    // A broken precondition below io (std::invalid_argument, fem/errors.hpp) or any other
    // unexpected exception: a bug, not bad input.
    std::cerr << "internal error: " << one_line(e.what()) << "\n";
    return kInternalErrorExit;
  }
}

}  // namespace sloshfem
