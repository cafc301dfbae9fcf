// `sloshfem sweep`: the analysis chain at a range of fill levels, in parallel, with parameter
// tables (CSV, JSON) and a sweep report versus fill level.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fem/tank.hpp"
#include "io/progress.hpp"

namespace sloshfem {

struct SweepOptions {
  std::vector<double> fills;          // fill values, ascending
  bool by_fraction = true;            // fills are volume fractions (true) or heights [m]
  std::vector<double> gravity_levels;  // extra apparent accelerations [m/s^2] for the frequency table
  int threads = 2;                    // worker threads (meshing itself is serialised)
  ProgressFunction progress;          // called as fill levels complete ("k of n", k / n)
};

// Parses "A:B:STEP" (inclusive, STEP > 0) into fill values; InputError naming --fill otherwise.
std::vector<double> parse_fill_range(const std::string& text);

// One row per fill level: the columns of the tables. Values of a level without a free surface
// (fraction 1) are null in JSON and empty in CSV.
struct SweepTable {
  std::vector<std::string> columns, units;
  std::vector<std::vector<double>> rows;  // NaN: not defined at that level
  std::vector<std::string> mode_shapes;   // shape key of lateral_mode1.. (see match_oscillators_by_shape)
};

// Mode matching across fill levels: shapes[i] are the shape keys of level i's oscillators (levels in
// ascending fill, oscillators in ascending frequency; an empty key never takes a column). Columns are
// the first `columns` distinct shapes of the lowest level that has any; returns, per level and column, the index of the level's first
// oscillator of that shape, -1 when it has none.
std::vector<std::vector<int>> match_oscillators_by_shape(const std::vector<std::vector<std::string>>& shapes,
                                                         int columns);

// Runs the chain (mesh, modes, Stokes-Zhukovsky, reduced model, equivalent models) at every fill.
SweepTable run_sweep(const TankProblem& base, const SweepOptions& options);

std::string sweep_csv(const SweepTable& table);
nlohmann::json sweep_json(const SweepTable& table, const TankProblem& base, const SweepOptions& options);
// Self-contained HTML (inline SVG) with one plot per quantity versus fill level.
std::string sweep_report_html(const SweepTable& table, const TankProblem& base, const SweepOptions& options);

}  // namespace sloshfem
