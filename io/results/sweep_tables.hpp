// The parameter tables of `sloshfem sweep` and of a burn schedule (io/app/sweep.hpp): the table,
// the sweep's options, and the table as CSV and as sweep.json.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "fem/tank.hpp"
#include "io/pipeline/progress.hpp"

namespace sloshfem {

inline constexpr double kDefaultLevelSeconds = 600.0;

struct SweepOptions {
  std::vector<double> fills;          // fill values, ascending
  bool by_fraction = true;            // fills are volume fractions (true) or heights [m]
  std::vector<double> gravity_levels;  // extra apparent accelerations [m/s^2] for the frequency table
  int threads = 2;                    // worker threads (meshing itself is serialised)
  // Wall-clock budget of one level (--level-time): a level predicted to need more before meshing, or
  // still running when it runs out, is skipped and reported (SweepLevel::skipped) instead of hanging
  // the sweep. Infinite: no budget.
  double level_seconds = kDefaultLevelSeconds;
  std::uint64_t memory_limit = 0;     // --max-memory of every level; 0: what is available
  ProgressFunction progress;          // called as fill levels complete ("k of n", k / n)
};

// One row per fill level: the columns of the tables. Values of a level without a free surface
// (fraction 1) are null in JSON and empty in CSV.
struct SweepTable {
  std::vector<std::string> columns, units;
  std::vector<std::vector<double>> rows;  // NaN: not defined at that level
  std::vector<std::string> mode_shapes;   // shape key of lateral_mode1.. (see match_oscillators_by_shape)
  std::vector<std::pair<double, std::string>> skipped;  // fill value and reason of each skipped level
};

// A table cell: 10 significant digits, empty when not defined (NaN).
std::string csv_number(double x);

// The table as CSV: a header of "column [unit]", then one row per level (csv_number cells).
std::string sweep_csv(const SweepTable& table);
// sweep.json (schema sloshfem.sweep/1): the columns with their units and values (NaN as null).
nlohmann::json sweep_json(const SweepTable& table, const TankProblem& base, const SweepOptions& options);

}  // namespace sloshfem
