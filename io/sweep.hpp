// `sloshfem sweep`: the analysis chain at a range of fill levels, in parallel, with parameter
// tables (CSV, JSON) and a sweep report versus fill level.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fem/tank.hpp"

namespace sloshfem {

struct SweepOptions {
  std::vector<double> fills;          // fill values, ascending
  bool by_fraction = true;            // fills are volume fractions (true) or heights [m]
  std::vector<double> gravity_levels;  // extra apparent accelerations [m/s^2] for the frequency table
  int threads = 2;                    // worker threads (meshing itself is serialised)
  bool progress = false;
};

// Parses "A:B:STEP" (inclusive, STEP > 0) into fill values; InputError naming --fill otherwise.
std::vector<double> parse_fill_range(const std::string& text);

// One row per fill level: the columns of the tables. Values of a level without a free surface
// (fraction 1) are null in JSON and empty in CSV.
struct SweepTable {
  std::vector<std::string> columns, units;
  std::vector<std::vector<double>> rows;  // NaN: not defined at that level
};

// Runs the chain (mesh, modes, Stokes-Zhukovsky, reduced model, equivalent models) at every fill.
SweepTable run_sweep(const TankProblem& base, const SweepOptions& options);

std::string sweep_csv(const SweepTable& table);
nlohmann::json sweep_json(const SweepTable& table, const TankProblem& base, const SweepOptions& options);
// Self-contained HTML (inline SVG) with one plot per quantity versus fill level.
std::string sweep_report_html(const SweepTable& table, const TankProblem& base, const SweepOptions& options);

}  // namespace sloshfem
