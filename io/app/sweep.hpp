// `sloshfem sweep`: the analysis chain at a range of fill levels, in parallel, with parameter
// tables (CSV, JSON) and a sweep report versus fill level.
#pragma once
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "coupling/equivalent_model.hpp"
#include "fem/tank.hpp"
#include "io/pipeline/pipeline.hpp"
#include "io/pipeline/progress.hpp"
#include "io/results/sweep_tables.hpp"
#include "modal/sloshing_modes.hpp"

namespace sloshfem {

// Mode matching across fill levels: shapes[i] are the shape keys of level i's oscillators (levels in
// ascending fill, oscillators in ascending frequency; an empty key never takes a column). Columns are
// the first `columns` distinct shapes in order of appearance, lowest level first; returns, per level and column, the index of the level's first
// oscillator of that shape, -1 when it has none.
std::vector<std::vector<int>> match_oscillators_by_shape(const std::vector<std::vector<std::string>>& shapes,
                                                         int columns);

// Equivalent-model oscillator of one level with the shape key that identifies it across levels.
struct SweepOscillator {
  std::string shape;           // see oscillator_shapes; empty: never takes a column
  // frequency, its eigenvalue's error estimate, slosh mass, its height, pendulum length, hinge height,
  // damping-ratio estimate and its dashpot c = 2 zeta m omega (NaN without a viscosity), and the
  // error bars of the slosh mass, its height and the hinge height (NaN where none could be given)
  std::vector<double> values;
};

// What one level contributes to its row: the columns before, at and after the oscillators.
struct SweepLevel {
  std::vector<double> head, tail;
  std::vector<SweepOscillator> oscillators;  // ascending frequency
  std::string skipped;  // non-empty: why the level was not computed (its values are NaN)
};

// Shape key of each oscillator of an equivalent model, equal for the same mode family at every
// level: azimuthal number and nodal circles in a tank of revolution, otherwise direction of motion
// and rank among the oscillators of that direction; empty below 1e-6 m_L.
std::vector<std::string> oscillator_shapes(const EquivalentModel& model, const SloshModes& modes);

// The chain (mesh, modes, Stokes-Zhukovsky, reduced model, equivalent models) at one fill.
// `mesh_lock` (may be null) serialises CGAL between threads. Over `budget_seconds` (predicted before
// meshing, or elapsed) the level comes back skipped.
SweepLevel run_sweep_level(const TankProblem& base, bool by_fraction, double fill, std::mutex* mesh_lock,
                           double budget_seconds = kDefaultLevelSeconds, std::uint64_t memory_limit = 0);

// Runs `run(i)` for every i in `indices` on `threads` worker threads; the first exception stops
// the others and is rethrown. `done(k)` (under a lock, in order) after each of them.
void run_in_parallel(const std::vector<std::size_t>& indices, int threads, const std::function<void(std::size_t)>& run,
                     const std::function<void(std::size_t)>& done);

// The table of a complete set of levels (one per options.fills, in order), modes matched by shape.
SweepTable tabulate_sweep(const std::vector<SweepLevel>& levels, const TankProblem& base, const SweepOptions& options);

// run_sweep_level at every fill, then tabulate_sweep.
SweepTable run_sweep(const TankProblem& base, const SweepOptions& options);

// The row values of one finished analysis (coupling stage run) at fill value `fill`: fill,
// depth, m_L, the equivalent-model oscillators with their shape keys, fixed mass, I_l.
SweepLevel sweep_level_of(const TankAnalysis& analysis, double fill);

// A level as JSON (values round-trip exactly; NaN as null) and back (InputError naming `what`).
nlohmann::json sweep_level_json(const SweepLevel& level);
SweepLevel sweep_level_from_json(const nlohmann::json& json, const std::string& what);

// Stages sweep.csv, sweep.json, sweep_report.html and sloshfem_model.m in `out` (the caller, which
// has held the directory's lock since before the first level, commits).
class OutputDirectory;
void write_sweep_outputs(OutputDirectory& out, const SweepTable& table, const TankProblem& base,
                         const SweepOptions& options);

}  // namespace sloshfem
